//! Smoothed curvature and heading against independent truth: the exact
//! piecewise geometry away from joins, a brute-force sum over every join of
//! many laps, finite differences, and dual numbers of several orders.

use gne_examples::track::{Segment, Track};
use num_dual::{Dual, Dual2_64, Dual3_64, Dual64, HyperDual64, HyperHyperDual64};
use std::f64::consts::PI;

/// Piecewise-constant curvature, its integral, and the distance to the
/// nearest join, straight from the segment list (one lap; unrolled by hand).
struct Sharp {
    segments: Vec<Segment>,
    closed: bool,
}

impl Sharp {
    fn of(track: &Track) -> Self {
        Self {
            segments: track.segments().to_vec(),
            closed: track.is_closed(),
        }
    }

    fn length(&self) -> f64 {
        self.segments.iter().map(|s| s.length).sum()
    }

    /// (kappa, theta, distance to nearest join) at `s`.
    fn at(&self, s: f64) -> (f64, f64, f64) {
        let l = self.length();
        let (lap, r) = if self.closed {
            ((s / l).floor(), s - (s / l).floor() * l)
        } else {
            (0.0, s)
        };
        let mut start = 0.0;
        let mut theta = 0.0;
        let n = self.segments.len();
        for (i, seg) in self.segments.iter().enumerate() {
            let end = start + seg.length;
            let last = i == n - 1;
            if r < end || last {
                let k = seg.curvature();
                let mut dist = f64::INFINITY;
                // Joins (and, for a circuit, the lap joins at 0 and L).
                let mut joins = Vec::new();
                let mut acc = 0.0;
                for (j, sg) in self.segments.iter().enumerate() {
                    if j > 0 || self.closed {
                        joins.push(acc);
                    }
                    acc += sg.length;
                }
                if self.closed {
                    joins.push(l);
                }
                for b in joins {
                    dist = dist.min((r - b).abs());
                }
                let turning: f64 = self.segments.iter().map(|s| s.curvature() * s.length).sum();
                return (k, theta + k * (r - start) + lap * turning, dist);
            }
            theta += seg.curvature() * seg.length;
            start = end;
        }
        unreachable!()
    }
}

fn chicane() -> Track {
    Track::open(&[
        Segment::straight(1.0),
        Segment::arc(1.5, 2.0),
        Segment::arc(0.8, -1.5),
        Segment::straight(0.7),
        Segment::arc(2.0, 3.0),
    ])
    .unwrap()
}

#[test]
fn kappa_and_theta_match_the_exact_geometry_away_from_joins() {
    for track in [
        Track::l_track(),
        chicane(),
        Track::straight(),
        Track::curve(),
    ] {
        let sharp = Sharp::of(&track);
        let l = track.length();
        let mut checked = 0;
        for i in 0..6000 {
            let s = -2.0 * l + 6.0 * l * i as f64 / 6000.0;
            let (k, theta, dist) = sharp.at(s);
            // 20 smoothing widths from every join the logistic is within e^-20 of its limit.
            if dist < 20.0 * track.smoothing_width() {
                continue;
            }
            checked += 1;
            assert!(
                (track.curvature(s) - k).abs() < 1e-8,
                "{} kappa at {s}",
                track.name()
            );
            assert!(
                (track.heading(s) - theta).abs() < 1e-7,
                "{} theta at {s}",
                track.name()
            );
        }
        assert!(
            checked > 1000,
            "{}: only {checked} points away from joins",
            track.name()
        );
    }
}

#[test]
fn curve_and_straight_are_exact_everywhere() {
    let (curve, straight) = (Track::curve(), Track::straight());
    for s in [-5.0_f64, -0.3, 0.0, 0.2, 3.0, 7.5, 40.0] {
        assert!((curve.curvature(s) - 1.0 / 1.2).abs() < 1e-15);
        assert!((curve.heading(s) - s / 1.2).abs() < 1e-13);
        assert_eq!(straight.curvature(s), 0.0);
        assert_eq!(straight.heading(s), 0.0);
    }
}

