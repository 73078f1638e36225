//! Win rate against `alpha` (log axis) with interval bars, one series per
//! race length.

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::style::{log_range, series_colour};
use super::{
    Figure, PlotError, check_alpha, check_finite, draw_alpha_mesh, draw_error, draw_legend_at,
};

/// One cell of a study grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WinRatePoint {
    /// The ego's `alpha`.
    pub alpha: f64,
    /// Fraction of races won, in `[0, 1]`.
    pub rate: f64,
    /// The 95% interval `[lo, hi]` of the rate.
    pub ci95: [f64; 2],
}

/// One curve: a race length, say.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct WinRateSeries {
    /// Legend entry (e.g. "2 s").
    pub label: String,
    /// The points, in any order (drawn sorted by `alpha`).
    pub points: Vec<WinRatePoint>,
}

/// Win rate against `alpha`: per series a line with a marker per point and
/// a vertical interval bar with caps; series are nudged apart horizontally
/// so that their bars do not overlap.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct WinRateFigure {
    /// Caption.
    pub title: String,
    /// One series per race length.
    pub series: Vec<WinRateSeries>,
}

impl WinRateFigure {
    fn check(&self) -> Result<(), PlotError> {
        for (i, s) in self.series.iter().enumerate() {
            for (k, p) in s.points.iter().enumerate() {
                let what = || format!("series {i} ({}), point {k}", s.label);
                check_alpha(what, p.alpha)?;
                check_finite(what, &[p.rate, p.ci95[0], p.ci95[1]])?;
            }
        }
        Ok(())
    }
}

/// Horizontal nudge (as a factor on `alpha`) of series `index` of `count`.
fn nudge(index: usize, count: usize) -> f64 {
    10f64.powf(0.015 * (index as f64 - (count as f64 - 1.0) / 2.0))
}

impl Figure for WinRateFigure {
    fn render_svg(&self) -> Result<String, PlotError> {
        self.check()?;
        let x_range = log_range(
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.alpha)),
        );
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (800, 500)).into_drawing_area();
            root.fill(&WHITE).map_err(draw_error)?;
            let mut chart = ChartBuilder::on(&root)
                .caption(&self.title, ("sans-serif", 20))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(50)
                .build_cartesian_2d(x_range.log_scale(), 0.0..1.0)
                .map_err(draw_error)?;
            draw_alpha_mesh(&mut chart, "ego alpha", "ego win rate")?;
            let count = self.series.len();
            for (i, series) in self.series.iter().enumerate() {
                let colour = series_colour(i);
                let factor = nudge(i, count);
                let mut points = series.points.clone();
                points.sort_by(|a, b| a.alpha.total_cmp(&b.alpha));
                chart
                    .draw_series(LineSeries::new(
                        points.iter().map(|p| (p.alpha * factor, p.rate)),
                        colour.stroke_width(2),
                    ))
                    .map_err(draw_error)?
                    .label(&series.label)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
                for p in &points {
                    let x = p.alpha * factor;
                    let [lo, hi] = p.ci95;
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(x, lo), (x, hi)],
                            colour,
                        )))
                        .map_err(draw_error)?;
                    for end in [lo, hi] {
                        let cap = EmptyElement::at((x, end))
                            + PathElement::new(vec![(-4, 0), (4, 0)], colour);
                        chart
                            .draw_series(std::iter::once(cap))
                            .map_err(draw_error)?;
                    }
                }
                chart
                    .draw_series(
                        points
                            .iter()
                            .map(|p| Circle::new((p.alpha * factor, p.rate), 4, colour.filled())),
                    )
                    .map_err(draw_error)?;
            }
            // Upper right: win rates near 1 are rare, and the middle of the
            // right edge is where a falling curve of large alphas runs.
            if count > 0 {
                draw_legend_at(&mut chart, SeriesLabelPosition::UpperRight)?;
            }
            root.present().map_err(draw_error)?;
        }
        Ok(svg)
    }
}
