//! Both cars' costs against `alpha` (log axis), coloured by solution branch,
//! with the normalized solution marked and KKT points that the certificate
//! rejected drawn apart (hollow: a local equilibrium another manoeuvre
//! beats; a cross: not even a local one).

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::style::{NORMALIZED_COLOUR, linear_range, log_range, series_colour};
use super::{
    Figure, PlotError, check_alpha, check_finite, draw_alpha_mesh, draw_error, draw_legend,
};

/// The costs of one equilibrium.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CostPoint {
    /// The `alpha` it was computed at.
    pub alpha: f64,
    /// `[J_1, J_2]`.
    pub costs: [f64; 2],
    /// Which family of solutions it belongs to (picks the colour).
    pub branch: usize,
    /// What the certificate said of it.
    #[serde(default)]
    pub verdict: Verdict,
}

/// What the certificate said of a KKT point.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// A certified equilibrium (filled circle).
    #[default]
    Certified,
    /// Rejected, with improvements found only from other starts: a local
    /// equilibrium beaten by another manoeuvre (hollow circle).
    LocalOnly,
    /// Rejected, a car improves by descending from the point itself: not a
    /// local equilibrium (cross).
    NotLocal,
}

/// Two panels, car 1's and car 2's cost against `alpha`; a point per
/// KKT point coloured by branch and marked by its [`Verdict`], and the
/// normalized solution (`alpha = 1`) as a black cross.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CostFigure {
    /// Caption prefix of both panels.
    pub title: String,
    /// The equilibria.
    pub points: Vec<CostPoint>,
    /// `[J_1, J_2]` of the normalized solution, if known.
    pub normalized: Option<[f64; 2]>,
}

impl Figure for CostFigure {
    fn render_svg(&self) -> Result<String, PlotError> {
        for (k, p) in self.points.iter().enumerate() {
            check_alpha(|| format!("cost point {k}"), p.alpha)?;
            check_finite(|| format!("cost point {k}"), &p.costs)?;
        }
        if let Some(n) = &self.normalized {
            check_finite(|| "normalized costs".to_string(), n)?;
        }
        let mut branches: Vec<usize> = self.points.iter().map(|p| p.branch).collect();
        branches.sort_unstable();
        branches.dedup();
        let x_range = log_range(
            self.points
                .iter()
                .map(|p| p.alpha)
                .chain(self.normalized.map(|_| 1.0)),
        );

        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (1000, 450)).into_drawing_area();
            root.fill(&WHITE).map_err(draw_error)?;
            let panels = root.split_evenly((1, 2));
            for (car, area) in panels.iter().enumerate() {
                let y_range = linear_range(
                    self.points
                        .iter()
                        .map(|p| p.costs[car])
                        .chain(self.normalized.map(|n| n[car])),
                );
                let mut chart = ChartBuilder::on(area)
                    .caption(
                        format!("{}: cost of car {}", self.title, car + 1),
                        ("sans-serif", 18),
                    )
                    .margin(10)
                    .x_label_area_size(40)
                    .y_label_area_size(55)
                    .build_cartesian_2d(x_range.clone().log_scale(), y_range)
                    .map_err(draw_error)?;
                draw_alpha_mesh(&mut chart, "alpha", &format!("J_{}", car + 1))?;
                for &branch in &branches {
                    let colour = series_colour(branch);
                    let of = |verdict: Verdict| {
                        self.points
                            .iter()
                            .filter(move |p| p.branch == branch && p.verdict == verdict)
                            .map(move |p| (p.alpha, p.costs[car]))
                    };
                    chart
                        .draw_series(
                            of(Verdict::Certified).map(|xy| Circle::new(xy, 4, colour.filled())),
                        )
                        .map_err(draw_error)?
                        .label(format!("branch {branch}"))
                        .legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.filled()));
                    chart
                        .draw_series(
                            of(Verdict::LocalOnly)
                                .map(|xy| Circle::new(xy, 4, colour.stroke_width(2))),
                        )
                        .map_err(draw_error)?;
                    chart
                        .draw_series(
                            of(Verdict::NotLocal)
                                .map(|xy| Cross::new(xy, 4, colour.stroke_width(2))),
                        )
                        .map_err(draw_error)?;
                }
                // Legend samples of the rejection markers, in grey, if any.
                let grey = RGBColor(110, 110, 110);
                if self.points.iter().any(|p| p.verdict == Verdict::LocalOnly) {
                    chart
                        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                        .map_err(draw_error)?
                        .label("rejected: local only (another start improves)")
                        .legend(move |(x, y)| Circle::new((x + 10, y), 4, grey.stroke_width(2)));
                }
                if self.points.iter().any(|p| p.verdict == Verdict::NotLocal) {
                    chart
                        .draw_series(std::iter::empty::<Cross<(f64, f64), i32>>())
                        .map_err(draw_error)?
                        .label("rejected: not a local equilibrium")
                        .legend(move |(x, y)| Cross::new((x + 10, y), 4, grey.stroke_width(2)));
                }
                if let Some(n) = self.normalized {
                    chart
                        .draw_series(std::iter::once(Cross::new(
                            (1.0, n[car]),
                            8,
                            NORMALIZED_COLOUR.stroke_width(3),
                        )))
                        .map_err(draw_error)?
                        .label("normalized (alpha = 1)")
                        .legend(|(x, y)| {
                            Cross::new((x + 10, y), 5, NORMALIZED_COLOUR.stroke_width(2))
                        });
                }
                if !branches.is_empty() || self.normalized.is_some() {
                    draw_legend(&mut chart)?;
                }
            }
            root.present().map_err(draw_error)?;
        }
        Ok(svg)
    }
}
