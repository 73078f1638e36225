//! Nonlinear MCPs with hand-derived solutions: every bound type, degenerate
//! solutions (z on a bound with F = 0), and Jacobians that are singular at
//! the solution or everywhere.

mod solver_support;

use gne_core::mcp::{ClosureMcp, JacobianPattern, Mcp};
use gne_core::solver::{Reformulation, SolveReport, Solver, SolverSettings, StepKind};
use solver_support::{jacobian_fd_error, natural_residual_independent};

const INF: f64 = f64::INFINITY;

fn solve_with<P: Mcp>(problem: &mut P, z0: &[f64], settings: SolverSettings) -> SolveReport {
    let mut solver = Solver::new(problem.pattern(), settings).unwrap();
    solver.solve(problem, z0).unwrap()
}

fn all_settings() -> Vec<SolverSettings> {
    let base = SolverSettings {
        record_log: true,
        ..Default::default()
    };
    vec![
        base.clone(),
        SolverSettings {
            reformulation: Reformulation::PenalizedFischerBurmeister { lambda: 0.95 },
            ..base.clone()
        },
        SolverSettings {
            nonmonotone_memory: 5,
            ..base
        },
    ]
}

/// One variable of each bound type, coupled through z0:
/// - z0 free: F0 = z0^3 + z0 - 2, so z0 = 1;
/// - z1 >= 0: F1 = exp(z1) + z0 - 1 > 0, so z1 = 0 (F1 = 1);
/// - z2 <= 2: F2 = z2 - 3 + 0.1 z0 (z0 = 1: F2 = z2 - 2.9 < 0 on z2 <= 2), so z2 = 2, F2 = -0.9;
/// - -1 <= z3 <= 1: F3 = sin(z3) - 0.5 z0, so z3 = pi/6 (interior);
/// - z4 fixed at 0.7: F4 = z4^2 + z0 (anything).
// The closures' types can only be named as `impl FnMut`.
#[allow(clippy::type_complexity)]
fn every_bound_type() -> ClosureMcp<impl FnMut(&[f64], &mut [f64]), impl FnMut(&[f64], &mut [f64])>
{
    let entries = [
        (0, 0),
        (1, 0),
        (1, 1),
        (2, 0),
        (2, 2),
        (3, 0),
        (3, 3),
        (4, 0),
        (4, 4),
    ];
    let pattern = JacobianPattern::from_entries(5, &entries).unwrap();
    let p = pattern.clone();
    ClosureMcp::new(
        vec![-INF, 0.0, -INF, -1.0, 0.7],
        vec![INF, INF, 2.0, 1.0, 0.7],
        pattern,
        |z: &[f64], f: &mut [f64]| {
            f[0] = z[0].powi(3) + z[0] - 2.0;
            f[1] = z[1].exp() + z[0] - 1.0;
            f[2] = z[2] - 3.0 + 0.1 * z[0];
            f[3] = z[3].sin() - 0.5 * z[0];
            f[4] = z[4] * z[4] + z[0];
        },
        move |z: &[f64], jac: &mut [f64]| {
            let mut set = |r, c, v| jac[p.position(r, c).unwrap()] = v;
            set(0, 0, 3.0 * z[0] * z[0] + 1.0);
            set(1, 0, 1.0);
            set(1, 1, z[1].exp());
            set(2, 0, 0.1);
            set(2, 2, 1.0);
            set(3, 0, -0.5);
            set(3, 3, z[3].cos());
            set(4, 0, 1.0);
            set(4, 4, 2.0 * z[4]);
        },
    )
    .unwrap()
}

