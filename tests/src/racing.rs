//! A two-car racing game in the form the examples use: indexed players,
//! staged states and inputs over a runtime horizon, the initial state fixed
//! by its bounds, dynamics through a user's generic function (RK4 of a
//! kinematic bicycle on a straight track, using `sin`, `cos`, `atan`,
//! `sqrt`), simple bounds and a shared collision constraint.

use gne_core::num_dual::DualNum;
use gne_macros::game;

/// A straight track with a constant curvature (zero: straight).
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Curvature of the centerline.
    pub kappa: f64,
}

/// Continuous dynamics `[v, e_psi, s, e_y, X, Y]' ` of a kinematic bicycle
/// in the Frenet frame of a constant-curvature track.
pub fn bicycle<D: DualNum<Primitive = f64> + Copy>(
    track: &Track,
    x: &[D; 6],
    u: &[D; 2],
) -> [D; 6] {
    let (l_f, l_r) = (0.13, 0.13);
    let [v, e_psi, s, e_y, _, _] = *x;
    let beta = (u[1].tan() * (l_r / (l_f + l_r))).atan();
    let s_dot = v * (e_psi + beta).cos() / (-e_y * track.kappa + 1.0);
    let theta = s * track.kappa;
    [
        u[0],
        v / l_r * beta.sin() - s_dot * track.kappa,
        s_dot,
        v * (e_psi + beta).sin(),
        v * (theta + e_psi + beta).cos(),
        v * (theta + e_psi + beta).sin(),
    ]
}

/// One explicit RK4 step of [`bicycle`].
pub fn rk4_step<D: DualNum<Primitive = f64> + Copy>(
    track: &Track,
    x: &[D; 6],
    u: &[D; 2],
    dt: f64,
) -> [D; 6] {
    let add =
        |a: &[D; 6], k: &[D; 6], h: f64| -> [D; 6] { std::array::from_fn(|j| a[j] + k[j] * h) };
    let k1 = bicycle(track, x, u);
    let k2 = bicycle(track, &add(x, &k1, dt / 2.0), u);
    let k3 = bicycle(track, &add(x, &k2, dt / 2.0), u);
    let k4 = bicycle(track, &add(x, &k3, dt), u);
    std::array::from_fn(|j| x[j] + (k1[j] + k2[j] * 2.0 + k3[j] * 2.0 + k4[j]) * (dt / 6.0))
}

game! {
    /// Two cars racing (specs/racing.md), written once for both cars.
    pub struct Racing {
        params {
            /// Number of stages `N`.
            horizon: usize,
            /// Time step of a stage.
            dt: f64,
            /// Input weight.
            beta_u: f64,
            /// Safety distance.
            d_safe: f64,
            /// Speed limit of each car.
            v_max: [f64; 2],
            /// Initial state of each car.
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
                for k in 0..horizon { -2.1 <= u[k][0] <= 2.1; -0.436 <= u[k][1] <= 0.436; }
                for k in 1..=horizon { 0.0 <= x[k][0] <= v_max[i]; -0.55 <= x[k][3] <= 0.55; }
            }
        }
        shared {
            for k in 1..=horizon {
                (car[0].x[k][4] - car[1].x[k][4]).powi(2) + (car[0].x[k][5] - car[1].x[k][5]).powi(2) >= d_safe * d_safe;
            }
        }
    }
}

impl Racing {
    /// The tests' instance: a constant-curvature track (radius 1.2), car 2
    /// 1 m behind on the inside, horizon `horizon`.
    pub fn example(horizon: usize) -> Self {
        Racing {
            horizon,
            dt: 0.1,
            beta_u: 0.1,
            d_safe: 0.4,
            v_max: [3.0, 2.85],
            init: [
                [1.5, 0.0, 1.0, 0.0, 1.0, 0.0],
                [2.5, 0.0, 0.4, 0.05, 0.4, 0.05],
            ],
            track: Track { kappa: 1.0 / 1.2 },
        }
    }
}
