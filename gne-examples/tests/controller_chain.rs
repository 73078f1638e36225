//! The closed-loop game controller's chain of attempts, driven through
//! `CarController::control` only: the exact game (solved), the relaxed game
//! when the exact one is infeasible (cars overlapping), and the kept plan
//! when nothing solves (a car already leaving the track); and the factory
//! the `gne` command uses, which must build each car's controller with that
//! car's `alpha`.
//!
//! Every applied input is checked against a game solved here with
//! `GameSolver` (its equilibrium certified where it matters), and every
//! "the game cannot be solved" claim against a bound worked out by hand.

use gne_core::game::{
    CertificateSettings, GameSolution, GameSolver, SharedPenalty, SharedWeights, Start,
    certify_point, certify_solution,
};
use gne_examples::bicycle::{
    ACCEL_LIMIT, L_F, L_R, STEER_LIMIT, initial_state, rk4_step, simulate,
};
use gne_examples::racing::controller::NONMONOTONE_MEMORY;
use gne_examples::racing::game::{D_SAFE, DEFAULT_HORIZON, DT};
use gne_examples::racing::plan::zero_input_rollout;
use gne_examples::racing::sweep::qualitative_initial_states;
use gne_examples::racing::{
    GameController, GameControllers, RELAXED_PENALTY, RacingGame, paired_controllers,
};
use gne_examples::sim::ControllerError;
use gne_examples::sim::{CarController, ControlStep, JointState, SolveOutcome};
use gne_examples::study::{
    ControllerFactory, ControllerRequest, RaceScratch, Scenario, StudyConfig, controller_factory,
    run_one, run_one_in,
};
use gne_examples::track::Track;
use gne_macros::game;
use num_dual::DualNum;

const V_MAX: [f64; 2] = [3.0, 3.0];
const N: usize = 6;

/// The exact game at `init` with weights `[1, alpha]`, solved from the
/// zero-input rollout with the solver's default settings but the
/// controller's line-search memory.
fn exact(track: &Track, init: JointState, v_max: [f64; 2], n: usize, alpha: f64) -> GameSolution {
    let mut solver = GameSolver::new(RacingGame::new(track.clone(), init, v_max, n));
    // The controller's line search: the racing game has several
    // equilibria, and which one a solve from the rollout reaches can
    // depend on it.
    solver.settings_mut().solver.nonmonotone_memory = NONMONOTONE_MEMORY;
    let structure = solver.structure().unwrap().clone();
    let weights = SharedWeights::per_player(&structure, &[1.0, alpha]).unwrap();
    let rollout = zero_input_rollout(solver.game()).unwrap();
    solver.solve(&weights, Start::Primal(&rollout)).unwrap()
}

/// `max(0, d_safe^2 - |p1 - p2|^2)^2`: the squared violation of the
/// collision constraint between two states.
fn collision_violation<D: DualNum<Primitive = f64> + Copy>(
    x1: &[D; 6],
    x2: &[D; 6],
    d_safe: f64,
) -> D {
    let (dx, dy) = (x1[4] - x2[4], x1[5] - x2[5]);
    let gap = -(dx * dx + dy * dy) + d_safe * d_safe;
    if gap.re() > 0.0 { gap * gap } else { D::zero() }
}

game! {
    /// The relaxed racing game written out by hand, as the controller's
    /// fallback was before it became the racing game with softened shared
    /// rows: the collision violation squared, times 1e3, in both cars'
    /// costs. An independent statement of what `RELAXED_PENALTY` means.
    struct PenaltyRacingGame {
        params {
            horizon: usize, dt: f64, beta_u: f64, d_safe: f64, penalty: f64,
            v_max: [f64; 2], half_width: f64, accel_limit: f64, steer_limit: f64,
            init: [[f64; 6]; 2], track: Track,
        }
        players car[i] for i in 0..2 {
            state x: [6] over 0..=horizon, x[0] = init[i];
            input u: [2] over 0..horizon;
            minimize {
                -x[horizon][2] + car[1 - i].x[horizon][2];
                for k in 0..horizon { (u[k][0] * u[k][0] + u[k][1] * u[k][1]) * (beta_u / 2.0) }
                for k in 1..=horizon { collision_violation(&car[0].x[k], &car[1].x[k], d_safe) * penalty }
            }
            subject_to {
                for k in 0..horizon { x[k + 1] == rk4_step(&track, &x[k], &u[k], dt); }
                for k in 0..horizon {
                    -accel_limit <= u[k][0] <= accel_limit;
                    -steer_limit <= u[k][1] <= steer_limit;
                }
                for k in 1..=horizon {
                    0.0 <= x[k][0] <= v_max[i];
                    -half_width <= x[k][3] <= half_width;
                }
            }
        }
    }
}