/// Every logistic term of laps -6..=8, summed with no window and no
/// saturation shortcut (stable logistic/softplus written out here).
fn brute_force(track: &Track, s: f64) -> (f64, f64) {
    let segs = track.segments();
    let n = segs.len();
    let l = track.length();
    let w = track.smoothing_width();
    let sig = |z: f64| {
        if z >= 0.0 {
            1.0 / (1.0 + (-z).exp())
        } else {
            z.exp() / (1.0 + z.exp())
        }
    };
    let sp = |z: f64| z.max(0.0) + (-z.abs()).exp().ln_1p();
    let mut joins = Vec::new();
    let mut acc = 0.0;
    for i in 0..n {
        let jump = segs[i].curvature() - segs[(i + n - 1) % n].curvature();
        if (i > 0 || track.is_closed()) && jump != 0.0 {
            joins.push((acc, jump));
        }
        acc += segs[i].length;
    }
    let laps: Vec<i32> = if track.is_closed() {
        (-6..=8).collect()
    } else {
        vec![0]
    };
    let k_left = if track.is_closed() {
        segs[n - 1].curvature()
    } else {
        segs[0].curvature()
    };
    let big_f = |x: f64| {
        let mut f = k_left * x;
        for &m in &laps {
            for &(b, j) in &joins {
                f += j * w * sp((x - b - m as f64 * l) / w);
            }
        }
        f
    };
    let mut kappa = k_left;
    for &m in &laps {
        for &(b, j) in &joins {
            kappa += j * sig((s - b - m as f64 * l) / w);
        }
    }
    (kappa, big_f(s) - big_f(0.0))
}

#[test]
fn windowed_evaluation_equals_the_full_sum_over_all_laps() {
    for track in [Track::l_track(), chicane()] {
        let l = track.length();
        let mut worst = (0.0f64, 0.0f64);
        for i in 0..4001 {
            let s = -2.0 * l + 6.0 * l * i as f64 / 4000.0;
            let (k, theta) = brute_force(&track, s);
            worst.0 = worst.0.max((track.curvature(s) - k).abs());
            worst.1 = worst.1.max((track.heading(s) - theta).abs());
        }
        assert!(worst.0 < 1e-13, "{} kappa off by {}", track.name(), worst.0);
        assert!(worst.1 < 1e-11, "{} theta off by {}", track.name(), worst.1);
    }
}

#[test]
fn a_join_entering_the_window_changes_nothing() {
    // The window edge is 40 w = 2.0 from a join; step across it.
    let track = Track::l_track();
    let w = track.smoothing_width();
    for &b in track.boundaries() {
        for edge in [b - 40.0 * w, b + 40.0 * w] {
            let (lo, hi) = (edge - 1e-9, edge + 1e-9);
            // Other joins may be near: remove the smooth change first.
            let slope = track.curvature(Dual64::from_re(edge).derivative()).eps;
            let jump = track.curvature(hi) - track.curvature(lo) - slope * (hi - lo);
            assert!(jump.abs() < 1e-14, "kappa jumps by {jump} at {edge}");
            let smooth_change = track.curvature(edge) * (hi - lo);
            assert!((track.heading(hi) - track.heading(lo) - smooth_change).abs() < 1e-13);
        }
    }
}

#[test]
fn heading_derivative_is_curvature_everywhere() {
    let track = Track::l_track();
    let l = track.length();
    let h = 1e-5;
    let mut worst = 0.0f64;
    for i in 0..20001 {
        let s = -2.0 * l + 6.0 * l * i as f64 / 20000.0;
        let fd = (track.heading(s + h) - track.heading(s - h)) / (2.0 * h);
        worst = worst.max((fd - track.curvature(s)).abs());
    }
    // Truncation h^2 / 6 |kappa''| <= 1e-9 (|kappa''| < 40), roundoff ~ 1e-16 * 40 / h.
    assert!(worst < 1e-8, "theta' - kappa up to {worst}");
}

#[test]
fn unrolled_laps_repeat_the_curvature_and_add_two_pi() {
    let track = Track::l_track();
    let l = track.length();
    for i in 0..500 {
        let s = l * i as f64 / 500.0;
        for m in [-2.0, -1.0, 1.0, 2.0, 3.0, 4.0] {
            assert!((track.curvature(s + m * l) - track.curvature(s)).abs() < 1e-12);
            let turned = track.heading(s + m * l) - track.heading(s);
            // The given digits close the heading to 3.3e-9 per lap.
            assert!(
                (turned - m * 2.0 * PI).abs() < 1e-7,
                "lap {m} at {s}: {turned}"
            );
        }
    }
    // The curvature after a lap is back to its start value.
    assert!((track.curvature(l) - track.curvature(0.0)).abs() < 1e-12);
    assert!(track.curvature(0.0_f64).abs() < 1e-6);
}

/// Derivatives of kappa and theta by central differences of `f`.
fn fd_derivatives(f: impl Fn(f64) -> f64, s: f64) -> [f64; 3] {
    let h = 1e-3;
    let d1 = (f(s + h) - f(s - h)) / (2.0 * h);
    let d2 = (f(s + h) - 2.0 * f(s) + f(s - h)) / (h * h);
    let d3 =
        (f(s + 2.0 * h) - 2.0 * f(s + h) + 2.0 * f(s - h) - f(s - 2.0 * h)) / (2.0 * h * h * h);
    [d1, d2, d3]
}

