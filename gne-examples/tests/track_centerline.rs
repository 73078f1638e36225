//! The tabulated centerline against closed forms, an independent adaptive
//! quadrature and the segment geometry; closure of the L-track; the Frenet
//! maps.

use gne_examples::track::{L_TRACK_SEGMENTS, Segment, Track};
use std::f64::consts::PI;

/// `integral_a^b (cos, sin)(heading)` by adaptive Simpson, independent of
/// the track's own table.
fn simpson(track: &Track, a: f64, b: f64) -> [f64; 2] {
    fn f(track: &Track, s: f64) -> [f64; 2] {
        let t: f64 = track.heading(s);
        [t.cos(), t.sin()]
    }
    #[allow(clippy::too_many_arguments)]
    fn rec(
        track: &Track,
        a: f64,
        b: f64,
        fa: [f64; 2],
        fm: [f64; 2],
        fb: [f64; 2],
        whole: [f64; 2],
        tol: f64,
        depth: u32,
    ) -> [f64; 2] {
        let m = 0.5 * (a + b);
        let (lm, rm) = (f(track, 0.5 * (a + m)), f(track, 0.5 * (m + b)));
        let h = (b - a) / 12.0;
        let left: [f64; 2] = std::array::from_fn(|c| h * (fa[c] + 4.0 * lm[c] + fm[c]));
        let right: [f64; 2] = std::array::from_fn(|c| h * (fm[c] + 4.0 * rm[c] + fb[c]));
        let err = (0..2)
            .map(|c| (left[c] + right[c] - whole[c]).abs())
            .fold(0.0, f64::max);
        if depth > 40 || err < 15.0 * tol {
            return std::array::from_fn(|c| {
                left[c] + right[c] + (left[c] + right[c] - whole[c]) / 15.0
            });
        }
        let l = rec(track, a, m, fa, lm, fm, left, 0.5 * tol, depth + 1);
        let r = rec(track, m, b, fm, rm, fb, right, 0.5 * tol, depth + 1);
        [l[0] + r[0], l[1] + r[1]]
    }
    let (fa, fm, fb) = (f(track, a), f(track, 0.5 * (a + b)), f(track, b));
    let whole = std::array::from_fn(|c| (b - a) / 6.0 * (fa[c] + 4.0 * fm[c] + fb[c]));
    rec(track, a, b, fa, fm, fb, whole, 1e-12, 0)
}

#[test]
fn centerline_matches_an_independent_quadrature_to_1e_8() {
    let chicane = Track::open(&[
        Segment::straight(1.0),
        Segment::arc(1.5, 2.0),
        Segment::arc(0.8, -1.5),
    ])
    .unwrap();
    for track in [Track::l_track(), chicane] {
        let l = track.length();
        let mut worst = 0.0f64;
        // Integrate piece by piece from 0 so the reference stays accurate.
        let (mut s, mut p) = (0.0, [0.0, 0.0]);
        let step = 0.37;
        while s < 2.5 * l {
            let d = simpson(&track, s, s + step);
            s += step;
            p = [p[0] + d[0], p[1] + d[1]];
            let c = track.centerline(s);
            worst = worst.max((c[0] - p[0]).abs().max((c[1] - p[1]).abs()));
        }
        // And backwards, below zero.
        let (mut s, mut p) = (0.0, [0.0, 0.0]);
        while s > -1.2 * l {
            let d = simpson(&track, s - step, s);
            s -= step;
            p = [p[0] - d[0], p[1] - d[1]];
            let c = track.centerline(s);
            worst = worst.max((c[0] - p[0]).abs().max((c[1] - p[1]).abs()));
        }
        assert!(worst < 1e-8, "{}: centerline off by {worst}", track.name());
    }
}

#[test]
fn straight_and_curve_centerlines_are_the_closed_forms() {
    let (straight, curve) = (Track::straight(), Track::curve());
    let r = 1.2;
    for i in 0..400 {
        let s = -10.0 + 50.0 * i as f64 / 400.0;
        let p = straight.centerline(s);
        assert!(
            (p[0] - s).abs() < 1e-12 && p[1].abs() < 1e-12,
            "straight at {s}"
        );
        let q = curve.centerline(s);
        let exact = [r * (s / r).sin(), r * (1.0 - (s / r).cos())];
        assert!(
            (q[0] - exact[0]).abs() < 1e-10 && (q[1] - exact[1]).abs() < 1e-10,
            "curve at {s}"
        );
    }
}

/// Exact end points, end headings and start arc lengths of the unsmoothed segments.
fn sharp_joins(segments: &[(f64, f64)]) -> Vec<([f64; 2], f64, f64)> {
    let mut out: Vec<([f64; 2], f64, f64)> = vec![([0.0, 0.0], 0.0, 0.0)];
    for &(len, radius) in segments {
        let (p, th, s) = *out.last().unwrap();
        let next = if radius == 0.0 {
            [p[0] + len * th.cos(), p[1] + len * th.sin()]
        } else {
            let k = 1.0 / radius;
            [
                p[0] + radius * ((th + k * len).sin() - th.sin()),
                p[1] - radius * ((th + k * len).cos() - th.cos()),
            ]
        };
        let dth = if radius == 0.0 { 0.0 } else { len / radius };
        out.push((next, th + dth, s + len));
    }
    out
}

#[test]
fn the_l_track_segments_close_exactly() {
    let joins = sharp_joins(&L_TRACK_SEGMENTS);
    let (end, heading, length) = *joins.last().unwrap();
    assert!(end[0].hypot(end[1]) < 1e-8, "sharp L-track ends at {end:?}");
    assert!((heading - 2.0 * PI).abs() < 1e-8);
    assert!((length - 17.4614122).abs() < 1e-12);
    let track = Track::l_track();
    assert!((track.length() - 17.4614122).abs() < 1e-12);
    assert!((track.turning_per_lap().unwrap() - 2.0 * PI).abs() < 1e-8);
}