#[test]
fn every_bound_type_reaches_the_hand_derived_solution() {
    let expected = [1.0, 0.0, 2.0, std::f64::consts::FRAC_PI_6, 0.7];
    let starts: [&[f64]; 3] = [
        &[0.0; 5],
        &[5.0, 3.0, -4.0, 0.9, 0.0],
        &[-3.0, -1.0, 10.0, -5.0, 100.0],
    ];
    for settings in all_settings() {
        for z0 in starts {
            let mut problem = every_bound_type();
            assert!(jacobian_fd_error(&mut problem, &[0.3, 0.2, 1.1, 0.4, 0.7]) < 1e-6);
            let report = solve_with(&mut problem, z0, settings.clone());
            assert!(
                report.is_solved(),
                "{:?} from {z0:?}: {:?}",
                settings.reformulation,
                report.status
            );
            for (i, (&z, &e)) in report.z.iter().zip(&expected).enumerate() {
                assert!((z - e).abs() < 1e-8, "z[{i}] = {z}, expected {e}");
            }
            assert!((report.f[1] - 1.0).abs() < 1e-7 && (report.f[2] + 0.9).abs() < 1e-7);
            let r = natural_residual_independent(
                problem.lower(),
                problem.upper(),
                &report.z,
                &report.f,
            );
            assert!(r <= 1e-8);
        }
    }
}

/// A solution where every bounded variable sits on a bound with F = 0:
/// - z0 >= 0: F0 = z0 + z1 - 1 + z0^2, z1 free: F1 = 2 (z1 - 1) + z0 → z = (0, 1), F0 = 0;
/// - z2 <= 3: F2 = (z2 - 3) + (z1 - 1)^3 → z2 = 3, F2 = 0;
/// - -1 <= z3 <= 2: F3 = exp(z3 + 1) - 1 → z3 = -1 (lower), F3 = 0;
/// - -1 <= z4 <= 2: F4 = tanh(z4 - 2) → z4 = 2 (upper), F4 = 0.
///
/// The Jacobian is a P-matrix on the box, so the solution is unique.
// The closures' types can only be named as `impl FnMut`.
#[allow(clippy::type_complexity)]
fn degenerate_problem() -> ClosureMcp<impl FnMut(&[f64], &mut [f64]), impl FnMut(&[f64], &mut [f64])>
{
    let entries = [
        (0, 0),
        (0, 1),
        (1, 0),
        (1, 1),
        (2, 1),
        (2, 2),
        (3, 3),
        (4, 4),
    ];
    let pattern = JacobianPattern::from_entries(5, &entries).unwrap();
    let p = pattern.clone();
    ClosureMcp::new(
        vec![0.0, -INF, -INF, -1.0, -1.0],
        vec![INF, INF, 3.0, 2.0, 2.0],
        pattern,
        |z: &[f64], f: &mut [f64]| {
            f[0] = z[0] + z[1] - 1.0 + z[0] * z[0];
            f[1] = 2.0 * (z[1] - 1.0) + z[0];
            f[2] = (z[2] - 3.0) + (z[1] - 1.0).powi(3);
            f[3] = (z[3] + 1.0).exp() - 1.0;
            f[4] = (z[4] - 2.0).tanh();
        },
        move |z: &[f64], jac: &mut [f64]| {
            let mut set = |r, c, v| jac[p.position(r, c).unwrap()] = v;
            set(0, 0, 1.0 + 2.0 * z[0]);
            set(0, 1, 1.0);
            set(1, 0, 1.0);
            set(1, 1, 2.0);
            set(2, 1, 3.0 * (z[1] - 1.0).powi(2));
            set(2, 2, 1.0);
            set(3, 3, (z[3] + 1.0).exp());
            set(4, 4, 1.0 - (z[4] - 2.0).tanh().powi(2));
        },
    )
    .unwrap()
}

#[test]
fn degenerate_solutions_on_every_kind_of_bound() {
    let expected = [0.0, 1.0, 3.0, -1.0, 2.0];
    // The second start puts z3 and z4 exactly on their kinks (bound and F = 0)
    // while the rest is far from the solution, so the kink rows are used.
    let starts: [&[f64]; 3] = [
        &[2.0, -2.0, 0.0, 1.0, 0.0],
        &[0.0, 0.0, 5.0, -1.0, 2.0],
        &[10.0; 5],
    ];
    for settings in all_settings() {
        for z0 in starts {
            let mut problem = degenerate_problem();
            assert!(jacobian_fd_error(&mut problem, &[0.4, 0.3, 1.0, 0.2, -0.5]) < 1e-6);
            let report = solve_with(&mut problem, z0, settings.clone());
            assert!(
                report.is_solved(),
                "from {z0:?}: {:?} {:?}",
                report.status,
                report.log
            );
            for (i, (&z, &e)) in report.z.iter().zip(&expected).enumerate() {
                assert!((z - e).abs() < 1e-6, "z[{i}] = {z}, expected {e}");
            }
            let r = natural_residual_independent(
                problem.lower(),
                problem.upper(),
                &report.z,
                &report.f,
            );
            assert!(r <= 1e-8);
        }
    }
}

