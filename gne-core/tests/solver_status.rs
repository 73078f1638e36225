//! Every way a solve can end other than success, and every error.

use std::time::Duration;

use gne_core::mcp::{ClosureMcp, JacobianPattern, McpError};
use gne_core::solver::{Reformulation, Restart, SolveStatus, Solver, SolverError, SolverSettings};

const INF: f64 = f64::INFINITY;

type Closure = fn(&[f64], &mut [f64]);

/// Free scalar problem with closures given as plain functions.
fn scalar(residual: Closure, jacobian: Closure) -> ClosureMcp<Closure, Closure> {
    ClosureMcp::new(
        vec![-INF],
        vec![INF],
        JacobianPattern::dense(1),
        residual,
        jacobian,
    )
    .unwrap()
}

fn solver_for_dim(n: usize, settings: SolverSettings) -> Solver {
    Solver::new(&JacobianPattern::dense(n), settings).unwrap()
}

#[test]
fn iteration_limit_is_reported_after_exactly_that_many_steps() {
    // F = atan(z) from z = 3: Newton needs a damped path and several steps.
    let mut p = scalar(
        |z, f| f[0] = z[0].atan(),
        |z, j| j[0] = 1.0 / (1.0 + z[0] * z[0]),
    );
    let mut solver = solver_for_dim(
        1,
        SolverSettings {
            max_iterations: 2,
            restarts: Vec::new(),
            ..Default::default()
        },
    );
    let report = solver.solve(&mut p, &[3.0]).unwrap();
    assert_eq!(report.status, SolveStatus::IterationLimit);
    assert_eq!(report.iterations, 2);
    // With restarts the limit holds per attempt, and each is reported.
    solver.settings_mut().restarts = vec![Restart::Unscaled, Restart::Penalized];
    let restarted = solver.solve(&mut p, &[3.0]).unwrap();
    assert_eq!(restarted.attempts.len(), 3);
    assert!(restarted.attempts.iter().all(|a| a.iterations <= 2));
    assert_eq!(
        restarted.iterations,
        restarted
            .attempts
            .iter()
            .map(|a| a.iterations)
            .sum::<usize>()
    );
    assert_eq!(restarted.attempts[1].restart, Some(Restart::Unscaled));
    solver.settings_mut().restarts.clear();
    assert!(!report.is_solved());
    assert!(report.residual > 1e-8);
    // With the default limit the same problem is solved.
    solver.settings_mut().max_iterations = 100;
    assert!(solver.solve(&mut p, &[3.0]).unwrap().is_solved());
}

#[test]
fn nan_residual_at_the_start_is_non_finite_evaluation() {
    let mut p = scalar(|_z, f| f[0] = f64::NAN, |_z, j| j[0] = 1.0);
    let report = solver_for_dim(1, SolverSettings::default())
        .solve(&mut p, &[0.0])
        .unwrap();
    assert_eq!(report.status, SolveStatus::NonFiniteEvaluation);
    assert_eq!(report.iterations, 0);
}

#[test]
fn infinite_jacobian_is_non_finite_evaluation() {
    let mut p = scalar(|z, f| f[0] = z[0] - 1.0, |_z, j| j[0] = f64::INFINITY);
    let report = solver_for_dim(1, SolverSettings::default())
        .solve(&mut p, &[0.0])
        .unwrap();
    assert_eq!(report.status, SolveStatus::NonFiniteEvaluation);
}

#[test]
fn nan_everywhere_but_the_start_is_non_finite_evaluation() {
    let mut p = scalar(
        |z, f| f[0] = if z[0] == 0.0 { 1.0 } else { f64::NAN },
        |_z, j| j[0] = 1.0,
    );
    let report = solver_for_dim(1, SolverSettings::default())
        .solve(&mut p, &[0.0])
        .unwrap();
    assert_eq!(report.status, SolveStatus::NonFiniteEvaluation);
    assert_eq!(report.z, vec![0.0], "the last finite iterate is returned");
}

#[test]
fn line_search_backs_out_of_a_region_where_f_is_nan() {
    // F = sqrt(z) - 1 (NaN for z < 0), solution z = 1. From z = 9 the full
    // Newton step lands at z = -3.
    let mut p = scalar(
        |z, f| f[0] = z[0].sqrt() - 1.0,
        |z, j| j[0] = 0.5 / z[0].sqrt(),
    );
    let report = solver_for_dim(1, SolverSettings::default())
        .solve(&mut p, &[9.0])
        .unwrap();
    assert!(report.is_solved(), "{:?}", report.status);
    assert!((report.z[0] - 1.0).abs() < 1e-7);
}

