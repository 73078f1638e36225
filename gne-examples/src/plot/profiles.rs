//! Speed and steering over the horizon for several `alpha`.

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::style::{AXIS_COLOUR, AlphaColours, alpha_label, linear_range, linear_tick_label};
use super::{Figure, PlotError, check_alpha, check_finite, draw_error, draw_legend};

/// One car's planned speed and steering at one `alpha`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HorizonProfile {
    /// The `alpha` of the game.
    pub alpha: f64,
    /// Car index, 0 or 1 (picks the column).
    pub car: usize,
    /// Speed at stages `0..=N` (drawn at `k * dt`).
    pub speed: Vec<f64>,
    /// Steering angle at stages `0..N`.
    pub steering: Vec<f64>,
}

/// A 2 x 2 grid: speed (top) and steering (bottom) of car 1 (left) and car 2
/// (right) against time over the horizon, one line per `alpha`, the
/// normalized solution in black.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ProfileFigure {
    /// Caption prefix of the panels.
    pub title: String,
    /// Stage length (s).
    pub dt: f64,
    /// The profiles.
    pub profiles: Vec<HorizonProfile>,
}

impl Figure for ProfileFigure {
    fn render_svg(&self) -> Result<String, PlotError> {
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(PlotError::InvalidData {
                what: "profile figure".into(),
                reason: format!("dt = {} must be finite and positive", self.dt),
            });
        }
        for (i, p) in self.profiles.iter().enumerate() {
            let what = || format!("profile {i}");
            check_alpha(what, p.alpha)?;
            check_finite(what, &p.speed)?;
            check_finite(what, &p.steering)?;
            if p.car > 1 {
                return Err(PlotError::InvalidData {
                    what: what(),
                    reason: format!("car index {} is not 0 or 1", p.car),
                });
            }
        }
        let colours = AlphaColours::new(self.profiles.iter().map(|p| p.alpha));
        let longest = self
            .profiles
            .iter()
            .map(|p| p.speed.len().max(p.steering.len()))
            .max()
            .unwrap_or(2)
            .max(2);
        let t_end = (longest - 1) as f64 * self.dt;

        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (1000, 700)).into_drawing_area();
            root.fill(&WHITE).map_err(draw_error)?;
            let panels = root.split_evenly((2, 2));
            type Pick = fn(&HorizonProfile) -> &[f64];
            let quantities: [(&str, &str, Pick); 2] = [
                ("speed", "v [m/s]", |p| &p.speed),
                ("steering", "delta [rad]", |p| &p.steering),
            ];
            for (row, (name, unit, pick)) in quantities.iter().enumerate() {
                let y_range = linear_range(self.profiles.iter().flat_map(|p| pick(p).to_vec()));
                for car in 0..2 {
                    let area = &panels[row * 2 + car];
                    let mut chart = ChartBuilder::on(area)
                        .caption(
                            format!("{}: {name} of car {}", self.title, car + 1),
                            ("sans-serif", 16),
                        )
                        .margin(8)
                        .x_label_area_size(35)
                        .y_label_area_size(50)
                        .build_cartesian_2d(0.0..t_end, y_range.clone())
                        .map_err(draw_error)?;
                    chart
                        .configure_mesh()
                        .axis_style(AXIS_COLOUR)
                        .x_label_formatter(&linear_tick_label)
                        .y_label_formatter(&linear_tick_label)
                        .x_desc("t [s]")
                        .y_desc(*unit)
                        .draw()
                        .map_err(draw_error)?;
                    let mut labelled = false;
                    for p in self.profiles.iter().filter(|p| p.car == car) {
                        let colour = colours.colour(p.alpha);
                        let values = pick(p);
                        chart
                            .draw_series(LineSeries::new(
                                values
                                    .iter()
                                    .enumerate()
                                    .map(|(k, v)| (k as f64 * self.dt, *v)),
                                colour.stroke_width(2),
                            ))
                            .map_err(draw_error)?
                            .label(alpha_label(p.alpha))
                            .legend(move |(x, y)| {
                                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                            });
                        labelled = true;
                    }
                    if labelled && row == 0 {
                        draw_legend(&mut chart)?;
                    }
                }
            }
            root.present().map_err(draw_error)?;
        }
        Ok(svg)
    }
}
