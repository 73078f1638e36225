//! Cold solves at long horizons, plain and by the horizon ladder, over
//! instances on three tracks: status, iterations and median time of each.
//!
//! `cargo run --release -p gne-examples --example horizon_continuation -- 80 [cap] [zero]`
use gne_core::game::{GameSolver, SharedWeights, Start};
use gne_examples::bicycle::initial_state;
use gne_examples::racing::plan::zero_input_rollout;
use gne_examples::racing::{FirstRungStart, HorizonLadder, LadderSettings, RacingGame};
use gne_examples::track::Track;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map_or(80, |s| s.parse().expect("a horizon"));
    let cap: usize = std::env::args()
        .nth(2)
        .map_or(40, |s| s.parse().expect("an iteration cap"));
    // A third argument `zero` starts the first rung from the zero-input
    // rollout instead of the lane-keeping one.
    let first_start = match std::env::args().nth(3).as_deref() {
        Some("zero") => FirstRungStart::ZeroInput,
        _ => FirstRungStart::LaneKeeping,
    };
    let settings = LadderSettings {
        rung_iterations: cap,
        first_start,
        ..LadderSettings::default()
    };
    let reps = 5;
    let (mut plain_solved, mut ladder_solved, mut same, mut count) = (0, 0, 0, 0);
    let (mut plain_ms, mut ladder_ms) = (Vec::new(), Vec::new());
    for track in [Track::straight(), Track::curve(), Track::l_track()] {
        for (s1, e1, v1, s2, e2, v2) in [
            (1.0, 0.0, 1.5, 0.4, 0.05, 2.5),
            (1.7, 0.0, 1.5, 1.2, 0.1, 1.8),
            (0.5, -0.2, 2.0, 0.9, 0.2, 1.0),
            (3.0, 0.1, 2.5, 2.6, -0.1, 2.8),
        ] {
            for alpha in [1.0, 0.2, 5.0] {
                let init = [
                    initial_state(&track, s1, e1, v1),
                    initial_state(&track, s2, e2, v2),
                ];
                let game = RacingGame::new(track.clone(), init, [2.85, 3.0], n);
                let mut plain = GameSolver::new(game.clone());
                let w =
                    SharedWeights::per_player(plain.structure().unwrap(), &[1.0, alpha]).unwrap();
                let roll = zero_input_rollout(plain.game()).unwrap();
                let mut ladder = HorizonLadder::new(game, settings.clone()).unwrap();
                let (mut tp, mut tl) = (Vec::new(), Vec::new());
                let (mut p, mut l) = (None, None);
                for _ in 0..reps {
                    let t = Instant::now();
                    p = Some(plain.solve(&w, Start::Primal(&roll)).unwrap());
                    tp.push(t.elapsed().as_secs_f64() * 1e3);
                    let t = Instant::now();
                    l = Some(ladder.solve(&[1.0, alpha]).unwrap());
                    tl.push(t.elapsed().as_secs_f64() * 1e3);
                }
                let (p, l) = (p.unwrap(), l.unwrap());
                let d =
                    p.x.iter()
                        .zip(&l.solution.x)
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max);
                count += 1;
                plain_solved += usize::from(p.is_solved());
                ladder_solved += usize::from(l.solution.is_solved());
                same += usize::from(p.is_solved() && l.solution.is_solved() && d < 1e-6);
                plain_ms.push(median(tp.clone()));
                ladder_ms.push(median(tl.clone()));
                let rungs: Vec<String> = l
                    .rungs
                    .iter()
                    .map(|r| format!("{}{}", r.iterations, if r.solved { "" } else { "!" }))
                    .collect();
                println!(
                    "{:8} s=({s1},{s2}) a={alpha:3}: plain {:5} {:3} it {:7.2} ms | ladder {:5} [{}]{} {:7.2} ms | max|dx| {d:.0e}",
                    track.name(),
                    p.is_solved(),
                    p.report.iterations,
                    median(tp),
                    l.solution.is_solved(),
                    rungs.join(" "),
                    if l.fell_back {
                        format!(" fallback {}", l.solution.report.iterations)
                    } else {
                        String::new()
                    },
                    median(tl),
                );
            }
        }
    }
    println!(
        "N = {n}: {count} instances; solved plain {plain_solved}, ladder {ladder_solved}; same equilibrium {same}; median of medians plain {:.2} ms, ladder {:.2} ms",
        median(plain_ms),
        median(ladder_ms)
    );
}
