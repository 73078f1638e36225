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
///
/// Four lanes of `if a > m { a } else { m }` (a comparison with NaN is
/// false, so this alone would skip a NaN) and a separate NaN flag per lane,
/// so that it vectorises; a fold over [`max_keep_nan`] branched per entry
/// and was about a third of a backward-error check on the racing game.
pub(crate) fn max_abs(v: &[f64]) -> f64 {
    let mut lanes = [0.0f64; 4];
    let mut nan = [false; 4];
    let chunks = v.chunks_exact(4);
    let tail = chunks.remainder();
    for chunk in chunks {
        for ((m, n), &x) in lanes.iter_mut().zip(&mut nan).zip(chunk) {
            let a = x.abs();
            *n |= a.is_nan();
            *m = if a > *m { a } else { *m };
        }
    }
    for ((m, n), &x) in lanes.iter_mut().zip(&mut nan).zip(tail) {
        let a = x.abs();
        *n |= a.is_nan();
        *m = if a > *m { a } else { *m };
    }
    if nan.iter().any(|&n| n) {
        return f64::NAN;
    }
    lanes.iter().fold(0.0, |m, &l| if l > m { l } else { m })
}

/// Whether every entry is finite, in one branch-free pass: `v * 0` is 0 for
/// finite `v` and NaN otherwise, so a sum of them is 0 exactly when every
/// entry is finite (four lanes, so that it vectorises; `iter().all` with
/// `is_finite` branches per entry and cost 3% of a warm racing solve on the
/// Jacobian's 2 022 entries).
pub(crate) fn all_finite(v: &[f64]) -> bool {
    all_finite_parts(&[v])
}

/// [`all_finite`] of several slices, in one sum.
pub(crate) fn all_finite_parts(parts: &[&[f64]]) -> bool {
    let mut lanes = [0.0f64; 4];
    for v in parts {
        let chunks = v.chunks_exact(4);
        let tail = chunks.remainder();
        for chunk in chunks {
            for (l, &x) in lanes.iter_mut().zip(chunk) {
                *l += x * 0.0;
            }
        }
        for (l, &x) in lanes.iter_mut().zip(tail) {
            *l += x * 0.0;
        }
    }
    lanes.iter().sum::<f64>() == 0.0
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
        // Every position of the lanes and the tail, and every size.
        for len in 1..11 {
            let v: Vec<f64> = (0..len).map(|i| (i as f64 - 4.5) * 0.5).collect();
            let expected = v.iter().map(|x| x.abs()).fold(0.0, f64::max);
            assert_eq!(max_abs(&v), expected, "len {len}");
            for i in 0..len {
                let mut w = v.clone();
                w[i] = f64::NAN;
                assert!(max_abs(&w).is_nan(), "NaN at {i} of {len}");
                w[i] = -7.0;
                assert_eq!(max_abs(&w), 7.0, "largest at {i} of {len}");
                w[i] = f64::NEG_INFINITY;
                assert_eq!(max_abs(&w), f64::INFINITY);
            }
        }
    }

    #[test]
    fn all_finite_sees_every_position_and_kind() {
        let v: Vec<f64> = (0..11).map(|i| i as f64 - 5.0).collect();
        assert!(all_finite(&v) && all_finite(&[]));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for i in 0..v.len() {
                let mut w = v.clone();
                w[i] = bad;
                assert!(!all_finite(&w), "{bad} at {i}");
            }
        }
        assert!(all_finite(&[f64::MAX, -f64::MAX, f64::MIN_POSITIVE]));
        assert!(all_finite_parts(&[&v, &[], &v[..3]]));
        assert!(!all_finite_parts(&[&v, &[1.0, f64::NAN], &v[..3]]));
    }
}
