//! The centerline `(Xc, Yc)(s) = integral (cos theta, sin theta)`, tabulated
//! once per track.
//!
//! Knots every `w / 8`; between knots the integral is 5-point Gauss-Legendre
//! (error far below `1e-12` at this spacing), and queries interpolate with
//! cubic Hermite polynomials whose slopes are the exact tangents
//! `(cos theta, sin theta)` at the knots (interpolation error about
//! `h^4 / 384 * max |theta'''| < 1e-9`). A circuit's table covers one lap and
//! repeats with the per-lap displacement; an open track's table reaches
//! past its outermost joins by more than the saturation reach, and beyond it
//! the curvature is exactly constant, so the centerline continues as an
//! exact arc or straight.

use super::curvature::{CurvatureProfile, REACH_IN_WIDTHS};
use super::segment::{constant_curvature_displacement, knot_spacing};

/// 5-point Gauss-Legendre nodes on [-1, 1] and weights.
const GL_NODES: [f64; 5] = [
    -0.906_179_845_938_664,
    -0.538_469_310_105_683_1,
    0.0,
    0.538_469_310_105_683_1,
    0.906_179_845_938_664,
];
const GL_WEIGHTS: [f64; 5] = [
    0.236_926_885_056_189_08,
    0.478_628_670_499_366_47,
    0.568_888_888_888_888_9,
    0.478_628_670_499_366_47,
    0.236_926_885_056_189_08,
];

/// Straight or arc continuation beyond an open track's table.
#[derive(Debug, Clone, Copy)]
struct End {
    s: f64,
    point: [f64; 2],
    theta: f64,
    kappa: f64,
}

#[derive(Debug, Clone)]
enum Extension {
    /// Circuit: reduce `s` to `[0, L)`; lap `m` is lap 0 rotated by
    /// `m * excess` and shifted (see [`Centerline::at`]).
    Periodic {
        length: f64,
        offset: [f64; 2],
        /// Turning per lap minus the nearest multiple of `2 pi` (rounding of
        /// the segment data, ~1e-9).
        excess: f64,
    },
    /// Open track: exact continuation beyond both ends.
    Open { low: End, high: End },
}

/// The tabulated centerline.
#[derive(Debug, Clone)]
pub(crate) struct Centerline {
    /// Arc length of knot 0.
    start: f64,
    h: f64,
    points: Vec<[f64; 2]>,
    tangents: Vec<[f64; 2]>,
    extension: Extension,
}

fn theta_at(profile: &CurvatureProfile, s: f64) -> f64 {
    profile.theta(s)
}

/// `integral_a^b (cos, sin) theta`.
fn segment_integral(profile: &CurvatureProfile, a: f64, b: f64) -> [f64; 2] {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    let mut acc = [0.0, 0.0];
    for (x, w) in GL_NODES.iter().zip(GL_WEIGHTS) {
        let (s, c) = theta_at(profile, mid + half * x).sin_cos();
        acc[0] += w * c;
        acc[1] += w * s;
    }
    [acc[0] * half, acc[1] * half]
}

impl Centerline {
    /// Tabulates the centerline of `profile` (lap length or nominal length `length`).
    pub(crate) fn new(profile: &CurvatureProfile, length: f64, width: f64) -> Self {
        let target = knot_spacing(width);
        match profile.period() {
            Some(p) => {
                let n = (p.length / target).ceil().max(1.0) as usize;
                let h = p.length / n as f64;
                let knots: Vec<f64> = (0..=n).map(|i| i as f64 * h).collect();
                let (points, tangents) = integrate_from(profile, &knots, 0);
                let offset = points[n];
                let two_pi = 2.0 * std::f64::consts::PI;
                let excess = p.turning - (p.turning / two_pi).round() * two_pi;
                Self {
                    start: 0.0,
                    h,
                    points,
                    tangents,
                    extension: Extension::Periodic {
                        length: p.length,
                        offset,
                        excess,
                    },
                }
            }
            None => {
                let pad = (REACH_IN_WIDTHS + 5.0) * width;
                let joins = profile.base_joins();
                let lo = joins.first().map_or(0.0, |b| b.min(0.0)) - pad;
                let hi = joins.last().map_or(length, |b| b.max(length)) + pad;
                let (n_lo, n_hi) = (
                    (-lo / target).ceil() as usize,
                    (hi / target).ceil() as usize,
                );
                let h = target;
                let knots: Vec<f64> = (0..=n_lo + n_hi)
                    .map(|i| (i as f64 - n_lo as f64) * h)
                    .collect();
                let (points, tangents) = integrate_from(profile, &knots, n_lo);
                let end = |i: usize| {
                    let s = knots[i];
                    End {
                        s,
                        point: points[i],
                        theta: theta_at(profile, s),
                        kappa: profile.kappa(s),
                    }
                };
                let (low, high) = (end(0), end(knots.len() - 1));
                Self {
                    start: knots[0],
                    h,
                    points,
                    tangents,
                    extension: Extension::Open { low, high },
                }
            }
        }
    }

