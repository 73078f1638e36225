//! The kinematic bicycle against hand-derived motions, an independent
//! transcription of the spec's equations, fine-step integration and finite
//! differences.

use gne_examples::bicycle::{
    GAME_DT, L_R, PLANT_SUBSTEPS, derivative, initial_state, rk4_step, simulate, simulate_substeps,
    simulate_substeps_into,
};
use gne_examples::track::Track;
use num_dual::{Dual, Dual2SVec64, Dual3_64, DualSVec64};

/// The spec's equations, written out again in plain `f64`.
fn spec_rhs(track: &Track, x: [f64; 6], u: [f64; 2]) -> [f64; 6] {
    let [v, e_psi, s, e_y, _, _] = x;
    let [a, delta] = u;
    let beta = (0.13 / (0.13 + 0.13) * delta.tan()).atan();
    let kappa: f64 = track.curvature(s);
    let theta: f64 = track.heading(s);
    let s_dot = v * (e_psi + beta).cos() / (1.0 - e_y * kappa);
    [
        a,
        v / 0.13 * beta.sin() - kappa * s_dot,
        s_dot,
        v * (e_psi + beta).sin(),
        v * (theta + e_psi + beta).cos(),
        v * (theta + e_psi + beta).sin(),
    ]
}

/// A state near a join of the L-track, turning and off-centre.
fn busy_state(track: &Track) -> ([f64; 6], [f64; 2]) {
    let b = track.boundaries()[0];
    let mut x = initial_state(track, b - 0.15, 0.21, 2.3);
    x[1] = 0.12;
    (x, [0.7, 0.25])
}

#[test]
fn derivative_is_the_spec_model() {
    let track = Track::l_track();
    let l = track.length();
    for i in 0..200 {
        let t = i as f64;
        let x = [
            0.5 + 2.0 * (0.3 * t).sin().abs(),
            0.3 * (0.7 * t).sin(),
            -l + 3.0 * l * i as f64 / 200.0,
            0.5 * (1.1 * t).cos(),
            3.0,
            -1.0,
        ];
        let u = [2.0 * (0.9 * t).sin(), 0.43 * (1.7 * t).cos()];
        let (f, g) = (derivative(&track, &x, &u), spec_rhs(&track, x, u));
        for c in 0..6 {
            assert!(
                (f[c] - g[c]).abs() < 1e-12 * (1.0 + g[c].abs()),
                "component {c} at {x:?} {u:?}"
            );
        }
    }
}

#[test]
fn straight_line_motion_with_constant_acceleration() {
    let track = Track::straight();
    let (v0, a, s0, e_y) = (1.2, 0.8, 0.5, -0.2);
    let mut x = initial_state(&track, s0, e_y, v0);
    assert_eq!(x, [v0, 0.0, s0, e_y, s0, e_y]);
    for k in 1..=20 {
        x = rk4_step(&track, &x, &[a, 0.0], GAME_DT);
        let t = k as f64 * GAME_DT;
        let s = s0 + v0 * t + 0.5 * a * t * t;
        // RK4 integrates the quadratic exactly.
        assert!((x[0] - (v0 + a * t)).abs() < 1e-12);
        assert!((x[2] - s).abs() < 1e-12 && (x[4] - s).abs() < 1e-12);
        assert_eq!((x[1], x[3], x[5]), (0.0, e_y, e_y));
    }
}

