//! The smoothed curvature `kappa(s)` and its exact integral `theta(s)`.
//!
//! `kappa(s) = kappa_left + sum_j J_j logistic((s - b_j) / w)` over the joins
//! `b_j` (jumps `J_j`), and `theta(s) = F(s) - F(0)` with
//! `F(s) = kappa_left s + sum_j J_j w softplus((s - b_j) / w)`.
//!
//! Only joins within [`REACH_IN_WIDTHS`] `w` of `s` are evaluated; the ones
//! further left are saturated (logistic 1, softplus linear) and summed in
//! closed form from prefix sums of `J_j` and `J_j b_j`, the ones further
//! right vanish. A closed circuit is unrolled by computing the lap index of
//! `s`: the join table covers enough laps around the reduced arc length, and
//! `theta` gains the lap's turning per lap.

use super::join_window::JoinWindows;
use super::segment::Segment;
use super::taylor::{Local, LogisticJet, Powers, logistic_dual, softplus_dual};
use num_dual::DualNum;

/// Joins further than this many smoothing widths from `s` are saturated:
/// `logistic(-40) = 4e-18`, below half an ulp of 1.
pub const REACH_IN_WIDTHS: f64 = 40.0;

/// Unrolling data of a closed circuit.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Period {
    /// Lap length `L`.
    pub length: f64,
    /// Turning per lap, `sum kappa_i l_i` (a multiple of `2 pi`).
    pub turning: f64,
}

/// The smoothed curvature profile of a segment list.
#[derive(Debug, Clone)]
pub(crate) struct CurvatureProfile {
    width: f64,
    inv_width: f64,
    /// Curvature left of every tabulated join.
    kappa_left: f64,
    period: Option<Period>,
    /// The joins of one lap (or of the open track), in `[0, L)`.
    base_joins: Vec<f64>,
    /// Tabulated joins (several laps for a circuit), sorted, and where
    /// those within reach of a point are.
    joins: JoinWindows,
    jumps: Vec<f64>,
    /// `prefix_jump[j] = sum_{k < j} J_k`.
    prefix_jump: Vec<f64>,
    /// `prefix_moment[j] = sum_{k < j} J_k b_k`.
    prefix_moment: Vec<f64>,
    /// `F(0)`, so that `theta(0) = 0`.
    f_at_zero: f64,
}

/// Taylor coefficients `[f, f', f'', f''']` of kappa and theta at one point.
pub(crate) struct Coefficients {
    pub kappa: [f64; 4],
    pub theta: [f64; 4],
}

impl CurvatureProfile {
    pub(crate) fn new(segments: &[Segment], closed: bool, width: f64) -> Self {
        let curv: Vec<f64> = segments.iter().map(Segment::curvature).collect();
        let n = segments.len();
        let mut starts = Vec::with_capacity(n);
        let mut acc = 0.0;
        for seg in segments {
            starts.push(acc);
            acc += seg.length;
        }
        let length = acc;
        let reach = REACH_IN_WIDTHS * width;
        let mut base = Vec::new();
        let mut base_jumps = Vec::new();
        // A circuit also has a join at s = 0 (last segment -> first).
        let first = if closed { 0 } else { 1 };
        for i in first..n {
            let prev = curv[(i + n - 1) % n];
            if curv[i] != prev {
                base.push(starts[i]);
                base_jumps.push(curv[i] - prev);
            }
        }
        let (kappa_left, period, joins, jumps) = if closed {
            let turning: f64 = segments.iter().map(|s| s.curvature() * s.length).sum();
            // Laps -m..=m around the reduced arc length in [0, L) reach 40 w past both ends.
            let m = (reach / length).ceil().max(1.0) as i64;
            let mut joins = Vec::with_capacity(base.len() * (2 * m as usize + 1));
            let mut jumps = Vec::with_capacity(joins.capacity());
            for lap in -m..=m {
                for (b, j) in base.iter().zip(&base_jumps) {
                    joins.push(b + lap as f64 * length);
                    jumps.push(*j);
                }
            }
            (curv[n - 1], Some(Period { length, turning }), joins, jumps)
        } else {
            (curv[0], None, base.clone(), base_jumps)
        };
        let mut prefix_jump = Vec::with_capacity(joins.len() + 1);
        let mut prefix_moment = Vec::with_capacity(joins.len() + 1);
        let (mut pj, mut pm) = (0.0, 0.0);
        prefix_jump.push(0.0);
        prefix_moment.push(0.0);
        for (b, j) in joins.iter().zip(&jumps) {
            pj += j;
            pm += j * b;
            prefix_jump.push(pj);
            prefix_moment.push(pm);
        }
        let mut profile = Self {
            width,
            inv_width: 1.0 / width,
            kappa_left,
            period,
            base_joins: base,
            joins: JoinWindows::new(joins, reach),
            jumps,
            prefix_jump,
            prefix_moment,
            f_at_zero: 0.0,
        };
        profile.f_at_zero = profile.raw(0.0).1;
        profile
    }