#[test]
fn dual_derivatives_of_kappa_and_theta_match_finite_differences() {
    let track = Track::l_track();
    let &b = track.boundaries().first().unwrap();
    // Points on and near a join (where kappa changes fastest), and one lap back.
    for s in [
        b - 0.07,
        b - 0.01,
        b,
        b + 0.03,
        b + 0.11,
        b - track.length() + 0.02,
    ] {
        let fk = fd_derivatives(|x| track.curvature(x), s);
        let ft = fd_derivatives(|x| track.heading(x), s);
        let k3 = track.curvature(Dual3_64::from_re(s).derivative());
        let t3 = track.heading(Dual3_64::from_re(s).derivative());
        // FD truncation ~ h^2 |kappa^(5)| ~ 1e-6 * 2e5 near a join.
        assert!(
            (k3.v1 - fk[0]).abs() < 1e-3 * (1.0 + fk[0].abs()),
            "kappa' at {s}"
        );
        assert!(
            (k3.v2 - fk[1]).abs() < 1e-2 * (1.0 + fk[1].abs()),
            "kappa'' at {s}"
        );
        assert!(
            (k3.v3 - fk[2]).abs() < 5e-2 * (1.0 + fk[2].abs()),
            "kappa''' at {s}"
        );
        assert!(
            (t3.v1 - ft[0]).abs() < 1e-5 * (1.0 + ft[0].abs()),
            "theta' at {s}"
        );
        assert!((t3.v1 - track.curvature(s)).abs() < 1e-14);
        assert!((t3.v2 - k3.v1).abs() < 1e-12 * (1.0 + k3.v1.abs()));
        assert!((t3.v3 - k3.v2).abs() < 1e-12 * (1.0 + k3.v2.abs()));
        assert!((k3.re - track.curvature(s)).abs() < 1e-15);
    }
}

#[test]
fn every_dual_type_agrees_including_the_direct_fallback_path() {
    let track = Track::l_track();
    let &b = track.boundaries().get(2).unwrap();
    let tol = |x: f64| 1e-12 * (1.0 + x.abs());
    for s in [b - 0.04, b + 0.002, b + 0.5, 3.0 * track.length() + b] {
        let d1 = track.curvature(Dual64::from_re(s).derivative());
        let d2 = track.curvature(Dual2_64::from_re(s).derivative());
        let d3 = track.curvature(Dual3_64::from_re(s).derivative());
        let th = track.heading(Dual3_64::from_re(s).derivative());
        assert!((d1.eps - d3.v1).abs() < tol(d3.v1));
        assert!((d2.v1 - d3.v1).abs() < tol(d3.v1) && (d2.v2 - d3.v2).abs() < tol(d3.v2));
        // Other second- and third-order types.
        let hd = track.heading(HyperDual64::from_re(s).derivative1().derivative2());
        assert!((hd.eps1eps2 - th.v2).abs() < tol(th.v2));
        let hh = track.curvature(
            HyperHyperDual64::from_re(s)
                .derivative1()
                .derivative2()
                .derivative3(),
        );
        assert!((hh.eps1 - d3.v1).abs() < tol(d3.v1));
        assert!((hh.eps1eps2 - d3.v2).abs() < tol(d3.v2));
        assert!((hh.eps1eps2eps3 - d3.v3).abs() < tol(d3.v3));
        // Fourth order (a dual of a third-order dual) is evaluated term by
        // term in dual arithmetic, not through the Taylor shortcut.
        let x4 = Dual::new(Dual3_64::from_re(s).derivative(), Dual3_64::from_re(1.0));
        let (k4, t4) = (track.curvature(x4), track.heading(x4));
        assert!((k4.re.re - d3.re).abs() < 1e-14);
        assert!((k4.re.v1 - d3.v1).abs() < tol(d3.v1) && (k4.eps.re - d3.v1).abs() < tol(d3.v1));
        assert!((k4.eps.v1 - d3.v2).abs() < tol(d3.v2) && (k4.eps.v2 - d3.v3).abs() < tol(d3.v3));
        assert!((t4.re.re - th.re).abs() < 1e-12 && (t4.eps.v2 - th.v3).abs() < tol(th.v3));
        let (kk, tt) = track.curvature_and_heading(Dual2_64::from_re(s).derivative());
        assert_eq!((kk.re, kk.v1, kk.v2), (d2.re, d2.v1, d2.v2));
        assert!((tt.re - th.re).abs() < 1e-15 && (tt.v2 - th.v2).abs() < tol(th.v2));
    }
}

#[test]
fn non_finite_arc_lengths_give_nan_not_a_panic() {
    let track = Track::l_track();
    for s in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(track.curvature(s).is_nan());
        assert!(track.heading(s).is_nan());
        assert!(track.centerline(s)[0].is_nan());
    }
    // Far-away laps still work.
    let far = 1000.0 * track.length() + 1.0;
    assert!((track.curvature(far) - track.curvature(1.0)).abs() < 1e-9);
}
