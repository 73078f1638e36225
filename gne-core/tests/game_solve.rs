//! Solving games with known, hand-derived equilibria.

mod common;

use common::*;
use gne_core::game::{Game, GameError, GameSolver, SharedWeights, Start, solve_game};
use gne_core::solver::SolveStatus;

fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| (lo.ln() + (hi.ln() - lo.ln()) * k as f64 / (n - 1) as f64).exp())
        .collect()
}

#[test]
fn three_cars_match_the_closed_form_for_every_alpha() {
    let mut solver = GameSolver::new(ThreeCars::default());
    let structure = solver.structure().unwrap().clone();
    for alpha in log_grid(1e-2, 1e2, 9) {
        let weights = SharedWeights::per_player(&structure, &[1.0, 1.0, alpha]).unwrap();
        let sol = solver.solve(&weights, Start::Cold).unwrap();
        assert!(sol.is_solved(), "alpha {alpha}: {:?}", sol.report.status);
        let (x, sigma) = three_cars_answer(alpha);
        for (v, (&got, &want)) in sol.x.iter().zip(&x).enumerate() {
            assert!(
                (got - want).abs() < 1e-7,
                "alpha {alpha}, x[{v}] = {got} vs {want}"
            );
        }
        assert!((sol.sigma[0] - sigma).abs() < 1e-7);
        // Car 2 carries sigma, car 3 alpha * sigma.
        assert!((sol.player_shared_multipliers(1)[0] - sigma).abs() < 1e-7);
        assert!((sol.player_shared_multipliers(2)[0] - alpha * sigma).abs() < 1e-7);
        // Dynamics multipliers: mu_i = v_i (hand derivation).
        for p in 0..3 {
            assert!((sol.player_mu(p)[0] - x[2 * p + 1]).abs() < 1e-7);
        }
        let c = x[2];
        let cost3 = -1.0 + c + (c - 0.75).powi(2) / 2.0;
        assert!((sol.costs[2] - cost3).abs() < 1e-7);
        assert!((sol.block("car3", "x").unwrap().scalar().unwrap() - c).abs() < 1e-7);
        assert_eq!(sol.block("car3", "v").unwrap().get(0, 0), Some(sol.x[5]));
        assert!(sol.block("car4", "x").is_none() && sol.block("car1", "y").is_none());
    }
    // One symbolic analysis for all nine solves.
    assert_eq!(solver.rebuilds(), 1);
}

#[test]
fn new_parameters_reuse_the_solver_and_warm_starts_converge_fast() {
    let mut solver = GameSolver::new(ThreeCars::default());
    let structure = solver.structure().unwrap().clone();
    let alpha = 0.3;
    let weights = SharedWeights::per_player(&structure, &[1.0, 1.0, alpha]).unwrap();
    let first = solver.solve(&weights, Start::Cold).unwrap();
    assert!(first.is_solved());
    // New initial positions: sigma = (x2(0) + 1 - x3(0)) / (1 + alpha).
    solver.game_mut().x0 = [0.0, 0.4, 0.9];
    let second = solver.solve(&weights, Start::Full(first.z())).unwrap();
    assert!(second.is_solved());
    let sigma = 0.5 / (1.0 + alpha);
    assert!((second.sigma[0] - sigma).abs() < 1e-7);
    assert!((second.x[2] - (1.4 - sigma)).abs() < 1e-7);
    assert!((second.x[4] - (0.9 + alpha * sigma)).abs() < 1e-7);
    assert_eq!(solver.rebuilds(), 1);
    // Re-solving from a solution takes no step at all.
    let again = solver.solve(&weights, Start::Full(second.z())).unwrap();
    assert_eq!(again.report.iterations, 0);
    // The primal-only warm start works too.
    let primal = solver.solve(&weights, Start::Primal(&second.x)).unwrap();
    assert!(primal.is_solved());
}

#[test]
fn a_change_of_shape_is_an_error_until_recompiled() {
    let mut solver = GameSolver::new(NonConvex { two_players: false });
    let w1 = SharedWeights::normalized(solver.structure().unwrap());
    assert!(
        solver
            .solve(&w1, Start::Primal(&[0.5]))
            .unwrap()
            .is_solved()
    );
    // A second player is a new shape: refused by the update and by every
    // solve after it, not silently rebuilt.
    let err = solver.update_params(|g| g.two_players = true).unwrap_err();
    let GameError::ShapeChanged { compiled, now } = &err else {
        panic!("expected ShapeChanged, got {err:?}");
    };
    assert_ne!(compiled, now);
    assert!(err.to_string().contains("recompile"), "{err}");
    assert!(matches!(
        solver.solve(&w1, Start::Cold),
        Err(GameError::ShapeChanged { .. })
    ));
    assert_eq!(solver.rebuilds(), 1);
    // Setting the shape back makes the compiled solver usable again.
    solver.update_params(|g| g.two_players = false).unwrap();
    assert!(solver.solve(&w1, Start::Cold).unwrap().is_solved());
    solver.game_mut().two_players = true;
    solver.recompile().unwrap();
    let w2 = SharedWeights::normalized(solver.structure().unwrap());
    assert_eq!(solver.rebuilds(), 2);
    let sol = solver.solve(&w2, Start::Primal(&[1.0, 0.0])).unwrap();
    assert!(sol.is_solved());
    // Player 1 follows player 0 (at its bound x0 = 1).
    assert!((sol.x[1] - sol.x[0]).abs() < 1e-7);
    // Old weights no longer fit.
    assert!(matches!(
        solver.solve(&w1, Start::Cold),
        Err(GameError::LengthMismatch { .. })
    ));
}