#[test]
fn degenerate_lcp_converges_fast_from_far_away() {
    // F(z) = M z with M positive definite, z >= 0: the unique solution z = 0
    // has F = 0 in every row. A P-matrix makes it strongly regular, so the
    // semismooth Newton method still converges fast.
    let m = [[4.0, 1.0, 0.0], [-1.0, 3.0, 1.0], [0.0, -1.0, 2.0]];
    let pattern = JacobianPattern::dense(3);
    let mut problem = ClosureMcp::new(
        vec![0.0; 3],
        vec![INF; 3],
        pattern.clone(),
        move |z: &[f64], f: &mut [f64]| {
            for i in 0..3 {
                f[i] = (0..3).map(|j| m[i][j] * z[j]).sum();
            }
        },
        move |_z: &[f64], jac: &mut [f64]| {
            for (k, (r, c)) in pattern.entries().enumerate() {
                jac[k] = m[r][c];
            }
        },
    )
    .unwrap();
    assert!(jacobian_fd_error(&mut problem, &[1.0, 2.0, 3.0]) < 1e-8);
    let report = solve_with(&mut problem, &[50.0, -20.0, 3.0], SolverSettings::default());
    assert!(report.is_solved(), "{:?}", report.status);
    assert!(report.z.iter().all(|z| z.abs() < 1e-8), "{:?}", report.z);
    assert!(report.iterations <= 20, "{} iterations", report.iterations);
}

#[test]
fn singular_jacobian_at_the_solution() {
    // Free F(z) = z^3: solution 0 where F' = 0; Newton converges linearly
    // (z_{k+1} = 2 z_k / 3), and the natural residual |z|^3 reaches 1e-8 at |z| ~ 2e-3.
    let mut cubic = ClosureMcp::new(
        vec![-INF],
        vec![INF],
        JacobianPattern::dense(1),
        |z: &[f64], f: &mut [f64]| f[0] = z[0].powi(3),
        |z: &[f64], jac: &mut [f64]| jac[0] = 3.0 * z[0] * z[0],
    )
    .unwrap();
    assert!(jacobian_fd_error(&mut cubic, &[0.7]) < 1e-8);
    let report = solve_with(&mut cubic, &[1.0], SolverSettings::default());
    assert!(report.is_solved(), "{:?}", report.status);
    assert!(
        report.iterations <= 30,
        "{} iterations: linear rate 2/3 expected",
        report.iterations
    );
    assert!(report.z[0].abs() < 3e-3 && report.z[0].powi(3).abs() <= 1e-8);

    // NCP z >= 0 ⟂ F(z) = z^2: the only solution z = 0 is degenerate and
    // F' = 0 there.
    let mut square = ClosureMcp::new(
        vec![0.0],
        vec![INF],
        JacobianPattern::dense(1),
        |z: &[f64], f: &mut [f64]| f[0] = z[0] * z[0],
        |z: &[f64], jac: &mut [f64]| jac[0] = 2.0 * z[0],
    )
    .unwrap();
    assert!(jacobian_fd_error(&mut square, &[0.7]) < 1e-8);
    for z0 in [3.0, -2.0, 0.5] {
        let report = solve_with(&mut square, &[z0], SolverSettings::default());
        assert!(report.is_solved(), "from {z0}: {:?}", report.status);
        // Natural residual min(z, z^2) = z^2 <= 1e-8 for 0 <= z <= 1e-4.
        let z = report.z[0];
        assert!((-1e-8..=1e-4).contains(&z), "from {z0}: z = {z}");
    }
}