/// The hand-written penalty game at `init`.
fn penalty_game(track: &Track, init: JointState, n: usize) -> PenaltyRacingGame {
    let g = RacingGame::new(track.clone(), init, V_MAX, n);
    PenaltyRacingGame {
        horizon: g.horizon,
        dt: g.dt,
        beta_u: g.beta_u,
        d_safe: g.d_safe,
        penalty: 1.0e3,
        v_max: g.v_max,
        half_width: g.half_width,
        accel_limit: g.accel_limit,
        steer_limit: g.steer_limit,
        init: g.init,
        track: g.track,
    }
}

/// The relaxed equilibrium at `init`: the racing game with its shared rows
/// softened by `RELAXED_PENALTY` (normalized weights), solved from the
/// zero-input rollout, and certified as a Nash equilibrium of the
/// hand-written penalty game (each car's best response re-solved there).
fn relaxed(track: &Track, init: JointState, n: usize) -> GameSolution {
    assert_eq!(RELAXED_PENALTY, SharedPenalty::Quadratic { weight: 2.0e3 });
    let g = RacingGame::new(track.clone(), init, V_MAX, n);
    let mut solver = GameSolver::new(g.clone());
    solver.soften_shared(Some(RELAXED_PENALTY)).unwrap();
    let s = solver.structure().unwrap().clone();
    let rollout = zero_input_rollout(&g).unwrap();
    let sol = solver
        .solve(&SharedWeights::normalized(&s), Start::Primal(&rollout))
        .unwrap();
    assert!(sol.is_solved() && sol.is_relaxed());
    let penalty = penalty_game(track, init, n);
    let cert = certify_point(&penalty, &sol.x, &CertificateSettings::default(), &[]).unwrap();
    assert!(
        cert.certified,
        "not an equilibrium of the penalty game: {cert:?}"
    );
    sol
}

/// Car `car`'s planned input at stage `k` of a solution.
fn input(s: &GameSolution, car: usize, k: usize) -> [f64; 2] {
    let b = s
        .blocks
        .iter()
        .find(|b| b.player == car && b.name == "u")
        .expect("the racing games declare u for each car");
    let i = b.index(k, 0).expect("stage within the horizon");
    [s.x[i], s.x[i + 1]]
}

/// Car `car`'s planned state at stage `k` of a solution.
fn state(s: &GameSolution, car: usize, k: usize) -> [f64; 6] {
    let b = s
        .blocks
        .iter()
        .find(|b| b.player == car && b.name == "x")
        .expect("the racing games declare x for each car");
    let i = b.index(k, 0).expect("stage within the horizon");
    std::array::from_fn(|j| s.x[i + j])
}

fn gap(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).abs().max((a[1] - b[1]).abs())
}

fn assert_input(step: &ControlStep, want: [f64; 2], what: &str) {
    assert!(
        gap(step.input, want) < 1e-7,
        "{what}: applied {:?}, expected {want:?}",
        step.input
    );
    assert!(
        step.solve_time_s.is_finite() && step.solve_time_s > 0.0,
        "{what}: solve time {}",
        step.solve_time_s
    );
}

/// One plant period (0.1 s, 10 RK4 sub-steps) of both cars under `inputs`.
fn advance(track: &Track, states: JointState, inputs: [[f64; 2]; 2]) -> JointState {
    [0, 1].map(|car| simulate(track, states[car], inputs[car], 0.1, 10))
}

/// Cars 2 m apart on lanes 0.6 m apart, car 2 behind: they cannot meet
/// within the horizon, the collision constraint is inactive and the
/// equilibrium is each car's own optimal control, whatever the start (so a
/// controller coming from any plan must land on the one solved here).
fn far_apart(track: &Track) -> JointState {
    [
        initial_state(track, 3.0, 0.3, 1.5),
        initial_state(track, 1.0, -0.3, 2.0),
    ]
}

/// A state that makes every game of the controller infeasible: car 2 just
/// inside the left edge of the straight, heading 1 rad off the centreline
/// at 2 m/s. Whatever the input, its `e_y` at the first stage is beyond
/// the half-width (checked by hand below), so neither the exact nor the
/// relaxed game (which only softens the collision) has a feasible point.
fn leaving_the_track(track: &Track, others: JointState) -> JointState {
    let h = track.half_width();
    let mut states = others;
    let s = others[1][2];
    let [x, y] = track.to_global(s, h - 0.01);
    states[1] = [2.0, 1.0, s, h - 0.01, x, y];
    states
}

