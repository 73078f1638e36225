//! Helpers shared by the solver tests (`mod solver_support;`). Compiled on
//! its own too, as an empty test target.
#![allow(dead_code)]

use gne_core::mcp::Mcp;

/// Largest difference between the hand-written Jacobian and central finite
/// differences of `F` at `z`, relative to `1 + |entry|`; entries outside the
/// pattern must have a zero finite difference.
pub fn jacobian_fd_error<P: Mcp + ?Sized>(problem: &mut P, z: &[f64]) -> f64 {
    let n = problem.dim();
    let pattern = problem.pattern().clone();
    let mut f = vec![0.0; n];
    let mut jac = vec![0.0; pattern.nnz()];
    problem.residual_and_jacobian(z, &mut f, &mut jac);
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    let mut worst = 0.0f64;
    for col in 0..n {
        let h = 1e-6 * (1.0 + z[col].abs());
        let mut zp = z.to_vec();
        let mut zm = z.to_vec();
        zp[col] += h;
        zm[col] -= h;
        problem.residual(&zp, &mut fp);
        problem.residual(&zm, &mut fm);
        for row in 0..n {
            let fd = (fp[row] - fm[row]) / (2.0 * h);
            let exact = pattern.position(row, col).map_or(0.0, |k| jac[k]);
            worst = worst.max((fd - exact).abs() / (1.0 + exact.abs()));
        }
    }
    worst
}

/// `max_i |z_i - min(max(z_i - F_i, l_i), u_i)|`, written out again here so
/// that the tests do not trust the library's own residual.
pub fn natural_residual_independent(l: &[f64], u: &[f64], z: &[f64], f: &[f64]) -> f64 {
    let mut worst = 0.0f64;
    for i in 0..z.len() {
        let mut p = z[i] - f[i];
        if p < l[i] {
            p = l[i];
        }
        if p > u[i] {
            p = u[i];
        }
        let r = (z[i] - p).abs();
        if r.is_nan() {
            return f64::INFINITY;
        }
        worst = worst.max(r);
    }
    worst
}
