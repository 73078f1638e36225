//! Lifting scalar functions known in `f64` to any dual-number type.
//!
//! A dual number of derivative order `n` (`D::NDERIV`) is a truncated
//! polynomial: with `d = x - x.re()` (zero real part), `d^(n+1) = 0`. So a
//! scalar function `f` applied to `x` is *exactly* its Taylor polynomial
//! `f(x0) + f'(x0) d + f''(x0) d^2 / 2 + ...` of degree `n`. Computing the
//! Taylor coefficients in `f64` and combining them with the powers of `d`
//! costs one unary chain rule (for second order) however complicated `f`
//! is, which is what makes the many logistic terms of the smoothed curvature
//! cheap inside Newton iterations.

use num_dual::DualNum;

/// Powers of the displacement `d = x - x0` of a dual number from its real
/// part, divided by their factorials.
///
/// `d^2 / 2 = cosh(d) - 1` and `d^3 / 6 = sinh(d) - d` exactly (the higher
/// terms vanish for orders up to three): one unary chain rule each, which
/// for second-order vector duals costs one outer product instead of the two
/// of `d * d`.
#[derive(Clone, Copy)]
pub(crate) struct Powers<D> {
    d: D,
    half_d2: Option<D>,
    sixth_d3: Option<D>,
}

impl<D: DualNum<Primitive = f64> + Copy> Powers<D> {
    /// The powers of `x - x.re()`, or `None` if `D` has derivatives of an
    /// order above three (then the caller evaluates directly).
    #[inline]
    pub(crate) fn new(x: D) -> Option<Self> {
        let d = x - x.re();
        let (half_d2, sixth_d3) = match D::NDERIV {
            0 | 1 => (None, None),
            2 => (Some(d.cosh() - 1.0), None),
            3 => (Some(d.cosh() - 1.0), Some(d.sinh() - d)),
            _ => return None,
        };
        Some(Self {
            d,
            half_d2,
            sixth_d3,
        })
    }

    /// `f(x)` from `c = [f(x0), f'(x0), f''(x0), f'''(x0)]`.
    #[inline]
    pub(crate) fn lift(&self, c: [f64; 4]) -> D {
        if D::NDERIV == 0 {
            return D::from(c[0]);
        }
        let mut r = self.d * c[1] + c[0];
        if let Some(h2) = self.half_d2 {
            r += h2 * c[2];
        }
        if let Some(s3) = self.sixth_d3 {
            r += s3 * c[3];
        }
        r
    }
}

/// A function of a dual number that is either exactly constant near the
/// point (all its Taylor coefficients beyond the value vanish) or a dual
/// number. Arithmetic with a constant is an `f64` operation (or none at
/// all for `0` and `1`), far cheaper than a dual product for second-order
/// vector duals, and gives the same numbers.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Local<D> {
    /// The value, with derivatives exactly zero.
    Constant(f64),
    /// A varying value.
    Varying(D),
}

/// Logistic function and its derivatives, and softplus, at one argument,
/// computed without overflow for any `z`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LogisticJet {
    /// `softplus(z) = ln(1 + e^z)`.
    pub softplus: f64,
    /// `sigma(z) = 1 / (1 + e^-z)`.
    pub sigma: f64,
    /// `sigma'(z)`.
    pub d1: f64,
    /// `sigma''(z)`.
    pub d2: f64,
    /// `sigma'''(z)`.
    pub d3: f64,
}

impl LogisticJet {
    /// Everything from a single `exp(-|z|)`, which never overflows.
    #[inline]
    pub(crate) fn at(z: f64) -> Self {
        let e = (-z.abs()).exp();
        let inv = 1.0 / (1.0 + e);
        // sigma(|z|) = 1 / (1 + e), sigma(-|z|) = e / (1 + e).
        let sigma = if z >= 0.0 { inv } else { e * inv };
        // sigma' = sigma (1 - sigma) = e / (1 + e)^2, symmetric in z.
        let d1 = e * inv * inv;
        // sigma'' = -sigma' tanh(z / 2), tanh(|z| / 2) = (1 - e) / (1 + e).
        let tanh_half = (1.0 - e) * inv;
        let d2 = if z >= 0.0 {
            -d1 * tanh_half
        } else {
            d1 * tanh_half
        };
        // sigma''' = sigma' (1 - 6 sigma').
        let d3 = d1 * (1.0 - 6.0 * d1);
        let softplus = z.max(0.0) + e.ln_1p();
        Self {
            softplus,
            sigma,
            d1,
            d2,
            d3,
        }
    }
}