#[test]
fn steady_turn_follows_the_curve_centerline() {
    // Steady circular motion along the centerline: the velocity must be
    // tangent, e_psi + beta = 0, and e_psi_dot = 0 needs sin(beta) = kappa l_r.
    let track = Track::curve();
    let (r, v) = (1.2, 1.7);
    let beta = (L_R / r).asin();
    let delta = (beta.tan() / 0.5).atan();
    let mut x = initial_state(&track, 0.0, 0.0, v);
    x[1] = -beta;
    let f = derivative(&track, &x, &[0.0, delta]);
    assert!(
        f[1].abs() < 1e-14 && f[3].abs() < 1e-14,
        "not steady: {f:?}"
    );
    assert!((f[2] - v).abs() < 1e-14, "s_dot {} != v", f[2]);
    for k in 1..=30 {
        x = rk4_step(&track, &x, &[0.0, delta], GAME_DT);
        let s = v * k as f64 * GAME_DT;
        assert!((x[2] - s).abs() < 1e-12, "s after {k} steps");
        assert!(x[3].abs() < 1e-13 && (x[1] + beta).abs() < 1e-13);
        // RK4 error of the circle, O((v dt)^5 / R^4) per step.
        let exact = [r * (s / r).sin(), r * (1.0 - (s / r).cos())];
        assert!(
            (x[4] - exact[0]).abs() < 1e-5 && (x[5] - exact[1]).abs() < 1e-5,
            "step {k}"
        );
    }
}

/// Fine-step midpoint integration, independent of `rk4_step`.
fn midpoint(track: &Track, x: [f64; 6], u: [f64; 2], t: f64, n: usize) -> [f64; 6] {
    let h = t / n as f64;
    let mut x = x;
    for _ in 0..n {
        let k1 = spec_rhs(track, x, u);
        let mid = std::array::from_fn(|c| x[c] + 0.5 * h * k1[c]);
        let k2 = spec_rhs(track, mid, u);
        x = std::array::from_fn(|c| x[c] + h * k2[c]);
    }
    x
}

#[test]
fn rk4_step_agrees_with_fine_integration_and_has_fourth_order() {
    let track = Track::l_track();
    let (x, u) = busy_state(&track);
    let truth = midpoint(&track, x, u, GAME_DT, 20000);
    let err = |dt: f64, n: usize| {
        let mut y = x;
        for _ in 0..n {
            y = rk4_step(&track, &y, &u, dt);
        }
        (0..6).map(|c| (y[c] - truth[c]).abs()).fold(0.0, f64::max)
    };
    // Crossing a smoothed join (width 0.05) at 2.3 m/s within one step of
    // 0.1: the game's discretisation is off by a few 1e-3 here.
    let e1 = err(GAME_DT, 1);
    assert!(e1 < 5e-3, "one step of 0.1 off by {e1}");
    // Once the steps resolve the join, halving them divides the error by ~16.
    let (e8, e16, e32) = (
        err(GAME_DT / 8.0, 8),
        err(GAME_DT / 16.0, 16),
        err(GAME_DT / 32.0, 32),
    );
    assert!(e8 < e1 / 100.0, "errors {e1} {e8}");
    assert!(
        e16 < e8 / 10.0 && e32 < e16 / 10.0,
        "errors {e8} {e16} {e32}"
    );
    assert!(err(GAME_DT / 64.0, 64) < 1e-9);
}

#[test]
fn plant_with_ten_substeps_is_close_to_one_step_but_not_equal() {
    let track = Track::l_track();
    let (x, u) = busy_state(&track);
    let one = rk4_step(&track, &x, &u, GAME_DT);
    let ten = simulate(&track, x, u, GAME_DT, PLANT_SUBSTEPS);
    let truth = midpoint(&track, x, u, GAME_DT, 20000);
    let diff = (0..6).map(|c| (one[c] - ten[c]).abs()).fold(0.0, f64::max);
    assert!(diff > 1e-7 && diff < 5e-3, "one step vs ten: {diff}");
    let ten_err = (0..6)
        .map(|c| (ten[c] - truth[c]).abs())
        .fold(0.0, f64::max);
    assert!(ten_err < 2e-7, "ten sub-steps off by {ten_err}");
    // The sub-step path ends where simulate does, and starts one sub-step in.
    let path = simulate_substeps(&track, x, u, GAME_DT, PLANT_SUBSTEPS);
    assert_eq!(path.len(), 10);
    assert_eq!(path[9], ten);
    assert_eq!(path[0], rk4_step(&track, &x, &u, GAME_DT / 10.0));
    let mut buf = vec![[9.0; 6]; 3];
    simulate_substeps_into(&track, x, u, GAME_DT, PLANT_SUBSTEPS, &mut buf);
    assert_eq!(buf, path);
    assert_eq!(simulate(&track, x, u, GAME_DT, 0), x);
}

