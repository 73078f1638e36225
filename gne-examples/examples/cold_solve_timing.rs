//! The racing bench's N = 10 solves timed the way `bench/path-reference`
//! times PATH, for a ratio measured in the same run: the median of `reps`
//! solves from the cold start (the zero-input rollout, zero multipliers) and
//! from the solution, each after at least one second of warm-up solves (the
//! CPU's clock ramps up). The criterion benches `racing/straight_n10_cold`
//! and `racing/straight_n10_from_solution` measure the same solves.
//!
//! `cargo run --release -p gne-examples --example cold_solve_timing -- [reps]`
//! (default 101)

use std::time::{Duration, Instant};

use gne_core::game::{GameSolution, GameSolver, SharedWeights, Start};
use gne_examples::racing::RacingGame;
use gne_examples::racing::plan::zero_input_rollout;
use gne_examples::racing::sweep::qualitative_initial_states;
use gne_examples::track::Track;

fn main() -> Result<(), gne_core::game::GameError> {
    let reps: usize = std::env::args().nth(1).map_or(101, |a| a.parse().unwrap());
    let track = Track::straight();
    let init = qualitative_initial_states(&track);
    let mut solver = GameSolver::new(RacingGame::new(track, init, [2.85, 3.0], 10));
    let weights = SharedWeights::normalized(solver.structure()?);
    let rollout = zero_input_rollout(solver.game())?;
    let mut cold = || solver.solve(&weights, Start::Primal(&rollout));
    let (cold_us, solution) = median_us(reps, &mut cold)?;
    let z = solution.report.z.clone();
    let mut warm = || solver.solve(&weights, Start::Full(&z));
    let (warm_us, at_solution) = median_us(reps, &mut warm)?;
    println!(
        "{}",
        serde_json::json!({
            "reps": reps,
            "cold_median_us": cold_us,
            "cold_iterations": solution.report.iterations,
            "cold_status": solution.report.status.as_str(),
            "from_solution_median_us": warm_us,
            "from_solution_iterations": at_solution.report.iterations,
        })
    );
    Ok(())
}

/// The median wall time of `reps` calls after at least one second of calls,
/// and the last result.
fn median_us(
    reps: usize,
    solve: &mut impl FnMut() -> Result<GameSolution, gne_core::game::GameError>,
) -> Result<(f64, GameSolution), gne_core::game::GameError> {
    let warm_up = Instant::now();
    let mut last = solve()?;
    while warm_up.elapsed() < Duration::from_secs(1) {
        last = solve()?;
    }
    let mut times = Vec::with_capacity(reps);
    for _ in 0..reps.max(1) {
        let t = Instant::now();
        last = solve()?;
        times.push(t.elapsed().as_secs_f64() * 1e6);
    }
    times.sort_by(f64::total_cmp);
    let mid = times.len() / 2;
    let median = if times.len() % 2 == 1 {
        times[mid]
    } else {
        (times[mid - 1] + times[mid]) / 2.0
    };
    Ok((median, last))
}
