//! Random LCPs and box-constrained affine MCPs with P-matrices: the solution
//! is unique, so the solver's answer is compared with an independent
//! enumeration of active sets (dense nalgebra solves) and with the
//! complementarity conditions themselves.

use gne_core::mcp::{ClosureMcp, JacobianPattern, Mcp, natural_residual};
use gne_core::solver::{Method, SolveStatus, Solver, SolverSettings, StepKind};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `B' B + S + I` with `S` skew: positive definite (not symmetric), hence a P-matrix.
fn random_p_matrix(n: usize, rng: &mut ChaCha8Rng) -> DMatrix<f64> {
    let b = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
    let s = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
    &b.transpose() * &b + (&s - s.transpose()) + DMatrix::identity(n, n)
}

/// Strictly row diagonally dominant with a positive diagonal: a P-matrix.
fn random_dominant_matrix(n: usize, rng: &mut ChaCha8Rng) -> DMatrix<f64> {
    let mut m: DMatrix<f64> = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
    for i in 0..n {
        let off: f64 = (0..n).filter(|&j| j != i).map(|j| m[(i, j)].abs()).sum();
        m[(i, i)] = off + rng.random_range(0.5..2.0);
    }
    m
}

// The closures' types can only be named as `impl FnMut`.
#[allow(clippy::type_complexity)]
fn affine_mcp(
    m: DMatrix<f64>,
    q: DVector<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
) -> ClosureMcp<impl FnMut(&[f64], &mut [f64]), impl FnMut(&[f64], &mut [f64])> {
    let n = q.len();
    let m2 = m.clone();
    ClosureMcp::new(
        lower,
        upper,
        JacobianPattern::dense(n),
        move |z: &[f64], f: &mut [f64]| {
            for i in 0..n {
                f[i] = q[i] + (0..n).map(|j| m[(i, j)] * z[j]).sum::<f64>();
            }
        },
        // Dense pattern: column-major order, which is nalgebra's storage order.
        move |_z: &[f64], jac: &mut [f64]| jac.copy_from_slice(m2.as_slice()),
    )
    .unwrap()
}

#[derive(Clone, Copy, PartialEq)]
enum Active {
    Lower,
    Upper,
    Inactive,
}

/// Enumerates all active sets of the box MCP `l <= z <= u ⟂ M z + q` and
/// returns every solution found (one, for a P-matrix).
fn enumerate_solutions(
    m: &DMatrix<f64>,
    q: &DVector<f64>,
    l: &[f64],
    u: &[f64],
) -> Vec<DVector<f64>> {
    let n = q.len();
    let mut found = Vec::new();
    let mut state = vec![Active::Lower; n];
    let total = 3usize.pow(n as u32);
    'sets: for code in 0..total {
        let mut c = code;
        for s in state.iter_mut() {
            *s = match c % 3 {
                0 => Active::Lower,
                1 => Active::Upper,
                _ => Active::Inactive,
            };
            c /= 3;
        }
        let mut z = DVector::zeros(n);
        for i in 0..n {
            match state[i] {
                Active::Lower if l[i].is_finite() => z[i] = l[i],
                Active::Upper if u[i].is_finite() && u[i] > l[i] => z[i] = u[i],
                Active::Inactive if l[i] < u[i] => {}
                _ => continue 'sets,
            }
        }
        let free: Vec<usize> = (0..n).filter(|&i| state[i] == Active::Inactive).collect();
        if !free.is_empty() {
            let k = free.len();
            let a = DMatrix::from_fn(k, k, |r, c| m[(free[r], free[c])]);
            let rhs_full = -(m * &z + q);
            let rhs = DVector::from_fn(k, |r, _| rhs_full[free[r]]);
            let Some(x) = a.lu().solve(&rhs) else {
                continue;
            };
            for (r, &i) in free.iter().enumerate() {
                z[i] = x[r];
            }
        }
        let f = m * &z + q;
        let eps = 1e-10;
        let ok = (0..n).all(|i| match state[i] {
            Active::Lower => l[i] == u[i] || f[i] >= -eps,
            Active::Upper => f[i] <= eps,
            Active::Inactive => z[i] >= l[i] - eps && z[i] <= u[i] + eps,
        });
        if ok && !found.iter().any(|s: &DVector<f64>| (s - &z).amax() < 1e-8) {
            found.push(z);
        }
    }
    found
}

