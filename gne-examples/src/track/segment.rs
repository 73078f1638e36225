//! Segment lists: the description a track is built from, and its validation.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Half-width of every track of the racing study (the track is 1.1 wide).
pub const HALF_WIDTH: f64 = 0.55;

/// Width `w` of the logistic smoothing of the curvature at segment joins.
pub const SMOOTHING_WIDTH: f64 = 0.05;

/// A closed track's tangent angle must come back to a multiple of `2 pi`
/// within this many radians per lap.
pub const CLOSURE_HEADING_TOLERANCE: f64 = 1e-6;

/// A closed track's (unsmoothed) segments must end within this fraction of
/// the lap length of where they start.
pub const CLOSURE_GAP_TOLERANCE: f64 = 1e-4;

/// The largest number of centerline table knots a track may need.
pub const MAX_TABLE_KNOTS: usize = 4_000_000;

/// One piece of a track: a straight or a circular arc.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Arc length of the segment (positive).
    pub length: f64,
    /// Signed radius: positive turns left, negative turns right, `0` is a straight.
    pub radius: f64,
}

impl Segment {
    /// A straight of the given length.
    pub fn straight(length: f64) -> Self {
        Self {
            length,
            radius: 0.0,
        }
    }

    /// An arc of the given length and signed radius (positive = left turn).
    pub fn arc(length: f64, radius: f64) -> Self {
        Self { length, radius }
    }

    /// Signed curvature `1 / radius` (`0` for a straight).
    pub fn curvature(&self) -> f64 {
        if self.radius == 0.0 {
            0.0
        } else {
            1.0 / self.radius
        }
    }
}

/// Everything a [`Track`](super::Track) is built from; what a track
/// serializes to and deserializes from (JSON via serde).
///
/// ```
/// use gne_examples::track::{Segment, Track, TrackDescription};
/// let desc = TrackDescription::new("oval", vec![
///     Segment::straight(2.0), Segment::arc(std::f64::consts::PI, 1.0),
///     Segment::straight(2.0), Segment::arc(std::f64::consts::PI, 1.0),
/// ], true);
/// let track = Track::from_description(&desc).unwrap();
/// let json = serde_json::to_string(&track).unwrap();
/// let back: Track = serde_json::from_str(&json).unwrap();
/// assert_eq!(back.length(), track.length());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackDescription {
    /// A name for tables and plots.
    #[serde(default)]
    pub name: String,
    /// The segments in driving order, starting at the origin heading `+X`.
    pub segments: Vec<Segment>,
    /// Whether the segments form a circuit (then `s` is unrolled over laps).
    pub closed: bool,
    /// Half-width of the drivable band around the centerline.
    #[serde(default = "default_half_width")]
    pub half_width: f64,
    /// Width `w` of the logistic smoothing of the curvature.
    #[serde(default = "default_smoothing_width")]
    pub smoothing_width: f64,
}

fn default_half_width() -> f64 {
    HALF_WIDTH
}

fn default_smoothing_width() -> f64 {
    SMOOTHING_WIDTH
}

impl TrackDescription {
    /// A description with the study's half-width and smoothing width.
    pub fn new(name: impl Into<String>, segments: Vec<Segment>, closed: bool) -> Self {
        Self {
            name: name.into(),
            segments,
            closed,
            half_width: HALF_WIDTH,
            smoothing_width: SMOOTHING_WIDTH,
        }
    }

    /// Total arc length of the segments.
    pub fn length(&self) -> f64 {
        self.segments.iter().map(|s| s.length).sum()
    }
}

/// What is wrong with a track description, or a failed track query.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrackError {
    /// No segments.
    #[error("a track needs at least one segment; got an empty segment list")]
    Empty,
    /// A segment length is NaN or infinite.
    #[error("segment {index} has non-finite length {length}; give a finite positive length")]
    NonFiniteLength {
        /// Index of the segment.
        index: usize,
        /// The offending length.
        length: f64,
    },
    /// A segment length is zero or negative.
    #[error("segment {index} has length {length}; lengths must be positive (drop empty segments)")]
    NonPositiveLength {
        /// Index of the segment.
        index: usize,
        /// The offending length.
        length: f64,
    },
    /// A segment radius is NaN or infinite.
    #[error(
        "segment {index} has non-finite radius {radius}; use a finite signed radius, or 0 for a straight"
    )]
    NonFiniteRadius {
        /// Index of the segment.
        index: usize,
        /// The offending radius.
        radius: f64,
    },
    /// An arc is tighter than the half-width: its inner edge would fold over.
    #[error(
        "segment {index} has radius {radius}, tighter than the half-width {half_width}: the inner edge \
         would pass the centre of the turn; use |radius| > {half_width}"
    )]
    RadiusBelowHalfWidth {
        /// Index of the segment.
        index: usize,
        /// The offending radius.
        radius: f64,
        /// The track's half-width.
        half_width: f64,
    },
    /// The half-width is not a finite positive number.
    #[error("half-width {0} must be finite and positive")]
    InvalidHalfWidth(f64),
    /// The smoothing width is not a finite positive number.
    #[error("smoothing width {0} must be finite and positive")]
    InvalidSmoothingWidth(f64),
    /// A closed track whose tangent does not turn by a non-zero multiple of `2 pi`.
    #[error(
        "closed track turns by {turning} rad, not a non-zero multiple of 2 pi (off by {mismatch:e}); \
         adjust the arc lengths or radii, or build an open track"
    )]
    HeadingNotClosed {
        /// Total signed turning of the segments.
        turning: f64,
        /// Distance to the nearest non-zero multiple of `2 pi`.
        mismatch: f64,
    },
    /// A closed track whose segments end away from where they start.
    #[error(
        "closed track ends at ({x}, {y}), {gap} away from its start; adjust the segment lengths, \
         or build an open track"
    )]
    PositionNotClosed {
        /// End point `x`.
        x: f64,
        /// End point `y`.
        y: f64,
        /// Distance from the origin.
        gap: f64,
    },
    /// The centerline table would be too large (smoothing width tiny against the length).
    #[error(
        "the centerline table would need {knots} knots (more than {max}); use a larger smoothing \
         width or a shorter track"
    )]
    TableTooLarge {
        /// Knots needed.
        knots: usize,
        /// The limit, [`MAX_TABLE_KNOTS`].
        max: usize,
    },
    /// A point or arc length given to a query is NaN or infinite.
    #[error("{what} must be finite; got {value}")]
    NonFiniteInput {
        /// Which input.
        what: &'static str,
        /// The offending value.
        value: f64,
    },
    /// Projection onto the centerline did not converge.
    #[error(
        "projection of ({x}, {y}) onto the centerline did not converge from s = {s_guess}; give a \
         guess closer to the point (the projection is local)"
    )]
    ProjectionFailed {
        /// Point `x`.
        x: f64,
        /// Point `y`.
        y: f64,
        /// The starting arc length.
        s_guess: f64,
    },
}