/// The smallest first-stage `e_y` of the leaving car over a grid of
/// admissible inputs, corners included (a numerical check beside the
/// bound worked out in the test).
fn smallest_next_e_y(track: &Track, x: &[f64; 6]) -> f64 {
    let mut lowest = f64::INFINITY;
    for i in 0..=8 {
        for j in 0..=8 {
            let a = -ACCEL_LIMIT + 2.0 * ACCEL_LIMIT * i as f64 / 8.0;
            let d = -STEER_LIMIT + 2.0 * STEER_LIMIT * j as f64 / 8.0;
            lowest = lowest.min(rk4_step(track, x, &[a, d], DT)[3]);
        }
    }
    lowest
}

#[test]
fn the_exact_game_is_solved_first_and_from_the_plan_next_period() {
    let track = Track::straight();
    let init = qualitative_initial_states(&track);
    let alpha = 0.5;
    let mut cars = [0, 1].map(|car| {
        GameController::new(RacingGame::new(track.clone(), init, V_MAX, N), car, alpha).unwrap()
    });
    let own = exact(&track, init, V_MAX, N, alpha);
    assert!(own.is_solved(), "{:?}", own.report.status);
    // What we compare with is an equilibrium, and the collision constraint
    // is active in it (so alpha matters).
    let rollout = zero_input_rollout(&RacingGame::new(track.clone(), init, V_MAX, N)).unwrap();
    let cert = certify_solution(
        &RacingGame::new(track.clone(), init, V_MAX, N),
        &own,
        &CertificateSettings::default(),
        std::slice::from_ref(&rollout),
    )
    .unwrap();
    assert!(cert.certified, "{cert:?}");
    assert!(own.sigma.iter().any(|&s| s > 1e-3), "{:?}", own.sigma);
    let normalized = exact(&track, init, V_MAX, N, 1.0);
    assert!(gap(input(&normalized, 1, 0), input(&own, 1, 0)) > 1e-4);

    for (car, controller) in cars.iter_mut().enumerate() {
        let step = controller.control(0, &init).unwrap();
        assert_eq!(step.outcome, SolveOutcome::Solved);
        assert_input(&step, input(&own, car, 0), &format!("car {car}, period 0"));
    }
    // Next period from where the plant takes both cars: the controller
    // warm-starts from its shifted plan; it must land on the equilibrium of
    // the new state's game.
    let next = advance(&track, init, [input(&own, 0, 0), input(&own, 1, 0)]);
    let own_next = exact(&track, next, V_MAX, N, alpha);
    assert!(own_next.is_solved());
    for (car, controller) in cars.iter_mut().enumerate() {
        let step = controller.control(1, &next).unwrap();
        assert_eq!(step.outcome, SolveOutcome::Solved);
        assert_input(
            &step,
            input(&own_next, car, 0),
            &format!("car {car}, period 1"),
        );
    }
}

#[test]
fn overlapping_cars_fall_back_to_the_relaxed_game_and_keep_its_plan() {
    let track = Track::straight();
    // 5 cm apart at 1 m/s: in one 0.1 s stage a car moves at most
    // v dt + a_max dt^2 / 2 = 0.1105 m, so the cars are at most
    // 0.05 + 2 * 0.1105 = 0.271 < d_safe = 0.4 apart at stage 1. The exact
    // game has no feasible point.
    let overlap = [
        initial_state(&track, 1.0, 0.0, 1.0),
        initial_state(&track, 1.0, 0.05, 1.0),
    ];
    const { assert!(0.05 + 2.0 * (1.0 * DT + 0.5 * ACCEL_LIMIT * DT * DT) < D_SAFE) };
    let own_exact = exact(&track, overlap, V_MAX, N, 0.5);
    assert!(!own_exact.is_solved(), "the exact game is infeasible");
    let own = relaxed(&track, overlap, N);
    assert!(own.is_solved(), "{:?}", own.report.status);
    // The relaxed plan does violate d_safe: it is no exact equilibrium.
    let (p1, p2) = (state(&own, 0, 1), state(&own, 1, 1));
    assert!((p1[4] - p2[4]).hypot(p1[5] - p2[5]) < D_SAFE);

    let mut controller =
        GameController::new(RacingGame::new(track.clone(), overlap, V_MAX, N), 1, 0.5).unwrap();
    let step = controller.control(0, &overlap).unwrap();
    assert_eq!(step.outcome, SolveOutcome::Relaxed);
    assert_input(&step, input(&own, 1, 0), "relaxed");

    // Nothing solves next: the car applies the relaxed plan's next input.
    let stuck = leaving_the_track(&track, overlap);
    let step = controller.control(1, &stuck).unwrap();
    assert_eq!(step.outcome, SolveOutcome::Failed);
    assert_input(&step, input(&own, 1, 1), "failed after relaxed");

    // Cars far apart again: the exact game is solved.
    let apart = far_apart(&track);
    let own_apart = exact(&track, apart, V_MAX, N, 0.5);
    assert!(own_apart.is_solved());
    let step = controller.control(2, &apart).unwrap();
    assert_eq!(step.outcome, SolveOutcome::Solved);
    assert_input(&step, input(&own_apart, 1, 0), "solved after failed");
}

