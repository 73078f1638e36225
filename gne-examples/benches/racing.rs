//! Speed of the racing game's solve: the spec's benchmark instance (straight
//! track, alpha = 1, the qualitative examples' initial states, v_max 2.85
//! for car 1 and 3.0 for car 2), cold from the zero-input rollout and warm
//! from the previous period's solution shifted by one stage, and cold over
//! horizons 10 to 80, plain and by continuation in the horizon; the solve
//! started at its own solution (the floor of any warm start); and one sensitivity `dz*/dalpha` of the cold
//! solution at N = 10 (its linearization factorized, one solve), which
//! should cost a small fraction of the solve (`racing/straight_n10_cold`).
//!
//! `cargo bench -p gne-examples --bench racing`

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use gne_core::game::{GameSolver, KktSystem, SensitivitySettings, SharedWeights, Start};
use gne_core::mcp::Mcp;
use gne_examples::bicycle::{initial_state, simulate};
use gne_examples::racing::plan::{first_input, shifted_start, zero_input_rollout};
use gne_examples::racing::sweep::qualitative_initial_states;
use gne_examples::racing::{GameController, HorizonLadder, LadderSettings, RacingGame};
use gne_examples::sim::{CarController, SolveOutcome};
use gne_examples::track::Track;

const V_MAX: [f64; 2] = [2.85, 3.0];

/// The benchmark instance's solver, weights and cold start at horizon `n`.
fn instance(n: usize) -> (GameSolver<RacingGame>, SharedWeights, Vec<f64>) {
    let track = Track::straight();
    let init = qualitative_initial_states(&track);
    instance_on(track, init, n)
}

/// Solver, normalized weights and zero-input rollout of a racing game.
fn instance_on(
    track: Track,
    init: [[f64; 6]; 2],
    n: usize,
) -> (GameSolver<RacingGame>, SharedWeights, Vec<f64>) {
    let mut solver = GameSolver::new(RacingGame::new(track, init, V_MAX, n));
    let structure = solver.structure().expect("valid game").clone();
    let weights = SharedWeights::normalized(&structure);
    let rollout = zero_input_rollout(solver.game()).expect("rollout");
    (solver, weights, rollout)
}

/// Solves cold, applies both cars' first inputs on the plant for one period
/// and returns the full start shifted from that solution: the closed loop's
/// warm solve.
fn shifted_instance(
    solver: &mut GameSolver<RacingGame>,
    weights: &SharedWeights,
    rollout: &[f64],
) -> Vec<f64> {
    let first = solver
        .solve(weights, Start::Primal(rollout))
        .expect("solve");
    assert!(first.is_solved());
    let game = solver.game();
    let track = game.track.clone();
    let mut next = game.init;
    for (car, state) in next.iter_mut().enumerate() {
        let u = first_input(game, &first.x, car).expect("inputs");
        *state = simulate(&track, *state, u, 0.1, 10);
    }
    solver.game_mut().init = next;
    let start = shifted_start(solver, &first).expect("shift");
    let check = solver.solve(weights, Start::Full(&start)).expect("solve");
    assert!(check.is_solved());
    start
}

fn cold(c: &mut Criterion) {
    let mut group = c.benchmark_group("racing");
    for n in [10, 20, 40, 80] {
        // Built on first use, so that a filter that skips this horizon
        // skips its solves too (they would show in a profile of another).
        let mut built = None;
        group.bench_function(
            BenchmarkId::from_parameter(format!("straight_n{n}_cold")),
            |b| {
                let (solver, weights, rollout) = built.get_or_insert_with(|| {
                    let (mut solver, weights, rollout) = instance(n);
                    let check = solver
                        .solve(&weights, Start::Primal(&rollout))
                        .expect("solve");
                    assert!(check.is_solved(), "N = {n}: {:?}", check.report.status);
                    (solver, weights, rollout)
                });
                b.iter(|| {
                    solver
                        .solve(weights, Start::Primal(rollout))
                        .expect("solve")
                })
            },
        );
    }
    group.finish();
}

/// The same cold solves by continuation in the horizon
/// ([`HorizonLadder`]: N = 10 from the rollout, then each doubled horizon
/// from the solution below it).
fn continued(c: &mut Criterion) {
    let mut group = c.benchmark_group("racing");
    for n in [20, 40, 80] {
        let mut built = None;
        group.bench_function(
            BenchmarkId::from_parameter(format!("straight_n{n}_continued")),
            |b| {
                let ladder = built.get_or_insert_with(|| {
                    let track = Track::straight();
                    let init = qualitative_initial_states(&track);
                    let game = RacingGame::new(track, init, V_MAX, n);
                    let mut ladder =
                        HorizonLadder::new(game, LadderSettings::default()).expect("valid game");
                    let check = ladder.solve(&[1.0, 1.0]).expect("solve");
                    assert!(check.solution.is_solved() && !check.fell_back, "N = {n}");
                    ladder
                });
                b.iter(|| ladder.solve(&[1.0, 1.0]).expect("solve"))
            },
        );
    }
    group.finish();
}

