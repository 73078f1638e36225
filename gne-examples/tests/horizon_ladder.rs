//! The horizon ladder (`racing::continuation`) against plain cold solves of
//! the same games: the same equilibrium where both solve, the plain solve
//! where a rung fails, and on the curve an equilibrium the plain cold solve
//! does not find, certified by best responses.

use gne_core::game::{CertificateSettings, GameSolution, GameSolver, SharedWeights, Start};
use gne_examples::bicycle::initial_state;
use gne_examples::racing::plan::zero_input_rollout;
use gne_examples::racing::sweep::qualitative_initial_states;
use gne_examples::racing::{FirstRungStart, HorizonLadder, LadderSettings, RacingGame};
use gne_examples::track::Track;

const V_MAX: [f64; 2] = [2.85, 3.0];

fn plain_cold(game: &RacingGame, alphas: &[f64]) -> GameSolution {
    let mut solver = GameSolver::new(game.clone());
    let w = SharedWeights::per_player(solver.structure().unwrap(), alphas).unwrap();
    let rollout = zero_input_rollout(solver.game()).unwrap();
    solver.solve(&w, Start::Primal(&rollout)).unwrap()
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The default ladder solves `game` (normalized weights) without falling
/// back, and best responses certify its solution.
fn assert_climbs_to_a_certified_equilibrium(game: RacingGame) {
    let mut ladder = HorizonLadder::new(game.clone(), LadderSettings::default()).unwrap();
    let found = ladder.solve(&[1.0, 1.0]).unwrap();
    assert!(
        found.solution.is_solved() && !found.fell_back,
        "{:?}",
        found.rungs
    );
    let cert = GameSolver::new(game)
        .certify(&found.solution, &CertificateSettings::default(), &[])
        .unwrap();
    assert!(cert.certified, "{cert:?}");
}

#[test]
fn the_ladder_finds_the_plain_cold_equilibrium_of_the_benchmark_instance() {
    let track = Track::straight();
    let game = RacingGame::new(track.clone(), qualitative_initial_states(&track), V_MAX, 40);
    let plain = plain_cold(&game, &[1.0, 1.0]);
    assert!(plain.is_solved());
    let mut ladder = HorizonLadder::new(game, LadderSettings::default()).unwrap();
    assert_eq!(ladder.horizons(), vec![10, 20, 40]);
    let found = ladder.solve(&[1.0, 1.0]).unwrap();
    assert!(found.solution.is_solved());
    assert!(!found.fell_back);
    assert_eq!(
        found.rungs.iter().map(|r| r.horizon).collect::<Vec<_>>(),
        vec![10, 20, 40]
    );
    assert!(max_diff(&found.solution.x, &plain.x) < 1e-6);
    // The point of the ladder: the long solve starts close to its answer.
    let last = found.rungs.last().unwrap().iterations;
    assert!(
        last < plain.report.iterations / 2,
        "{last} iterations at N = 40 against {} cold",
        plain.report.iterations
    );
}

#[test]
fn a_rung_that_fails_falls_back_to_the_plain_cold_solve() {
    let track = Track::straight();
    let init = [
        initial_state(&track, 1.7, 0.0, 1.5),
        initial_state(&track, 1.2, 0.1, 1.8),
    ];
    let game = RacingGame::new(track, init, V_MAX, 40);
    let plain = plain_cold(&game, &[1.0, 0.2]);
    assert!(plain.is_solved());
    // With a two-iteration limit the rungs above the first cannot solve.
    let settings = LadderSettings {
        rung_iterations: 2,
        ..LadderSettings::default()
    };
    let mut ladder = HorizonLadder::new(game, settings).unwrap();
    let found = ladder.solve(&[1.0, 0.2]).unwrap();
    assert!(found.fell_back);
    let failed = found.rungs.last().unwrap();
    assert!(
        !failed.solved && failed.iterations == 2,
        "{:?}",
        found.rungs
    );
    assert!(found.solution.is_solved());
    assert!(max_diff(&found.solution.x, &plain.x) < 1e-6);
    assert_eq!(
        found.total_iterations(),
        found.rungs.iter().map(|r| r.iterations).sum::<usize>() + found.solution.report.iterations
    );
}

#[test]
fn on_the_curve_the_ladder_finds_a_certified_equilibrium_where_the_cold_solve_fails() {
    let track = Track::curve();
    let init = [
        initial_state(&track, 1.0, 0.0, 1.5),
        initial_state(&track, 0.4, 0.05, 2.5),
    ];
    let game = RacingGame::new(track, init, V_MAX, 40);
    assert!(!plain_cold(&game, &[1.0, 1.0]).is_solved());
    assert_climbs_to_a_certified_equilibrium(game);
}

#[test]
fn a_short_horizon_is_one_plain_cold_solve() {
    let track = Track::straight();
    let game = RacingGame::new(track.clone(), qualitative_initial_states(&track), V_MAX, 15);
    let plain = plain_cold(&game, &[1.0, 5.0]);
    let settings = LadderSettings {
        first_start: FirstRungStart::ZeroInput,
        ..LadderSettings::default()
    };
    let mut ladder = HorizonLadder::new(game, settings).unwrap();
    assert_eq!(ladder.horizons(), vec![15]);
    let found = ladder.solve(&[1.0, 5.0]).unwrap();
    assert!(!found.fell_back);
    assert_eq!(found.solution.x, plain.x);
    assert_eq!(found.solution.report.iterations, plain.report.iterations);
}

#[test]
fn new_initial_states_reach_every_rung() {
    let track = Track::straight();
    let game = RacingGame::new(track.clone(), qualitative_initial_states(&track), V_MAX, 20);
    let mut ladder = HorizonLadder::new(game.clone(), LadderSettings::default()).unwrap();
    let init = [
        initial_state(&track, 0.5, -0.2, 2.0),
        initial_state(&track, 0.9, 0.2, 1.0),
    ];
    ladder.update_params(|g| g.init = init).unwrap();
    assert_eq!(ladder.horizons(), vec![10, 20]);
    let found = ladder.solve(&[1.0, 1.0]).unwrap();
    let mut moved = game;
    moved.init = init;
    let plain = plain_cold(&moved, &[1.0, 1.0]);
    assert!(found.solution.is_solved() && plain.is_solved());
    assert!(max_diff(&found.solution.x, &plain.x) < 1e-6);
}

#[test]
fn a_zero_base_horizon_is_refused() {
    let track = Track::straight();
    let game = RacingGame::new(track.clone(), qualitative_initial_states(&track), V_MAX, 20);
    let settings = LadderSettings {
        base_horizon: 0,
        ..LadderSettings::default()
    };
    assert!(HorizonLadder::new(game, settings).is_err());
}

/// On the curve at N = 80 the ladder climbs from the lane-keeping start,
/// to a certified equilibrium, and not from the zero-input rollout (whose
/// fallback, the plain cold solve, fails too).
#[test]
fn on_the_curve_at_n80_the_ladder_climbs_from_the_lane_keeping_start() {
    let track = Track::curve();
    let init = [
        initial_state(&track, 1.0, 0.0, 1.5),
        initial_state(&track, 0.4, 0.05, 2.5),
    ];
    let game = RacingGame::new(track, init, V_MAX, 80);
    let zero = LadderSettings {
        first_start: FirstRungStart::ZeroInput,
        ..LadderSettings::default()
    };
    let from_zero = HorizonLadder::new(game.clone(), zero)
        .unwrap()
        .solve(&[1.0, 1.0])
        .unwrap();
    assert!(!from_zero.solution.is_solved(), "{:?}", from_zero.rungs);
    assert_climbs_to_a_certified_equilibrium(game);
}

/// A short horizon's one rung is the plain cold solve only from the
/// zero-input rollout; from the lane-keeping start a failed rung still
/// falls back to it.
#[test]
fn a_failed_single_rung_falls_back_unless_it_was_the_plain_solve() {
    let track = Track::straight();
    let game = RacingGame::new(track.clone(), qualitative_initial_states(&track), V_MAX, 15);
    for (first_start, falls_back) in [
        (FirstRungStart::LaneKeeping, true),
        (FirstRungStart::ZeroInput, false),
    ] {
        let mut settings = LadderSettings {
            first_start,
            ..LadderSettings::default()
        };
        // One iteration solves nothing.
        settings.solver.solver.max_iterations = 1;
        settings.solver.solver.restarts.clear();
        let found = HorizonLadder::new(game.clone(), settings)
            .unwrap()
            .solve(&[1.0, 1.0])
            .unwrap();
        assert!(!found.solution.is_solved());
        assert_eq!(found.rungs.len(), 1);
        assert!(!found.rungs[0].solved);
        assert_eq!(found.fell_back, falls_back, "{first_start:?}");
    }
}