#[test]
fn when_nothing_solves_the_shifted_plan_is_kept() {
    let track = Track::straight();
    let init = qualitative_initial_states(&track);
    let stuck = leaving_the_track(&track, init);
    // The hand check that the stuck state is infeasible: the slowest
    // lateral drift still ends beyond the half-width after one stage...
    let lowest = smallest_next_e_y(&track, &stuck[1]);
    assert!(lowest > track.half_width() + 0.05, "{lowest}");
    // ... and not only on the grid. On the straight e_y' = v sin(e_psi +
    // beta) and e_psi' = v sin(beta) / l_r, with |beta| <= beta_max =
    // atan(l_r / (l_f + l_r) tan(delta_max)) and v within 2 -+ 2.1 dt over
    // the stage; every RK4 stage slope is one of these rates at a state
    // within those bounds, so the stage's drift is at least
    // dt v_min sin(e_psi_min - beta_max) (the angle stays in (0, pi - that)).
    let beta_max = (L_R / (L_F + L_R) * STEER_LIMIT.tan()).atan();
    let (v_min, v_top) = (2.0 - ACCEL_LIMIT * DT, 2.0 + ACCEL_LIMIT * DT);
    let psi_min = 1.0 - DT * v_top * beta_max.sin() / L_R;
    let psi_top = 1.0 + DT * v_top * beta_max.sin() / L_R;
    assert!(
        psi_min - beta_max > 0.0
            && psi_top + beta_max < std::f64::consts::PI - (psi_min - beta_max)
    );
    let drift = DT * v_min * (psi_min - beta_max).sin();
    assert!(drift > 0.01, "{drift}");

    let alpha = 0.5;
    let own = exact(&track, init, V_MAX, N, alpha);
    assert!(own.is_solved());
    let mut controller =
        GameController::new(RacingGame::new(track.clone(), init, V_MAX, N), 1, alpha).unwrap();
    let step = controller.control(0, &init).unwrap();
    assert_eq!(step.outcome, SolveOutcome::Solved);
    assert_input(&step, input(&own, 1, 0), "period 0");
    // Each failed period shifts the plan once more: inputs u_1, u_2, ...,
    // and the last input repeats once the plan runs out.
    for period in 1..=N {
        let step = controller.control(period, &stuck).unwrap();
        assert_eq!(step.outcome, SolveOutcome::Failed, "period {period}");
        assert_input(
            &step,
            input(&own, 1, period.min(N - 1)),
            &format!("failed period {period}"),
        );
    }
    // And it recovers once the state allows it.
    let apart = far_apart(&track);
    let own_apart = exact(&track, apart, V_MAX, N, alpha);
    let step = controller.control(N + 1, &apart).unwrap();
    assert_eq!(step.outcome, SolveOutcome::Solved);
    assert_input(&step, input(&own_apart, 1, 0), "recovered");

    // A car that never had a plan applies zero.
    let mut fresh =
        GameController::new(RacingGame::new(track.clone(), init, V_MAX, N), 1, alpha).unwrap();
    let step = fresh.control(0, &stuck).unwrap();
    assert_eq!(step.outcome, SolveOutcome::Failed);
    assert_eq!(step.input, [0.0, 0.0]);
}

