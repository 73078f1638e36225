//! `run_sweep` on a tiny instance, its numbers checked from first
//! principles: the log-spaced alphas, the order of the passes, and for
//! every converged point the reported trajectories, costs and final arc
//! lengths against the bicycle model integrated here, and the game's KKT
//! conditions (each car's Lagrangian stationary in its own inputs, with the
//! reported shared multipliers) evaluated here by finite differences.

use gne_core::game::SweepPass;
use gne_core::solver::SolveStatus;
use gne_examples::bicycle::{ACCEL_LIMIT, STEER_LIMIT, rk4_step};
use gne_examples::racing::game::{BETA_U, D_SAFE, DT};
use gne_examples::racing::sweep::{SweepConfig, SweepPointReport, SweepTrack, run_sweep};
use gne_examples::track::Track;

/// Both cars' inputs `[a, delta]` per stage.
type Inputs = [Vec<[f64; 2]>; 2];

/// Both cars' states at stages `0..=N` under `u`, by the game's model (one
/// RK4 step of `DT` per stage).
fn integrate(track: &Track, init: [[f64; 6]; 2], u: &Inputs) -> [Vec<[f64; 6]>; 2] {
    [0, 1].map(|car| {
        let mut x = vec![init[car]];
        for uk in &u[car] {
            let next = rk4_step(track, x.last().unwrap(), uk, DT);
            x.push(next);
        }
        x
    })
}

/// `J_i = -s^i_N + s^j_N + beta_u / 2 sum_k |u^i_k|^2`.
fn cost(x: &[Vec<[f64; 6]>; 2], u: &Inputs, car: usize) -> f64 {
    let n = u[car].len();
    let effort: f64 = u[car].iter().map(|v| v[0] * v[0] + v[1] * v[1]).sum();
    -x[car][n][2] + x[1 - car][n][2] + 0.5 * BETA_U * effort
}

/// The collision constraints `|p1_k - p2_k|^2 - d_safe^2 >= 0`, `k = 1..=N`.
fn collision(x: &[Vec<[f64; 6]>; 2]) -> Vec<f64> {
    (1..x[0].len())
        .map(|k| {
            let (dx, dy) = (x[0][k][4] - x[1][k][4], x[0][k][5] - x[1][k][5]);
            dx * dx + dy * dy - D_SAFE * D_SAFE
        })
        .collect()
}

/// Car `car`'s Lagrangian `J_i - sum_k w_i sigma_k c_k` (the state bounds
/// are checked inactive separately, so they carry no multiplier).
fn lagrangian(
    track: &Track,
    init: [[f64; 6]; 2],
    u: &Inputs,
    car: usize,
    weighted_sigma: &[f64],
) -> f64 {
    let x = integrate(track, init, u);
    let c = collision(&x);
    cost(&x, u, car)
        - weighted_sigma
            .iter()
            .zip(&c)
            .map(|(s, c)| s * c)
            .sum::<f64>()
}

/// The inputs of a reported point: `a_k` from the speeds (`v' = a`, so
/// `v_{k+1} = v_k + a_k dt` exactly), `delta_k` as reported.
fn inputs(p: &SweepPointReport) -> Inputs {
    [0, 1].map(|car| {
        let v = &p.trajectories.speed[car];
        p.trajectories.steering[car]
            .iter()
            .enumerate()
            .map(|(k, &d)| [(v[k + 1] - v[k]) / DT, d])
            .collect()
    })
}

/// The spec's qualitative initial states on the straight, by hand: car 1
/// at `s = 1, e_y = 0, v = 1.5`, car 2 at `s = 0.4, e_y = 0.05, v = 2.5`
/// (on the straight `X = s`, `Y = e_y`).
const INIT: [[f64; 6]; 2] = [
    [1.5, 0.0, 1.0, 0.0, 1.0, 0.0],
    [2.5, 0.0, 0.4, 0.05, 0.4, 0.05],
];

