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

use crate::track::{Local, Powers, Track};
use num_dual::DualNum;

/// Distance from the centre of mass to the front axle.
pub const L_F: f64 = 0.13;
/// Distance from the centre of mass to the rear axle.
pub const L_R: f64 = 0.13;
/// Stage length of the game's discretisation (one RK4 step per stage).
pub const GAME_DT: f64 = 0.1;
/// RK4 sub-steps per control period in the closed-loop plant.
pub const PLANT_SUBSTEPS: usize = 10;
/// Bounds of the longitudinal acceleration (m/s^2).
pub const ACCEL_LIMIT: f64 = 2.1;
/// Bounds of the front steering angle (rad).
pub const STEER_LIMIT: f64 = 0.436;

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
    /// On a straight along `X` (zero curvature and heading): `x` is `s`
    /// and `y` is `e_y`, the same numbers.
    along_x: bool,
}

/// The rates at one stage with speed `v`; `v_sin_beta` is
/// `v sin(beta) / l_r` (the caller shares it between stages).
#[inline]
fn rates<D: DualNum<Primitive = f64> + Copy>(
    track: &Track,
    steer: &Steering<D>,
    v: D,
    v_sin_beta: D,
    e_psi: D,
    s: D,
    e_y: D,
) -> Rates<D> {
    let (kappa, theta) = track.local_curvature_and_heading(s);
    let phi = e_psi + steer.beta;
    let (sin_phi, cos_phi) = phi.sin_cos();
    if let (Local::Constant(0.0), Local::Constant(0.0)) = (kappa, theta) {
        // A straight along X: s_dot = X_dot = v cos(phi), e_y_dot = Y_dot =
        // v sin(phi), and no curvature term.
        let (s_dot, e_y_dot) = (v * cos_phi, v * sin_phi);
        return Rates {
            e_psi: v_sin_beta,
            s: s_dot,
            e_y: e_y_dot,
            x: s_dot,
            y: e_y_dot,
            along_x: true,
        };
    }
    // 1 / (1 - e_y kappa) as a reciprocal and two products: cheaper than a
    // quotient under second-order duals. A locally constant curvature (a
    // straight, mid-arc) needs no dual product with kappa, a zero one none
    // of it (the same numbers: 1 / (1 - 0) = 1 and kappa s_dot = 0).
    let (s_dot, e_psi_dot) = match kappa {
        Local::Constant(0.0) => (v * cos_phi, v_sin_beta),
        Local::Constant(k) => {
            let inv = (-(e_y * k) + 1.0).recip();
            let s_dot = v * (cos_phi * inv);
            (s_dot, v_sin_beta - s_dot * k)
        }
        Local::Varying(k) => {
            let inv = (-(e_y * k) + 1.0).recip();
            let s_dot = v * (cos_phi * inv);
            (s_dot, v_sin_beta - k * s_dot)
        }
    };
    let (sin_g, cos_g) = match theta {
        Local::Constant(t) => (phi + t).sin_cos(),
        Local::Varying(t) => (t + phi).sin_cos(),
    };
    Rates {
        e_psi: e_psi_dot,
        s: s_dot,
        e_y: v * sin_phi,
        x: v * cos_g,
        y: v * sin_g,
        along_x: false,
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
    let v_sin_beta = x[0] * steer.sin_beta_over_lr;
    let r = rates(track, &steer, x[0], v_sin_beta, x[1], x[2], x[3]);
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
    // v_dot = a is constant: the stage speeds are exact and shared, and so
    // is v sin(beta) / l_r at each stage (two products instead of four).
    let v_half = v + a * half;
    let v_end = v + a * dt;
    let (v_sb, a_sb) = (v * steer.sin_beta_over_lr, a * steer.sin_beta_over_lr);
    let (v_half_sb, v_end_sb) = (v_sb + a_sb * half, v_sb + a_sb * dt);
    let k1 = rates(track, &steer, v, v_sb, e_psi, s, e_y);
    let k2 = rates(
        track,
        &steer,
        v_half,
        v_half_sb,
        e_psi + k1.e_psi * half,
        s + k1.s * half,
        e_y + k1.e_y * half,
    );
    let k3 = rates(
        track,
        &steer,
        v_half,
        v_half_sb,
        e_psi + k2.e_psi * half,
        s + k2.s * half,
        e_y + k2.e_y * half,
    );
    let k4 = rates(
        track,
        &steer,
        v_end,
        v_end_sb,
        e_psi + k3.e_psi * dt,
        s + k3.s * dt,
        e_y + k3.e_y * dt,
    );
    let (sixth, third) = (dt / 6.0, dt / 3.0);
    // x + (r1 + r4) dt / 6 + (r2 + r3) dt / 3, as the two increments.
    let increments = |r1: D, r2: D, r3: D, r4: D| ((r1 + r4) * sixth, (r2 + r3) * third);
    let (e_psi_a, e_psi_b) = increments(k1.e_psi, k2.e_psi, k3.e_psi, k4.e_psi);
    let (s_a, s_b) = increments(k1.s, k2.s, k3.s, k4.s);
    let (e_y_a, e_y_b) = increments(k1.e_y, k2.e_y, k3.e_y, k4.e_y);
    // Along X every stage has X_dot = s_dot and Y_dot = e_y_dot.
    let ((x_a, x_b), (y_a, y_b)) = if k1.along_x && k2.along_x && k3.along_x && k4.along_x {
        ((s_a, s_b), (e_y_a, e_y_b))
    } else {
        (
            increments(k1.x, k2.x, k3.x, k4.x),
            increments(k1.y, k2.y, k3.y, k4.y),
        )
    };
    [
        v_end,
        e_psi + e_psi_a + e_psi_b,
        s + s_a + s_b,
        e_y + e_y_a + e_y_b,
        x[4] + x_a + x_b,
        x[5] + y_a + y_b,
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

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual2SVec64;

    /// Values, Jacobian and Hessians of the 6 outputs in the 8 inputs.
    type Derivatives = ([f64; 6], [[f64; 8]; 6], [[[f64; 8]; 8]; 6]);

    /// Values, Jacobian and Hessians of `rk4_step` in `(x, u)`.
    fn derivatives(track: &Track, z: [f64; 8]) -> Derivatives {
        let v: [Dual2SVec64<8>; 8] =
            std::array::from_fn(|i| Dual2SVec64::from_re(z[i]).derivative(i));
        let r = rk4_step(
            track,
            &[v[0], v[1], v[2], v[3], v[4], v[5]],
            &[v[6], v[7]],
            GAME_DT,
        );
        let mut jac = [[0.0; 8]; 6];
        let mut hess = [[[0.0; 8]; 8]; 6];
        for c in 0..6 {
            for i in 0..8 {
                jac[c][i] = r[c].v1.0.map_or(0.0, |g| g[i]);
                for j in 0..8 {
                    hess[c][i][j] = r[c].v2.0.map_or(0.0, |h| h[(i, j)]);
                }
            }
        }
        (r.map(|d| d.re), jac, hess)
    }

    fn step(track: &Track, z: [f64; 8]) -> [f64; 6] {
        rk4_step(
            track,
            &[z[0], z[1], z[2], z[3], z[4], z[5]],
            &[z[6], z[7]],
            GAME_DT,
        )
    }

    /// The constant-curvature paths (straight, curve) and the varying one
    /// (next to a join of the L-track) against central differences.
    #[test]
    fn derivatives_on_every_curvature_path_match_finite_differences() {
        for (track, s) in [
            (Track::straight(), 1.0),
            (Track::curve(), 0.7),
            (Track::l_track(), 2.2),
        ] {
            let z = [1.7, 0.08, s, 0.12, 0.4, -0.3, 0.6, 0.2];
            let (val, jac, hess) = derivatives(&track, z);
            assert_eq!(val, step(&track, z));
            let h = 1e-5;
            for i in 0..8 {
                let (mut zp, mut zm) = (z, z);
                zp[i] += h;
                zm[i] -= h;
                let (fp, fm) = (step(&track, zp), step(&track, zm));
                let (jp, jm) = (derivatives(&track, zp).1, derivatives(&track, zm).1);
                for c in 0..6 {
                    let fd = (fp[c] - fm[c]) / (2.0 * h);
                    assert!(
                        (jac[c][i] - fd).abs() < 1e-7 * (1.0 + fd.abs()),
                        "d{c}/d{i} at s = {s}"
                    );
                    for j in 0..8 {
                        let fd2 = (jp[c][j] - jm[c][j]) / (2.0 * h);
                        assert!(
                            (hess[c][j][i] - fd2).abs() < 1e-6 * (1.0 + fd2.abs()),
                            "d2{c}/d{j}d{i} at s = {s}: {} vs {fd2}",
                            hess[c][j][i]
                        );
                    }
                }
            }
        }
    }
}