    /// The joins of one lap (closed) or of the whole track (open).
    pub(crate) fn base_joins(&self) -> &[f64] {
        &self.base_joins
    }

    pub(crate) fn period(&self) -> Option<Period> {
        self.period
    }

    /// Lap index and the arc length it shifts by (`0` for open tracks).
    #[inline]
    fn lap(&self, s: f64) -> (f64, f64) {
        match self.period {
            Some(p) => {
                let lap = (s / p.length).floor();
                (lap, lap * p.length)
            }
            None => (0.0, 0.0),
        }
    }

    /// Window `[lo, hi)` of joins within reach of `x`.
    #[inline]
    fn window(&self, x: f64) -> (usize, usize) {
        self.joins.window(x)
    }

    /// Kappa coefficients and `F(x)` at a reduced arc length `x`.
    #[inline]
    fn raw(&self, x: f64) -> ([f64; 4], f64) {
        let (lo, hi) = self.window(x);
        let saturated = self.kappa_left + self.prefix_jump[lo];
        let mut k = [saturated, 0.0, 0.0, 0.0];
        let mut f = saturated * x - self.prefix_moment[lo];
        let (iw, iw2) = (self.inv_width, self.inv_width * self.inv_width);
        for j in lo..hi {
            let jump = self.jumps[j];
            let jet = LogisticJet::at((x - self.joins.joins()[j]) * iw);
            k[0] += jump * jet.sigma;
            k[1] += jump * jet.d1 * iw;
            k[2] += jump * jet.d2 * iw2;
            k[3] += jump * jet.d3 * iw2 * iw;
            f += jump * self.width * jet.softplus;
        }
        (k, f)
    }

    /// Taylor coefficients of kappa and theta at the (unreduced) arc length `s`.
    pub(crate) fn coefficients(&self, s: f64) -> Coefficients {
        if !s.is_finite() {
            return Coefficients {
                kappa: [f64::NAN; 4],
                theta: [f64::NAN; 4],
            };
        }
        let (lap, shift) = self.lap(s);
        let (k, f) = self.raw(s - shift);
        let turned = self.period.map_or(0.0, |p| lap * p.turning);
        Coefficients {
            kappa: k,
            theta: [f - self.f_at_zero + turned, k[0], k[1], k[2]],
        }
    }

    /// `(kappa(s), theta(s))` for any dual-number type.
    #[inline]
    pub(crate) fn eval<D: DualNum<Primitive = f64> + Copy>(&self, s: D) -> (D, D) {
        match Powers::new(s) {
            Some(p) => {
                let c = self.coefficients(s.re());
                (p.lift(c.kappa), p.lift(c.theta))
            }
            None => self.eval_direct(s),
        }
    }

    /// `(kappa(s), theta(s))`, each marked [`Local::Constant`] where its
    /// derivatives vanish exactly: kappa on a straight or an arc beyond the
    /// reach of every join, theta as well where kappa is zero. The numbers
    /// are those of [`Self::eval`]; only the work differs (no dual lift of
    /// a constant, and a linear lift of theta when kappa is constant).
    #[inline]
    pub(crate) fn eval_local<D: DualNum<Primitive = f64> + Copy>(
        &self,
        s: D,
    ) -> (Local<D>, Local<D>) {
        if D::NDERIV > 3 {
            let (k, t) = self.eval_direct(s);
            return (Local::Varying(k), Local::Varying(t));
        }
        let c = self.coefficients(s.re());
        if c.kappa[1] != 0.0 || c.kappa[2] != 0.0 || c.kappa[3] != 0.0 {
            let p = Powers::new(s).expect("order at most three");
            return (
                Local::Varying(p.lift(c.kappa)),
                Local::Varying(p.lift(c.theta)),
            );
        }
        let kappa = Local::Constant(c.kappa[0]);
        if c.kappa[0] == 0.0 {
            return (kappa, Local::Constant(c.theta[0]));
        }
        // theta = theta0 + kappa0 (s - s0): the lift of [theta0, kappa0, 0, 0].
        let d = s - s.re();
        (kappa, Local::Varying(d * c.theta[1] + c.theta[0]))
    }

