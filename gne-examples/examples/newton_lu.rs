//! Times one factorization + solve of the semismooth Newton matrix on the
//! racing game's real iterates (straight track, horizons 10/20/40/80).
//!
//! A cold solve records every point where the Jacobian is evaluated; the
//! Newton matrices at those points are then replayed `reps` times through
//! `gne_core::solver::bench_hook` (so the pivot sequence carries over from
//! one matrix to the next, as in a solve, and a rejected sequence counts as
//! often as the replay meets it). Printed per horizon: the factor's
//! nonzeros and multiply-adds of the last pivot sequence, the median and
//! minimum time per factorization + solve, how many replayed
//! factorizations reused the pivot sequence, and the median time of a
//! whole cold solve with its pivoted factorizations.
//!
//! `cargo run --release -p gne-examples --example newton_lu [reps] [N,N,..]`
use std::time::Instant;

use gne_core::game::{GameSolver, SharedWeights};
use gne_core::mcp::Mcp;
use gne_core::solver::SolverSettings;
use gne_core::solver::bench_hook::{NewtonBench, Recorder};
use gne_examples::racing::RacingGame;
use gne_examples::racing::plan::zero_input_rollout;
use gne_examples::racing::sweep::qualitative_initial_states;
use gne_examples::track::Track;

fn main() {
    let reps: usize = std::env::args().nth(1).map_or(200, |s| s.parse().unwrap());
    let sizes: Vec<usize> = std::env::args().nth(2).map_or(vec![10, 20, 40, 80], |s| {
        s.split(',').map(|t| t.parse().unwrap()).collect()
    });
    for n in sizes {
        let track = Track::straight();
        let init = qualitative_initial_states(&track);
        let mut gs = GameSolver::new(RacingGame::new(track, init, [2.85, 3.0], n));
        let structure = gs.structure().unwrap().clone();
        let weights = SharedWeights::normalized(&structure);
        let rollout = zero_input_rollout(gs.game()).unwrap();
        let mut system = gs.kkt_system(&weights).unwrap();
        let z0 = system.start_from_primal(&rollout).unwrap();
        let pattern = system.pattern().clone();
        let mut solver = system.solver(&SolverSettings::default()).unwrap();
        let mut rec = Recorder {
            inner: &mut system,
            points: Vec::new(),
        };
        let report = solver.solve(&mut rec, &z0).unwrap();
        let points = rec.points;
        // Cold solves from the same start, timed whole.
        let mut cold: Vec<f64> = (0..reps.clamp(3, 20))
            .map(|_| {
                let t = Instant::now();
                solver.solve(&mut system, &z0).unwrap();
                t.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        cold.sort_by(f64::total_cmp);
        let (lower, upper) = (system.lower().to_vec(), system.upper().to_vec());
        let mut bench =
            NewtonBench::new(&pattern, Some(system.ordering_hint()), &lower, &upper).unwrap();
        bench.scale_rows(&points[0].2);
        let dim = pattern.dim();
        let mut rhs = vec![0.0; dim];
        let mut first_pass = Vec::new();
        let mut times = Vec::new();
        let mut reused = 0usize;
        let mut total = 0usize;
        for r in 0..reps + 1 {
            for (z, f, jac) in &points {
                bench.assemble(z, f, jac, 0.0);
                for (x, &fi) in rhs.iter_mut().zip(f) {
                    *x = -fi;
                }
                let t = Instant::now();
                let out = bench.factor_and_solve(&mut rhs);
                let dt = t.elapsed().as_secs_f64() * 1e6;
                if r == 0 {
                    first_pass.push(out.clone());
                } else {
                    times.push(dt);
                    total += 1;
                    reused += usize::from(out == Ok(true));
                }
            }
        }
        times.sort_by(f64::total_cmp);
        let pivots0 = first_pass.iter().filter(|o| **o != Ok(true)).count();
        println!(
            "N = {n}: dim {dim}, nnz(J) {}, iterations {}, {} points ({} not reused on the first pass, {:?}), factor nnz {}, madds {}, median {:.1} us, min {:.1} us, reused {reused}/{total}, cold solve {:.2} ms ({}/{} factorizations pivoted)",
            pattern.nnz(),
            report.iterations,
            points.len(),
            pivots0,
            first_pass.iter().filter(|o| o.is_err()).collect::<Vec<_>>(),
            bench.factor_nnz(),
            bench.multiply_adds(),
            times[times.len() / 2],
            times[0],
            cold[cold.len() / 2],
            report.pivoted_factorizations,
            report.factorizations,
        );
    }
}
