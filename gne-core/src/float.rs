//! Floating-point helpers that do not let a NaN disappear.
//!
//! `f64::max(NaN, x)` is `x` (IEEE `maxNum`), so a fold over `f64::max` turns
//! a NaN residual into a plausible small number. Every maximum that judges
//! whether something converged goes through [`max_keep_nan`] instead.

/// `max(a, b)`, but NaN if either is NaN.
#[inline]
pub(crate) fn max_keep_nan(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// `max_i |v_i|` (0 for an empty slice), NaN if any entry is NaN.
pub(crate) fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| max_keep_nan(m, x.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_survives_in_any_position() {
        assert!(max_abs(&[f64::NAN, 1.0, 2.0]).is_nan());
        assert!(max_abs(&[1.0, f64::NAN]).is_nan());
        assert_eq!(max_abs(&[1.0, -3.0, 2.0]), 3.0);
        assert_eq!(max_abs(&[]), 0.0);
        assert_eq!(max_abs(&[f64::NEG_INFINITY]), f64::INFINITY);
    }
}