/// `logistic(z)` evaluated directly in dual arithmetic, stable for any `z`
/// (used for dual types of an order above three).
pub(crate) fn logistic_dual<D: DualNum<Primitive = f64> + Copy>(z: D) -> D {
    if z.re() >= 0.0 {
        ((-z).exp() + 1.0).recip()
    } else {
        let e = z.exp();
        e / (e + 1.0)
    }
}

/// `softplus(z) = ln(1 + e^z)` evaluated directly in dual arithmetic, stable
/// for any `z`.
pub(crate) fn softplus_dual<D: DualNum<Primitive = f64> + Copy>(z: D) -> D {
    if z.re() >= 0.0 {
        z + (-z).exp().ln_1p()
    } else {
        z.exp().ln_1p()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::{Dual2_64, Dual3_64, Dual64};

    #[test]
    fn jet_is_finite_and_saturates_for_huge_arguments() {
        for z in [-1e308, -800.0, -40.0, 40.0, 800.0, 1e308] {
            let j = LogisticJet::at(z);
            assert!(j.sigma.is_finite() && j.d1.is_finite() && j.d2.is_finite());
            assert!(j.softplus.is_finite());
        }
        assert_eq!(LogisticJet::at(800.0).sigma, 1.0);
        assert_eq!(LogisticJet::at(-800.0).sigma, 0.0);
        assert_eq!(LogisticJet::at(800.0).softplus, 800.0);
        assert_eq!(LogisticJet::at(-800.0).softplus, 0.0);
    }

    #[test]
    fn jet_matches_naive_formulas_where_they_are_accurate() {
        for z in [-5.0_f64, -1.3, -0.2, 0.0, 0.4, 2.0, 7.5] {
            let j = LogisticJet::at(z);
            let s = 1.0 / (1.0 + (-z).exp());
            assert!((j.sigma - s).abs() < 1e-15);
            assert!((j.d1 - s * (1.0 - s)).abs() < 1e-15);
            assert!((j.d2 - s * (1.0 - s) * (1.0 - 2.0 * s)).abs() < 1e-15);
            let d3 = s * (1.0 - s) * (1.0 - 6.0 * s + 6.0 * s * s);
            assert!((j.d3 - d3).abs() < 1e-15);
            assert!((j.softplus - (1.0 + z.exp()).ln()).abs() < 1e-14);
        }
    }

    #[test]
    fn lifting_reproduces_native_dual_functions() {
        // f = exp: all Taylor coefficients equal exp(x0).
        let x0: f64 = 0.37;
        let e = x0.exp();
        let c = [e, e, e, e];
        let x1 = Dual64::from_re(x0).derivative();
        let x2 = Dual2_64::from_re(x0).derivative();
        let x3 = Dual3_64::from_re(x0).derivative();
        let (l1, l2, l3) = (
            Powers::new(x1).unwrap().lift(c),
            Powers::new(x2).unwrap().lift(c),
            Powers::new(x3).unwrap().lift(c),
        );
        let (n1, n2, n3) = (x1.exp(), x2.exp(), x3.exp());
        assert!((l1.re - n1.re).abs() < 1e-15 && (l1.eps - n1.eps).abs() < 1e-15);
        assert!((l2.v1 - n2.v1).abs() < 1e-15 && (l2.v2 - n2.v2).abs() < 1e-15);
        assert!((l3.v2 - n3.v2).abs() < 1e-15 && (l3.v3 - n3.v3).abs() < 1e-15);
    }

    #[test]
    fn direct_dual_logistic_and_softplus_are_stable() {
        for z in [-900.0, -3.0, 0.0, 2.5, 900.0] {
            let x = Dual2_64::from_re(z).derivative();
            let (s, p) = (logistic_dual(x), softplus_dual(x));
            let j = LogisticJet::at(z);
            assert!((s.re - j.sigma).abs() < 1e-15 && (s.v1 - j.d1).abs() < 1e-15);
            assert!((s.v2 - j.d2).abs() < 1e-15);
            assert!((p.re - j.softplus).abs() < 1e-13 && (p.v1 - j.sigma).abs() < 1e-15);
            assert!((p.v2 - j.d1).abs() < 1e-15);
        }
    }
}