#[test]
fn a_tiny_sweep_reports_kkt_points_with_their_own_costs() {
    let config = SweepConfig {
        track: SweepTrack::Straight,
        alpha_min: 0.3,
        alpha_max: 3.0,
        count: 3,
        horizon: 4,
        // Top speeds out of reach: the speed bounds stay inactive, so the
        // KKT check needs no multiplier of theirs.
        v_max: [10.0, 10.0],
    };
    // Log-spaced, the inner value rounded to four significant digits:
    // sqrt(0.3 * 3) = 0.948683... -> 0.9487.
    let alphas = [0.3, 0.9487, 3.0];
    assert_eq!(config.alphas().unwrap(), alphas);
    // One alpha is a range only with equal ends.
    let one = |lo: f64, hi: f64| SweepConfig {
        alpha_min: lo,
        alpha_max: hi,
        count: 1,
        ..config.clone()
    };
    assert_eq!(one(0.5, 0.5).alphas().unwrap(), [0.5]);
    assert!(one(0.3, 3.0).alphas().is_err());
    let report = run_sweep(&config).unwrap();
    let track = Track::straight();
    let n = config.horizon;

    // Three continuation seeds, each forward then backward, then one cold
    // solve per alpha.
    let mut expected = Vec::new();
    for _ in 0..3 {
        expected.extend(alphas.iter().map(|&a| (SweepPass::Forward, a)));
        expected.extend(alphas.iter().rev().map(|&a| (SweepPass::Backward, a)));
    }
    expected.extend(alphas.iter().map(|&a| (SweepPass::Cold, a)));
    let got: Vec<(SweepPass, f64)> = report.points.iter().map(|p| (p.pass, p.alpha)).collect();
    assert_eq!(got, expected);
    assert!(report.wall_s >= report.certify_s && report.certify_s > 0.0);

    let mut certified = 0;
    let mut active = 0;
    let mut car2_costs = [Vec::new(), Vec::new(), Vec::new()];
    for (i, p) in report.points.iter().enumerate() {
        let what = format!("point {i} ({:?}, alpha {})", p.pass, p.alpha);
        if p.status != SolveStatus::Solved {
            assert_eq!(p.branch, "unsolved", "{what}");
            assert!(!p.certified && p.max_improvement.is_none(), "{what}");
            continue;
        }
        let u = inputs(p);
        let x = integrate(&track, INIT, &u);
        let t = &p.trajectories;
        for car in 0..2 {
            assert_eq!(t.positions[car].len(), n + 1, "{what}");
            assert_eq!(t.steering[car].len(), n, "{what}");
            // The reported plan satisfies the dynamics from the initial states.
            for (k, xk) in x[car].iter().enumerate() {
                let close = |a: f64, b: f64| (a - b).abs() < 1e-7;
                assert!(
                    close(t.positions[car][k][0], xk[4])
                        && close(t.positions[car][k][1], xk[5])
                        && close(t.lateral[car][k], xk[3])
                        && close(t.speed[car][k], xk[0]),
                    "{what}: car {car} stage {k}"
                );
                // State bounds inactive (speed in (0, v_max), inside the track).
                if k > 0 {
                    assert!(xk[0] > 1e-3 && xk[0] < 10.0 - 1e-3, "{what}");
                    assert!(xk[3].abs() < track.half_width() - 1e-3, "{what}");
                }
            }
            for uk in &u[car] {
                assert!(uk[0].abs() <= ACCEL_LIMIT + 1e-7 && uk[1].abs() <= STEER_LIMIT + 1e-7);
            }
            assert!((p.s_final[car] - x[car][n][2]).abs() < 1e-7, "{what}");
            let j = cost(&x, &u, car);
            assert!(
                (p.cost[car] - j).abs() < 1e-7,
                "{what}: car {car} cost {} vs {j}",
                p.cost[car]
            );
        }

        // Complementarity of the shared constraint.
        let c = collision(&x);
        assert_eq!(p.sigma.len(), n, "{what}");
        for (k, (&s, &ck)) in p.sigma.iter().zip(&c).enumerate() {
            assert!(
                s >= -1e-8 && ck >= -1e-7,
                "{what}: stage {}: sigma {s}, c {ck}",
                k + 1
            );
            assert!(
                (s * ck).abs() < 1e-7,
                "{what}: stage {}: sigma {s}, c {ck}",
                k + 1
            );
        }
        if p.sigma.iter().any(|&s| s > 1e-3) {
            active += 1;
        }
        // Stationarity: each car's Lagrangian in its own inputs, car 1
        // carrying sigma and car 2 alpha sigma; at an input bound only the
        // sign that pushes outwards may remain.
        for car in 0..2 {
            let w = if car == 0 { 1.0 } else { p.alpha };
            let ws: Vec<f64> = p.sigma.iter().map(|s| w * s).collect();
            for k in 0..n {
                for (j, limit) in [ACCEL_LIMIT, STEER_LIMIT].into_iter().enumerate() {
                    let h = 1e-6;
                    let (mut up, mut down) = (u.clone(), u.clone());
                    up[car][k][j] += h;
                    down[car][k][j] -= h;
                    let g = (lagrangian(&track, INIT, &up, car, &ws)
                        - lagrangian(&track, INIT, &down, car, &ws))
                        / (2.0 * h);
                    let v = u[car][k][j];
                    let ok = if v >= limit - 1e-6 {
                        g <= 1e-6
                    } else if v <= -limit + 1e-6 {
                        g >= -1e-6
                    } else {
                        g.abs() <= 1e-6
                    };
                    assert!(ok, "{what}: car {car} dL/du[{k}][{j}] = {g} at u = {v}");
                }
            }
        }

        // The branch label is the documented rule: who is on the left at
        // the closest stage.
        let d = |k: usize| {
            (t.positions[0][k][0] - t.positions[1][k][0])
                .hypot(t.positions[0][k][1] - t.positions[1][k][1])
        };
        let closest = (0..=n).min_by(|&a, &b| d(a).total_cmp(&d(b))).unwrap();
        let left = t.lateral[1][closest] > t.lateral[0][closest];
        assert_eq!(
            p.branch,
            if left { "car2_left" } else { "car2_right" },
            "{what}"
        );

        if p.certified {
            certified += 1;
            let worst = p.max_improvement.expect("certified points were checked");
            let scale = 1.0 + p.cost[0].abs().max(p.cost[1].abs());
            assert!(worst <= 1e-6 * scale, "{what}: improvement {worst}");
            let a = alphas.iter().position(|&a| a == p.alpha).unwrap();
            car2_costs[a].push(p.cost[1]);
        }
    }
    assert!(certified >= 3, "{certified} certified points");
    assert!(
        active >= 3,
        "the collision constraint binds at {active} points"
    );
    // Car 2's weight changes the outcome: a more aggressive car 2 (smaller
    // alpha) does at least as well on each alpha's best certified point.
    let best = |a: usize| car2_costs[a].iter().copied().fold(f64::INFINITY, f64::min);
    assert!(best(0) < best(2), "{car2_costs:?}");
}
