//! Race tracks: a centerline with a smoothed curvature, and the Frenet frame
//! around it.
//!
//! A track is a list of straights and circular arcs (see [`Segment`]),
//! open or closed, with half-width [`HALF_WIDTH`]. The piecewise-constant
//! curvature is smoothed at every join `s_j` by a logistic step of width
//! `w` ([`SMOOTHING_WIDTH`]),
//!
//! ```text
//! kappa(s) = kappa_0 + sum_j (kappa_j - kappa_{j-1}) logistic((s - s_j) / w)
//! theta(s) = integral_0^s kappa     (exactly, with softplus terms; theta(0) = 0)
//! ```
//!
//! so that the racing game's KKT function is smooth. Both are generic over
//! the dual-number type ([`Track::curvature`], [`Track::heading`]) and cheap
//! inside Newton iterations: joins more than 40 `w` away are summed in closed
//! form, and the few near ones are combined in `f64` into one Taylor
//! polynomial in `s` (exact for dual numbers up to third order; see
//! `docs/racing-model.md`). Closed circuits are unrolled: `s` is never
//! wrapped, the curvature repeats every lap and the heading gains `2 pi` per
//! lap.
//!
//! ```
//! use gne_examples::track::Track;
//! let track = Track::l_track();
//! let lap = track.length();
//! // Unrolled: one lap later the curvature repeats and the heading gained 2 pi.
//! assert!((track.curvature(3.0 + lap) - track.curvature(3.0)).abs() < 1e-12);
//! let turned = track.heading(3.0 + lap) - track.heading(3.0);
//! assert!((turned - 2.0 * std::f64::consts::PI).abs() < 1e-7);
//! // Frenet <-> global.
//! let p = track.to_global(5.0, 0.2);
//! let (s, e_y) = track.to_frenet(p, 4.8).unwrap();
//! assert!((s - 5.0).abs() < 1e-9 && (e_y - 0.2).abs() < 1e-9);
//! ```

mod centerline;
mod curvature;
mod join_window;
mod segment;
mod taylor;

pub use curvature::REACH_IN_WIDTHS;
pub use segment::{
    CLOSURE_GAP_TOLERANCE, CLOSURE_HEADING_TOLERANCE, HALF_WIDTH, MAX_TABLE_KNOTS, SMOOTHING_WIDTH,
    Segment, TrackDescription, TrackError,
};

pub(crate) use taylor::{Local, Powers};

use centerline::Centerline;
use curvature::CurvatureProfile;
use num_dual::DualNum;
use serde::{Deserialize, Serialize};

/// Radius of the curve track.
pub const CURVE_RADIUS: f64 = 1.2;

/// Nominal length of the straight track (the straight extends beyond it).
pub const STRAIGHT_LENGTH: f64 = 20.0;

/// The segments of the closed L-shaped circuit of the Berkeley small-scale
/// racing cars, as (length, signed radius).
pub const L_TRACK_SEGMENTS: [(f64, f64); 9] = [
    (2.251, 0.0),
    (3.62068553, 1.1525),
    (0.901, 0.0),
    (1.60247536, -1.0201675),
    (0.15, 0.0),
    (3.85844912, 1.2281825),
    (2.25454, 0.0),
    (1.91735719, 1.2206275),
    (0.905905, 0.0),
];

/// A race track: centerline geometry, smoothed curvature and heading, half-width.
///
/// Built from a [`TrackDescription`] (which is also what it serializes to).
/// Beyond the ends of an open track its first and last segments continue.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "TrackDescription", into = "TrackDescription")]
pub struct Track {
    description: TrackDescription,
    length: f64,
    profile: CurvatureProfile,
    centerline: Centerline,
}

impl TryFrom<TrackDescription> for Track {
    type Error = TrackError;
    fn try_from(desc: TrackDescription) -> Result<Self, TrackError> {
        Track::from_description(&desc)
    }
}

impl From<Track> for TrackDescription {
    fn from(track: Track) -> Self {
        track.description
    }
}

impl Track {
    /// Builds a track from a description.
    ///
    /// # Errors
    /// [`TrackError`] for an empty list, a non-finite or non-positive length,
    /// a non-finite radius, an arc tighter than the half-width, an invalid
    /// half-width or smoothing width, or a "closed" list that does not close.
    pub fn from_description(desc: &TrackDescription) -> Result<Self, TrackError> {
        segment::validate(desc)?;
        Ok(Self::build(desc.clone()))
    }

