//! Least squares with some variables nonnegative (Lawson and Hanson's
//! active-set method, with free variables always in the passive set). Used to
//! estimate a player's multipliers from a primal point.

use nalgebra::{DMatrix, DVector};

/// Minimises `|C y - b|_2` subject to `y_j >= 0` where `nonneg[j]`.
///
/// Rank-deficient `C` is handled by minimum-norm subproblem solutions (SVD);
/// the iteration count is capped, so degenerate problems end with a
/// feasible, possibly suboptimal, `y`.
pub(crate) fn bounded_least_squares(
    c: &DMatrix<f64>,
    b: &DVector<f64>,
    nonneg: &[bool],
) -> DVector<f64> {
    let p = c.ncols();
    debug_assert_eq!(nonneg.len(), p);
    let mut passive: Vec<bool> = nonneg.iter().map(|&nn| !nn).collect();
    let solve_on = |passive: &[bool]| -> DVector<f64> {
        let idx: Vec<usize> = (0..p).filter(|&j| passive[j]).collect();
        let mut full = DVector::zeros(p);
        if idx.is_empty() {
            return full;
        }
        let sub = c.select_columns(&idx);
        let svd = sub.svd(true, true);
        let largest = svd.singular_values.max();
        let eps = largest * 1e-12 * (c.nrows().max(idx.len()) as f64);
        if let Ok(s) = svd.solve(b, eps) {
            for (k, &j) in idx.iter().enumerate() {
                full[j] = s[k];
            }
        }
        full
    };
    let mut y = solve_on(&passive);
    let scale = 1.0 + (c.transpose() * b).amax();
    let limit = 3 * p + 10;
    for _ in 0..limit {
        let w = c.transpose() * (b - c * &y);
        let entering = (0..p)
            .filter(|&j| nonneg[j] && !passive[j] && w[j] > 1e-12 * scale)
            .max_by(|&i, &j| w[i].total_cmp(&w[j]));
        let Some(j) = entering else { break };
        passive[j] = true;
        for _ in 0..limit {
            let s = solve_on(&passive);
            let blocking: Vec<usize> = (0..p)
                .filter(|&k| nonneg[k] && passive[k] && s[k] <= 0.0)
                .collect();
            if blocking.is_empty() {
                y = s;
                break;
            }
            let step = blocking
                .iter()
                .map(|&k| {
                    if y[k] - s[k] > 0.0 {
                        y[k] / (y[k] - s[k])
                    } else {
                        0.0
                    }
                })
                .fold(1.0f64, f64::min);
            y += (s - &y) * step;
            for k in 0..p {
                if nonneg[k] && passive[k] && y[k] <= 1e-14 * scale {
                    passive[k] = false;
                    y[k] = 0.0;
                }
            }
        }
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_enumeration_of_active_sets() {
        // min |C y - b| with y0 free, y1, y2 >= 0: compare with brute force
        // over which nonnegative variables are zero.
        let c = DMatrix::from_row_slice(
            4,
            3,
            &[1.0, 2.0, 0.0, 0.5, -1.0, 1.0, 0.0, 1.0, 3.0, 2.0, 0.0, -1.0],
        );
        for b in [
            [1.0, -2.0, 0.5, 3.0],
            [-1.0, 4.0, -2.0, 0.0],
            [0.3, 0.3, -5.0, 1.0],
        ] {
            let b = DVector::from_row_slice(&b);
            let y = bounded_least_squares(&c, &b, &[false, true, true]);
            assert!(y[1] >= 0.0 && y[2] >= 0.0);
            let obj = |y: &DVector<f64>| (&c * y - &b).norm();
            let mut best = f64::INFINITY;
            for mask in 0..4u32 {
                let idx: Vec<usize> = (0..3)
                    .filter(|&j| j == 0 || mask & (1 << (j - 1)) != 0)
                    .collect();
                let sub = c.select_columns(&idx);
                let s = sub.clone().svd(true, true).solve(&b, 1e-14).unwrap();
                let mut full = DVector::zeros(3);
                for (k, &j) in idx.iter().enumerate() {
                    full[j] = s[k];
                }
                if full[1] >= -1e-12 && full[2] >= -1e-12 {
                    best = best.min(obj(&full));
                }
            }
            assert!((obj(&y) - best).abs() < 1e-10, "{} vs {best}", obj(&y));
        }
    }
}
