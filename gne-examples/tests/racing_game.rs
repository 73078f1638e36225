//! The racing game: its KKT Jacobian against finite differences, its
//! starting points, and its equilibria on the straight (issue: racing).

use gne_core::game::Game;
use gne_core::game::{
    CertificateSettings, GameSolver, KktSystem, SharedPenalty, SharedWeights, Start,
    certify_solution,
};
use gne_core::mcp::Mcp;
use gne_core::solver::StepKind;
use gne_examples::bicycle::{rk4_step, simulate};
use gne_examples::racing::plan::{shifted_start, zero_input_rollout};
use gne_examples::racing::sweep::qualitative_initial_states;
use gne_examples::racing::{RELAXED_PENALTY, RacingGame};
use gne_examples::track::Track;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn game(track: Track, horizon: usize) -> RacingGame {
    let init = qualitative_initial_states(&track);
    RacingGame::new(track, init, [2.85, 3.0], horizon)
}

/// Central differences of `residual` against `residual_and_jacobian`, at
/// random points near the rollout with random positive multipliers.
fn check_jacobian<G: gne_core::game::Game>(
    g: &G,
    weights: &SharedWeights,
    seed: u64,
    base: &[f64],
    soft: Option<SharedPenalty>,
) {
    let structure = g.structure().unwrap();
    let mut kkt = KktSystem::full(g, &structure, weights).unwrap();
    if let Some(p) = soft {
        kkt.set_shared_penalties(&vec![p; structure.num_shared()])
            .unwrap();
    }
    let n = kkt.dim();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut z = kkt.start_from_primal(base).unwrap();
    for v in z.iter_mut() {
        *v += rng.random_range(-0.05..0.05);
    }
    let (mut f, mut jac) = (vec![0.0; n], vec![0.0; kkt.pattern().nnz()]);
    kkt.residual_and_jacobian(&z, &mut f, &mut jac);
    let pattern = kkt.pattern().clone();
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    for col in 0..n {
        let mut zp = z.clone();
        zp[col] += h;
        let mut zm = z.clone();
        zm[col] -= h;
        kkt.residual(&zp, &mut fp);
        kkt.residual(&zm, &mut fm);
        for row in 0..n {
            let fd = (fp[row] - fm[row]) / (2.0 * h);
            let exact = pattern.position(row, col).map_or(0.0, |k| jac[k]);
            let err = (fd - exact).abs() / (1.0 + exact.abs());
            assert!(
                err < 1e-5,
                "J[{row}, {col}] = {exact}, finite differences {fd}"
            );
            worst = worst.max(err);
        }
    }
    assert!(worst.is_finite());
}

#[test]
fn kkt_jacobian_matches_finite_differences_on_straight_and_curve() {
    for (seed, track) in [
        (1, Track::straight()),
        (2, Track::curve()),
        (3, Track::l_track()),
    ] {
        let g = game(track, 4);
        let structure = g.structure().unwrap();
        let x = zero_input_rollout(&g).unwrap();
        let weights = SharedWeights::per_player(&structure, &[1.0, 0.3]).unwrap();
        check_jacobian(&g, &weights, seed, &x, None);
        check_jacobian(
            &g,
            &SharedWeights::normalized(&structure),
            seed,
            &x,
            Some(RELAXED_PENALTY),
        );
    }
}