#[test]
fn harker_has_only_the_normalized_solution_at_alpha_one() {
    let game = Harker;
    let structure = game.structure().unwrap();
    let weights = SharedWeights::per_player(&structure, &[1.0, 1.0]).unwrap();
    let mut solver = GameSolver::new(Harker);
    for start in [
        [0.0, 0.0],
        [10.0, 10.0],
        [10.0, 0.0],
        [0.0, 10.0],
        [9.5, 5.5],
        [10.0, 5.0],
        [3.0, 7.0],
    ] {
        let sol = solver.solve(&weights, Start::Primal(&start)).unwrap();
        assert!(sol.is_solved(), "from {start:?}: {:?}", sol.report.status);
        assert!(
            (sol.x[0] - 5.0).abs() < 1e-6 && (sol.x[1] - 9.0).abs() < 1e-6,
            "from {start:?}: {:?}",
            sol.x
        );
        // The shared constraint is inactive there.
        assert!(sol.sigma[0].abs() < 1e-6);
    }
}

#[test]
fn harker_has_three_solutions_at_alpha_twenty() {
    let game = Harker;
    let structure = game.structure().unwrap();
    let alpha = 20.0;
    let weights = SharedWeights::per_player(&structure, &[1.0, alpha]).unwrap();
    let t = harker_segment_t(alpha);
    assert!((t - 9.0795).abs() < 1e-4);
    let settings = Default::default();
    let cases = [
        ([5.5, 8.5], (5.0, 9.0), 0.0),
        ([9.9, 5.1], (10.0, 5.0), 1.75 / alpha),
        ([9.1, 5.9], (t, 15.0 - t), 2.0 * t / 3.0 - 6.0),
    ];
    for (start, (x1, x2), sigma) in cases {
        let sol = solve_game(&game, &weights, Start::Primal(&start), &settings).unwrap();
        assert!(sol.is_solved(), "from {start:?}: {:?}", sol.report.status);
        assert!(
            (sol.x[0] - x1).abs() < 1e-6 && (sol.x[1] - x2).abs() < 1e-6,
            "from {start:?}: {:?}",
            sol.x
        );
        assert!(
            (sol.sigma[0] - sigma).abs() < 1e-6,
            "sigma {} vs {sigma}",
            sol.sigma[0]
        );
        assert!((sol.shared_multipliers[1][0] - alpha * sigma).abs() < 1e-5);
    }
}

#[test]
fn bad_starts_are_errors_and_solutions_serialize() {
    let mut solver = GameSolver::new(ThreeCars::default());
    let weights = SharedWeights::normalized(solver.structure().unwrap());
    assert!(matches!(
        solver.solve(&weights, Start::Full(&[0.0; 4])),
        Err(GameError::LengthMismatch {
            expected: 10,
            found: 4,
            ..
        })
    ));
    assert!(matches!(
        solver.solve(
            &weights,
            Start::Primal(&[0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0])
        ),
        Err(GameError::NonFiniteInput { index: 2, .. })
    ));
    let sol = solver.solve(&weights, Start::Cold).unwrap();
    assert_eq!(sol.report.status, SolveStatus::Solved);
    let json = serde_json::to_value(&sol).unwrap();
    assert_eq!(json["report"]["status"], "solved");
    assert_eq!(json["x"].as_array().unwrap().len(), 6);
    assert_eq!(json["players"][2]["name"], "car3");
    // The normalized answer of the paper: x2 = x3 = 1.125.
    assert!((json["x"][4].as_f64().unwrap() - 1.125).abs() < 1e-7);
}

/// The progress callback sees every iteration (numbered as in the log) and
/// can stop the solve; the interrupted solution keeps the best point.
#[test]
fn progress_reports_every_iteration_and_can_interrupt() {
    use std::ops::ControlFlow;
    let mut solver = GameSolver::new(Harker);
    solver.settings_mut().solver.record_log = true;
    let weights = SharedWeights::normalized(solver.structure().unwrap());
    let mut seen = Vec::new();
    let full = solver
        .solve_with_progress(&weights, Start::Cold, &mut |r| {
            seen.push((r.iteration, r.residual));
            ControlFlow::Continue(())
        })
        .unwrap();
    assert!(full.is_solved());
    assert!(full.report.iterations >= 2, "{}", full.report.iterations);
    assert_eq!(seen.len(), full.report.iterations);
    let logged: Vec<_> = full.report.log[1..]
        .iter()
        .map(|r| (r.iteration, r.residual))
        .collect();
    assert_eq!(seen, logged);

    let stopped = solver
        .solve_with_progress(&weights, Start::Cold, &mut |_| ControlFlow::Break(()))
        .unwrap();
    assert_eq!(stopped.report.status, SolveStatus::Interrupted);
    assert_eq!(stopped.report.iterations, 1);
    assert_eq!(
        stopped.report.attempts.len(),
        1,
        "no restart after an interrupt"
    );
    assert!(stopped.x.iter().all(|v| v.is_finite()));
    assert!(stopped.report.residual <= full.report.log[0].residual);
}
