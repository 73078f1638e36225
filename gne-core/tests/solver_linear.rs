//! The solver keeps the pivot sequence of its last LU factorization and
//! reuses it while it stays accurate. These tests reuse one solver across
//! problems that need different pivots and check every answer against
//! nalgebra's dense solve.

use gne_core::mcp::{ClosureMcp, JacobianPattern};
use gne_core::solver::{Solver, SolverSettings};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Free linear problem `F(z) = A z - b` on the dense pattern.
// The closures' types can only be named as `impl FnMut`.
#[allow(clippy::type_complexity)]
fn linear(
    a: DMatrix<f64>,
    b: DVector<f64>,
) -> ClosureMcp<impl FnMut(&[f64], &mut [f64]), impl FnMut(&[f64], &mut [f64])> {
    let n = b.len();
    let a2 = a.clone();
    ClosureMcp::new(
        vec![f64::NEG_INFINITY; n],
        vec![f64::INFINITY; n],
        JacobianPattern::dense(n),
        move |z: &[f64], f: &mut [f64]| {
            for i in 0..n {
                f[i] = (0..n).map(|j| a[(i, j)] * z[j]).sum::<f64>() - b[i];
            }
        },
        move |_z: &[f64], jac: &mut [f64]| jac.copy_from_slice(a2.as_slice()),
    )
    .unwrap()
}

#[test]
fn permuted_matrices_force_new_pivots_and_are_solved_exactly() {
    // A_k = P_k D: each permutation puts the nonzeros elsewhere, so the
    // previous pivot positions hold exact zeros and must be rejected.
    let n = 4;
    let perms = [
        [0, 1, 2, 3],
        [1, 0, 3, 2],
        [3, 2, 1, 0],
        [2, 3, 0, 1],
        [0, 1, 2, 3],
    ];
    let mut solver = Solver::new(&JacobianPattern::dense(n), SolverSettings::default()).unwrap();
    let mut pivots = Vec::new();
    for (k, perm) in perms.iter().enumerate() {
        let mut a = DMatrix::zeros(n, n);
        for (row, &col) in perm.iter().enumerate() {
            a[(row, col)] = 1.0 + row as f64 + k as f64;
        }
        let b = DVector::from_fn(n, |i, _| i as f64 - 1.5);
        let exact = a.clone().lu().solve(&b).unwrap();
        let mut problem = linear(a, b);
        let report = solver.solve(&mut problem, &[0.0; 4]).unwrap();
        assert!(report.is_solved(), "{k}: {:?}", report.status);
        for i in 0..n {
            assert!(
                (report.z[i] - exact[i]).abs() < 1e-12,
                "{k}: {:?} vs {exact}",
                report.z
            );
        }
        pivots.push(report.pivoted_factorizations);
    }
    assert!(
        pivots[1..4].iter().all(|&p| p >= 1),
        "each new permutation needs new pivots: {pivots:?}"
    );
}

#[test]
fn pivots_are_reused_for_similar_matrices() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let n = 12;
    let base = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            6.0
        } else {
            rng.random_range(-1.0..1.0)
        }
    });
    let mut solver = Solver::new(&JacobianPattern::dense(n), SolverSettings::default()).unwrap();
    let mut total_pivots = 0;
    for k in 0..20 {
        let a = base.map(|v| v * (1.0 + 0.01 * rng.random_range(-1.0..1.0)));
        let b = DVector::from_fn(n, |_, _| rng.random_range(-1.0..1.0));
        let exact = a.clone().lu().solve(&b).unwrap();
        let mut problem = linear(a, b);
        let report = solver.solve(&mut problem, &vec![0.0; n]).unwrap();
        assert!(report.is_solved());
        assert!(
            (DVector::from_column_slice(&report.z) - &exact).amax() < 1e-12,
            "{k}"
        );
        total_pivots += report.pivoted_factorizations;
    }
    assert_eq!(
        total_pivots, 1,
        "only the first factorization needs pivoting"
    );
}