#[test]
fn stationary_point_of_the_merit_is_a_failed_line_search() {
    // F = z^2 + 1 has no zero; at z = 0 the merit's gradient vanishes.
    let mut p = scalar(|z, f| f[0] = z[0] * z[0] + 1.0, |z, j| j[0] = 2.0 * z[0]);
    let alone = SolverSettings {
        restarts: Vec::new(),
        ..Default::default()
    };
    let report = solver_for_dim(1, alone).solve(&mut p, &[0.0]).unwrap();
    assert_eq!(report.status, SolveStatus::LineSearchFailed);
    // With the default restarts every attempt fails (there is no
    // solution); the report's status is the last attempt's, and the first
    // is still the failed line search.
    let report = solver_for_dim(1, SolverSettings::default())
        .solve(&mut p, &[0.0])
        .unwrap();
    assert!(!report.is_solved());
    assert_eq!(report.attempts.len(), 1 + Restart::DEFAULT.len());
    assert_eq!(report.attempts[0].status, SolveStatus::LineSearchFailed);
    assert_eq!(report.status, report.attempts.last().unwrap().status);
}

#[test]
fn zero_time_limit_stops_before_the_first_step() {
    let mut p = scalar(|z, f| f[0] = z[0] - 1.0, |_z, j| j[0] = 1.0);
    let settings = SolverSettings {
        time_limit: Some(Duration::ZERO),
        ..Default::default()
    };
    let report = solver_for_dim(1, settings).solve(&mut p, &[0.0]).unwrap();
    assert_eq!(report.status, SolveStatus::TimeLimit);
    assert_eq!(report.iterations, 0);
}

#[test]
fn bad_starts_are_errors() {
    let mut p = scalar(|z, f| f[0] = z[0], |_z, j| j[0] = 1.0);
    let mut solver = solver_for_dim(1, SolverSettings::default());
    assert_eq!(
        solver.solve(&mut p, &[0.0, 1.0]),
        Err(SolverError::StartLength {
            expected: 1,
            found: 2
        })
    );
    assert_eq!(
        solver.solve(&mut p, &[]),
        Err(SolverError::StartLength {
            expected: 1,
            found: 0
        })
    );
    let err = solver.solve(&mut p, &[f64::NAN]).unwrap_err();
    assert!(
        matches!(err, SolverError::NonFiniteStart { index: 0, .. }),
        "{err}"
    );
    let err = solver.solve(&mut p, &[f64::NEG_INFINITY]).unwrap_err();
    assert!(matches!(err, SolverError::NonFiniteStart { index: 0, .. }));
    assert!(err.to_string().contains("finite"));
}

#[test]
fn problems_that_do_not_match_the_solver_are_errors() {
    let mut p = scalar(|z, f| f[0] = z[0], |_z, j| j[0] = 1.0);
    let mut wrong_dim = solver_for_dim(2, SolverSettings::default());
    assert_eq!(
        wrong_dim.solve(&mut p, &[0.0]),
        Err(SolverError::DimensionMismatch {
            expected: 2,
            found: 1
        })
    );

    let diagonal = JacobianPattern::from_entries(2, &[(0, 0), (1, 1)]).unwrap();
    let mut q = ClosureMcp::new(
        vec![0.0; 2],
        vec![INF; 2],
        diagonal,
        |z: &[f64], f: &mut [f64]| f.copy_from_slice(z),
        |_z: &[f64], j: &mut [f64]| j.fill(1.0),
    )
    .unwrap();
    let mut dense = solver_for_dim(2, SolverSettings::default());
    assert_eq!(
        dense.solve(&mut q, &[1.0, 1.0]),
        Err(SolverError::PatternMismatch {
            expected_nnz: 4,
            found_nnz: 2
        })
    );
}

