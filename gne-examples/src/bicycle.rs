//! The kinematic bicycle in the track's Frenet frame, and its RK4
//! discretisation.
//!
//! State `x = [v, e_psi, s, e_y, X, Y]` (see [`index`]), input
//! `u = [a, delta]`, `l_f = l_r = 0.13`:
//!
//! ```text
//! beta      = atan(l_r / (l_f + l_r) tan(delta))
//! s_dot     = v cos(e_psi + beta) / (1 - e_y kappa(s))
//! v_dot     = a
//! e_psi_dot = v / l_r sin(beta) - kappa(s) s_dot
//! e_y_dot   = v sin(e_psi + beta)
//! X_dot     = v cos(theta(s) + e_psi + beta)
//! Y_dot     = v sin(theta(s) + e_psi + beta)
//! ```
//!
//! Everything is generic over the dual-number type and written for the
//! racing game's hot path (one [`rk4_step`] per stage and player in every
//! Newton iteration, under second-order duals): the steering terms are
//! computed once per step, as Taylor polynomials in `delta`; the stage
//! speeds `v + a dt / 2` and `v + a dt` are shared; stage values of `X` and
//! `Y` (which nothing depends on) are never formed; constants multiply from
//! the `f64` side.
//!
//! ```
//! use gne_examples::bicycle::{initial_state, rk4_step, simulate, GAME_DT, PLANT_SUBSTEPS};
//! use gne_examples::track::Track;
//! let track = Track::straight();
//! let x0 = initial_state(&track, 1.0, 0.0, 1.5);
//! let game = rk4_step(&track, &x0, &[0.5, 0.0], GAME_DT);
//! let plant = simulate(&track, x0, [0.5, 0.0], GAME_DT, PLANT_SUBSTEPS);
//! // Straight line, constant acceleration: s = s0 + v0 t + a t^2 / 2.
//! assert!((game[2] - (1.0 + 0.15 + 0.0025)).abs() < 1e-12);
//! assert!((plant[2] - game[2]).abs() < 1e-12);
//! ```

use crate::track::{Powers, Track};
use num_dual::DualNum;

/// Distance from the centre of mass to the front axle.
pub const L_F: f64 = 0.13;
/// Distance from the centre of mass to the rear axle.
pub const L_R: f64 = 0.13;
/// Stage length of the game's discretisation (one RK4 step per stage).
pub const GAME_DT: f64 = 0.1;
/// RK4 sub-steps per control period in the closed-loop plant.
pub const PLANT_SUBSTEPS: usize = 10;

/// Positions of the state and input components.
pub mod index {
    /// Speed `v`.
    pub const V: usize = 0;
    /// Heading relative to the centerline tangent, `e_psi`.
    pub const E_PSI: usize = 1;
    /// Arc length `s` (unrolled).
    pub const S: usize = 2;
    /// Lateral offset `e_y` (positive = left).
    pub const E_Y: usize = 3;
    /// Inertial `X`.
    pub const X: usize = 4;
    /// Inertial `Y`.
    pub const Y: usize = 5;
    /// Input: longitudinal acceleration `a`.
    pub const A: usize = 0;
    /// Input: front steering angle `delta`.
    pub const DELTA: usize = 1;
}

/// `l_r / (l_f + l_r)`.
const SLIP_RATIO: f64 = L_R / (L_F + L_R);

/// Slip angle `beta` and `sin(beta) / l_r`: functions of the steering only,
/// shared by all stages of a step.
#[derive(Clone, Copy)]
struct Steering<D> {
    beta: D,
    sin_beta_over_lr: D,
}

