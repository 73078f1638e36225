//! Evaluation counts of the racing bench's solves (what `docs/performance.md`
//! tabulates): iterations, residuals, Jacobians and factorizations of the
//! cold solves at N = 10..80 and the warm solve from the shifted plan (on the
//! straight and, as in `racing/ltrack_n10_closed_loop`, on the L-track across
//! a join), with Jacobian reuse on (the default) and off. `GNE_LOG=1` prints
//! every iteration.
//!
//! `cargo run --release -p gne-examples --example solve_counts`

use gne_core::game::{GameSolver, SharedWeights, Start};
use gne_examples::bicycle::{initial_state, simulate};
use gne_examples::racing::RacingGame;
use gne_examples::racing::plan::{first_input, shifted_start, zero_input_rollout};
use gne_examples::racing::sweep::qualitative_initial_states;
use gne_examples::track::Track;

fn main() -> Result<(), gne_core::game::GameError> {
    for reuse in [Some(0.01), None] {
        println!("jacobian_reuse_ratio = {reuse:?}");
        for (n, track) in [
            (10, Track::straight()),
            (20, Track::straight()),
            (40, Track::straight()),
            (80, Track::straight()),
            (10, Track::l_track()),
        ] {
            let l_track = track.description().closed;
            // The L-track instance of the bench: the horizon crosses the
            // first join.
            let init = if l_track {
                [
                    initial_state(&track, 1.7, 0.0, 1.5),
                    initial_state(&track, 1.2, 0.1, 1.8),
                ]
            } else {
                qualitative_initial_states(&track)
            };
            let mut solver = GameSolver::new(RacingGame::new(track, init, [2.85, 3.0], n));
            solver.settings_mut().solver.jacobian_reuse_ratio = reuse;
            solver.settings_mut().solver.record_log = std::env::var_os("GNE_LOG").is_some();
            let structure = solver.structure()?.clone();
            let weights = SharedWeights::normalized(&structure);
            let rollout = zero_input_rollout(solver.game())?;
            let cold = solver.solve(&weights, Start::Primal(&rollout))?;
            let name = if l_track { "L-track" } else { "straight" };
            print_counts(&format!("{name} N = {n} cold"), &cold.report);
            if n == 10 {
                let game = solver.game();
                let mut next = game.init;
                for (car, state) in next.iter_mut().enumerate() {
                    let u = first_input(game, &cold.x, car).expect("inputs");
                    *state = simulate(&game.track, *state, u, 0.1, 10);
                }
                solver.game_mut().init = next;
                let start = shifted_start(&mut solver, &cold)?;
                let warm = solver.solve(&weights, Start::Full(&start))?;
                print_counts(&format!("{name} N = 10 warm shifted"), &warm.report);
            }
        }
    }
    Ok(())
}

fn print_counts(what: &str, r: &gne_core::solver::SolveReport) {
    println!(
        "  {what}: {:?}, {} iterations, {} residuals, {} Jacobians, {} factorizations ({} pivoted), {:.3} ms",
        r.status,
        r.iterations,
        r.residual_evaluations,
        r.jacobian_evaluations,
        r.factorizations,
        r.pivoted_factorizations,
        r.elapsed.as_secs_f64() * 1e3
    );
    for rec in &r.log {
        println!(
            "    {:>3} merit {:.3e} residual {:.3e} step {:.3e} {:?} trials {}",
            rec.iteration,
            rec.merit,
            rec.residual,
            rec.step_length,
            rec.step,
            rec.line_search_trials
        );
    }
}
