//! Any game's players drawn as paths in the plane: one colour per player,
//! from the game's typed profile and a mapping to positions the caller
//! gives (a game knows its variables, not which of them are positions).

use gne_core::game::{GameSolution, TypedGame};
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::style::{Bounds, series_colour};
use super::track_figures::{panel_size, reasonable_aspect, track_panel};
use super::{Figure, PlotError, TrackOutline, check_finite, draw_error, draw_legend};

/// One player's path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlayerPath {
    /// The player's name (the legend entry).
    pub player: String,
    /// Positions `[X, Y]` in time order (a circle marks the first, a
    /// triangle the last).
    pub points: Vec<[f64; 2]>,
}

/// Every player's path, one colour per player, over an optional track.
///
/// ```
/// use gne_core::game::{GameSolver, SharedWeights, Start};
/// use gne_examples::games::three_cars::ThreeCars;
/// use gne_examples::plot::{Figure, PathsFigure};
///
/// let mut solver = GameSolver::new(ThreeCars::default());
/// let weights = SharedWeights::normalized(solver.structure()?);
/// let eq = solver.solve(&weights, Start::Cold)?;
/// // Car 1 drives in lane 0, cars 2 and 3 in lane 1: from x0 to x.
/// let g = solver.game();
/// let figure = PathsFigure::from_solution("three cars", g, &eq, |p| {
///     vec![
///         vec![[g.x0[0], 0.0], [p.car1.x, 0.0]],
///         vec![[g.x0[1], 1.0], [p.car2.x, 1.0]],
///         vec![[g.x0[2], 1.0], [p.car3.x, 1.0]],
///     ]
/// })
/// .unwrap();
/// assert_eq!(figure.paths[2].player, "car3");
/// let svg = figure.render_svg().unwrap();
/// assert!(svg.contains("car1") && svg.contains("car3"));
/// # Ok::<(), gne_core::game::GameError>(())
/// ```
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PathsFigure {
    /// Caption.
    pub title: String,
    /// A track under the paths (empty: none).
    pub outline: TrackOutline,
    /// The paths, in player order.
    pub paths: Vec<PlayerPath>,
}

impl PathsFigure {
    /// The paths of `solution`, a solution of `game`: `positions` maps the
    /// game's typed profile to one path per player, in player order.
    ///
    /// # Errors
    /// [`PlotError::InvalidData`] if the solution does not belong to the
    /// game or `positions` gives another number of paths than players.
    pub fn from_solution<G: TypedGame>(
        title: impl Into<String>,
        game: &G,
        solution: &GameSolution,
        positions: impl Fn(&G::Profile) -> Vec<Vec<[f64; 2]>>,
    ) -> Result<Self, PlotError> {
        let invalid = |reason: String| PlotError::InvalidData {
            what: "paths of a solution".into(),
            reason,
        };
        let profile = solution.profile(game).map_err(|e| invalid(e.to_string()))?;
        let paths = positions(&profile);
        if paths.len() != solution.players.len() {
            return Err(invalid(format!(
                "{} paths for {} players: give one path per player",
                paths.len(),
                solution.players.len()
            )));
        }
        Ok(Self {
            title: title.into(),
            outline: TrackOutline::default(),
            paths: solution
                .players
                .iter()
                .zip(paths)
                .map(|(p, points)| PlayerPath {
                    player: p.name.clone(),
                    points,
                })
                .collect(),
        })
    }
}

impl Figure for PathsFigure {
    fn render_svg(&self) -> Result<String, PlotError> {
        self.outline.check()?;
        let mut bounds = Bounds::empty();
        for (line, _) in self.outline.lines() {
            bounds.include_all(line);
        }
        for (i, path) in self.paths.iter().enumerate() {
            for (k, p) in path.points.iter().enumerate() {
                check_finite(|| format!("path of {} ({i}), point {k}", path.player), p)?;
            }
            bounds.include_all(&path.points);
        }
        if self.paths.iter().all(|p| p.points.is_empty())
            && self.outline.lines().iter().all(|(l, _)| l.is_empty())
        {
            return Err(PlotError::InvalidData {
                what: "paths figure".into(),
                reason: "there is nothing to draw: give at least one point".into(),
            });
        }
        let bounds = reasonable_aspect(bounds.padded(0.08));
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, panel_size(&bounds)).into_drawing_area();
            root.fill(&WHITE).map_err(draw_error)?;
            let mut chart = track_panel(&root, &bounds, &self.title, &self.outline)?;
            for (i, path) in self.paths.iter().enumerate() {
                let colour = series_colour(i);
                let points = path.points.iter().map(|p| (p[0], p[1]));
                chart
                    .draw_series(LineSeries::new(points, colour.stroke_width(2)))
                    .map_err(draw_error)?
                    .label(path.player.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
                if let (Some(first), Some(last)) = (path.points.first(), path.points.last()) {
                    chart
                        .draw_series(std::iter::once(Circle::new(
                            (first[0], first[1]),
                            4,
                            colour.filled(),
                        )))
                        .map_err(draw_error)?;
                    chart
                        .draw_series(std::iter::once(TriangleMarker::new(
                            (last[0], last[1]),
                            6,
                            colour.filled(),
                        )))
                        .map_err(draw_error)?;
                }
            }
            if !self.paths.is_empty() {
                draw_legend(&mut chart)?;
            }
            root.present().map_err(draw_error)?;
        }
        Ok(svg)
    }
}