/// `beta(delta)` and `sin(beta(delta)) / l_r` as Taylor polynomials in
/// `delta` (one dual product for second-order duals) where exact.
#[inline]
fn steering<D: DualNum<Primitive = f64> + Copy>(delta: D) -> Steering<D> {
    let k = SLIP_RATIO;
    let Some(p) = Powers::new(delta) else {
        let beta = (delta.tan() * k).atan();
        return Steering {
            beta,
            sin_beta_over_lr: beta.sin() * (1.0 / L_R),
        };
    };
    let d = delta.re();
    let (sd, cd) = d.sin_cos();
    let (s2, c2) = (2.0 * sd * cd, cd * cd - sd * sd);
    // beta' = k / g with g = cos^2 + k^2 sin^2, g' = -(1 - k^2) sin(2 delta).
    let g = cd * cd + k * k * sd * sd;
    let q = k * (1.0 - k * k);
    let b0 = (k * d.tan()).atan();
    let b1 = k / g;
    let b2 = q * s2 / (g * g);
    let b3 = q * (2.0 * c2 / (g * g) + 2.0 * (1.0 - k * k) * s2 * s2 / (g * g * g));
    let (sb, cb) = b0.sin_cos();
    let sin_beta = [
        sb,
        cb * b1,
        cb * b2 - sb * b1 * b1,
        cb * b3 - cb * b1 * b1 * b1 - 3.0 * sb * b1 * b2,
    ];
    let over_lr = sin_beta.map(|c| c / L_R);
    Steering {
        beta: p.lift([b0, b1, b2, b3]),
        sin_beta_over_lr: p.lift(over_lr),
    }
}

/// Rates of the position-like states `[e_psi, s, e_y, X, Y]` at one stage.
#[derive(Clone, Copy)]
struct Rates<D> {
    e_psi: D,
    s: D,
    e_y: D,
    x: D,
    y: D,
}

#[inline]
fn rates<D: DualNum<Primitive = f64> + Copy>(
    track: &Track,
    steer: &Steering<D>,
    v: D,
    e_psi: D,
    s: D,
    e_y: D,
) -> Rates<D> {
    let (kappa, theta) = track.curvature_and_heading(s);
    let phi = e_psi + steer.beta;
    let (sin_phi, cos_phi) = phi.sin_cos();
    // 1 / (1 - e_y kappa) as a reciprocal and two products: cheaper than a
    // quotient under second-order duals.
    let inv = (-(e_y * kappa) + 1.0).recip();
    let s_dot = v * (cos_phi * inv);
    let (sin_g, cos_g) = (theta + phi).sin_cos();
    Rates {
        e_psi: v * steer.sin_beta_over_lr - kappa * s_dot,
        s: s_dot,
        e_y: v * sin_phi,
        x: v * cos_g,
        y: v * sin_g,
    }
}

/// The continuous-time model `x_dot = f(x, u)`.
///
/// ```
/// use gne_examples::bicycle::derivative;
/// use gne_examples::track::Track;
/// let track = Track::straight();
/// let f = derivative(&track, &[2.0, 0.0, 0.0, 0.1, 0.0, 0.1], &[0.3, 0.0]);
/// assert_eq!(f, [0.3, 0.0, 2.0, 0.0, 2.0, 0.0]);
/// ```
pub fn derivative<D: DualNum<Primitive = f64> + Copy>(
    track: &Track,
    x: &[D; 6],
    u: &[D; 2],
) -> [D; 6] {
    let steer = steering(u[1]);
    let r = rates(track, &steer, x[0], x[1], x[2], x[3]);
    [u[0], r.e_psi, r.s, r.e_y, r.x, r.y]
}

