//! Three unicycles driving to their goals: indexed players, staged states
//! and inputs over a runtime horizon with the initial state fixed by its
//! bounds, dynamics and costs through user-written generic functions that
//! use `sin`, `cos`, `atan` and `sqrt`, and a pairwise shared distance
//! constraint over player indices taken from constant loops.

use gne_core::num_dual::DualNum;
use gne_macros::game;

/// One explicit Euler step of a unicycle `[x, y, theta]` with input
/// `[speed, steer]`; the turn rate is `atan(steer)` (bounded).
pub fn unicycle_step<D: DualNum<Primitive = f64> + Copy>(
    p: &[D; 3],
    w: &[D; 2],
    dt: f64,
) -> [D; 3] {
    [
        p[0] + w[0] * p[2].cos() * dt,
        p[1] + w[0] * p[2].sin() * dt,
        p[2] + w[1].atan() * dt,
    ]
}

/// A smoothed Euclidean norm `sqrt(dx^2 + dy^2 + eps)`.
pub fn smooth_norm<D: DualNum<Primitive = f64> + Copy>(dx: D, dy: D, eps: f64) -> D {
    (dx * dx + dy * dy + eps).sqrt()
}

game! {
    /// Three unicycles, each heading for its goal, keeping apart.
    pub struct Unicycles {
        params {
            horizon: usize,
            dt: f64,
            start: [[f64; 3]; 3],
            goal: [[f64; 2]; 3],
            effort: f64,
            max_speed: f64,
            clearance: f64,
        }
        players car[i] for i in 0..3 {
            state p: [3] over 0..=horizon, p[0] = start[i];
            input w: [2] over 0..horizon;
            minimize {
                for k in 1..=horizon { smooth_norm(p[k][0] - goal[i][0], p[k][1] - goal[i][1], 1e-3) }
                for k in 0..horizon { effort * (w[k][0] * w[k][0] + w[k][1] * w[k][1]) }
            }
            subject_to {
                for k in 0..horizon {
                    p[k + 1] == unicycle_step(&p[k], &w[k], dt);
                    0.0 <= w[k][0] <= max_speed;
                }
            }
        }
        shared {
            for a in 0..3 {
                for b in a + 1..3 {
                    for k in 1..=horizon {
                        smooth_norm(car[a].p[k][0] - car[b].p[k][0], car[a].p[k][1] - car[b].p[k][1], 0.0) >= clearance;
                    }
                }
            }
        }
    }
}