/// `dz*/dalpha` and `dz*/dbeta_u` at the cold solve's solution (N = 10):
/// the factorization of the linearization and one forward solve for car
/// 2's weight or the effort weight; the solve itself is not timed.
fn dx_dalpha(c: &mut Criterion) {
    let (mut solver, weights, rollout) = instance(10);
    let eq = solver
        .solve(&weights, Start::Primal(&rollout))
        .expect("solve");
    assert!(eq.is_solved());
    let settings = SensitivitySettings::default();
    c.bench_function("racing/straight_n10_dx_dalpha", |b| {
        b.iter(|| {
            let mut sens = solver.sensitivities(&eq, &settings).expect("linearization");
            sens.weight(1).expect("derivative")
        })
    });
    // A declared parameter: `dF/dbeta_u` from the elements' hyper-duals.
    c.bench_function("racing/straight_n10_dx_dbeta", |b| {
        b.iter(|| {
            let mut sens = solver.sensitivities(&eq, &settings).expect("linearization");
            sens.parameter_entry("beta_u", 0).expect("derivative")
        })
    });
}

/// The floor of any warm start: the solve started at its own solution
/// (one evaluation of `F` and the convergence test); compare with PATH's
/// solve from the solution (`bench/path-reference`).
fn from_solution(c: &mut Criterion) {
    let (mut solver, weights, rollout) = instance(10);
    let solution = solver
        .solve(&weights, Start::Primal(&rollout))
        .expect("solve");
    assert!(solution.is_solved());
    let z = solution.report.z.clone();
    c.bench_function("racing/straight_n10_from_solution", |b| {
        b.iter(|| solver.solve(&weights, Start::Full(&z)).expect("solve"))
    });
}

fn warm_shifted(c: &mut Criterion) {
    let (mut solver, weights, rollout) = instance(10);
    let start = shifted_instance(&mut solver, &weights, &rollout);
    c.bench_function("racing/straight_n10_warm_shifted", |b| {
        b.iter(|| solver.solve(&weights, Start::Full(&start)).expect("solve"))
    });
}

/// The study's solve: both cars on the L-track, the horizon crossing the
/// first join (straight into the arc at s = 2.251), warm from the shifted
/// plan after one plant period.
fn ltrack_closed_loop(c: &mut Criterion) {
    let track = Track::l_track();
    let init = [
        initial_state(&track, 1.7, 0.0, 1.5),
        initial_state(&track, 1.2, 0.1, 1.8),
    ];
    let (mut solver, weights, rollout) = instance_on(track, init, 10);
    let start = shifted_instance(&mut solver, &weights, &rollout);
    c.bench_function("racing/ltrack_n10_closed_loop", |b| {
        b.iter(|| solver.solve(&weights, Start::Full(&start)).expect("solve"))
    });
}

/// The adaptive ego's estimation work per period beyond its own solve:
/// the prediction of the opponent's next state and its derivative in
/// `alpha`, on the study's L-track instance.
fn alpha_estimate(c: &mut Criterion) {
    let track = Track::l_track();
    let init = [
        initial_state(&track, 1.7, 0.0, 1.5),
        initial_state(&track, 1.2, 0.1, 1.8),
    ];
    let game = RacingGame::new(track, init, V_MAX, 10);
    let mut ego = GameController::new(game, 1, 1.0).expect("controller");
    let step = ego.control(0, &init).expect("control");
    assert_eq!(step.outcome, SolveOutcome::Solved);
    c.bench_function("racing/ltrack_n10_alpha_estimate", |b| {
        b.iter(|| ego.predicted_state(0).expect("prediction").expect("exists"))
    });
}

/// One evaluation of `F` and the full KKT Jacobian of the straight
/// instance at its solution (what CasADi's generated code does in
/// `shared/bench/casadi_racing_kkt.py`).
fn kkt_jacobian(c: &mut Criterion) {
    let mut group = c.benchmark_group("racing");
    for n in [10, 80] {
        let (mut solver, weights, rollout) = instance(n);
        let eq = solver
            .solve(&weights, Start::Primal(&rollout))
            .expect("solve");
        assert!(eq.is_solved());
        let structure = solver.structure().expect("valid game").clone();
        let mut kkt = KktSystem::full(solver.game(), &structure, &weights).expect("kkt");
        let z = eq.report.z.clone();
        let mut f = vec![0.0; kkt.dim()];
        let mut jac = vec![0.0; kkt.pattern().nnz()];
        group.bench_function(
            BenchmarkId::from_parameter(format!("kkt_jacobian_n{n}")),
            |b| b.iter(|| kkt.residual_and_jacobian(&z, &mut f, &mut jac)),
        );
        group.bench_function(
            BenchmarkId::from_parameter(format!("kkt_residual_n{n}")),
            |b| b.iter(|| kkt.residual(&z, &mut f)),
        );
    }
    group.finish();
}

criterion_group!(
    benches,
    cold,
    continued,
    dx_dalpha,
    warm_shifted,
    from_solution,
    ltrack_closed_loop,
    alpha_estimate,
    kkt_jacobian
);
criterion_main!(benches);
