//! The two-car racing game of the paper, written with `game!`
//! (`shared/specs/racing.md`, "The game").
//!
//! Each car decides its states `x_1 .. x_N` and inputs `u_0 .. u_{N-1}`;
//! `x_0` is the current state (a parameter). Car `i` minimises
//! `-s^i_N + s^j_N + beta_u / 2 sum_k |u^i_k|^2` subject to the RK4-discretised
//! kinematic bicycle, input, speed and track-width bounds; both hold the
//! collision-avoidance constraints `|p^1_k - p^2_k|^2 >= d_safe^2`,
//! `k = 1..N`, weighted by `A_i` (car 1 carries `sigma`, car 2 `alpha sigma`
//! in the scalar case).

use gne_core::game::SharedPenalty;
use gne_macros::game;

use crate::bicycle::rk4_step;
pub use crate::bicycle::{ACCEL_LIMIT, STEER_LIMIT};
use crate::track::Track;

/// Control period and game time step (s).
pub const DT: f64 = 0.1;
/// Weight of the input effort in the cost.
pub const BETA_U: f64 = 0.1;
/// Safety distance between the cars' centres at the stage instants (m).
pub const D_SAFE: f64 = 0.4;
/// The default horizon.
pub const DEFAULT_HORIZON: usize = 10;

game! {
    /// Two cars racing on a track: maximise your progress relative to the
    /// other car's over the horizon, with little input effort, without
    /// coming closer than `d_safe`.
    #[derive(Clone)]
    pub struct RacingGame {
        params {
            /// Number of stages `N`.
            horizon: usize,
            /// Time step of one stage (s).
            dt: f64,
            /// Weight of the input effort.
            beta_u: f64,
            /// Safety distance (m).
            d_safe: f64,
            /// Top speed of each car (m/s).
            v_max: [f64; 2],
            /// Half-width of the drivable corridor for the car's centre (m).
            half_width: f64,
            /// Acceleration limit (m/s^2), symmetric.
            accel_limit: f64,
            /// Steering limit (rad), symmetric.
            steer_limit: f64,
            /// Current state `[v, e_psi, s, e_y, X, Y]` of each car.
            init: [[f64; 6]; 2],
            /// The track.
            track: Track,
        }
        players car[i] for i in 0..2 {
            state x: [6] over 0..=horizon, x[0] = init[i];
            input u: [2] over 0..horizon;
            minimize {
                -x[horizon][2] + car[1 - i].x[horizon][2];
                for k in 0..horizon { (u[k][0] * u[k][0] + u[k][1] * u[k][1]) * (beta_u / 2.0) }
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
        shared {
            for k in 1..=horizon {
                (car[0].x[k][4] - car[1].x[k][4]) * (car[0].x[k][4] - car[1].x[k][4])
                    + (car[0].x[k][5] - car[1].x[k][5]) * (car[0].x[k][5] - car[1].x[k][5])
                    >= d_safe * d_safe;
            }
        }
    }
}

/// The controller's relaxed fallback: the collision constraints as a
/// quadratic penalty ([`GameSolver::soften_shared`]), solved with
/// normalized weights, so that each car pays
/// `1e3 * max(0, d_safe^2 - |p1 - p2|^2)^2` per stage instead. Its
/// solutions are Nash equilibria of that penalised game, reported as
/// relaxed, never as equilibria of [`RacingGame`].
///
/// [`GameSolver::soften_shared`]: gne_core::game::GameSolver::soften_shared
pub const RELAXED_PENALTY: SharedPenalty = SharedPenalty::Quadratic { weight: 2.0e3 };

impl RacingGame {
    /// The spec's game on `track` from the current states `init`, with top
    /// speeds `v_max` and horizon `horizon`.
    pub fn new(track: Track, init: [[f64; 6]; 2], v_max: [f64; 2], horizon: usize) -> Self {
        let half_width = track.half_width();
        Self {
            horizon,
            dt: DT,
            beta_u: BETA_U,
            d_safe: D_SAFE,
            v_max,
            half_width,
            accel_limit: ACCEL_LIMIT,
            steer_limit: STEER_LIMIT,
            init,
            track,
        }
    }
}