#[test]
fn invalid_settings_are_errors_at_construction_and_at_solve() {
    let pattern = JacobianPattern::dense(1);
    let cases = [
        SolverSettings {
            tolerance: 0.0,
            ..Default::default()
        },
        SolverSettings {
            tolerance: f64::NAN,
            ..Default::default()
        },
        SolverSettings {
            armijo_sigma: 0.7,
            ..Default::default()
        },
        SolverSettings {
            nonmonotone_memory: 0,
            ..Default::default()
        },
        SolverSettings {
            backtrack_min: 0.6,
            backtrack_max: 0.5,
            ..Default::default()
        },
        SolverSettings {
            regularization_increase: 1.0,
            ..Default::default()
        },
        SolverSettings {
            reformulation: Reformulation::PenalizedFischerBurmeister { lambda: 0.0 },
            ..Default::default()
        },
        SolverSettings {
            active_set_steps: Some(1.0),
            ..Default::default()
        },
        SolverSettings {
            active_set_steps: Some(f64::NAN),
            ..Default::default()
        },
    ];
    for settings in cases {
        let err = Solver::new(&pattern, settings.clone()).unwrap_err();
        assert!(
            matches!(err, SolverError::InvalidSettings { .. }),
            "{settings:?}"
        );
        assert!(err.to_string().contains("must be"));
    }
    let mut solver = Solver::new(&pattern, SolverSettings::default()).unwrap();
    solver.settings_mut().tolerance = -1.0;
    let mut p = scalar(|z, f| f[0] = z[0], |_z, j| j[0] = 1.0);
    let err = solver.solve(&mut p, &[1.0]).unwrap_err();
    assert!(matches!(
        err,
        SolverError::InvalidSettings {
            name: "tolerance",
            ..
        }
    ));
}

/// A hand-rolled `Mcp` with inverted bounds (ClosureMcp would refuse them).
struct InvertedBounds {
    pattern: JacobianPattern,
}

impl gne_core::mcp::Mcp for InvertedBounds {
    fn dim(&self) -> usize {
        1
    }
    fn lower(&self) -> &[f64] {
        &[1.0]
    }
    fn upper(&self) -> &[f64] {
        &[0.0]
    }
    fn pattern(&self) -> &JacobianPattern {
        &self.pattern
    }
    fn residual(&mut self, z: &[f64], f: &mut [f64]) {
        f[0] = z[0];
    }
    fn residual_and_jacobian(&mut self, z: &[f64], f: &mut [f64], jac: &mut [f64]) {
        f[0] = z[0];
        jac[0] = 1.0;
    }
}

#[test]
fn malformed_bounds_are_errors() {
    let mut p = InvertedBounds {
        pattern: JacobianPattern::dense(1),
    };
    let err = solver_for_dim(1, SolverSettings::default())
        .solve(&mut p, &[0.5])
        .unwrap_err();
    assert_eq!(
        err,
        SolverError::InvalidProblem(McpError::InvertedBounds {
            index: 0,
            lower: 1.0,
            upper: 0.0
        })
    );
}

#[test]
fn empty_problem_is_solved_at_once() {
    let mut p = ClosureMcp::new(
        vec![],
        vec![],
        JacobianPattern::dense(0),
        |_z: &[f64], _f: &mut [f64]| {},
        |_z: &[f64], _j: &mut [f64]| {},
    )
    .unwrap();
    let report = solver_for_dim(0, SolverSettings::default())
        .solve(&mut p, &[])
        .unwrap();
    assert!(report.is_solved());
    assert_eq!(report.iterations, 0);
}

#[test]
fn report_serialises_with_snake_case_status_and_seconds() {
    let mut p = scalar(|z, f| f[0] = z[0] - 1.0, |_z, j| j[0] = 1.0);
    let settings = SolverSettings {
        record_log: true,
        ..Default::default()
    };
    let report = solver_for_dim(1, settings).solve(&mut p, &[0.0]).unwrap();
    let json: serde_json::Value = serde_json::to_value(&report).unwrap();
    assert_eq!(json["status"], "solved");
    assert!(json["elapsed"].as_f64().unwrap() >= 0.0);
    assert_eq!(json["log"][0]["step"], "start");
    assert_eq!(json["log"][1]["step"], "newton");
    assert_eq!(
        serde_json::to_value(SolveStatus::LineSearchFailed).unwrap(),
        "line_search_failed"
    );
    assert_eq!(
        SolveStatus::NonFiniteEvaluation.to_string(),
        "non_finite_evaluation"
    );
    assert_eq!(
        serde_json::to_value(SolveStatus::Stalled).unwrap(),
        "stalled"
    );
    assert_eq!(SolveStatus::Stalled.to_string(), "stalled");
}