#[test]
fn ill_conditioned_matrices_stay_accurate() {
    // Hilbert-like matrices (condition numbers up to ~1e10 here): the
    // refactorization may only be used if its backward error is tiny.
    let mut solver = Solver::new(&JacobianPattern::dense(7), SolverSettings::default()).unwrap();
    for shift in [0.0, 1e-3, 0.5, 0.0] {
        let a = DMatrix::from_fn(7, 7, |i, j| {
            1.0 / (i + j + 1) as f64 + if i == j { shift } else { 0.0 }
        });
        let x_true = DVector::from_fn(7, |i, _| (i as f64).sin());
        let b = &a * &x_true;
        let mut problem = linear(a.clone(), b.clone());
        let settings = SolverSettings {
            tolerance: 1e-12,
            ..Default::default()
        };
        *solver.settings_mut() = settings;
        let report = solver.solve(&mut problem, &[0.0; 7]).unwrap();
        assert!(report.is_solved(), "{shift}: {:?}", report.status);
        let residual = (&a * DVector::from_column_slice(&report.z) - &b).amax();
        assert!(residual <= 1e-12, "{shift}: residual {residual}");
    }
}

#[test]
fn large_grid_obstacle_problem_with_dense_factors_is_solved() {
    // 64 x 64 five-point Laplacian (an M-matrix: the LCP has one solution)
    // pushed onto an obstacle. Its LU factors are dense enough that, when
    // allowed, the solver switches to faer's supernodal LU. Both paths are
    // checked by recomputing F and the complementarity conditions here.
    let m = 64;
    let n = m * m;
    let idx = |i: usize, j: usize| i + m * j;
    let mut entries = Vec::new();
    for j in 0..m {
        for i in 0..m {
            let k = idx(i, j);
            entries.push((k, k));
            if i > 0 {
                entries.push((k, idx(i - 1, j)));
            }
            if i + 1 < m {
                entries.push((k, idx(i + 1, j)));
            }
            if j > 0 {
                entries.push((k, idx(i, j - 1)));
            }
            if j + 1 < m {
                entries.push((k, idx(i, j + 1)));
            }
        }
    }
    let pattern = JacobianPattern::from_entries(n, &entries).unwrap();
    let apply = move |z: &[f64], f: &mut [f64]| {
        for j in 0..m {
            for i in 0..m {
                let k = idx(i, j);
                let mut v = 4.0 * z[k];
                if i > 0 {
                    v -= z[k - 1];
                }
                if i + 1 < m {
                    v -= z[k + 1];
                }
                if j > 0 {
                    v -= z[k - m];
                }
                if j + 1 < m {
                    v -= z[k + m];
                }
                f[k] = v + 0.05;
            }
        }
    };
    let lower: Vec<f64> = (0..n)
        .map(|k| {
            let (x, y) = (
                (k % m) as f64 / m as f64 - 0.5,
                (k / m) as f64 / m as f64 - 0.5,
            );
            -2.0 + 4.0 * (x * x + y * y)
        })
        .collect();
    let p = pattern.clone();
    let mut problem = ClosureMcp::new(
        lower.clone(),
        vec![f64::INFINITY; n],
        pattern.clone(),
        apply,
        move |_z: &[f64], jac: &mut [f64]| {
            for (k, (r, c)) in p.entries().enumerate() {
                jac[k] = if r == c { 4.0 } else { -1.0 };
            }
        },
    )
    .unwrap();
    for supernodal_lu in [true, false] {
        let settings = SolverSettings {
            supernodal_lu,
            ..Default::default()
        };
        let mut solver = Solver::new(&pattern, settings).unwrap();
        let report = solver.solve(&mut problem, &vec![0.0; n]).unwrap();
        assert!(report.is_solved(), "{:?}", report.status);
        if supernodal_lu {
            assert_eq!(
                report.pivoted_factorizations, report.factorizations,
                "the supernodal LU pivots at every factorization"
            );
        } else {
            assert!(report.pivoted_factorizations < report.factorizations);
        }
        let mut f = vec![0.0; n];
        apply(&report.z, &mut f);
        let mut contact = 0;
        for k in 0..n {
            let gap = report.z[k] - lower[k];
            assert!(gap >= -1e-8, "below the obstacle at {k}");
            assert!(f[k] >= -1e-8, "F < 0 at {k}");
            assert!(gap.min(f[k]).abs() <= 1e-8, "not complementary at {k}");
            contact += usize::from(gap.abs() <= 1e-8);
        }
        assert!(
            contact > 0 && contact < n,
            "partial contact expected, got {contact}"
        );
    }
}
