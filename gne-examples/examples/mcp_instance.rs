//! The racing bench's MCP (straight track, alpha 1, N from the command line,
//! default 10) as JSON: what every component of `z` is, its bounds, the cold
//! start of `racing/straight_n*_cold` (the zero-input rollout, zero
//! multipliers), gne's solution and `F` at both points, so that an external
//! solver can be measured on exactly the same problem
//! (`bench/path-reference`: PATH 5.2 with CasADi callbacks). Infinite bounds
//! are written as the strings `"inf"` and `"-inf"`.
//!
//! `cargo run --release -p gne-examples --example mcp_instance -- 10`
use gne_core::game::{GameSolver, KktSystem, SharedWeights, Start};
use gne_core::mcp::Mcp;
use gne_examples::racing::RacingGame;
use gne_examples::racing::plan::zero_input_rollout;
use gne_examples::racing::sweep::qualitative_initial_states;
use gne_examples::track::Track;

fn main() {
    let n: usize = std::env::args().nth(1).map_or(10, |a| a.parse().unwrap());
    let track = Track::straight();
    let init = qualitative_initial_states(&track);
    let game = RacingGame::new(track, init, [2.85, 3.0], n);
    let mut solver = GameSolver::new(game.clone());
    let structure = solver.structure().unwrap().clone();
    let weights = SharedWeights::normalized(&structure);
    let rollout = zero_input_rollout(solver.game()).unwrap();
    let eq = solver.solve(&weights, Start::Primal(&rollout)).unwrap();
    assert!(eq.is_solved());
    let mut sys = KktSystem::full(&game, &structure, &weights).unwrap();
    let z0 = sys.start_from_primal(&rollout).unwrap();
    let layout = sys.layout().clone();
    let names: Vec<String> = (0..sys.dim())
        .map(|r| match layout.row(&structure, r) {
            gne_core::game::KktRow::Stationarity { var, .. } => structure.describe_var(var),
            other => format!("{other:?}"),
        })
        .collect();
    let (lower, upper) = (sys.lower().to_vec(), sys.upper().to_vec());
    let mut f0 = vec![0.0; sys.dim()];
    sys.residual(&z0, &mut f0);
    let zs = eq.report.z.clone();
    let mut fs = vec![0.0; sys.dim()];
    sys.residual(&zs, &mut fs);
    let out = serde_json::json!({
        "horizon": n, "n": sys.dim(), "nnz": sys.pattern().nnz(),
        "dt": game.dt, "beta_u": game.beta_u, "d_safe": game.d_safe,
        "l_f": gne_examples::bicycle::L_F, "l_r": gne_examples::bicycle::L_R,
        "init": init, "v_max": [2.85, 3.0], "half_width": game.half_width,
        "accel_limit": game.accel_limit, "steer_limit": game.steer_limit,
        "names": names, "lower": with_infinities(&lower), "upper": with_infinities(&upper),
        "z_cold": z0, "z_star": zs, "f_cold": f0, "f_star": fs,
        "iterations": eq.report.iterations,
    });
    println!("{}", serde_json::to_string_pretty(&out).unwrap());
}

/// JSON numbers, with infinities as strings (JSON has no infinity).
fn with_infinities(v: &[f64]) -> Vec<serde_json::Value> {
    v.iter()
        .map(|&x| match x {
            f64::INFINITY => serde_json::json!("inf"),
            f64::NEG_INFINITY => serde_json::json!("-inf"),
            _ => serde_json::json!(x),
        })
        .collect()
}