#[test]
fn rank_deficient_jacobian_everywhere_needs_regularisation() {
    // F = (s - 2, 2 (s - 2)) with s = z0 + z1, both free: J = [[1, 1], [2, 2]]
    // is singular everywhere, and the solutions are the line z0 + z1 = 2.
    let mut problem = ClosureMcp::new(
        vec![-INF; 2],
        vec![INF; 2],
        JacobianPattern::dense(2),
        |z: &[f64], f: &mut [f64]| {
            let s = z[0] + z[1] - 2.0;
            f[0] = s;
            f[1] = 2.0 * s;
        },
        // Column-major: (0,0), (1,0), (0,1), (1,1).
        |_z: &[f64], jac: &mut [f64]| jac.copy_from_slice(&[1.0, 2.0, 1.0, 2.0]),
    )
    .unwrap();
    assert!(jacobian_fd_error(&mut problem, &[0.3, -1.0]) < 1e-8);
    let settings = SolverSettings {
        record_log: true,
        ..Default::default()
    };
    let report = solve_with(&mut problem, &[5.0, 7.0], settings);
    assert!(report.is_solved(), "{:?} {:?}", report.status, report.log);
    assert!((report.z[0] + report.z[1] - 2.0).abs() < 1e-8);
    assert!(
        report
            .log
            .iter()
            .any(|r| r.regularization > 0.0 || r.step == StepKind::Gradient),
        "a singular system must be regularised or replaced by the gradient step"
    );
}

#[test]
fn warm_start_at_the_solution_takes_no_step_and_the_solver_is_reusable() {
    let mut problem = every_bound_type();
    let mut solver = Solver::new(problem.pattern(), SolverSettings::default()).unwrap();
    let first = solver.solve(&mut problem, &[0.0; 5]).unwrap();
    assert!(first.is_solved() && first.iterations > 0);
    let again = solver.solve(&mut problem, &first.z).unwrap();
    assert!(again.is_solved());
    assert_eq!(again.iterations, 0);
    assert_eq!(again.residual_evaluations, 1);
    // Same pattern, different problem.
    let mut other = every_bound_type();
    let third = solver
        .solve(&mut other, &[4.0, 4.0, 4.0, 4.0, 4.0])
        .unwrap();
    assert!(third.is_solved());
    for (a, b) in third.z.iter().zip(&first.z) {
        assert!((a - b).abs() < 1e-8);
    }
}

#[test]
fn start_outside_the_box_is_projected() {
    let mut problem = every_bound_type();
    let settings = SolverSettings {
        max_iterations: 0,
        ..Default::default()
    };
    let report = solve_with(&mut problem, &[1.0, -5.0, 9.0, 3.0, -2.0], settings);
    assert_eq!(report.z, vec![1.0, 0.0, 2.0, 1.0, 0.7]);
}

#[test]
fn newton_converges_quadratically_near_a_regular_solution() {
    let mut problem = every_bound_type();
    // Exact Newton: a fresh Jacobian at every iterate.
    let settings = SolverSettings {
        record_log: true,
        tolerance: 1e-14,
        jacobian_reuse_ratio: None,
        ..Default::default()
    };
    let report = solve_with(&mut problem, &[1.2, 0.1, 1.9, 0.6, 0.7], settings);
    assert!(report.is_solved());
    let residuals: Vec<f64> = report.log.iter().map(|r| r.residual).collect();
    // Once the residual is below 1e-2, each step at least squares it (up to a constant).
    for w in residuals.windows(2) {
        if w[0] < 1e-2 && w[1] > 1e-13 {
            assert!(w[1] <= 10.0 * w[0] * w[0], "residuals {residuals:?}");
        }
    }
    assert!(
        report
            .log
            .iter()
            .skip(1)
            .all(|r| r.step == StepKind::Newton)
    );
}

