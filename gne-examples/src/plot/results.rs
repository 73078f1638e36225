//! The figures of the domain modules' results: a race
//! ([`RaceRecord`]), a study ([`StudyResults`]), a study grid
//! ([`GridTable`]) and an `alpha` sweep ([`SweepReport`]). The domain
//! modules return data; these functions turn it into figure data.

use std::path::{Path, PathBuf};

use super::{
    CostFigure, CostPoint, Figure, HorizonProfile, MonteCarloFigure, MonteCarloPanel, PlotError,
    ProfileFigure, StartPoint, TrackOutline, TrajectoryFigure, TrajectoryLine, Verdict,
    WinRateFigure, WinRatePoint, WinRateSeries,
};
use crate::bicycle::index;
use crate::racing::game::DT;
use crate::racing::sweep::{Rejection, SweepPointReport, SweepReport};
use crate::sim::{CAR_1, CAR_2, RaceRecord};
use crate::study::{GridTable, StudyConfig, StudyResults};
use crate::track::Track;

/// The race drawn on its track: both cars' paths, coloured by the `alpha`
/// each car solved with (`alphas[i]` for car index `i`). A circuit is drawn
/// whole; an open track from 1 m before the rearmost start to 1 m past the
/// furthest finish.
pub fn race_trajectory_figure(
    record: &RaceRecord,
    track: &Track,
    alphas: [f64; 2],
    title: impl Into<String>,
) -> TrajectoryFigure {
    let outline = if track.is_closed() {
        TrackOutline::whole(track)
    } else {
        let s = record
            .states
            .iter()
            .flat_map(|j| [j[0][index::S], j[1][index::S]]);
        let (lo, hi) = s.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(s), hi.max(s))
        });
        let samples = (((hi - lo + 2.0) / 0.02).ceil() as usize).clamp(2, 20_000);
        TrackOutline::from_track(track, lo - 1.0, hi + 1.0, samples)
    };
    let [p0, p1] = record.paths();
    TrajectoryFigure {
        title: title.into(),
        outline,
        trajectories: vec![
            TrajectoryLine {
                alpha: alphas[0],
                car: CAR_1,
                points: p0,
            },
            TrajectoryLine {
                alpha: alphas[1],
                car: CAR_2,
                points: p1,
            },
        ],
    }
}

/// The paper's figure 4 from a study's races (run with `config`): one panel
/// per scenario, each race's ego start point green (win) or red (loss).
pub fn monte_carlo_figure(results: &StudyResults, config: &StudyConfig) -> MonteCarloFigure {
    let ego = config.race.ego;
    MonteCarloFigure {
        outline: TrackOutline::whole(&config.track),
        panels: config
            .scenarios
            .iter()
            .map(|sc| MonteCarloPanel {
                title: format!("{} (ego alpha = {})", sc.name, sc.ego_alpha),
                starts: results
                    .races
                    .iter()
                    .filter(|l| l.scenario == sc.name)
                    .map(|l| StartPoint {
                        position: [l.outcome.initial[ego][4], l.outcome.initial[ego][5]],
                        win: l.outcome.ego_wins,
                    })
                    .collect(),
            })
            .collect(),
    }
}

/// A study grid's win rate against `alpha`, one series per race length.
pub fn win_rate_figure(table: &GridTable) -> WinRateFigure {
    WinRateFigure {
        title: format!("ego win rate ({} races per point)", table.races),
        series: table
            .race_lengths
            .iter()
            .map(|&length| WinRateSeries {
                label: format!("{length} s race"),
                points: table
                    .cells
                    .iter()
                    .filter(|c| c.race_length == length)
                    .map(|c| WinRatePoint {
                        alpha: c.ego_alpha,
                        rate: c.win_rate,
                        ci95: c.ci95,
                    })
                    .collect(),
            })
            .collect(),
    }
}

/// About `count` of a sweep's equilibria spread over the `alpha` range
/// (every branch represented), for the trajectory and profile figures.
fn representatives(report: &SweepReport, count: usize) -> Vec<&SweepPointReport> {
    let all = report.equilibria();
    let mut alphas: Vec<f64> = all.iter().map(|p| p.alpha).collect();
    alphas.sort_by(f64::total_cmp);
    alphas.dedup();
    let step = (alphas.len() / count.max(1)).max(1);
    let mut picked: Vec<f64> = alphas.iter().step_by(step).copied().collect();
    if let Some(&last) = alphas.last()
        && !picked.contains(&last)
    {
        picked.push(last);
    }
    all.into_iter()
        .filter(|p| picked.contains(&p.alpha))
        .collect()
}