    /// An open track through the segments, starting at the origin heading `+X`.
    ///
    /// ```
    /// use gne_examples::track::{Segment, Track, TrackError};
    /// let chicane = Track::open(&[Segment::straight(1.0), Segment::arc(0.5, 2.0),
    ///                             Segment::arc(0.5, -2.0)]).unwrap();
    /// assert!(!chicane.is_closed());
    /// assert!(matches!(Track::open(&[Segment::arc(1.0, 0.3)]),
    ///                  Err(TrackError::RadiusBelowHalfWidth { .. })));
    /// ```
    ///
    /// # Errors
    /// See [`Track::from_description`].
    pub fn open(segments: &[Segment]) -> Result<Self, TrackError> {
        Self::from_description(&TrackDescription::new("open", segments.to_vec(), false))
    }

    /// A closed circuit through the segments, unrolled over laps.
    ///
    /// # Errors
    /// See [`Track::from_description`]; in particular the segments must turn
    /// by a non-zero multiple of `2 pi` and end where they start.
    pub fn closed(segments: &[Segment]) -> Result<Self, TrackError> {
        Self::from_description(&TrackDescription::new("closed", segments.to_vec(), true))
    }

    /// The straight track: `kappa = 0`, centerline along `+X` from the origin.
    pub fn straight() -> Self {
        Self::build(TrackDescription::new(
            "straight",
            vec![Segment::straight(STRAIGHT_LENGTH)],
            false,
        ))
    }

    /// The curve track: a left turn of radius [`CURVE_RADIUS`] for every `s`
    /// (`theta = s / R`); nominal length one full circle.
    pub fn curve() -> Self {
        let circle = 2.0 * std::f64::consts::PI * CURVE_RADIUS;
        Self::build(TrackDescription::new(
            "curve",
            vec![Segment::arc(circle, CURVE_RADIUS)],
            false,
        ))
    }

    /// The closed L-shaped circuit ([`L_TRACK_SEGMENTS`], length `17.4614122`).
    pub fn l_track() -> Self {
        let segments = L_TRACK_SEGMENTS
            .iter()
            .map(|&(l, r)| Segment::arc(l, r))
            .collect();
        Self::build(TrackDescription::new("l-track", segments, true))
    }

    /// Builds a validated description (the presets are valid by construction).
    fn build(description: TrackDescription) -> Self {
        let length = description.length();
        let w = description.smoothing_width;
        let profile = CurvatureProfile::new(&description.segments, description.closed, w);
        let centerline = Centerline::new(&profile, length, w);
        Self {
            description,
            length,
            profile,
            centerline,
        }
    }

    /// What the track was built from.
    pub fn description(&self) -> &TrackDescription {
        &self.description
    }

    /// The track's name.
    pub fn name(&self) -> &str {
        &self.description.name
    }

    /// Lap length of a circuit, or total segment length of an open track.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Half-width of the drivable band (`|e_y| <= half_width`).
    pub fn half_width(&self) -> f64 {
        self.description.half_width
    }

    /// Width `w` of the curvature smoothing.
    pub fn smoothing_width(&self) -> f64 {
        self.description.smoothing_width
    }

    /// Whether the track is a circuit (unrolled over laps).
    pub fn is_closed(&self) -> bool {
        self.description.closed
    }

    /// The segments, in driving order.
    pub fn segments(&self) -> &[Segment] {
        &self.description.segments
    }

    /// Arc lengths `s_j` of the joins where the curvature jumps, in `[0, L)`:
    /// for a circuit those of one lap (they repeat every [`length`](Self::length),
    /// and `0` is one if the last and first segments differ).
    pub fn boundaries(&self) -> &[f64] {
        self.profile.base_joins()
    }

    /// Turning of the tangent over one lap of a circuit (`2 pi` for a
    /// counter-clockwise loop), `None` for open tracks.
    pub fn turning_per_lap(&self) -> Option<f64> {
        self.profile.period().map(|p| p.turning)
    }

    /// Smoothed curvature `kappa(s)`, for any dual-number type.
    ///
    /// ```
    /// use gne_examples::track::Track;
    /// use num_dual::{Dual2_64, DualNum};
    /// let track = Track::curve();
    /// assert!((track.curvature(0.7_f64) - 1.0 / 1.2).abs() < 1e-15);
    /// let k = track.curvature(Dual2_64::from_re(0.7).derivative());
    /// assert_eq!((k.v1, k.v2), (0.0, 0.0));
    /// ```
    #[inline]
    pub fn curvature<D: DualNum<Primitive = f64> + Copy>(&self, s: D) -> D {
        self.profile.kappa(s)
    }