#[test]
fn smoothing_rounds_each_corner_inwards_by_pi2_w2_over_6_per_unit_jump() {
    // First-order theory: a logistic step of the curvature (jump J, heading
    // theta_j) displaces the path beyond it by i e^{i theta_j} J w^2 pi^2 / 6.
    // The smoothed L-track therefore does NOT close: it misses its start by
    // about 1e-2 per lap, the displacement summed over its corners.
    let track = Track::l_track();
    let w = track.smoothing_width();
    let c = PI * PI * w * w / 6.0;
    let joins = sharp_joins(&L_TRACK_SEGMENTS);
    let n = L_TRACK_SEGMENTS.len();
    let curv = |i: usize| {
        if L_TRACK_SEGMENTS[i].1 == 0.0 {
            0.0
        } else {
            1.0 / L_TRACK_SEGMENTS[i].1
        }
    };
    let mut shift = [0.0, 0.0];
    for i in 0..n {
        let (start, theta, s0) = joins[i];
        let jump = curv(i) - curv((i + n - 1) % n);
        shift = [
            shift[0] - theta.sin() * jump * c,
            shift[1] + theta.cos() * jump * c,
        ];
        // Mid-segment (away from the joins), the centerline is the exact
        // geometry displaced by the corners passed so far, up to second-order
        // terms of size (kappa w)^2 w per corner.
        let (len, radius) = L_TRACK_SEGMENTS[i];
        let half = 0.5 * len;
        let mid = if radius == 0.0 {
            [start[0] + half * theta.cos(), start[1] + half * theta.sin()]
        } else {
            let k = 1.0 / radius;
            [
                start[0] + radius * ((theta + k * half).sin() - theta.sin()),
                start[1] - radius * ((theta + k * half).cos() - theta.cos()),
            ]
        };
        let p = track.centerline(s0 + half);
        let raw = (p[0] - mid[0]).hypot(p[1] - mid[1]);
        let corrected = (p[0] - mid[0] - shift[0]).hypot(p[1] - mid[1] - shift[1]);
        assert!(raw < 1.6e-2, "segment {i}: {raw} from the sharp geometry");
        assert!(
            corrected < 1e-3,
            "segment {i}: {corrected} from the corrected geometry"
        );
    }
    let offset = track.lap_offset().unwrap();
    let gap = offset[0].hypot(offset[1]);
    assert!(gap > 5e-3 && gap < 2e-2, "lap offset {offset:?}");
    let miss = (offset[0] - shift[0]).hypot(offset[1] - shift[1]);
    assert!(miss < 2e-4, "offset {offset:?} vs first-order {shift:?}");
}

#[test]
fn unrolled_centerline_repeats_with_the_lap_offset() {
    let track = Track::l_track();
    let (l, off) = (track.length(), track.lap_offset().unwrap());
    assert_eq!(track.centerline(0.0), [0.0, 0.0]);
    let end = track.centerline(l);
    assert!((end[0] - off[0]).abs() < 1e-12 && (end[1] - off[1]).abs() < 1e-12);
    for i in 0..300 {
        let s = -2.0 * l + 6.0 * l * i as f64 / 300.0;
        let (p, q) = (track.centerline(s), track.centerline(s + l));
        assert!((q[0] - p[0] - off[0]).abs() < 1e-7 && (q[1] - p[1] - off[1]).abs() < 1e-7);
    }
    // Continuity across the lap seam.
    let (a, b) = (track.centerline(l - 1e-9), track.centerline(l + 1e-9));
    assert!((a[0] - b[0]).hypot(a[1] - b[1]) < 1e-8);
}

#[test]
fn to_global_offsets_along_the_left_normal() {
    let curve = Track::curve();
    // On a left turn of radius R, a point e_y to the left is at radius R - e_y.
    for (s, e_y) in [(0.3, 0.2), (2.0, -0.4), (5.5, 0.5)] {
        let p = curve.to_global(s, e_y);
        let centre = [0.0, 1.2];
        let r = (p[0] - centre[0]).hypot(p[1] - centre[1]);
        assert!((r - (1.2 - e_y)).abs() < 1e-10);
    }
    let straight = Track::straight();
    assert_eq!(straight.to_global(3.0, 0.25), [3.0, 0.25]);
}

#[test]
fn to_frenet_inverts_to_global() {
    let chicane = Track::open(&[
        Segment::straight(1.0),
        Segment::arc(1.5, 2.0),
        Segment::arc(0.8, -1.5),
    ])
    .unwrap();
    for track in [Track::l_track(), Track::curve(), chicane] {
        let l = track.length();
        let h = track.half_width();
        for i in 0..400 {
            let s = -l + 3.0 * l * i as f64 / 400.0;
            let e_y = h * ((i as f64 * 0.7).sin());
            let p = track.to_global(s, e_y);
            let guess = s + 0.3 * ((i as f64 * 1.3).cos());
            let (s2, e2) = track.to_frenet(p, guess).unwrap();
            assert!((s2 - s).abs() < 1e-9, "{} s {s} -> {s2}", track.name());
            assert!(
                (e2 - e_y).abs() < 1e-9,
                "{} e_y {e_y} -> {e2}",
                track.name()
            );
        }
    }
}

#[test]
fn to_frenet_rejects_non_finite_input() {
    let track = Track::l_track();
    assert!(track.to_frenet([f64::NAN, 0.0], 0.0).is_err());
    assert!(track.to_frenet([0.0, 0.0], f64::INFINITY).is_err());
}