/// A sweep's planned paths of both cars on the track, one colour per
/// `alpha` (the paper's figures 2 and 3).
pub fn sweep_trajectory_figure(report: &SweepReport) -> TrajectoryFigure {
    let track = report.config.track.track();
    let reps = representatives(report, 6);
    let s_max = reps.iter().flat_map(|p| p.s_final).fold(1.0, f64::max);
    TrajectoryFigure {
        title: format!(
            "{:?} track: equilibria for several alpha",
            report.config.track
        ),
        outline: TrackOutline::from_track(&track, 0.0, s_max + 0.5, 200),
        trajectories: reps
            .iter()
            .flat_map(|p| {
                (0..2).map(move |car| TrajectoryLine {
                    alpha: p.alpha,
                    car,
                    points: p.trajectories.positions[car].clone(),
                })
            })
            .collect(),
    }
}

/// A sweep's costs of both cars against `alpha`, by branch: its certified
/// equilibria, the KKT points the certificate rejected (marked by the kind
/// of rejection), and the normalized solution.
pub fn sweep_cost_figure(report: &SweepReport) -> CostFigure {
    let branches = report.branches();
    let eq = report.equilibria();
    let point = |p: &SweepPointReport, verdict: Verdict| CostPoint {
        alpha: p.alpha,
        costs: p.cost,
        branch: branches.iter().position(|b| *b == p.branch).unwrap_or(0),
        verdict,
    };
    let mut points: Vec<CostPoint> = eq.iter().map(|p| point(p, Verdict::Certified)).collect();
    for p in report.points.iter().filter(|p| !p.certified) {
        let verdict = match p.rejection {
            Some(Rejection::LocalOnly) => Verdict::LocalOnly,
            Some(Rejection::NotLocal) => Verdict::NotLocal,
            None => continue,
        };
        let candidate = point(p, verdict);
        let known = points
            .iter()
            .any(|q| q.alpha == candidate.alpha && q.branch == candidate.branch);
        if !known && p.cost.iter().all(|c| c.is_finite()) {
            points.push(candidate);
        }
    }
    CostFigure {
        title: format!("{:?} track", report.config.track),
        points,
        normalized: eq
            .iter()
            .find(|p| (p.alpha - 1.0).abs() < 1e-12)
            .map(|p| p.cost),
    }
}

/// A sweep's speed and steering over the horizon for several `alpha`.
pub fn sweep_profile_figure(report: &SweepReport) -> ProfileFigure {
    ProfileFigure {
        title: format!("{:?} track", report.config.track),
        dt: DT,
        profiles: representatives(report, 6)
            .iter()
            .flat_map(|p| {
                (0..2).map(move |car| HorizonProfile {
                    alpha: p.alpha,
                    car,
                    speed: p.trajectories.speed[car].clone(),
                    steering: p.trajectories.steering[car].clone(),
                })
            })
            .collect(),
    }
}

/// Writes a sweep's three figures ([`sweep_trajectory_figure`],
/// [`sweep_cost_figure`], [`sweep_profile_figure`]) as `{stem}.svg`,
/// `{stem}-costs.svg` and `{stem}-profiles.svg` next to `path` (whose
/// extension is replaced), and returns those paths.
///
/// # Errors
/// [`PlotError`] if a figure cannot be drawn or written.
pub fn write_sweep_figures(report: &SweepReport, path: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let stem = path.with_extension("");
    let name = |suffix: &str| {
        let mut p = stem.clone().into_os_string();
        p.push(suffix);
        PathBuf::from(p)
    };
    let paths = [name(".svg"), name("-costs.svg"), name("-profiles.svg")];
    sweep_trajectory_figure(report).write_svg(&paths[0])?;
    sweep_cost_figure(report).write_svg(&paths[1])?;
    sweep_profile_figure(report).write_svg(&paths[2])?;
    Ok(paths.to_vec())
}