#[test]
fn stall_settings_are_validated_and_zero_disables_stall_detection() {
    for bad in [
        SolverSettings {
            stall_step: 0.0,
            ..Default::default()
        },
        SolverSettings {
            stall_decrease: 1.0,
            ..Default::default()
        },
        SolverSettings {
            jacobian_reuse_ratio: Some(1.5),
            ..Default::default()
        },
    ] {
        assert!(matches!(
            bad.validate(),
            Err(SolverError::InvalidSettings { .. })
        ));
    }
    assert!(
        SolverSettings {
            stall_iterations: 0,
            ..Default::default()
        }
        .validate()
        .is_ok()
    );
}

/// Regression: `(z - F).max(l)` is `l` for `F = NaN`, so a variable at its
/// lower bound with a NaN residual used to count as complementary and the
/// solve came back `Solved` after 0 iterations.
#[test]
fn nan_residual_at_a_lower_bound_is_not_solved() {
    let mut p = ClosureMcp::new(
        vec![0.0, 0.0],
        vec![INF, INF],
        JacobianPattern::dense(2),
        |_z: &[f64], f: &mut [f64]| {
            f[0] = f64::NAN;
            f[1] = 1.0;
        },
        |_z: &[f64], j: &mut [f64]| j.copy_from_slice(&[1.0, 0.0, 0.0, 1.0]),
    )
    .unwrap();
    let report = solver_for_dim(2, SolverSettings::default())
        .solve(&mut p, &[0.0, 0.0])
        .unwrap();
    assert_eq!(report.status, SolveStatus::NonFiniteEvaluation);
    assert!(!report.is_solved());
    assert!(!report.residual.is_finite() || report.residual > 0.0);
}

#[test]
fn nan_residual_at_an_upper_bound_and_in_the_interior_is_not_solved() {
    // Component 0 sits at its upper bound, component 1 in the interior of a
    // box; either one being NaN must keep the solve from `Solved`.
    for bad in 0..2 {
        let residual = move |_z: &[f64], f: &mut [f64]| {
            f.fill(0.0);
            f[0] = -1.0; // complementary at the upper bound
            f[bad] = f64::NAN;
        };
        let mut p = ClosureMcp::new(
            vec![-1.0, -1.0],
            vec![1.0, 1.0],
            JacobianPattern::dense(2),
            residual,
            |_z: &[f64], j: &mut [f64]| j.copy_from_slice(&[1.0, 0.0, 0.0, 1.0]),
        )
        .unwrap();
        let report = solver_for_dim(2, SolverSettings::default())
            .solve(&mut p, &[1.0, 0.0])
            .unwrap();
        assert_eq!(
            report.status,
            SolveStatus::NonFiniteEvaluation,
            "NaN in F[{bad}]"
        );
        assert!(!report.is_solved());
    }
}

#[test]
fn nan_in_one_jacobian_entry_is_non_finite_evaluation() {
    // F is finite and not yet solved; one Jacobian entry is NaN. The Newton
    // matrix must not be factored into a NaN step that then "converges".
    let mut p = ClosureMcp::new(
        vec![-INF, -INF],
        vec![INF, INF],
        JacobianPattern::dense(2),
        |z: &[f64], f: &mut [f64]| {
            f[0] = z[0] - 1.0;
            f[1] = z[1] + 2.0;
        },
        |_z: &[f64], j: &mut [f64]| j.copy_from_slice(&[1.0, f64::NAN, 0.0, 1.0]),
    )
    .unwrap();
    let report = solver_for_dim(2, SolverSettings::default())
        .solve(&mut p, &[0.0, 0.0])
        .unwrap();
    assert_eq!(report.status, SolveStatus::NonFiniteEvaluation);
    assert!(
        report.z.iter().all(|v| v.is_finite()),
        "the last finite iterate is kept"
    );
}

/// Scaling that follows the iterate: `F = z^3 - 8` from `z = 100` has
/// `|J| = 3 z^2 = 30 000` at the start and 12 at the solution, so the
/// start's row scale ends up 2 500 times too small and is replaced (the test
/// runs every 4th iteration and after any step that is not a full Newton
/// step); with `rescale_ratio: None` it never is. Both reach `z = 2`.
#[test]
fn a_stale_row_scaling_is_recomputed() {
    let mut p = scalar(
        |z, f| f[0] = z[0].powi(3) - 8.0,
        |z, j| j[0] = 3.0 * z[0] * z[0],
    );
    for (ratio, rescaled) in [(Some(1000.0), true), (None, false)] {
        let mut solver = solver_for_dim(
            1,
            SolverSettings {
                rescale_ratio: ratio,
                ..Default::default()
            },
        );
        let report = solver.solve(&mut p, &[100.0]).unwrap();
        assert!(report.is_solved(), "{ratio:?}: {:?}", report.status);
        assert!((report.z[0] - 2.0).abs() < 1e-8);
        assert_eq!(
            report.rescalings > 0,
            rescaled,
            "{ratio:?}: {}",
            report.rescalings
        );
    }
    // A ratio must be finite and above 1.
    let bad = SolverSettings {
        rescale_ratio: Some(0.5),
        ..Default::default()
    };
    assert!(matches!(
        bad.validate(),
        Err(SolverError::InvalidSettings {
            name: "rescale_ratio",
            ..
        })
    ));
}