/// Value, Jacobian and Hessians of the 6 outputs w.r.t. 8 inputs.
type StepDerivatives = ([f64; 6], [[f64; 8]; 6], [[[f64; 8]; 8]; 6]);

/// Value, Jacobian (6 x 8) and Hessians of `rk4_step` w.r.t. `(x, u)` from
/// second-order duals.
fn dual_step(track: &Track, z: [f64; 8]) -> StepDerivatives {
    let v: [Dual2SVec64<8>; 8] = std::array::from_fn(|i| Dual2SVec64::from_re(z[i]).derivative(i));
    let x = [v[0], v[1], v[2], v[3], v[4], v[5]];
    let r = rk4_step(track, &x, &[v[6], v[7]], GAME_DT);
    let mut jac = [[0.0; 8]; 6];
    let mut hess = [[[0.0; 8]; 8]; 6];
    for c in 0..6 {
        if let Some(g) = &r[c].v1.0 {
            for i in 0..8 {
                jac[c][i] = g[i];
            }
        }
        if let Some(h) = &r[c].v2.0 {
            for i in 0..8 {
                for j in 0..8 {
                    hess[c][i][j] = h[(i, j)];
                }
            }
        }
    }
    (r.map(|d| d.re), jac, hess)
}

fn plain_step(track: &Track, z: [f64; 8]) -> [f64; 6] {
    rk4_step(
        track,
        &[z[0], z[1], z[2], z[3], z[4], z[5]],
        &[z[6], z[7]],
        GAME_DT,
    )
}

