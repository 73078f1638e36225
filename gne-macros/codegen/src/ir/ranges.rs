//! Compile-time range checks of indices, where decidable: the smallest and
//! largest value of an affine index over its loops (and the player index),
//! compared with an affine range. Undecidable cases are checked at runtime,
//! when the structure is built.

use super::IntExpr;
use super::affine::Affine;
use super::scope::Scope;

impl Scope<'_, '_> {
    /// `Some(reason)` if `idx` certainly leaves `start..end` (or `..=`) for
    /// some iteration of its loops.
    pub fn check_in_range(
        &self,
        idx: &IntExpr,
        start: &IntExpr,
        end: &IntExpr,
        inclusive: bool,
    ) -> Option<String> {
        let a = idx.affine.as_ref()?;
        let first = start.affine.as_ref()?;
        let last = if inclusive {
            end.affine.clone()?
        } else {
            end.affine.as_ref()?.sub(&Affine::constant(1))?
        };
        let (min, max) = self.extremes(a)?;
        if let Some(d) = min.sub(first).and_then(|d| d.as_constant())
            && d < 0
        {
            return Some(format!("its smallest value is {min}, below {first}"));
        }
        if let Some(d) = last.sub(&max).and_then(|d| d.as_constant())
            && d < 0
        {
            return Some(format!("its largest value is {max}, above {last}"));
        }
        None
    }

    /// Smallest and largest value of `a` over the enclosing loops and the
    /// player index, as affine forms of the parameters.
    fn extremes(&self, a: &Affine) -> Option<(Affine, Affine)> {
        let mut min = a.clone();
        let mut max = a.clone();
        let mut vars: Vec<(String, Affine, Affine)> = Vec::new();
        for l in &self.loops {
            let lo = l.start.affine.clone();
            let hi = if l.inclusive {
                l.end.affine.clone()
            } else {
                l.end
                    .affine
                    .as_ref()
                    .and_then(|e| e.sub(&Affine::constant(1)))
            };
            match (lo, hi) {
                (Some(lo), Some(hi)) => vars.push((l.var.to_string(), lo, hi)),
                _ => {
                    if a.coeff(&l.var.to_string()) != 0 {
                        return None;
                    }
                    vars.push((l.var.to_string(), Affine::symbol("?"), Affine::symbol("?")));
                }
            }
        }
        if let Some((i, n)) = self.index_var() {
            vars.insert(
                0,
                (
                    i.to_string(),
                    Affine::constant(0),
                    Affine::constant(n as i64 - 1),
                ),
            );
        }
        for (name, lo, hi) in vars.iter().rev() {
            if min.coeff(name) != 0 {
                min = min.substitute(name, if min.coeff(name) > 0 { lo } else { hi })?;
            }
            if max.coeff(name) != 0 {
                max = max.substitute(name, if max.coeff(name) > 0 { hi } else { lo })?;
            }
        }
        if min.coeff("?") != 0 || max.coeff("?") != 0 {
            return None;
        }
        Some((min, max))
    }
}
