//! Figures as SVG files, drawn with plotters' SVG backend (no system fonts:
//! the SVG backend writes text as `<text>` elements and lets the viewer pick
//! the font, so labels render without any font file).
//!
//! Each figure is a plain data struct that a caller fills and renders with
//! [`Figure::render_svg`] or [`Figure::write_svg`]:
//!
//! - [`TrajectoryFigure`]: a track with the trajectories of both cars, one
//!   colour per `alpha`;
//! - [`MonteCarloFigure`]: the paper's figure 4, each race's ego start point
//!   green (win) or red (loss), one panel per scenario;
//! - [`WinRateFigure`]: win rate against `alpha` with interval bars, one
//!   series per race length;
//! - [`CostFigure`]: both cars' costs against `alpha`, coloured by branch,
//!   the normalized solution marked, rejected KKT points marked by the kind
//!   of rejection ([`Verdict`]);
//! - [`ProfileFigure`]: speed and steering over the horizon for several
//!   `alpha`;
//! - [`PathsFigure`]: any game's players as paths in the plane, one colour
//!   per player, from its typed profile and a mapping to positions.
//!
//! The domain modules (sweeps, races, studies) only return data; the
//! functions here turn their results into figures:
//! [`race_trajectory_figure`] (a [`RaceRecord`](crate::sim::RaceRecord)),
//! [`monte_carlo_figure`] (a [`StudyResults`](crate::study::StudyResults)),
//! [`win_rate_figure`] (a [`GridTable`](crate::study::GridTable)) and
//! [`sweep_trajectory_figure`], [`sweep_cost_figure`],
//! [`sweep_profile_figure`] and [`write_sweep_figures`] (a
//! [`SweepReport`](crate::racing::sweep::SweepReport)).
//!
//! Colours: `alpha = 1` (the normalized GNE) is black; other `alpha` run from
//! red (small: car 2 aggressive) to cyan (large: car 1 aggressive), as in the
//! paper's figures.
//!
//! ```
//! use gne_examples::plot::{Figure, WinRateFigure, WinRatePoint, WinRateSeries};
//!
//! let figure = WinRateFigure {
//!     title: "ego win rate".into(),
//!     series: vec![WinRateSeries {
//!         label: "2 s".into(),
//!         points: vec![
//!             WinRatePoint { alpha: 0.05, rate: 0.54, ci95: [0.44, 0.64] },
//!             WinRatePoint { alpha: 1.0, rate: 0.43, ci95: [0.34, 0.53] },
//!         ],
//!     }],
//! };
//! let svg = figure.render_svg().unwrap();
//! assert!(svg.starts_with("<svg") && svg.contains("2 s"));
//! ```

mod costs;
mod paths;
mod profiles;
mod results;
pub mod select;
mod style;
mod track_figures;
mod win_rate;

use std::path::Path;

use thiserror::Error;

pub use costs::{CostFigure, CostPoint, Verdict};
pub use paths::{PathsFigure, PlayerPath};
pub use profiles::{HorizonProfile, ProfileFigure};
pub use results::{
    monte_carlo_figure, race_trajectory_figure, sweep_cost_figure, sweep_profile_figure,
    sweep_trajectory_figure, win_rate_figure, write_sweep_figures,
};
pub use style::{
    AXIS_COLOUR, AlphaColours, CENTERLINE_COLOUR, EDGE_COLOUR, LOSS_COLOUR, NORMALIZED_COLOUR,
    WIN_COLOUR, series_colour,
};
pub use track_figures::{
    MonteCarloFigure, MonteCarloPanel, StartPoint, TrackOutline, TrajectoryFigure, TrajectoryLine,
};
pub use win_rate::{WinRateFigure, WinRatePoint, WinRateSeries};

/// Why a figure could not be drawn or written.
#[derive(Debug, Error)]
pub enum PlotError {
    /// The figure's data hold a value that cannot be drawn.
    #[error("cannot plot {what}: {reason}")]
    InvalidData {
        /// Which datum (e.g. "trajectory 2, point 5").
        what: String,
        /// What is wrong with it.
        reason: String,
    },
    /// plotters failed while drawing.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// The SVG file could not be written.
    #[error("cannot write the figure to {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
}

/// A figure that renders to SVG text.
pub trait Figure {
    /// The figure as a complete SVG document.
    fn render_svg(&self) -> Result<String, PlotError>;

    /// Render the figure and write it to `path` (parent directories must
    /// exist).
    fn write_svg(&self, path: &Path) -> Result<(), PlotError> {
        let svg = self.render_svg()?;
        std::fs::write(path, svg).map_err(|source| PlotError::Io {
            path: path.display().to_string(),
            source,
        })
    }
}

/// Draws the legend of `chart`'s labelled series, in every figure's style,
/// at the middle of the right edge.
fn draw_legend<'a, DB, CT>(
    chart: &mut plotters::chart::ChartContext<'a, DB, CT>,
) -> Result<(), PlotError>
where
    DB: plotters::prelude::DrawingBackend + 'a,
    CT: plotters::coord::CoordTranslate,
{
    draw_legend_at(chart, plotters::chart::SeriesLabelPosition::MiddleRight)
}

/// [`draw_legend`] at `position`.
fn draw_legend_at<'a, DB, CT>(
    chart: &mut plotters::chart::ChartContext<'a, DB, CT>,
    position: plotters::chart::SeriesLabelPosition,
) -> Result<(), PlotError>
where
    DB: plotters::prelude::DrawingBackend + 'a,
    CT: plotters::coord::CoordTranslate,
{
    use plotters::style::{Color, WHITE};
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(AXIS_COLOUR)
        .draw()
        .map_err(draw_error)
}

/// Draws the grid of a chart over a log-scale `alpha` axis (the sweeps',
/// the selection's and the study's figures), in every figure's style.
fn draw_alpha_mesh<'a, DB, Y>(
    chart: &mut plotters::chart::ChartContext<
        'a,
        DB,
        plotters::coord::cartesian::Cartesian2d<plotters::coord::combinators::LogCoord<f64>, Y>,
    >,
    x_desc: &str,
    y_desc: &str,
) -> Result<(), PlotError>
where
    DB: plotters::prelude::DrawingBackend + 'a,
    Y: plotters::coord::ranged1d::Ranged<ValueType = f64>
        + plotters::coord::ranged1d::ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .axis_style(AXIS_COLOUR)
        .light_line_style(style::GRID_COLOUR)
        .bold_line_style(style::GRID_COLOUR)
        .x_labels(12)
        .x_label_formatter(&style::log_tick_label)
        .y_label_formatter(&style::linear_tick_label)
        .x_desc(x_desc)
        .y_desc(y_desc)
        .draw()
        .map_err(draw_error)
}

/// A plotters error as a [`PlotError`].
fn draw_error<E: std::fmt::Display>(error: E) -> PlotError {
    PlotError::Draw(error.to_string())
}

/// Fails unless every value is finite.
fn check_finite(what: impl Fn() -> String, values: &[f64]) -> Result<(), PlotError> {
    match values.iter().find(|v| !v.is_finite()) {
        None => Ok(()),
        Some(v) => Err(PlotError::InvalidData {
            what: what(),
            reason: format!("value {v} is not finite"),
        }),
    }
}

/// Fails unless `alpha` can sit on a log axis.
fn check_alpha(what: impl Fn() -> String, alpha: f64) -> Result<(), PlotError> {
    if alpha.is_finite() && alpha > 0.0 {
        Ok(())
    } else {
        Err(PlotError::InvalidData {
            what: what(),
            reason: format!("alpha = {alpha} must be finite and positive (it is on a log axis)"),
        })
    }
}