/// Checks a description; closure is checked on the exact (unsmoothed) geometry.
pub(crate) fn validate(desc: &TrackDescription) -> Result<(), TrackError> {
    if !(desc.half_width.is_finite() && desc.half_width > 0.0) {
        return Err(TrackError::InvalidHalfWidth(desc.half_width));
    }
    if !(desc.smoothing_width.is_finite() && desc.smoothing_width > 0.0) {
        return Err(TrackError::InvalidSmoothingWidth(desc.smoothing_width));
    }
    if desc.segments.is_empty() {
        return Err(TrackError::Empty);
    }
    for (index, seg) in desc.segments.iter().enumerate() {
        if !seg.length.is_finite() {
            return Err(TrackError::NonFiniteLength {
                index,
                length: seg.length,
            });
        }
        if seg.length <= 0.0 {
            return Err(TrackError::NonPositiveLength {
                index,
                length: seg.length,
            });
        }
        if !seg.radius.is_finite() {
            return Err(TrackError::NonFiniteRadius {
                index,
                radius: seg.radius,
            });
        }
        if seg.radius != 0.0 && seg.radius.abs() <= desc.half_width {
            return Err(TrackError::RadiusBelowHalfWidth {
                index,
                radius: seg.radius,
                half_width: desc.half_width,
            });
        }
    }
    let length = desc.length();
    if !length.is_finite() {
        return Err(TrackError::NonFiniteLength {
            index: desc.segments.len() - 1,
            length,
        });
    }
    if desc.closed {
        let (end, turning) = sharp_end(&desc.segments);
        let laps = (turning / (2.0 * PI)).round();
        let mismatch = (turning - laps * 2.0 * PI).abs();
        if laps == 0.0 {
            // The nearest non-zero multiple is +-2 pi.
            let mismatch = 2.0 * PI - turning.abs();
            return Err(TrackError::HeadingNotClosed { turning, mismatch });
        }
        if mismatch > CLOSURE_HEADING_TOLERANCE {
            return Err(TrackError::HeadingNotClosed { turning, mismatch });
        }
        let gap = end[0].hypot(end[1]);
        if gap > CLOSURE_GAP_TOLERANCE * length {
            return Err(TrackError::PositionNotClosed {
                x: end[0],
                y: end[1],
                gap,
            });
        }
    }
    let knots = (length + 200.0 * desc.smoothing_width) / knot_spacing(desc.smoothing_width);
    // Length and width are finite and positive here, so `knots` is a number.
    if knots > MAX_TABLE_KNOTS as f64 {
        return Err(TrackError::TableTooLarge {
            knots: knots.min(usize::MAX as f64) as usize,
            max: MAX_TABLE_KNOTS,
        });
    }
    Ok(())
}

/// Knot spacing of the centerline table for smoothing width `w`.
pub(crate) fn knot_spacing(width: f64) -> f64 {
    width / 8.0
}

/// `integral_0^len (cos, sin)(theta0 + k t) dt`, stable for `k len -> 0` and
/// for negative `len`.
pub(crate) fn constant_curvature_displacement(theta0: f64, k: f64, len: f64) -> [f64; 2] {
    let x = k * len;
    // (e^{ix} - 1) / (ix) = sin(x)/x + i (1 - cos x)/x
    let (re, im) = if x.abs() < 1e-4 {
        let x2 = x * x;
        (1.0 - x2 / 6.0, x * (0.5 - x2 / 24.0))
    } else {
        let half = (0.5 * x).sin();
        (x.sin() / x, 2.0 * half * half / x)
    };
    let (s, c) = theta0.sin_cos();
    [len * (c * re - s * im), len * (s * re + c * im)]
}

/// End point and total turning of the unsmoothed segments, in closed form.
pub(crate) fn sharp_end(segments: &[Segment]) -> ([f64; 2], f64) {
    let (mut p, mut theta) = ([0.0, 0.0], 0.0);
    for seg in segments {
        let k = seg.curvature();
        let chord = constant_curvature_displacement(theta, k, seg.length);
        p = [p[0] + chord[0], p[1] + chord[1]];
        theta += k * seg.length;
    }
    (p, theta)
}