/// Today a non-finite state is not a failed solve but an error (the game's
/// fixed initial stage gets a NaN bound); the simulator never hands one to
/// a controller (`run_race` rejects non-finite initial states and stops on
/// a diverged plant). The controller stays usable afterwards.
#[test]
fn a_non_finite_state_is_an_error_and_the_controller_carries_on() {
    let track = Track::straight();
    let init = qualitative_initial_states(&track);
    let mut controller =
        GameController::new(RacingGame::new(track.clone(), init, V_MAX, N), 1, 0.5).unwrap();
    assert_eq!(
        controller.control(0, &init).unwrap().outcome,
        SolveOutcome::Solved
    );
    let mut bad = init;
    bad[0][0] = f64::NAN;
    let err = controller.control(1, &bad).unwrap_err();
    assert!(err.to_string().contains("init"), "{err}");
    let apart = far_apart(&track);
    let own = exact(&track, apart, V_MAX, N, 0.5);
    assert!(own.sigma.iter().all(|&s| s.abs() < 1e-9), "{:?}", own.sigma);
    let step = controller.control(2, &apart).unwrap();
    assert_eq!(step.outcome, SolveOutcome::Solved);
    assert_input(&step, input(&own, 1, 0), "after the error");
}

#[test]
fn controllers_refuse_a_third_car_and_bad_alphas() {
    let track = Track::straight();
    let init = qualitative_initial_states(&track);
    let game = || RacingGame::new(track.clone(), init, V_MAX, N);
    assert!(GameController::new(game(), 2, 1.0).is_err());
    for alpha in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(GameController::new(game(), 1, alpha).is_err(), "{alpha}");
    }
}

/// The factory of `gne race`, `gne study` and `gne reproduce`: each car's
/// controller solves the study's game (its track, both speed limits, the
/// factory's horizon) with that car's own `alpha`.
#[test]
fn the_command_factory_gives_each_car_its_own_alpha() {
    assert_eq!(GameControllers::default().horizon, DEFAULT_HORIZON);
    let mut config = StudyConfig::paper(1, 0);
    config.opponent_alpha = 1.0;
    let scenario = Scenario {
        name: "B".into(),
        ego_alpha: 0.05,
        policy: Default::default(),
    };
    config.scenarios = vec![scenario.clone()];
    let track = config.track.clone();
    // Car 2 (the ego) 0.55 m behind and 1 m/s faster: they meet within the
    // horizon, so the collision constraint and hence alpha matter.
    let initial = [
        initial_state(&track, 1.0, 0.0, 1.5),
        initial_state(&track, 0.45, 0.05, 2.5),
    ];
    let horizon = 6;
    let factory = GameControllers::new(horizon);
    let alphas = [config.opponent_alpha, scenario.ego_alpha];
    let scratch = RaceScratch::default();
    for car in 0..2 {
        let request = ControllerRequest {
            car,
            alpha: alphas[car],
            config: &config,
            scenario: &scenario,
            race: 0,
            initial,
            scratch: &scratch,
        };
        let mut controller = factory.make(&request).unwrap();
        let step = controller.control(0, &initial).unwrap();
        assert_eq!(step.outcome, SolveOutcome::Solved, "car {car}");
        let own = exact(&track, initial, config.v_max, horizon, alphas[car]);
        assert!(own.is_solved());
        assert_input(&step, input(&own, car, 0), &format!("car {car}"));
        // The test can tell: the other car's alpha, or the default horizon,
        // give other inputs.
        let other = exact(&track, initial, config.v_max, horizon, alphas[1 - car]);
        assert!(gap(step.input, input(&other, car, 0)) > 1e-5, "car {car}");
        let longer = exact(&track, initial, config.v_max, DEFAULT_HORIZON, alphas[car]);
        assert!(gap(step.input, input(&longer, car, 0)) > 1e-5, "car {car}");
    }
}

