//! Affine integer forms `c + sum a_s * s` over named symbols (loop
//! variables, the player index, integer parameters), used to decide at
//! compile time whether an index stays inside a range, and to tell apart
//! stage references that can never coincide (`x[k]` and `x[k + 1]`).

use std::collections::BTreeMap;
use std::fmt;

/// `constant + sum coeff * symbol`, kept canonical (no zero coefficients).
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct Affine {
    /// Non-zero coefficients by symbol name.
    pub terms: BTreeMap<String, i64>,
    /// The constant part.
    pub constant: i64,
}

impl Affine {
    /// The constant `c`.
    pub fn constant(c: i64) -> Self {
        Affine {
            terms: BTreeMap::new(),
            constant: c,
        }
    }

    /// The symbol `s`.
    pub fn symbol(s: &str) -> Self {
        let mut terms = BTreeMap::new();
        terms.insert(s.to_string(), 1);
        Affine { terms, constant: 0 }
    }

    /// The constant value, if there are no symbols.
    pub fn as_constant(&self) -> Option<i64> {
        self.terms.is_empty().then_some(self.constant)
    }

    /// Coefficient of `s` (zero if absent).
    pub fn coeff(&self, s: &str) -> i64 {
        self.terms.get(s).copied().unwrap_or(0)
    }

    /// `self + other`.
    pub fn add(&self, other: &Affine) -> Option<Affine> {
        self.combine(other, 1)
    }

    /// `self - other`.
    pub fn sub(&self, other: &Affine) -> Option<Affine> {
        self.combine(other, -1)
    }

    fn combine(&self, other: &Affine, sign: i64) -> Option<Affine> {
        let mut out = self.clone();
        out.constant = out
            .constant
            .checked_add(other.constant.checked_mul(sign)?)?;
        for (s, a) in &other.terms {
            let e = out.terms.entry(s.clone()).or_insert(0);
            *e = e.checked_add(a.checked_mul(sign)?)?;
        }
        out.terms.retain(|_, a| *a != 0);
        Some(out)
    }

    /// `factor * self`.
    pub fn scale(&self, factor: i64) -> Option<Affine> {
        let mut out = Affine::constant(self.constant.checked_mul(factor)?);
        for (s, a) in &self.terms {
            out.terms.insert(s.clone(), a.checked_mul(factor)?);
        }
        out.terms.retain(|_, a| *a != 0);
        Some(out)
    }

    /// Replaces symbol `s` by `by`.
    pub fn substitute(&self, s: &str, by: &Affine) -> Option<Affine> {
        let a = self.coeff(s);
        if a == 0 {
            return Some(self.clone());
        }
        let mut rest = self.clone();
        rest.terms.remove(s);
        rest.add(&by.scale(a)?)
    }
}

impl fmt::Display for Affine {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut first = true;
        for (s, a) in &self.terms {
            let (sign, mag) = if *a < 0 { ("-", -a) } else { ("+", *a) };
            match (first, sign) {
                (true, "-") => write!(f, "-")?,
                (true, _) => {}
                (false, _) => write!(f, " {sign} ")?,
            }
            if mag == 1 {
                write!(f, "{s}")?;
            } else {
                write!(f, "{mag} * {s}")?;
            }
            first = false;
        }
        if first {
            write!(f, "{}", self.constant)
        } else if self.constant > 0 {
            write!(f, " + {}", self.constant)
        } else if self.constant < 0 {
            write!(f, " - {}", -self.constant)
        } else {
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_and_display() {
        let k1 = Affine::symbol("k").add(&Affine::constant(1)).unwrap();
        assert_eq!(k1.to_string(), "k + 1");
        let n = Affine::symbol("horizon");
        let d = n.sub(&k1).unwrap();
        assert_eq!(d.to_string(), "horizon - k - 1");
        let s = d
            .substitute("k", &n.sub(&Affine::constant(1)).unwrap())
            .unwrap();
        assert_eq!(s.as_constant(), Some(0));
        assert_eq!(Affine::symbol("k").scale(-2).unwrap().to_string(), "-2 * k");
        assert_eq!(Affine::constant(-3).to_string(), "-3");
    }
}
