//! Figures drawn on the track, at equal scale in X and Y: trajectories, and
//! the Monte Carlo start points.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::style::{
    AXIS_COLOUR, AlphaColours, Bounds, CENTERLINE_COLOUR, EDGE_COLOUR, LOSS_COLOUR, WIN_COLOUR,
    alpha_label, linear_tick_label,
};
use super::{Figure, PlotError, check_alpha, check_finite, draw_error, draw_legend};
use crate::track::Track;

/// The drawable outline of a track: centerline and both edges, as polylines
/// in the inertial frame.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TrackOutline {
    /// Centerline points.
    pub centerline: Vec<[f64; 2]>,
    /// Left edge (`e_y = +H`).
    pub left: Vec<[f64; 2]>,
    /// Right edge (`e_y = -H`).
    pub right: Vec<[f64; 2]>,
}

impl TrackOutline {
    /// Samples `track` at `samples` evenly spaced arc lengths over
    /// `[s_from, s_to]` (at least two samples are taken).
    pub fn from_track(track: &Track, s_from: f64, s_to: f64, samples: usize) -> Self {
        let samples = samples.max(2);
        let h = track.half_width();
        let at = |i: usize| s_from + (s_to - s_from) * i as f64 / (samples - 1) as f64;
        Self {
            centerline: (0..samples).map(|i| track.centerline(at(i))).collect(),
            left: (0..samples).map(|i| track.to_global(at(i), h)).collect(),
            right: (0..samples).map(|i| track.to_global(at(i), -h)).collect(),
        }
    }

    /// One lap of a closed track, or its whole length if open, with a sample
    /// about every 2 cm.
    pub fn whole(track: &Track) -> Self {
        let length = track.length();
        let samples = ((length / 0.02).ceil() as usize).clamp(2, 20_000);
        Self::from_track(track, 0.0, length, samples)
    }

    pub(super) fn lines(&self) -> [(&[[f64; 2]], RGBColor); 3] {
        [
            (&self.centerline, CENTERLINE_COLOUR),
            (&self.left, EDGE_COLOUR),
            (&self.right, EDGE_COLOUR),
        ]
    }

    pub(super) fn check(&self) -> Result<(), PlotError> {
        for (name, line) in [
            ("centerline", &self.centerline),
            ("left edge", &self.left),
            ("right edge", &self.right),
        ] {
            for (i, p) in line.iter().enumerate() {
                check_finite(|| format!("track {name}, point {i}"), p)?;
            }
        }
        Ok(())
    }
}

/// One car's path, coloured by the `alpha` of the game that produced it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryLine {
    /// The `alpha` of the game (picks the colour and the legend entry).
    pub alpha: f64,
    /// Car index: 0 (car 1, marked with a circle at its end) or 1 (car 2,
    /// a triangle).
    pub car: usize,
    /// Inertial positions `[X, Y]` in time order.
    pub points: Vec<[f64; 2]>,
}

/// A track with trajectories, one colour per `alpha` and one legend entry
/// per distinct `alpha`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryFigure {
    /// Caption.
    pub title: String,
    /// The track.
    pub outline: TrackOutline,
    /// The paths to draw.
    pub trajectories: Vec<TrajectoryLine>,
}

/// A race's ego start point and its outcome.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StartPoint {
    /// Inertial position `[X, Y]` of the ego at the start.
    pub position: [f64; 2],
    /// Whether the ego won the race.
    pub win: bool,
}

/// One scenario's start points.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloPanel {
    /// Panel caption (the win count is appended).
    pub title: String,
    /// One point per race.
    pub starts: Vec<StartPoint>,
}

/// The paper's figure 4: the track with each race's ego start point, green
/// for a win and red for a loss, one panel per scenario side by side.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloFigure {
    /// The track.
    pub outline: TrackOutline,
    /// One panel per scenario.
    pub panels: Vec<MonteCarloPanel>,
}

/// Pixel width of the plotting area of one track panel.
const PANEL_PLOT_WIDTH: f64 = 640.0;
/// Pixels around a panel's plotting area: caption, label areas, margins.
const CAPTION: u32 = 30;
const X_LABELS: u32 = 35;
const Y_LABELS: u32 = 50;
const MARGIN: u32 = 10;

/// Extends the bounds (never shrinks them) so that width over height lies in
/// `[0.6, 3]`, keeping one scale on both axes without extreme pictures.
pub(super) fn reasonable_aspect(bounds: Bounds) -> Bounds {
    let (w, h) = (bounds.x[1] - bounds.x[0], bounds.y[1] - bounds.y[0]);
    let mut out = bounds;
    let aspect = w / h;
    if aspect > 3.0 {
        let grow = (w / 3.0 - h) / 2.0;
        out.y = [bounds.y[0] - grow, bounds.y[1] + grow];
    } else if aspect < 0.6 {
        let grow = (h * 0.6 - w) / 2.0;
        out.x = [bounds.x[0] - grow, bounds.x[1] + grow];
    }
    out
}