/// A step that lands within the tolerance ends the solve without a
/// Jacobian there, even where the step's decrease does not qualify for
/// reuse: `z^3 + z - 2 = 0` from `z = 1.1`, tolerance `0.05`. One Newton
/// step gives `z = 1.00687`, `|F| = 0.0276`, a merit ratio of 0.004 (reuse
/// asks for `1e-6` here), so the only Jacobian is the start's.
#[test]
fn a_converged_step_evaluates_no_jacobian_at_its_point() {
    let pattern = JacobianPattern::from_entries(1, &[(0, 0)]).unwrap();
    let mut problem = ClosureMcp::new(
        vec![-INF],
        vec![INF],
        pattern,
        |z: &[f64], f: &mut [f64]| f[0] = z[0].powi(3) + z[0] - 2.0,
        |z: &[f64], jac: &mut [f64]| jac[0] = 3.0 * z[0] * z[0] + 1.0,
    )
    .unwrap();
    let report = solve_with(
        &mut problem,
        &[1.1],
        SolverSettings {
            tolerance: 0.05,
            jacobian_reuse_ratio: Some(1e-6),
            ..Default::default()
        },
    );
    assert!(report.is_solved());
    assert_eq!(report.iterations, 1);
    let newton = 1.1 - (1.1f64.powi(3) + 1.1 - 2.0) / (3.0 * 1.21 + 1.0);
    assert!((report.z[0] - newton).abs() < 1e-15);
    assert_eq!(report.jacobian_evaluations, 1);
}

/// With Jacobian reuse (the default) the same solve needs fewer Jacobians,
/// still converges superlinearly (each step near the solution cuts the
/// residual by at least 10x, the square root of the reuse ratio), and ends at the
/// exact-Newton solution.
#[test]
fn jacobian_reuse_saves_jacobians_and_keeps_fast_convergence() {
    let start = [1.2, 0.1, 1.9, 0.6, 0.7];
    let exact = solve_with(
        &mut every_bound_type(),
        &start,
        SolverSettings {
            tolerance: 1e-14,
            jacobian_reuse_ratio: None,
            ..Default::default()
        },
    );
    let reuse = solve_with(
        &mut every_bound_type(),
        &start,
        SolverSettings {
            tolerance: 1e-14,
            record_log: true,
            ..Default::default()
        },
    );
    assert!(exact.is_solved() && reuse.is_solved());
    assert_eq!(exact.jacobian_evaluations, exact.iterations + 1);
    assert!(
        reuse.jacobian_evaluations < reuse.iterations + 1,
        "{} Jacobians for {} iterations",
        reuse.jacobian_evaluations,
        reuse.iterations
    );
    for (a, b) in reuse.z.iter().zip(&exact.z) {
        assert!((a - b).abs() < 1e-12);
    }
    let residuals: Vec<f64> = reuse.log.iter().map(|r| r.residual).collect();
    for w in residuals.windows(2) {
        if w[0] < 1e-3 && w[1] > 1e-13 {
            assert!(w[1] <= 0.1 * w[0], "residuals {residuals:?}");
        }
    }
}

/// `F = z^3 - 8` on a free variable, `J = 3 z^2`.
fn cube_root_of_8() -> impl Mcp {
    ClosureMcp::new(
        vec![f64::NEG_INFINITY],
        vec![f64::INFINITY],
        JacobianPattern::dense(1),
        |z: &[f64], f: &mut [f64]| f[0] = z[0].powi(3) - 8.0,
        |z: &[f64], j: &mut [f64]| j[0] = 3.0 * z[0] * z[0],
    )
    .unwrap()
}

/// A stale Jacobian that stops being good enough is replaced: on a problem
/// whose Jacobian changes fast (`F = z^3 - 8`, `J = 3 z^2`) from far away,
/// the solve ends at the root in about as many iterations as exact Newton.
#[test]
fn stale_jacobians_fall_back_to_fresh_ones() {
    let report = solve_with(
        &mut cube_root_of_8(),
        &[9.0],
        SolverSettings {
            record_log: true,
            ..Default::default()
        },
    );
    assert!(report.is_solved(), "{:?}", report.status);
    assert!((report.z[0] - 2.0).abs() < 1e-8);
    let exact = solve_with(
        &mut cube_root_of_8(),
        &[9.0],
        SolverSettings {
            jacobian_reuse_ratio: None,
            ..Default::default()
        },
    );
    assert!(
        report.iterations <= exact.iterations + 2,
        "{report:?} vs {exact:?}"
    );
}