#[test]
fn zero_input_rollout_follows_the_model_within_the_bounds() {
    let g = game(Track::curve(), 6);
    let structure = g.structure().unwrap();
    let x = zero_input_rollout(&g).unwrap();
    for car in 0..2 {
        let xb = structure
            .blocks
            .iter()
            .find(|b| b.player == car && b.name == "x")
            .unwrap();
        let mut state = g.init[car];
        for k in 1..=6 {
            state = rk4_step(&g.track, &state, &[0.0, 0.0], g.dt);
            // Driving straight on a left turn drifts outwards: clipped to the track.
            state[3] = state[3].max(-g.half_width);
            for j in 0..6 {
                assert!((x[xb.index(k, j).unwrap()] - state[j]).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn shifted_start_moves_every_stage_one_earlier() {
    let mut solver = GameSolver::new(game(Track::straight(), 6));
    let structure = solver.structure().unwrap().clone();
    let weights = SharedWeights::normalized(&structure);
    let x0 = zero_input_rollout(solver.game()).unwrap();
    let first = solver.solve(&weights, Start::Primal(&x0)).unwrap();
    assert!(first.is_solved(), "{:?}", first.report.status);
    // New initial states: one plant period under each car's first input.
    let mut next = solver.game().init;
    let u = |car: usize, k: usize| {
        let ub = first
            .blocks
            .iter()
            .find(|b| b.player == car && b.name == "u")
            .unwrap();
        let i = ub.index(k, 0).unwrap();
        [first.x[i], first.x[i + 1]]
    };
    for (car, s) in next.iter_mut().enumerate() {
        *s = simulate(&solver.game().track, *s, u(car, 0), 0.1, 10);
    }
    solver.game_mut().init = next;
    let z = shifted_start(&mut solver, &first).unwrap();
    let layout = first.layout();
    for (car, next_state) in next.iter().enumerate() {
        let xb = first
            .blocks
            .iter()
            .find(|b| b.player == car && b.name == "x")
            .unwrap();
        for k in 1..6 {
            for j in 0..6 {
                assert_eq!(
                    z[xb.index(k, j).unwrap()],
                    first.x[xb.index(k + 1, j).unwrap()]
                );
            }
        }
        assert_eq!(
            &z[xb.index(0, 0).unwrap()..xb.index(0, 0).unwrap() + 6],
            next_state
        );
        let ub = first
            .blocks
            .iter()
            .find(|b| b.player == car && b.name == "u")
            .unwrap();
        let i = ub.index(5, 0).unwrap();
        assert_eq!([z[i], z[i + 1]], u(car, 5), "the last input repeats");
        let mu = layout.player_mu_range(car);
        assert_eq!(mu.len(), 36, "six dynamics multipliers per stage");
        assert_eq!(z[mu.start], first.z()[mu.start + 6]);
    }
    let sigma = layout.sigma_range();
    assert_eq!(z[sigma.start], first.z()[sigma.start + 1]);
    // The shifted start is a good start: the solve converges, and fast.
    solver.settings_mut().solver.record_log = true;
    let warm = solver.solve(&weights, Start::Full(&z)).unwrap();
    assert!(warm.is_solved());
    assert!(
        warm.report.iterations <= first.report.iterations,
        "{} > {}",
        warm.report.iterations,
        first.report.iterations
    );
    // A full start takes active-set steps by default; without them the
    // same start reaches the same equilibrium.
    assert!(
        warm.report
            .log
            .iter()
            .any(|r| r.step == StepKind::ActiveSet),
        "{:?}",
        warm.report.log
    );
    solver.settings_mut().full_start_active_set_steps = None;
    let plain = solver.solve(&weights, Start::Full(&z)).unwrap();
    assert!(plain.is_solved());
    assert!(!takes_active_set_steps(&plain));
    let gap = max_gap(&warm.x, &plain.x);
    assert!(gap < 1e-7, "the two warm solves differ by {gap}");
}

#[test]
fn straight_equilibria_are_certified_and_aggressiveness_pays() {
    let mut solver = GameSolver::new(game(Track::straight(), 10));
    let structure = solver.structure().unwrap().clone();
    let x0 = zero_input_rollout(solver.game()).unwrap();
    let mut costs = Vec::new();
    let mut z = None::<Vec<f64>>;
    for alpha in [0.1, 1.0, 10.0] {
        let weights = SharedWeights::per_player(&structure, &[1.0, alpha]).unwrap();
        let start = z.as_deref().map_or(Start::Primal(&x0), Start::Full);
        let s = solver.solve(&weights, start).unwrap();
        assert!(s.is_solved(), "alpha {alpha}: {:?}", s.report.status);
        let cert = certify_solution(
            solver.game(),
            &s,
            &CertificateSettings::default(),
            std::slice::from_ref(&x0),
        )
        .unwrap();
        assert!(cert.certified, "alpha {alpha}: {cert:?}");
        costs.push(s.costs.clone());
        z = Some(s.z().to_vec());
    }
    // More aggressive car 2 (smaller alpha): car 2's cost lower, car 1's higher.
    assert!(
        costs[0][1] < costs[1][1] && costs[1][1] < costs[2][1],
        "{costs:?}"
    );
    assert!(
        costs[0][0] > costs[1][0] && costs[1][0] > costs[2][0],
        "{costs:?}"
    );
}

/// Regression: the cold L-track solve with the horizon across a join, for
/// alpha 0.2, 1 and 5, converges with the default settings. With alpha = 5
/// it takes ~55 iterations through nonsmooth regions, and a Jacobian-reusing
/// step accepted by the non-monotone line search while the merit grew once
/// sent it to the iteration limit.
#[test]
fn cold_l_track_solves_across_a_join_converge() {
    let track = Track::l_track();
    let init = [
        gne_examples::bicycle::initial_state(&track, 1.7, 0.0, 1.5),
        gne_examples::bicycle::initial_state(&track, 1.2, 0.1, 1.8),
    ];
    let mut solver = GameSolver::new(RacingGame::new(track, init, [2.85, 3.0], 10));
    let structure = solver.structure().unwrap().clone();
    let rollout = zero_input_rollout(solver.game()).unwrap();
    for alpha in [0.2, 1.0, 5.0] {
        let weights = SharedWeights::per_player(&structure, &[1.0, alpha]).unwrap();
        let s = solver.solve(&weights, Start::Primal(&rollout)).unwrap();
        assert!(s.is_solved(), "alpha {alpha}: {:?}", s.report.status);
        assert!(s.report.residual <= 1e-8);
    }
}

#[test]
fn a_cold_solve_tries_active_set_steps_only_after_the_merit_fell_a_hundredfold() {
    let mut solver = GameSolver::new(game(Track::straight(), 10));
    solver.settings_mut().solver.record_log = true;
    let structure = solver.structure().unwrap().clone();
    let weights = SharedWeights::normalized(&structure);
    let x0 = zero_input_rollout(solver.game()).unwrap();
    let gated = solver.solve(&weights, Start::Primal(&x0)).unwrap();
    assert!(gated.is_solved());
    let log = &gated.report.log;
    let start_merit = log[0].merit;
    let first_active = log
        .iter()
        .position(|r| r.step == StepKind::ActiveSet)
        .expect("the cold solve takes active-set steps once close");
    // The step that reached record k was chosen at record k - 1.
    assert!(
        log[first_active - 1].merit <= 1e-2 * start_merit,
        "{:?}",
        log
    );
    // Off, the same start reaches the same equilibrium.
    solver.settings_mut().primal_start_active_set_after = None;
    let plain = solver.solve(&weights, Start::Primal(&x0)).unwrap();
    assert!(plain.is_solved());
    assert!(!takes_active_set_steps(&plain));
    let gap = max_gap(&gated.x, &plain.x);
    assert!(gap < 1e-7, "the two cold solves differ by {gap}");
    assert!(gated.report.factorizations < plain.report.factorizations);
}

/// The largest entrywise difference of two vectors.
fn max_gap(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

/// Whether a logged solve took an active-set step.
fn takes_active_set_steps(s: &gne_core::game::GameSolution) -> bool {
    s.report.log.iter().any(|r| r.step == StepKind::ActiveSet)
}