#[test]
fn rk4_derivatives_match_finite_differences() {
    let track = Track::l_track();
    let (x, u) = busy_state(&track);
    let z = [x[0], x[1], x[2], x[3], x[4], x[5], u[0], u[1]];
    let (val, jac, hess) = dual_step(&track, z);
    assert_eq!(val, plain_step(&track, z));
    let h = 1e-5;
    for i in 0..8 {
        let (mut zp, mut zm) = (z, z);
        zp[i] += h;
        zm[i] -= h;
        let (fp, fm) = (plain_step(&track, zp), plain_step(&track, zm));
        let (jp, jm) = (dual_step(&track, zp).1, dual_step(&track, zm).1);
        for c in 0..6 {
            let fd = (fp[c] - fm[c]) / (2.0 * h);
            assert!(
                (jac[c][i] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                "d{c}/d{i}: {} vs {fd}",
                jac[c][i]
            );
            for j in 0..8 {
                let fd2 = (jp[c][j] - jm[c][j]) / (2.0 * h);
                let an = hess[c][j][i];
                assert!(
                    (an - fd2).abs() < 1e-5 * (1.0 + fd2.abs()),
                    "d2{c}/d{j}d{i}: {an} vs {fd2}"
                );
            }
        }
    }
    // X and Y enter additively; nothing depends on them.
    for c in 0..6 {
        for i in [4, 5] {
            assert_eq!(jac[c][i], if c == i { 1.0 } else { 0.0 });
            assert!(hess[c][i].iter().all(|&h| h == 0.0));
        }
    }
}

#[test]
fn first_order_and_fallback_duals_agree_with_the_second_order_pass() {
    let track = Track::l_track();
    let (x, u) = busy_state(&track);
    let z = [x[0], x[1], x[2], x[3], x[4], x[5], u[0], u[1]];
    let (_, jac, hess) = dual_step(&track, z);
    let v: [DualSVec64<8>; 8] = std::array::from_fn(|i| DualSVec64::from_re(z[i]).derivative(i));
    let r = rk4_step(
        &track,
        &[v[0], v[1], v[2], v[3], v[4], v[5]],
        &[v[6], v[7]],
        GAME_DT,
    );
    for c in 0..6 {
        let g = r[c].eps.0.unwrap();
        for i in 0..8 {
            assert!((g[i] - jac[c][i]).abs() < 1e-12 * (1.0 + g[i].abs()));
        }
    }
    // Fourth-order duals (steering and curvature evaluated term by term):
    // the second derivative along delta then s must agree.
    let along = |i: usize, j: usize| {
        let inner: [Dual3_64; 8] = std::array::from_fn(|k| {
            let d = Dual3_64::from_re(z[k]);
            if k == i { d.derivative() } else { d }
        });
        let outer: [Dual<Dual3_64>; 8] = std::array::from_fn(|k| {
            Dual::new(inner[k], Dual3_64::from_re(if k == j { 1.0 } else { 0.0 }))
        });
        let r = rk4_step(
            &track,
            &[outer[0], outer[1], outer[2], outer[3], outer[4], outer[5]],
            &[outer[6], outer[7]],
            GAME_DT,
        );
        r.map(|d| d.eps.v1)
    };
    let mixed = along(7, 2);
    for c in 0..6 {
        assert!(
            (mixed[c] - hess[c][7][2]).abs() < 1e-10 * (1.0 + mixed[c].abs()),
            "component {c}"
        );
    }
    let dd = along(7, 7);
    for c in 0..6 {
        assert!((dd[c] - hess[c][7][7]).abs() < 1e-10 * (1.0 + dd[c].abs()));
    }
}

#[test]
fn initial_state_places_the_car_from_the_track_geometry() {
    let track = Track::l_track();
    let x = initial_state(&track, 9.3, -0.3, 1.4);
    let p = track.to_global(9.3, -0.3);
    assert_eq!(x, [1.4, 0.0, 9.3, -0.3, p[0], p[1]]);
    // And the position is consistent with a car driving there: start on the
    // centerline and drive along it (steady state on a straight).
    let straight_start = 0.2;
    let mut y = initial_state(&track, straight_start, 0.0, 2.0);
    for _ in 0..5 {
        y = rk4_step(&track, &y, &[0.0, 0.0], GAME_DT);
    }
    let c = track.centerline(y[2]);
    assert!((y[4] - c[0]).abs() < 1e-9 && (y[5] - c[1]).abs() < 1e-9);
}

#[test]
fn continuous_model_derivatives_match_finite_differences() {
    let track = Track::l_track();
    let (x, u) = busy_state(&track);
    let z = [x[0], x[1], x[2], x[3], x[4], x[5], u[0], u[1]];
    let f = |z: [f64; 8]| derivative(&track, &[z[0], z[1], z[2], z[3], z[4], z[5]], &[z[6], z[7]]);
    let v: [Dual2SVec64<8>; 8] = std::array::from_fn(|i| Dual2SVec64::from_re(z[i]).derivative(i));
    let r = derivative(&track, &[v[0], v[1], v[2], v[3], v[4], v[5]], &[v[6], v[7]]);
    let h = 1e-5;
    for i in 0..8 {
        let (mut zp, mut zm) = (z, z);
        zp[i] += h;
        zm[i] -= h;
        let (fp, fm, f0) = (f(zp), f(zm), f(z));
        for c in 0..6 {
            let g = r[c].v1.0.map_or(0.0, |g| g[i]);
            let fd = (fp[c] - fm[c]) / (2.0 * h);
            assert!(
                (g - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                "df{c}/dz{i}: {g} vs {fd}"
            );
            let hd = r[c].v2.0.map_or(0.0, |m| m[(i, i)]);
            let fd2 = (fp[c] - 2.0 * f0[c] + fm[c]) / (h * h);
            assert!(
                (hd - fd2).abs() < 1e-3 * (1.0 + fd2.abs()),
                "d2f{c}/dz{i}2: {hd} vs {fd2}"
            );
        }
    }
}