    /// Per-lap displacement of a circuit's centerline (`None` for open tracks).
    pub(crate) fn lap_offset(&self) -> Option<[f64; 2]> {
        match self.extension {
            Extension::Periodic { offset, .. } => Some(offset),
            Extension::Open { .. } => None,
        }
    }

    /// `(Xc, Yc)(s)`.
    pub(crate) fn at(&self, s: f64) -> [f64; 2] {
        if !s.is_finite() {
            return [f64::NAN, f64::NAN];
        }
        match &self.extension {
            Extension::Periodic {
                length,
                offset,
                excess,
            } => {
                // theta(s + m L) = theta(s) + 2 pi n m + m excess, and c(0) = 0, so
                // c(s + m L) = P_m + e^{i m excess} c(s) with
                // P_m = offset (e^{i m excess} - 1) / (e^{i excess} - 1).
                let lap = (s / length).floor();
                let p = self.interpolate(s - lap * length);
                let (sn, cs) = (lap * excess).sin_cos();
                let ratio = if *excess == 0.0 {
                    [lap, 0.0]
                } else {
                    let (hs, hc) = (0.5 * (lap - 1.0) * excess).sin_cos();
                    let mag = (0.5 * lap * excess).sin() / (0.5 * excess).sin();
                    [mag * hc, mag * hs]
                };
                let shift = [
                    offset[0] * ratio[0] - offset[1] * ratio[1],
                    offset[0] * ratio[1] + offset[1] * ratio[0],
                ];
                [
                    shift[0] + cs * p[0] - sn * p[1],
                    shift[1] + sn * p[0] + cs * p[1],
                ]
            }
            Extension::Open { low, high } => {
                let end = if s < low.s {
                    low
                } else if s > high.s {
                    high
                } else {
                    return self.interpolate(s);
                };
                let d = constant_curvature_displacement(end.theta, end.kappa, s - end.s);
                [end.point[0] + d[0], end.point[1] + d[1]]
            }
        }
    }

    /// Cubic Hermite interpolation inside the table.
    fn interpolate(&self, s: f64) -> [f64; 2] {
        let last = self.points.len() - 2;
        let u = (s - self.start) / self.h;
        let i = (u.floor().max(0.0) as usize).min(last);
        let t = u - i as f64;
        let (t2, t3) = (t * t, t * t * t);
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = (t3 - 2.0 * t2 + t) * self.h;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = (t3 - t2) * self.h;
        let (p0, p1, m0, m1) = (
            self.points[i],
            self.points[i + 1],
            self.tangents[i],
            self.tangents[i + 1],
        );
        std::array::from_fn(|c| h00 * p0[c] + h10 * m0[c] + h01 * p1[c] + h11 * m1[c])
    }
}

/// Points and unit tangents at `knots`, with the point at knot `origin` (arc length 0) at `(0, 0)`.
fn integrate_from(
    profile: &CurvatureProfile,
    knots: &[f64],
    origin: usize,
) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let n = knots.len();
    let mut points = vec![[0.0, 0.0]; n];
    for i in origin + 1..n {
        let d = segment_integral(profile, knots[i - 1], knots[i]);
        points[i] = [points[i - 1][0] + d[0], points[i - 1][1] + d[1]];
    }
    for i in (0..origin).rev() {
        let d = segment_integral(profile, knots[i], knots[i + 1]);
        points[i] = [points[i + 1][0] - d[0], points[i + 1][1] - d[1]];
    }
    let tangents = knots
        .iter()
        .map(|&s| {
            let (sn, c) = theta_at(profile, s).sin_cos();
            [c, sn]
        })
        .collect();
    (points, tangents)
}