/// Pixel size of one panel whose plotting area shows `bounds` at equal scale.
pub(super) fn panel_size(bounds: &Bounds) -> (u32, u32) {
    let plot_h = (PANEL_PLOT_WIDTH / bounds.aspect()).round() as u32;
    (
        PANEL_PLOT_WIDTH as u32 + Y_LABELS + 2 * MARGIN,
        plot_h + CAPTION + X_LABELS + 2 * MARGIN,
    )
}

pub(super) type TrackChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A panel with axes and the track drawn, ready for series.
pub(super) fn track_panel<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    bounds: &Bounds,
    title: &str,
    outline: &TrackOutline,
) -> Result<TrackChart<'a, 'b>, PlotError> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(bounds.x[0]..bounds.x[1], bounds.y[0]..bounds.y[1])
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .axis_style(AXIS_COLOUR)
        .x_label_formatter(&linear_tick_label)
        .y_label_formatter(&linear_tick_label)
        .disable_mesh()
        .x_desc("X [m]")
        .y_desc("Y [m]")
        .draw()
        .map_err(draw_error)?;
    for (line, colour) in outline.lines() {
        if !line.is_empty() {
            chart
                .draw_series(LineSeries::new(line.iter().map(|p| (p[0], p[1])), colour))
                .map_err(draw_error)?;
        }
    }
    Ok(chart)
}

impl Figure for TrajectoryFigure {
    fn render_svg(&self) -> Result<String, PlotError> {
        self.outline.check()?;
        for (i, t) in self.trajectories.iter().enumerate() {
            check_alpha(|| format!("trajectory {i}"), t.alpha)?;
            for (k, p) in t.points.iter().enumerate() {
                check_finite(|| format!("trajectory {i}, point {k}"), p)?;
            }
        }
        let mut bounds = Bounds::empty();
        for (line, _) in self.outline.lines() {
            bounds.include_all(line);
        }
        for t in &self.trajectories {
            bounds.include_all(&t.points);
        }
        let bounds = reasonable_aspect(bounds.padded(0.04));
        let colours = AlphaColours::new(self.trajectories.iter().map(|t| t.alpha));

        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, panel_size(&bounds)).into_drawing_area();
            root.fill(&WHITE).map_err(draw_error)?;
            let mut chart = track_panel(&root, &bounds, &self.title, &self.outline)?;
            let mut labelled: Vec<f64> = Vec::new();
            for t in &self.trajectories {
                let colour = colours.colour(t.alpha);
                let series = chart
                    .draw_series(LineSeries::new(
                        t.points.iter().map(|p| (p[0], p[1])),
                        colour.stroke_width(2),
                    ))
                    .map_err(draw_error)?;
                if !labelled.contains(&t.alpha) {
                    labelled.push(t.alpha);
                    series.label(alpha_label(t.alpha)).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
                }
                if let Some(end) = t.points.last() {
                    let at = (end[0], end[1]);
                    if t.car == 0 {
                        chart
                            .draw_series(std::iter::once(Circle::new(at, 5, colour.filled())))
                            .map_err(draw_error)?;
                    } else {
                        chart
                            .draw_series(std::iter::once(TriangleMarker::new(
                                at,
                                6,
                                colour.filled(),
                            )))
                            .map_err(draw_error)?;
                    }
                }
            }
            if !labelled.is_empty() {
                draw_legend(&mut chart)?;
            }
            root.present().map_err(draw_error)?;
        }
        Ok(svg)
    }
}

impl Figure for MonteCarloFigure {
    fn render_svg(&self) -> Result<String, PlotError> {
        self.outline.check()?;
        let mut bounds = Bounds::empty();
        for (line, _) in self.outline.lines() {
            bounds.include_all(line);
        }
        for (i, panel) in self.panels.iter().enumerate() {
            for (k, start) in panel.starts.iter().enumerate() {
                check_finite(|| format!("panel {i}, start {k}"), &start.position)?;
                bounds.include(start.position);
            }
        }
        let bounds = reasonable_aspect(bounds.padded(0.04));
        let (w, h) = panel_size(&bounds);
        let columns = self.panels.len().max(1);

        let mut svg = String::new();
        {
            let root =
                SVGBackend::with_string(&mut svg, (w * columns as u32, h)).into_drawing_area();
            root.fill(&WHITE).map_err(draw_error)?;
            let areas = root.split_evenly((1, columns));
            if self.panels.is_empty() {
                track_panel(&areas[0], &bounds, "no scenarios", &self.outline)?;
            }
            for (panel, area) in self.panels.iter().zip(&areas) {
                let wins = panel.starts.iter().filter(|s| s.win).count();
                let title = format!("{}: {wins}/{} wins", panel.title, panel.starts.len());
                let mut chart = track_panel(area, &bounds, &title, &self.outline)?;
                chart
                    .draw_series(panel.starts.iter().map(|s| {
                        let colour = if s.win { WIN_COLOUR } else { LOSS_COLOUR };
                        Circle::new((s.position[0], s.position[1]), 4, colour.filled())
                    }))
                    .map_err(draw_error)?;
            }
            root.present().map_err(draw_error)?;
        }
        Ok(svg)
    }
}