/// Chord steps (reusing the factors with the Jacobian) reach the same
/// solution with fewer factorizations than iterations.
#[test]
fn chord_steps_reuse_factorizations() {
    let start = [1.2, 0.1, 1.9, 0.6, 0.7];
    let settings = SolverSettings {
        tolerance: 1e-12,
        chord_steps: true,
        ..Default::default()
    };
    let chord = solve_with(&mut every_bound_type(), &start, settings.clone());
    let newton = solve_with(
        &mut every_bound_type(),
        &start,
        SolverSettings {
            jacobian_reuse_ratio: None,
            ..settings.clone()
        },
    );
    assert!(chord.is_solved() && newton.is_solved());
    assert!(chord.factorizations < chord.iterations, "{chord:?}");
    assert_eq!(newton.factorizations, newton.iterations);
    for (a, b) in chord.z.iter().zip(&newton.z) {
        assert!((a - b).abs() < 1e-10);
    }
    let cube = solve_with(&mut cube_root_of_8(), &[9.0], settings);
    assert!(cube.is_solved() && (cube.z[0] - 2.0).abs() < 1e-10);
}

/// The KKT system of `min -x + beta/2 u^2` subject to `x = u` (multiplier
/// `m`) and `-1 <= u <= 1`, a one-stage picture of the racing game:
/// `F = (m - 1, beta u - m, x - u)` over `(x, u, m)`, solved by
/// `x = u = m = 1` (u on its upper bound, `F_u = beta - 1 < 0`). From zero
/// the linearization sees no bound and its Newton step moves `u` to about
/// `1 / beta = 1000`: the line search rejects those trial points from the
/// bounds alone, without evaluating `F`, with plain halving and with the
/// interpolated shrink factor, and still reaches the solution.
#[test]
fn overshooting_trial_points_are_rejected_without_evaluating_f() {
    use std::cell::Cell;
    let beta = 1e-3;
    for (backtrack_min, backtrack_max) in [(0.5, 0.5), (0.1, 0.5)] {
        let calls = Cell::new(0usize);
        let farthest = Cell::new(0.0f64);
        // Columns x, u, m; CSC order: (m_row, x), (u_row, u), (m_row, u),
        // (x_row, m), (u_row, m).
        let pattern =
            JacobianPattern::from_entries(3, &[(2, 0), (1, 1), (2, 1), (0, 2), (1, 2)]).unwrap();
        let mut problem = ClosureMcp::new(
            vec![-INF, -1.0, -INF],
            vec![INF, 1.0, INF],
            pattern,
            |z: &[f64], f: &mut [f64]| {
                calls.set(calls.get() + 1);
                farthest.set(farthest.get().max(z[1].abs()));
                f[0] = z[2] - 1.0;
                f[1] = beta * z[1] - z[2];
                f[2] = z[0] - z[1];
            },
            |_z: &[f64], jac: &mut [f64]| jac.copy_from_slice(&[1.0, beta, -1.0, 1.0, -1.0]),
        )
        .unwrap();
        let settings = SolverSettings {
            record_log: true,
            backtrack_min,
            backtrack_max,
            ..Default::default()
        };
        let report = solve_with(&mut problem, &[0.0; 3], settings);
        assert!(report.is_solved(), "{:?}", report.status);
        for &zi in &report.z {
            assert!((zi - 1.0).abs() < 1e-7, "{:?}", report.z);
        }
        // The first line search walked back from u = 1000 (at least the
        // trials 1, 1/2, ..., down to u < 2), but F saw none beyond u = 2.
        let first = &report.log[1];
        assert_eq!(first.step, StepKind::Newton);
        assert!(first.line_search_trials >= 4, "{first:?}");
        assert!(first.step_length < 2e-3, "{first:?}");
        assert!(
            farthest.get() < 2.0,
            "F evaluated at u = {}",
            farthest.get()
        );
        assert_eq!(report.residual_evaluations, calls.get());
    }
}
