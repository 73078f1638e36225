//! Colours and axis ranges shared by the figures.

use plotters::style::RGBColor;

/// The normalized solution (`alpha = 1`): black, as in the paper.
pub const NORMALIZED_COLOUR: RGBColor = RGBColor(0, 0, 0);
/// Axes, ticks and legend frames: not black, which is the normalized
/// solution's colour.
pub const AXIS_COLOUR: RGBColor = RGBColor(90, 90, 90);
/// Track edges.
pub const EDGE_COLOUR: RGBColor = RGBColor(64, 64, 64);
/// Track centerline.
pub const CENTERLINE_COLOUR: RGBColor = RGBColor(170, 170, 170);
/// A race the ego won.
pub const WIN_COLOUR: RGBColor = RGBColor(0, 160, 0);
/// A race the ego lost.
pub const LOSS_COLOUR: RGBColor = RGBColor(210, 0, 0);

/// Discrete colours for series and branches, distinct from the colours above.
const SERIES: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// The colour of series (or branch) number `index`, cycling through eight.
pub fn series_colour(index: usize) -> RGBColor {
    SERIES[index % SERIES.len()]
}

/// Maps `alpha` to a colour: black at `alpha = 1`; otherwise, on a log
/// scale over the range of the figure's `alpha`, red (smallest) through
/// purple to cyan (largest).
#[derive(Debug, Clone, Copy)]
pub struct AlphaColours {
    log_lo: f64,
    log_hi: f64,
}

/// Ramp anchors: red, purple, cyan.
const RAMP: [(f64, f64, f64); 3] = [
    (230.0, 30.0, 30.0),
    (140.0, 50.0, 200.0),
    (0.0, 190.0, 210.0),
];

impl AlphaColours {
    /// The colour map for a figure showing these `alpha` (positive; others
    /// are ignored).
    pub fn new(alphas: impl IntoIterator<Item = f64>) -> Self {
        let (lo, hi) = alphas
            .into_iter()
            .filter(|a| a.is_finite() && *a > 0.0)
            .map(f64::ln)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), a| {
                (lo.min(a), hi.max(a))
            });
        if lo.is_finite() {
            Self {
                log_lo: lo,
                log_hi: hi,
            }
        } else {
            Self {
                log_lo: 0.0,
                log_hi: 0.0,
            }
        }
    }

    /// The colour of `alpha`.
    pub fn colour(&self, alpha: f64) -> RGBColor {
        if alpha == 1.0 {
            return NORMALIZED_COLOUR;
        }
        let span = self.log_hi - self.log_lo;
        let t = if span > 0.0 {
            ((alpha.ln() - self.log_lo) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (a, b, f) = if t < 0.5 {
            (RAMP[0], RAMP[1], t * 2.0)
        } else {
            (RAMP[1], RAMP[2], t * 2.0 - 1.0)
        };
        let mix = |x: f64, y: f64| (x + f * (y - x)).round() as u8;
        RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
    }
}

/// A label for `alpha` that keeps what the caller typed (0.05, 20, 1).
pub(crate) fn alpha_label(alpha: f64) -> String {
    format!("alpha = {alpha}")
}

/// A rectangle of data coordinates that grows to include points.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bounds {
    pub x: [f64; 2],
    pub y: [f64; 2],
}

impl Bounds {
    /// Contains nothing yet.
    pub fn empty() -> Self {
        Self {
            x: [f64::INFINITY, f64::NEG_INFINITY],
            y: [f64::INFINITY, f64::NEG_INFINITY],
        }
    }

    /// Grow to include `p`.
    pub fn include(&mut self, p: [f64; 2]) {
        self.x = [self.x[0].min(p[0]), self.x[1].max(p[0])];
        self.y = [self.y[0].min(p[1]), self.y[1].max(p[1])];
    }

    /// Grow to include every point.
    pub fn include_all<'a>(&mut self, points: impl IntoIterator<Item = &'a [f64; 2]>) {
        for p in points {
            self.include(*p);
        }
    }

    /// The bounds with a margin of `fraction` of the larger side on each
    /// side; `[0, 1]^2` if nothing was included, and a unit span around a
    /// degenerate side.
    pub fn padded(&self, fraction: f64) -> Self {
        if !(self.x[0] <= self.x[1] && self.y[0] <= self.y[1]) {
            return Self {
                x: [0.0, 1.0],
                y: [0.0, 1.0],
            };
        }
        let side = (self.x[1] - self.x[0]).max(self.y[1] - self.y[0]);
        let pad = if side > 0.0 { side * fraction } else { 0.5 };
        let widen = |[lo, hi]: [f64; 2]| {
            let (lo, hi) = (lo - pad, hi + pad);
            if hi > lo {
                [lo, hi]
            } else {
                [lo - 0.5, hi + 0.5]
            }
        };
        Self {
            x: widen(self.x),
            y: widen(self.y),
        }
    }

    /// Width over height.
    pub fn aspect(&self) -> f64 {
        (self.x[1] - self.x[0]) / (self.y[1] - self.y[0])
    }
}

/// A log-axis range covering `values` (positive) with a margin of a factor
/// 1.5; `[0.01, 100]` without values.
pub(crate) fn log_range(values: impl IntoIterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .into_iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo.is_finite() {
        lo / 1.5..hi * 1.5
    } else {
        0.01..100.0
    }
}

/// A linear range covering `values` with a 5% margin (at least 0.5 around a
/// single value); `[0, 1]` without values.
pub(crate) fn linear_range(values: impl IntoIterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .into_iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = if hi > lo { (hi - lo) * 0.05 } else { 0.5 };
    lo - pad..hi + pad
}

/// Tick label on a log axis: only ticks at 1, 2 and 5 times a power of ten
/// get a label, printed with as many decimals as they need (0.05, 0.2, 5).
pub(crate) fn log_tick_label(value: &f64) -> String {
    let decade = value.log10().floor();
    let mantissa = value / 10f64.powf(decade);
    let near = |m: f64| (mantissa - m).abs() < 1e-6 * m;
    if near(1.0) || near(2.0) || near(5.0) || near(10.0) {
        let decimals = (-decade).max(0.0) as usize;
        format!("{value:.decimals$}")
    } else {
        String::new()
    }
}

/// Light grid lines, so that the data stand out.
pub(crate) const GRID_COLOUR: RGBColor = RGBColor(238, 238, 238);

/// Tick label on a linear axis: rounded to 1e-6, and never "-0".
pub(crate) fn linear_tick_label(value: &f64) -> String {
    let rounded = (value * 1e6).round() / 1e6;
    if rounded == 0.0 {
        "0".to_string()
    } else {
        format!("{rounded}")
    }
}