/// Two cars that believe the same `alpha` share one solve per period
/// (`GameControllers::make_pair`), and the race is the one that two
/// controllers of their own drive, period for period; cars that believe
/// different `alpha`s solve their own games and share equilibria that
/// solve both (`paired_controllers`): the same race to the solver's
/// tolerance.
#[test]
fn cars_that_believe_the_same_alpha_share_one_solve_and_race_as_apart() {
    let mut config = StudyConfig::paper(1, 0);
    config.race.duration = 0.6;
    config.scenarios = vec![
        Scenario {
            name: "A".into(),
            ego_alpha: config.opponent_alpha,
            policy: Default::default(),
        },
        Scenario {
            name: "B".into(),
            ego_alpha: 0.05,
            policy: Default::default(),
        },
    ];
    let horizon = 6;
    let apart = controller_factory(|r: &ControllerRequest<'_>| {
        let game = RacingGame::new(r.config.track.clone(), r.initial, r.config.v_max, horizon);
        let controller = GameController::new(game, r.car, r.alpha).map_err(ControllerError::new)?;
        Ok(Box::new(controller) as Box<dyn CarController>)
    });
    let shared = GameControllers::new(horizon);
    let scratch = RaceScratch::default();
    let mut first_times = Vec::new();
    for (scenario, twins) in [(0, true), (1, false)] {
        let a = run_one_in(&config, scenario, 0, &shared, &scratch).unwrap();
        let b = run_one(&config, scenario, 0, &apart).unwrap();
        assert_eq!(a.solves, b.solves);
        if twins {
            assert_eq!(a.states, b.states, "scenario {scenario}");
            assert_eq!(a.inputs, b.inputs);
        } else {
            let far = a
                .states
                .iter()
                .zip(&b.states)
                .flat_map(|(x, y)| x.iter().flatten().zip(y.iter().flatten()))
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(far < 1e-6, "scenario {scenario}: states {far} apart");
        }
        // One solve serves both cars exactly when they are twins: the
        // same time for both, every period.
        let same_time = a.outcome.solve_times_s.iter().all(|t| t[0] == t[1]);
        assert_eq!(same_time, twins, "scenario {scenario}");
        first_times.push(a.outcome.solve_times_s[0]);
    }
    // B's opponent believes what A's cars believe, from the same draw: its
    // first period is A's solve, replayed from the race's scratch, and
    // reports that solve's time; B's ego solves (or checks) its own. The
    // race above is the one the controllers of their own drive all the
    // same. Without the shared scratch B's opponent solves again.
    let (ego, opponent) = (config.race.ego, config.race.opponent());
    assert_eq!(first_times[1][opponent], first_times[0][opponent]);
    assert_ne!(first_times[1][ego], first_times[0][ego]);
    let alone = run_one(&config, 1, 0, &shared).unwrap();
    assert_ne!(
        alone.outcome.solve_times_s[0][opponent],
        first_times[0][opponent]
    );
}

/// Cars of different beliefs (`paired_controllers`): where the collision
/// constraint does not bind, the second car of a period plays the first
/// car's equilibrium, which is its own game's (checked against the game
/// solved here with its own `alpha`); where it binds, the beliefs' games
/// differ and the second car solves its own, exactly as alone.
#[test]
fn a_car_of_another_belief_plays_the_first_cars_equilibrium_only_where_it_solves_its_own() {
    let track = Track::straight();
    let alphas = [1.0, 0.05];
    let controllers = |init: JointState| {
        [0, 1].map(|car| {
            GameController::new(
                RacingGame::new(track.clone(), init, V_MAX, N),
                car,
                alphas[car],
            )
            .unwrap()
        })
    };

    // Far apart: every period the second car adopts, and lands where its
    // own game's equilibrium is.
    let mut states = far_apart(&track);
    let mut pair = paired_controllers(controllers(states));
    for period in 0..3 {
        let steps = pair.each_mut().map(|c| c.control(period, &states).unwrap());
        let own = exact(&track, states, V_MAX, N, alphas[1]);
        assert!(own.is_solved());
        assert_eq!(steps[1].outcome, SolveOutcome::Solved);
        assert_input(&steps[1], input(&own, 1, 0), &format!("period {period}"));
        states = advance(&track, states, [steps[0].input, steps[1].input]);
    }
    assert_eq!(pair.each_ref().map(|c| c.adopted_periods()), [0, 3]);

    // Close: the collision constraint binds (alpha matters), the first
    // car's equilibrium does not solve the second car's game, and the
    // second car's solve is the one it makes alone, to the last bit.
    let init = qualitative_initial_states(&track);
    let [first, second] = alphas.map(|alpha| exact(&track, init, V_MAX, N, alpha));
    assert!(first.sigma.iter().any(|&s| s > 1e-3), "{:?}", first.sigma);
    assert!(gap(input(&first, 1, 0), input(&second, 1, 0)) > 1e-5);
    let mut pair = paired_controllers(controllers(init));
    let steps = pair.each_mut().map(|c| c.control(0, &init).unwrap());
    let mut alone = controllers(init);
    let alone_step = alone[1].control(0, &init).unwrap();
    assert_eq!(pair[1].adopted_periods(), 0);
    assert_eq!(steps[1].input, alone_step.input);
    assert_input(&steps[1], input(&second, 1, 0), "close");
}