    /// Tangent angle `theta(s) = integral_0^s kappa` (unrolled: not wrapped to
    /// `(-pi, pi]`), for any dual-number type.
    #[inline]
    pub fn heading<D: DualNum<Primitive = f64> + Copy>(&self, s: D) -> D {
        self.profile.theta(s)
    }

    /// `(kappa(s), theta(s))` together, sharing the work.
    #[inline]
    pub fn curvature_and_heading<D: DualNum<Primitive = f64> + Copy>(&self, s: D) -> (D, D) {
        self.profile.eval(s)
    }

    /// `(kappa(s), theta(s))` like [`Track::curvature_and_heading`], each
    /// marked constant where its derivatives vanish exactly (straights, and
    /// arcs away from every join), so that the bicycle model can skip dual
    /// arithmetic with them.
    #[inline]
    pub(crate) fn local_curvature_and_heading<D: DualNum<Primitive = f64> + Copy>(
        &self,
        s: D,
    ) -> (Local<D>, Local<D>) {
        self.profile.eval_local(s)
    }

    /// Centerline point `(Xc, Yc)(s)` (accurate to about `1e-9`).
    pub fn centerline(&self, s: f64) -> [f64; 2] {
        self.centerline.at(s)
    }

    /// Displacement of a circuit's centerline over one lap,
    /// `centerline(s + L) - centerline(s)`, `None` for open tracks.
    ///
    /// The smoothing rounds every corner slightly inwards, so the smoothed
    /// centerline of a closed segment list does not close exactly: for the
    /// L-track the offset is about `1e-2` (first order:
    /// `i pi^2 w^2 / 6 * sum_j jump_j e^{i theta_j}`).
    pub fn lap_offset(&self) -> Option<[f64; 2]> {
        self.centerline.lap_offset()
    }

    /// Global position of the Frenet point `(s, e_y)`:
    /// `X = Xc - e_y sin theta`, `Y = Yc + e_y cos theta`.
    pub fn to_global(&self, s: f64, e_y: f64) -> [f64; 2] {
        let c = self.centerline(s);
        let (sn, cs) = self.heading(s).sin_cos();
        [c[0] - e_y * sn, c[1] + e_y * cs]
    }

    /// Frenet coordinates `(s, e_y)` of the global point `p`, by Newton's
    /// method on `(p - c(s)) . t(s) = 0` from `s_guess`.
    ///
    /// The projection is local: it finds the foot point nearest along the
    /// centerline to `s_guess`, which matters where the track passes close to
    /// itself.
    ///
    /// # Errors
    /// [`TrackError::NonFiniteInput`] for NaN or infinite inputs,
    /// [`TrackError::ProjectionFailed`] if Newton does not converge.
    pub fn to_frenet(&self, p: [f64; 2], s_guess: f64) -> Result<(f64, f64), TrackError> {
        for (what, value) in [("point x", p[0]), ("point y", p[1]), ("s_guess", s_guess)] {
            if !value.is_finite() {
                return Err(TrackError::NonFiniteInput { what, value });
            }
        }
        let fail = TrackError::ProjectionFailed {
            x: p[0],
            y: p[1],
            s_guess,
        };
        // A full step never moves further than this (keeps the search local).
        let max_step = 0.5 * self.length.max(1.0);
        let mut s = s_guess;
        for _ in 0..100 {
            let c = self.centerline(s);
            let (kappa, theta) = self.curvature_and_heading(s);
            let (sn, cs) = theta.sin_cos();
            let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
            let along = dx * cs + dy * sn;
            let e_y = -dx * sn + dy * cs;
            // d/ds (p - c) . t = -(1 - kappa e_y); beyond the centre of
            // curvature Newton's slope is wrong-signed, so step along instead.
            let slope = 1.0 - kappa * e_y;
            let step = if slope > 0.1 { along / slope } else { along };
            let step = step.clamp(-max_step, max_step);
            s += step;
            if step.abs() <= 1e-13 * s.abs().max(1.0) {
                let c = self.centerline(s);
                let (sn, cs) = self.heading(s).sin_cos();
                return Ok((s, -(p[0] - c[0]) * sn + (p[1] - c[1]) * cs));
            }
        }
        Err(fail)
    }
}