fn check_complementarity(z: &[f64], f: &[f64], l: &[f64], u: &[f64], tol: f64) {
    for i in 0..z.len() {
        assert!(
            z[i] >= l[i] - tol && z[i] <= u[i] + tol,
            "z[{i}] = {} outside [{}, {}]",
            z[i],
            l[i],
            u[i]
        );
        if z[i] - l[i] > tol {
            assert!(f[i] <= tol, "z[{i}] above its lower bound but F = {}", f[i]);
        }
        if u[i] - z[i] > tol {
            assert!(
                f[i] >= -tol,
                "z[{i}] below its upper bound but F = {}",
                f[i]
            );
        }
    }
}

#[test]
fn random_lcps_match_active_set_enumeration() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for case in 0..40 {
        let n = 1 + case % 8;
        let m = if case % 2 == 0 {
            random_p_matrix(n, &mut rng)
        } else {
            random_dominant_matrix(n, &mut rng)
        };
        let q = DVector::from_fn(n, |_, _| rng.random_range(-3.0..3.0));
        let (l, u) = (vec![0.0; n], vec![f64::INFINITY; n]);
        let truth = enumerate_solutions(&m, &q, &l, &u);
        assert_eq!(truth.len(), 1, "a P-matrix LCP has exactly one solution");
        let z0: Vec<f64> = (0..n).map(|_| rng.random_range(-5.0..5.0)).collect();
        let mut problem = affine_mcp(m, q, l.clone(), u.clone());
        let mut solver =
            Solver::new(&JacobianPattern::dense(n), SolverSettings::default()).unwrap();
        let report = solver.solve(&mut problem, &z0).unwrap();
        assert!(report.is_solved(), "case {case}: {:?}", report.status);
        let error = (DVector::from_column_slice(&report.z) - &truth[0]).amax();
        assert!(
            error < 1e-7,
            "case {case}: distance to the enumerated solution {error}"
        );
        check_complementarity(&report.z, &report.f, &l, &u, 1e-7);
    }
}

#[test]
fn random_box_mcps_with_mixed_bounds_match_enumeration() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for case in 0..40 {
        let n = 1 + case % 6;
        let m = if case % 2 == 0 {
            random_p_matrix(n, &mut rng)
        } else {
            random_dominant_matrix(n, &mut rng)
        };
        let q = DVector::from_fn(n, |_, _| rng.random_range(-4.0..4.0));
        let mut l = vec![0.0; n];
        let mut u = vec![0.0; n];
        for i in 0..n {
            let a = rng.random_range(-1.5..0.5);
            let b = a + rng.random_range(0.0..2.0);
            (l[i], u[i]) = match rng.random_range(0..5) {
                0 => (f64::NEG_INFINITY, f64::INFINITY),
                1 => (a, f64::INFINITY),
                2 => (f64::NEG_INFINITY, b),
                3 => (a, a),
                _ => (a, b),
            };
        }
        let truth = enumerate_solutions(&m, &q, &l, &u);
        assert_eq!(
            truth.len(),
            1,
            "case {case}: a P-matrix box MCP has exactly one solution"
        );
        let z0: Vec<f64> = (0..n).map(|_| rng.random_range(-10.0..10.0)).collect();
        let mut problem = affine_mcp(m, q, l.clone(), u.clone());
        let mut solver =
            Solver::new(&JacobianPattern::dense(n), SolverSettings::default()).unwrap();
        let report = solver.solve(&mut problem, &z0).unwrap();
        assert!(report.is_solved(), "case {case}: {:?}", report.status);
        let error = (DVector::from_column_slice(&report.z) - &truth[0]).amax();
        assert!(
            error < 1e-7,
            "case {case}: distance to the enumerated solution {error}"
        );
        check_complementarity(&report.z, &report.f, &l, &u, 1e-7);
        let recomputed = natural_residual(&l, &u, &report.z, &report.f);
        assert!(recomputed <= 1e-8);
    }
}