/// A huge iterate must not make a nonzero `F` vanish in the stopping test:
/// with rows `z1^3 - 8` and `atan(z2)` from `(100, 10)`, the merit's decrease
/// in the first row lets the second run off to about `1e17`, where
/// `z - (z - F)` rounds to 0 although `F = pi/2`. That used to end `Solved`.
#[test]
fn a_diverging_iterate_is_not_reported_solved() {
    let mut p = ClosureMcp::new(
        vec![-INF; 2],
        vec![INF; 2],
        JacobianPattern::dense(2),
        |z: &[f64], f: &mut [f64]| {
            f[0] = z[0].powi(3) - 8.0;
            f[1] = z[1].atan();
        },
        |z: &[f64], j: &mut [f64]| {
            // CSC order of the dense pattern: (0,0), (1,0), (0,1), (1,1).
            j.copy_from_slice(&[3.0 * z[0] * z[0], 0.0, 0.0, 1.0 / (1.0 + z[1] * z[1])]);
        },
    )
    .unwrap();
    let mut solver = solver_for_dim(
        2,
        SolverSettings {
            restarts: Vec::new(),
            ..Default::default()
        },
    );
    let report = solver.solve(&mut p, &[100.0, 10.0]).unwrap();
    if report.is_solved() {
        assert!(report.z[1].abs() < 1e-8, "Solved at {:?}", report.z);
    } else {
        assert!(report.residual > 1.0, "{}", report.residual);
    }
}

/// `F = z^3` from `z = 1`: Newton's steps are full and shrink `z` by 2/3,
/// so the residual `|z|^3` falls by `(2/3)^3` per iteration, 38x over
/// three. A watchdog that asks for 100x over three iterations ends the
/// attempt at the third as `Stalled`; one that asks for 20x never fires;
/// off (the default), the solve converges as before.
#[test]
fn progress_watchdog_ends_an_attempt_whose_best_residual_falls_too_slowly() {
    let mut p = scalar(|z, f| f[0] = z[0].powi(3), |z, j| j[0] = 3.0 * z[0] * z[0]);
    let settings = |progress_iterations, progress_factor| SolverSettings {
        progress_iterations,
        progress_factor,
        restarts: Vec::new(),
        record_log: true,
        ..Default::default()
    };
    let strict = solver_for_dim(1, settings(3, 100.0))
        .solve(&mut p, &[1.0])
        .unwrap();
    assert_eq!(strict.status, SolveStatus::Stalled);
    assert_eq!(strict.iterations, 3);
    // Every step was full: the short-step test of `stall_iterations` alone
    // would never have stopped this attempt.
    assert!(strict.log.iter().skip(1).all(|r| r.step_length == 1.0));
    let z = strict.z[0];
    assert!((z - (2.0f64 / 3.0).powi(3)).abs() < 1e-12, "z = {z}");

    let lenient = solver_for_dim(1, settings(3, 20.0))
        .solve(&mut p, &[1.0])
        .unwrap();
    assert!(lenient.is_solved(), "{:?}", lenient.status);
    let default = solver_for_dim(1, SolverSettings::default())
        .solve(&mut p, &[1.0])
        .unwrap();
    assert!(default.is_solved());
    assert_eq!(default.iterations, lenient.iterations);

    for bad in [0.0, 1.5, f64::NAN] {
        let s = SolverSettings {
            active_set_after_decrease: bad,
            ..Default::default()
        };
        assert!(matches!(
            s.validate(),
            Err(SolverError::InvalidSettings {
                name: "active_set_after_decrease",
                ..
            })
        ));
    }
    for bad in [1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            settings(3, bad).validate(),
            Err(SolverError::InvalidSettings {
                name: "progress_factor",
                ..
            })
        ));
    }
}