/// One explicit RK4 step of length `dt` with the input held constant (the
/// game uses one step of [`GAME_DT`] per stage).
pub fn rk4_step<D: DualNum<Primitive = f64> + Copy>(
    track: &Track,
    x: &[D; 6],
    u: &[D; 2],
    dt: f64,
) -> [D; 6] {
    let steer = steering(u[1]);
    let (a, v, e_psi, s, e_y) = (u[0], x[0], x[1], x[2], x[3]);
    let half = 0.5 * dt;
    // v_dot = a is constant: the stage speeds are exact and shared.
    let v_half = v + a * half;
    let v_end = v + a * dt;
    let k1 = rates(track, &steer, v, e_psi, s, e_y);
    let k2 = rates(
        track,
        &steer,
        v_half,
        e_psi + k1.e_psi * half,
        s + k1.s * half,
        e_y + k1.e_y * half,
    );
    let k3 = rates(
        track,
        &steer,
        v_half,
        e_psi + k2.e_psi * half,
        s + k2.s * half,
        e_y + k2.e_y * half,
    );
    let k4 = rates(
        track,
        &steer,
        v_end,
        e_psi + k3.e_psi * dt,
        s + k3.s * dt,
        e_y + k3.e_y * dt,
    );
    let (sixth, third) = (dt / 6.0, dt / 3.0);
    let combine = |x: D, r1: D, r2: D, r3: D, r4: D| x + (r1 + r4) * sixth + (r2 + r3) * third;
    [
        v_end,
        combine(e_psi, k1.e_psi, k2.e_psi, k3.e_psi, k4.e_psi),
        combine(s, k1.s, k2.s, k3.s, k4.s),
        combine(e_y, k1.e_y, k2.e_y, k3.e_y, k4.e_y),
        combine(x[4], k1.x, k2.x, k3.x, k4.x),
        combine(x[5], k1.y, k2.y, k3.y, k4.y),
    ]
}

/// The closed-loop plant: `substeps` RK4 steps of `period / substeps` with
/// the input held (the study uses [`GAME_DT`] and [`PLANT_SUBSTEPS`]).
///
/// With `substeps = 0` the state is returned unchanged. Non-finite inputs
/// give non-finite states (check them if they come from outside).
pub fn simulate(track: &Track, x: [f64; 6], u: [f64; 2], period: f64, substeps: usize) -> [f64; 6] {
    if substeps == 0 {
        return x;
    }
    let dt = period / substeps as f64;
    (0..substeps).fold(x, |state, _| rk4_step(track, &state, &u, dt))
}

/// Like [`simulate`], writing the state after every sub-step into `states`
/// (cleared first; `states.last()` is the final state). Reuses the buffer's
/// allocation, for collision checks at every plant sub-step.
pub fn simulate_substeps_into(
    track: &Track,
    x: [f64; 6],
    u: [f64; 2],
    period: f64,
    substeps: usize,
    states: &mut Vec<[f64; 6]>,
) {
    states.clear();
    if substeps == 0 {
        return;
    }
    let dt = period / substeps as f64;
    let mut state = x;
    for _ in 0..substeps {
        state = rk4_step(track, &state, &u, dt);
        states.push(state);
    }
}

/// The state after every sub-step of [`simulate`] (`substeps` entries).
///
/// ```
/// use gne_examples::bicycle::{initial_state, simulate, simulate_substeps};
/// use gne_examples::track::Track;
/// let track = Track::curve();
/// let x0 = initial_state(&track, 0.5, 0.1, 2.0);
/// let path = simulate_substeps(&track, x0, [0.0, 0.1], 0.1, 10);
/// assert_eq!(path.len(), 10);
/// assert_eq!(path[9], simulate(&track, x0, [0.0, 0.1], 0.1, 10));
/// ```
pub fn simulate_substeps(
    track: &Track,
    x: [f64; 6],
    u: [f64; 2],
    period: f64,
    substeps: usize,
) -> Vec<[f64; 6]> {
    let mut states = Vec::with_capacity(substeps);
    simulate_substeps_into(track, x, u, period, substeps, &mut states);
    states
}

/// The state at arc length `s`, lateral offset `e_y` and speed `v`, aligned
/// with the centerline (`e_psi = 0`), with `X, Y` from the track geometry.
pub fn initial_state(track: &Track, s: f64, e_y: f64, v: f64) -> [f64; 6] {
    let [x, y] = track.to_global(s, e_y);
    [v, 0.0, s, e_y, x, y]
}
