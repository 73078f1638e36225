//! Choosing `alpha` ([`run_select`](crate::racing::select::run_select)):
//! one car's cost at the sweep's certified equilibria against `alpha` (log
//! axis, coloured by branch), each branch's descent path drawn over them
//! and the selected `alpha` marked.
//!
//! ```
//! use gne_examples::plot::Figure;
//! use gne_examples::plot::select::{SelectFigure, SelectPath, SelectSweepPoint};
//!
//! let figure = SelectFigure {
//!     title: "straight track: car 2 chooses alpha".into(),
//!     player: 1,
//!     branches: vec!["car2_right".into()],
//!     sweep: vec![
//!         SelectSweepPoint { alpha: 0.1, cost: -0.21, branch: 0 },
//!         SelectSweepPoint { alpha: 1.0, cost: -0.19, branch: 0 },
//!     ],
//!     paths: vec![SelectPath { branch: 0, points: vec![[0.17, -0.2202], [0.2, -0.2206]] }],
//!     selected: Some([0.2, -0.2206]),
//! };
//! let svg = figure.render_svg().unwrap();
//! assert!(svg.starts_with("<svg") && svg.contains("car2_right"));
//! ```

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::style::{linear_range, log_range, series_colour};
use super::{
    Figure, PlotError, check_alpha, check_finite, draw_alpha_mesh, draw_error, draw_legend,
};
use crate::racing::select::SelectReport;

/// The selected equilibrium's cross: dark red, not black (black is the
/// normalized solution's colour in every figure).
pub const SELECTED_COLOUR: RGBColor = RGBColor(140, 0, 40);

/// A certified equilibrium of the sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SelectSweepPoint {
    /// Car 2's weight.
    pub alpha: f64,
    /// The chosen car's cost there.
    pub cost: f64,
    /// Index of its branch in [`SelectFigure::branches`] (picks the colour).
    pub branch: usize,
}

/// The accepted iterates of the descent on one branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SelectPath {
    /// Index of the branch in [`SelectFigure::branches`].
    pub branch: usize,
    /// `[alpha, cost]` of every iterate, in order.
    pub points: Vec<[f64; 2]>,
}

/// The chosen car's cost against `alpha`: the sweep's certified equilibria
/// as dots coloured by branch, each branch's descent as a line with
/// triangles, and the selected `alpha` (the lowest over branches) as a large
/// cross.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SelectFigure {
    /// Caption.
    pub title: String,
    /// The chosen car, as an index (`1` is car 2).
    pub player: usize,
    /// The branches' labels.
    pub branches: Vec<String>,
    /// The sweep's certified equilibria.
    pub sweep: Vec<SelectSweepPoint>,
    /// The descents.
    pub paths: Vec<SelectPath>,
    /// `[alpha, cost]` of the selected equilibrium.
    pub selected: Option<[f64; 2]>,
}

/// The figure of a [`SelectReport`].
pub fn select_figure(report: &SelectReport) -> SelectFigure {
    let player = report.config.player;
    let mut branches: Vec<String> = report.sweep.iter().map(|p| p.branch.clone()).collect();
    branches.extend(report.branches.iter().map(|b| b.branch.clone()));
    let mut seen = Vec::new();
    branches.retain(|b| {
        let new = !seen.contains(b);
        seen.push(b.clone());
        new
    });
    let index = |label: &str| branches.iter().position(|b| b == label).unwrap_or(0);
    SelectFigure {
        title: format!(
            "{:?} track: car {} chooses alpha",
            report.config.track,
            player + 1
        ),
        player,
        sweep: report
            .sweep
            .iter()
            .map(|p| SelectSweepPoint {
                alpha: p.alpha,
                cost: p.cost[player],
                branch: index(&p.branch),
            })
            .collect(),
        paths: report
            .branches
            .iter()
            .map(|b| SelectPath {
                branch: index(&b.branch),
                points: b.path.iter().map(|i| [i.alpha, i.cost[player]]).collect(),
            })
            .collect(),
        selected: report.best().map(|b| [b.alpha, b.cost[player]]),
        branches,
    }
}

impl Figure for SelectFigure {
    fn render_svg(&self) -> Result<String, PlotError> {
        for (k, p) in self.sweep.iter().enumerate() {
            check_alpha(|| format!("sweep point {k}"), p.alpha)?;
            check_finite(|| format!("sweep point {k}"), &[p.cost])?;
        }
        for (k, path) in self.paths.iter().enumerate() {
            for (j, p) in path.points.iter().enumerate() {
                check_alpha(|| format!("path {k}, point {j}"), p[0])?;
                check_finite(|| format!("path {k}, point {j}"), &p[1..])?;
            }
        }
        if let Some(s) = &self.selected {
            check_alpha(|| "selected point".to_string(), s[0])?;
            check_finite(|| "selected point".to_string(), &s[1..])?;
        }
        let all = || {
            self.sweep
                .iter()
                .map(|p| [p.alpha, p.cost])
                .chain(self.paths.iter().flat_map(|p| p.points.iter().copied()))
                .chain(self.selected)
        };
        let x_range = log_range(all().map(|p| p[0]));
        let y_range = linear_range(all().map(|p| p[1]));
        let name = |b: usize| {
            self.branches
                .get(b)
                .cloned()
                .unwrap_or(format!("branch {b}"))
        };

        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (800, 500)).into_drawing_area();
            root.fill(&WHITE).map_err(draw_error)?;
            let mut chart = ChartBuilder::on(&root)
                .caption(&self.title, ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(x_range.log_scale(), y_range)
                .map_err(draw_error)?;
            draw_alpha_mesh(
                &mut chart,
                "alpha (car 2's weight; car 1's is 1)",
                &format!("J_{} at the equilibrium", self.player + 1),
            )?;
            let mut used: Vec<usize> = self.sweep.iter().map(|p| p.branch).collect();
            used.sort_unstable();
            used.dedup();
            for &branch in &used {
                let colour = series_colour(branch);
                chart
                    .draw_series(
                        self.sweep
                            .iter()
                            .filter(|p| p.branch == branch)
                            .map(|p| Circle::new((p.alpha, p.cost), 4, colour.mix(0.6).filled())),
                    )
                    .map_err(draw_error)?
                    .label(format!("sweep: {}", name(branch)))
                    .legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.mix(0.6).filled()));
            }
            for path in &self.paths {
                let colour = series_colour(path.branch);
                let points: Vec<(f64, f64)> = path.points.iter().map(|p| (p[0], p[1])).collect();
                chart
                    .draw_series(LineSeries::new(points.clone(), colour.stroke_width(2)))
                    .map_err(draw_error)?
                    .label(format!("descent: {}", name(path.branch)))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
                chart
                    .draw_series(
                        points
                            .into_iter()
                            .map(|p| TriangleMarker::new(p, 6, colour.filled())),
                    )
                    .map_err(draw_error)?;
            }
            if let Some([alpha, cost]) = self.selected {
                let style = SELECTED_COLOUR.stroke_width(3);
                chart
                    .draw_series(std::iter::once(Cross::new((alpha, cost), 10, style)))
                    .map_err(draw_error)?
                    .label(format!("selected: alpha = {alpha:.4}, J = {cost:.5}"))
                    .legend(move |(x, y)| Cross::new((x + 10, y), 6, style));
            }
            if !used.is_empty() || !self.paths.is_empty() || self.selected.is_some() {
                draw_legend(&mut chart)?;
            }
            root.present().map_err(draw_error)?;
        }
        Ok(svg)
    }
}