/// A 1-D membrane `-u'' = f` with `1/h^2` entries (about 4e3), pushed down
/// onto an obstacle below and held under a ceiling above: a box LCP
/// `(M, q, l, u)` with a symmetric M-matrix, and its solution by projected
/// SOR (an independent method).
struct Membrane {
    m: DMatrix<f64>,
    q: DVector<f64>,
    l: Vec<f64>,
    u: Vec<f64>,
    truth: Vec<f64>,
}

fn membrane(n: usize) -> Membrane {
    let h = 1.0 / (n + 1) as f64;
    let mut m = DMatrix::zeros(n, n);
    for i in 0..n {
        m[(i, i)] = 2.0 / (h * h);
        if i > 0 {
            m[(i, i - 1)] = -1.0 / (h * h);
            m[(i - 1, i)] = -1.0 / (h * h);
        }
    }
    let x = |i: usize| (i + 1) as f64 * h;
    let q = DVector::from_fn(n, |i, _| 10.0 + 20.0 * x(i));
    let l: Vec<f64> = (0..n).map(|i| -0.3 + (x(i) - 0.5).powi(2)).collect();
    let u: Vec<f64> = (0..n)
        .map(|i| if i % 3 == 0 { 0.5 } else { f64::INFINITY })
        .collect();

    let mut truth = vec![0.0; n];
    for _ in 0..200_000 {
        let mut change = 0.0f64;
        for i in 0..n {
            let r = q[i] + (0..n).map(|j| m[(i, j)] * truth[j]).sum::<f64>();
            let next = (truth[i] - 1.9 * r / m[(i, i)]).max(l[i]).min(u[i]);
            change = change.max((next - truth[i]).abs());
            truth[i] = next;
        }
        if change < 1e-14 {
            break;
        }
    }
    let contact = (0..n).filter(|&i| (truth[i] - l[i]).abs() < 1e-9).count();
    assert!(
        contact > 0 && contact < n,
        "the obstacle must be partly in contact ({contact})"
    );
    Membrane { m, q, l, u, truth }
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

#[test]
fn badly_scaled_obstacle_lcp_matches_projected_sor_with_and_without_row_scaling() {
    let n = 60;
    let Membrane { m, q, l, u, truth } = membrane(n);
    for floor in [Some(1.0), None] {
        let settings = SolverSettings {
            row_scaling_floor: floor,
            max_iterations: 500,
            ..Default::default()
        };
        let mut problem = affine_mcp(m.clone(), q.clone(), l.clone(), u.clone());
        let mut solver = Solver::new(&JacobianPattern::dense(n), settings).unwrap();
        let report = solver.solve(&mut problem, &vec![0.0; n]).unwrap();
        assert!(report.is_solved(), "{floor:?}: {:?}", report.status);
        let error = distance(&report.z, &truth);
        assert!(
            error < 1e-7,
            "{floor:?}: distance to the PSOR solution {error}"
        );
    }
}

#[test]
fn active_set_step_solves_an_lcp_in_one_step_from_a_start_that_knows_its_active_set() {
    // Near the solution, with the contact set right, the active-set step
    // solves the linear system of that set: the PSOR solution, at once.
    let n = 60;
    let Membrane { m, q, l, u, truth } = membrane(n);
    let f = &m * DVector::from_column_slice(&truth) + &q;
    let on_bound = |i: usize| truth[i] == l[i] || truth[i] == u[i];
    let margin = (0..n)
        .map(|i| {
            if on_bound(i) {
                f[i].abs()
            } else {
                (truth[i] - l[i]).min(u[i] - truth[i])
            }
        })
        .fold(f64::INFINITY, f64::min);
    assert!(margin > 1e-3, "strictly complementary (margin {margin})");
    // Off the solution in the free variables only, by far less than the margin.
    let start: Vec<f64> = (0..n)
        .map(|i| {
            if on_bound(i) {
                truth[i]
            } else {
                truth[i] + 1e-8 * ((i % 7) as f64 - 3.0)
            }
        })
        .collect();

    let settings = SolverSettings {
        active_set_steps: Some(0.5),
        record_log: true,
        ..Default::default()
    };
    let mut problem = affine_mcp(m.clone(), q.clone(), l.clone(), u.clone());
    let mut solver = Solver::new(&JacobianPattern::dense(n), settings).unwrap();
    let report = solver.solve(&mut problem, &start).unwrap();
    assert!(report.is_solved(), "{:?}", report.status);
    assert_eq!(report.iterations, 1, "{:?}", report.log);
    assert_eq!(report.log[1].step, StepKind::ActiveSet);
    let error = distance(&report.z, &truth);
    assert!(error < 1e-9, "distance to the PSOR solution {error}");

    // From far away the step is tried but not taken unless it pays; the
    // solve still ends at the PSOR solution.
    let report = solver.solve(&mut problem, &vec![0.0; n]).unwrap();
    assert!(report.is_solved(), "{:?}", report.status);
    let error = distance(&report.z, &truth);
    assert!(
        error < 1e-7,
        "from zero: distance to the PSOR solution {error}"
    );
}

fn interior_point() -> SolverSettings {
    SolverSettings {
        method: Method::InteriorPoint,
        restarts: Vec::new(),
        record_log: true,
        ..Default::default()
    }
}

#[test]
fn interior_point_method_matches_projected_sor_on_the_membrane() {
    // Lower bounds everywhere, finite upper bounds on every third node,
    // entries 1/h^2 (about 4e3): both bound kinds, strictly inside the box.
    let n = 60;
    let Membrane { m, q, l, u, truth } = membrane(n);
    let mut problem = affine_mcp(m, q, l.clone(), u.clone());
    let mut solver = Solver::new(&JacobianPattern::dense(n), interior_point()).unwrap();
    let report = solver.solve(&mut problem, &vec![0.0; n]).unwrap();
    assert!(report.is_solved(), "{:?}", report.status);
    let error = distance(&report.z, &truth);
    assert!(error < 1e-7, "distance to the PSOR solution {error}");
    check_complementarity(&report.z, &report.f, &l, &u, 1e-7);
    assert!(
        report.log[1..]
            .iter()
            .all(|r| r.step == StepKind::InteriorPoint)
    );
    // One factorization per iteration: the corrector reuses the predictor's.
    assert_eq!(report.factorizations, report.iterations);
    assert_eq!(report.attempts.len(), 1);
}

/// `F` or its Jacobian, boxed.
type Evaluation = Box<dyn FnMut(&[f64], &mut [f64])>;

/// The 1-D obstacle LCP in finite-element scaling: `F = K z / h + h f`
/// with `K = tridiag(-1, 2, -1)`, `f = 10 + 20 x`, obstacle
/// `l = -0.3 + (x - 0.5)^2` and a ceiling `0.5` on every third node.
fn obstacle_1d(n: usize) -> ClosureMcp<Evaluation, Evaluation> {
    let h = 1.0 / (n + 1) as f64;
    let x = move |i: usize| (i + 1) as f64 * h;
    let lower = (0..n).map(|i| -0.3 + (x(i) - 0.5).powi(2)).collect();
    let upper = (0..n)
        .map(|i| if i % 3 == 0 { 0.5 } else { f64::INFINITY })
        .collect();
    let mut entries = Vec::with_capacity(3 * n);
    for j in 0..n {
        entries.push((j, j));
        if j > 0 {
            entries.extend([(j - 1, j), (j, j - 1)]);
        }
    }
    let pattern = JacobianPattern::from_entries(n, &entries).unwrap();
    let columns = pattern.clone();
    let residual: Evaluation = Box::new(move |z: &[f64], f: &mut [f64]| {
        for i in 0..n {
            let left = if i > 0 { z[i - 1] } else { 0.0 };
            let right = if i + 1 < n { z[i + 1] } else { 0.0 };
            f[i] = (2.0 * z[i] - left - right) / h + h * (10.0 + 20.0 * x(i));
        }
    });
    let jacobian: Evaluation = Box::new(move |_z: &[f64], jac: &mut [f64]| {
        let (ptr, rows) = (columns.col_ptrs(), columns.row_indices());
        for j in 0..n {
            for k in ptr[j]..ptr[j + 1] {
                jac[k] = if rows[k] == j { 2.0 / h } else { -1.0 / h };
            }
        }
    });
    ClosureMcp::new(lower, upper, pattern, residual, jacobian).unwrap()
}

#[test]
fn interior_point_iterations_barely_grow_with_the_mesh_on_the_obstacle_lcp() {
    // Measured: 14 / 19 / 24 iterations at n = 1e2 / 1e3 / 1e4 (27 at 1e5,
    // the bench), where the semismooth method without row scaling needs
    // 43 / 27 / 32 (144 at 1e5) and with its default row scaling fails
    // from 1e4 on. Each solution is checked against the semismooth one.
    let mut counts = Vec::new();
    for n in [100, 1000, 10_000] {
        let mut problem = obstacle_1d(n);
        let pattern = problem.pattern().clone();
        let report = Solver::new(&pattern, interior_point())
            .unwrap()
            .solve(&mut problem, &vec![0.0; n])
            .unwrap();
        assert!(report.is_solved(), "n = {n}: {:?}", report.status);
        let l = problem.lower().to_vec();
        let u = problem.upper().to_vec();
        check_complementarity(&report.z, &report.f, &l, &u, 1e-7);
        let semismooth = SolverSettings {
            row_scaling_floor: None,
            max_iterations: 400,
            ..Default::default()
        };
        let reference = Solver::new(&pattern, semismooth)
            .unwrap()
            .solve(&mut problem, &vec![0.0; n])
            .unwrap();
        assert!(reference.is_solved());
        let gap = distance(&report.z, &reference.z);
        assert!(gap < 1e-6, "n = {n}: {gap:e} from the semismooth solution");
        counts.push(report.iterations);
    }
    assert!(counts.iter().all(|&k| k <= 30), "iterations {counts:?}");
    // Growth per decade of n: a few iterations, not a factor.
    assert!(counts[2] <= counts[0] + 15, "iterations {counts:?}");
}

#[test]
fn interior_point_method_keeps_fixed_variables_and_solves_free_ones() {
    // F = M z + q on z0 fixed at 2, z1 free, z2 >= 0, z3 in [0, 1]:
    // M = [[2, 1, 0, 0], [1, 3, 1, 0], [0, 1, 2, 1], [0, 0, 1, 2]],
    // q = (0, -1, 4, -5). Solution: z = (2, -1/3, 0, 1), with
    // F = (11/3, 0, 11/3, -3) (z2 at its lower bound with F > 0, z3 at its
    // upper bound with F < 0).
    let m = DMatrix::from_row_slice(
        4,
        4,
        &[
            2.0, 1.0, 0.0, 0.0, 1.0, 3.0, 1.0, 0.0, 0.0, 1.0, 2.0, 1.0, 0.0, 0.0, 1.0, 2.0,
        ],
    );
    let q = DVector::from_column_slice(&[0.0, -1.0, 4.0, -5.0]);
    let l = vec![2.0, f64::NEG_INFINITY, 0.0, 0.0];
    let u = vec![2.0, f64::INFINITY, f64::INFINITY, 1.0];
    let mut problem = affine_mcp(m, q, l.clone(), u.clone());
    let report = Solver::new(&JacobianPattern::dense(4), interior_point())
        .unwrap()
        .solve(&mut problem, &[0.0, 5.0, 3.0, 0.5])
        .unwrap();
    assert!(report.is_solved(), "{:?}", report.status);
    let truth = [2.0, -1.0 / 3.0, 0.0, 1.0];
    assert!(distance(&report.z, &truth) < 1e-7, "{:?}", report.z);
    // The fixed variable never moves off its value.
    assert_eq!(report.z[0], 2.0);
    check_complementarity(&report.z, &report.f, &l, &u, 1e-7);
}

#[test]
fn a_failed_interior_point_attempt_is_followed_by_semismooth_restarts() {
    // F = atan(z), free, from z = 3: the interior-point method has no line
    // search, and undamped Newton steps on atan diverge from |z| > 1.39.
    // The restarts run the semismooth method, which solves it.
    let mut problem = ClosureMcp::new(
        vec![f64::NEG_INFINITY],
        vec![f64::INFINITY],
        JacobianPattern::dense(1),
        |z: &[f64], f: &mut [f64]| f[0] = z[0].atan(),
        |z: &[f64], j: &mut [f64]| j[0] = 1.0 / (1.0 + z[0] * z[0]),
    )
    .unwrap();
    let mut solver = Solver::new(&JacobianPattern::dense(1), interior_point()).unwrap();
    let alone = solver.solve(&mut problem, &[3.0]).unwrap();
    assert!(!alone.is_solved());
    assert_ne!(alone.status, SolveStatus::Interrupted);
    solver.settings_mut().restarts = SolverSettings::default().restarts;
    let restarted = solver.solve(&mut problem, &[3.0]).unwrap();
    assert!(restarted.is_solved(), "{:?}", restarted.attempts);
    assert!(restarted.attempts.len() >= 2);
    assert_eq!(restarted.attempts[0].status, alone.status);
    assert!(restarted.z[0].abs() < 1e-8);
    assert!(
        restarted
            .log
            .iter()
            .any(|r| matches!(r.step, StepKind::Newton | StepKind::Gradient))
    );
}

#[test]
fn after_an_active_set_step_the_same_active_set_reuses_its_factors() {
    // The membrane with a stiffening term, F = M z + q + c z^3: nonlinear,
    // so one active-set step does not finish. Started at the linear
    // membrane's solution (the right active set, the wrong values), the
    // first active-set step factorizes; the Jacobian is kept (the merit
    // fell by more than `jacobian_reuse_ratio`) and the active set is the
    // same at the new point, so later active-set steps only solve with
    // those factors. The result is the plain semismooth solve's.
    let n = 60;
    let Membrane { m, q, l, u, truth } = membrane(n);
    let c = 200.0;
    let m2 = m.clone();
    let mut problem = ClosureMcp::new(
        l.clone(),
        u.clone(),
        JacobianPattern::dense(n),
        move |z: &[f64], f: &mut [f64]| {
            for i in 0..n {
                f[i] = q[i] + (0..n).map(|j| m[(i, j)] * z[j]).sum::<f64>() + c * z[i].powi(3);
            }
        },
        move |z: &[f64], jac: &mut [f64]| {
            jac.copy_from_slice(m2.as_slice());
            for i in 0..n {
                jac[i * n + i] += 3.0 * c * z[i] * z[i];
            }
        },
    )
    .unwrap();
    let settings = SolverSettings {
        active_set_steps: Some(0.5),
        record_log: true,
        ..Default::default()
    };
    let report = Solver::new(&JacobianPattern::dense(n), settings)
        .unwrap()
        .solve(&mut problem, &truth)
        .unwrap();
    assert!(report.is_solved(), "{:?}", report.status);
    assert!(
        report.log[1..]
            .iter()
            .all(|r| r.step == StepKind::ActiveSet),
        "{:?}",
        report.log
    );
    assert!(report.iterations >= 2, "{:?}", report.log);
    assert!(
        report.factorizations < report.iterations,
        "{} factorizations in {} iterations",
        report.factorizations,
        report.iterations
    );
    let plain = Solver::new(&JacobianPattern::dense(n), SolverSettings::default())
        .unwrap()
        .solve(&mut problem, &truth)
        .unwrap();
    assert!(plain.is_solved());
    assert!(distance(&report.z, &plain.z) < 1e-8);
    check_complementarity(&report.z, &report.f, &l, &u, 1e-7);
}