    /// `kappa(s)` only.
    #[inline]
    pub(crate) fn kappa<D: DualNum<Primitive = f64> + Copy>(&self, s: D) -> D {
        match Powers::new(s) {
            Some(p) => p.lift(self.coefficients(s.re()).kappa),
            None => self.eval_direct(s).0,
        }
    }

    /// `theta(s)` only.
    #[inline]
    pub(crate) fn theta<D: DualNum<Primitive = f64> + Copy>(&self, s: D) -> D {
        match Powers::new(s) {
            Some(p) => p.lift(self.coefficients(s.re()).theta),
            None => self.eval_direct(s).1,
        }
    }

    /// Term-by-term dual evaluation, for dual types of order above three.
    fn eval_direct<D: DualNum<Primitive = f64> + Copy>(&self, s: D) -> (D, D) {
        let (lap, shift) = self.lap(s.re());
        let x = s - shift;
        let (lo, hi) = self.window(x.re());
        let saturated = self.kappa_left + self.prefix_jump[lo];
        let mut kappa = D::from(saturated);
        let mut f = x * saturated - self.prefix_moment[lo];
        for j in lo..hi {
            let z = (x - self.joins.joins()[j]) * self.inv_width;
            kappa += logistic_dual(z) * self.jumps[j];
            f += softplus_dual(z) * (self.jumps[j] * self.width);
        }
        let turned = self.period.map_or(0.0, |p| lap * p.turning);
        (kappa, f + (turned - self.f_at_zero))
    }
}

#[cfg(test)]
mod tests {
    use super::super::Track;
    use super::Local;
    use num_dual::Dual2SVec64;

    type D = Dual2SVec64<2>;

    /// A second-order dual in `s` (first variable) and a bystander.
    fn at(s: f64) -> D {
        D::from_re(s).derivative(0)
    }

    /// Value, gradient and Hessian, with absent derivatives as zeros.
    fn parts(x: D) -> (f64, [f64; 2], [f64; 4]) {
        let g = x.v1.0.map_or([0.0; 2], |g| [g[0], g[1]]);
        let h =
            x.v2.0
                .map_or([0.0; 4], |h| [h[(0, 0)], h[(0, 1)], h[(1, 0)], h[(1, 1)]]);
        (x.re, g, h)
    }

    fn value(l: Local<D>) -> D {
        match l {
            Local::Constant(c) => D::from(c),
            Local::Varying(x) => x,
        }
    }

    #[test]
    fn local_evaluation_gives_the_full_evaluation_numbers() {
        let l_track = Track::l_track();
        let tracks = [Track::straight(), Track::curve(), l_track.clone()];
        for track in &tracks {
            for n in 0..400 {
                let s = -5.0 + 0.137 * n as f64;
                let (k, t) = track.profile.eval(at(s));
                let (kl, tl) = track.profile.eval_local(at(s));
                // Equal (`==` also identifies 0 and -0: `0 * d` versus none).
                assert_eq!(parts(k), parts(value(kl)), "kappa at {s}");
                assert_eq!(parts(t), parts(value(tl)), "theta at {s}");
            }
        }
    }

    #[test]
    fn constants_are_recognised_exactly_where_derivatives_vanish() {
        // The straight: both constant everywhere.
        let (k, t) = Track::straight().profile.eval_local(at(3.0));
        assert!(matches!(
            (k, t),
            (Local::Constant(0.0), Local::Constant(0.0))
        ));
        // The curve: constant curvature 1 / R, heading s / R.
        let (k, t) = Track::curve().profile.eval_local(at(0.6));
        assert!(matches!(k, Local::Constant(c) if (c - 1.0 / 1.2).abs() < 1e-15));
        assert!(matches!(t, Local::Varying(t) if (parts(t).1[0] - 1.0 / 1.2).abs() < 1e-15));
        // Next to a join of the L-track (s = 2.251): both vary.
        let (k, t) = Track::l_track().profile.eval_local(at(2.3));
        assert!(matches!((k, t), (Local::Varying(_), Local::Varying(_))));
        // NaN propagates.
        let (k, _) = Track::straight().profile.eval_local(at(f64::NAN));
        assert!(matches!(k, Local::Varying(k) if k.re.is_nan()));
    }
}
