//! The study's numbers: per-scenario win rates with Wilson intervals, the
//! paired McNemar comparison of the first two scenarios, solve times.

use serde::{Deserialize, Serialize};

use super::{RaceLine, StudyConfig, StudyError};
use crate::stats::{
    Z_95, mcnemar_exact_p, median, percentile_of_sorted, sorted_finite, wilson_interval,
};

/// A count for each role.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PerCar<T> {
    /// The opponent's.
    pub opponent: T,
    /// The ego's.
    pub ego: T,
}

/// One scenario's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioSummary {
    /// Scenario name.
    pub name: String,
    /// The ego's `alpha`.
    pub ego_alpha: f64,
    /// Races finished.
    pub races: usize,
    /// Races the ego won (ahead, no collision, stayed on the track).
    pub wins: usize,
    /// `wins / races` (0 without races).
    pub win_rate: f64,
    /// Wilson 95% interval of the win rate.
    pub ci95: [f64; 2],
    /// Races the ego ended ahead (whether or not it won).
    pub ahead_at_end: usize,
    /// Races with a collision.
    pub collisions: usize,
    /// Races in which the ego left the track.
    pub off_track: usize,
    /// Races in which the opponent left the track.
    pub opponent_off_track: usize,
    /// Failed solves, per car.
    pub solver_failures: PerCar<usize>,
    /// Solves that fell back to the relaxed game, per car.
    pub fallbacks: PerCar<usize>,
    /// Controller calls (both cars, every period).
    pub solves: usize,
    /// Smallest centre distance over all races (`None` without races).
    pub min_distance: Option<f64>,
    /// Races without a collision whose cars came closer than
    /// [`RaceConfig::near_miss_distance`](crate::sim::RaceConfig::near_miss_distance).
    #[serde(default)]
    pub near_misses: usize,
    /// Median over the races of each race's smallest centre distance.
    #[serde(default)]
    pub min_distance_median: Option<f64>,
    /// Median solve time in ms (both cars).
    pub solve_ms_median: Option<f64>,
    /// 95th percentile of the solve time in ms (both cars).
    pub solve_ms_p95: Option<f64>,
    /// How well an adaptive ego estimated the opponent's `alpha` (`None`
    /// for an ego that does not estimate).
    #[serde(default)]
    pub estimation: Option<EstimationSummary>,
}

/// The error of an adaptive ego's final estimate of the opponent's `alpha`,
/// over a scenario's races: `|ln(estimate / true)|`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EstimationSummary {
    /// Races with an estimate.
    pub races: usize,
    /// Median of `|ln(estimate / true)|`.
    pub median_abs_log_error: f64,
    /// Races whose estimate is within a factor 2 of the truth.
    pub within_factor_2: usize,
    /// The same for the ego's starting `alpha` (what it knew before the race).
    pub prior_median_abs_log_error: f64,
    /// Races whose starting `alpha` was within a factor 2.
    pub prior_within_factor_2: usize,
    /// Races whose estimate moved from the start (the opponent's moves
    /// depended on its `alpha`: the shared constraint bound at some time).
    pub moved: usize,
    /// Median `|ln(estimate / true)|` over those races.
    pub moved_median_abs_log_error: Option<f64>,
}

/// The first two scenarios race by race: how often each won where the
/// other did not, and the exact McNemar p-value of the difference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairedComparison {
    /// Name of scenario A (the first).
    pub a: String,
    /// Name of scenario B (the second).
    pub b: String,
    /// Races finished in both.
    pub races: usize,
    /// Won in both.
    pub both: usize,
    /// Won in A only.
    pub only_a: usize,
    /// Won in B only.
    pub only_b: usize,
    /// Won in neither.
    pub neither: usize,
    /// Exact two-sided McNemar p-value.
    pub p_value: f64,
}

/// The study's summary, ready for `--json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudySummary {
    /// Races per scenario asked for.
    pub races: usize,
    /// One entry per scenario, in the configuration's order.
    pub scenarios: Vec<ScenarioSummary>,
    /// First two scenarios compared (`None` with a single scenario).
    pub paired: Option<PairedComparison>,
    /// Every later scenario compared with the first.
    #[serde(default)]
    pub versus_first: Vec<PairedComparison>,
    /// Median solve time in ms over every controller call (a solve that
    /// two cars share counts for each, as if each had solved it).
    pub solve_ms_median: Option<f64>,
    /// 95th percentile of the solve time in ms.
    pub solve_ms_p95: Option<f64>,
    /// Wall-clock seconds of this run (0 for a summary of stored races).
    pub wall_s: f64,
}

/// Wins of race `index` in `scenario`, for races with `index < races`.
fn wins_by_race(lines: &[RaceLine], scenario: &str, races: usize) -> Vec<Option<bool>> {
    let mut wins = vec![None; races];
    for line in lines {
        if line.scenario == scenario && line.index < races {
            wins[line.index] = Some(line.outcome.ego_wins);
        }
    }
    wins
}

/// Paired comparison of scenarios `a` and `b` over the races done in both.
pub fn paired_comparison(lines: &[RaceLine], a: &str, b: &str, races: usize) -> PairedComparison {
    let (wa, wb) = (wins_by_race(lines, a, races), wins_by_race(lines, b, races));
    let mut c = PairedComparison {
        a: a.to_string(),
        b: b.to_string(),
        races: 0,
        both: 0,
        only_a: 0,
        only_b: 0,
        neither: 0,
        p_value: 1.0,
    };
    for (x, y) in wa.iter().zip(&wb) {
        let (Some(x), Some(y)) = (x, y) else { continue };
        c.races += 1;
        match (x, y) {
            (true, true) => c.both += 1,
            (true, false) => c.only_a += 1,
            (false, true) => c.only_b += 1,
            (false, false) => c.neither += 1,
        }
    }
    c.p_value = mcnemar_exact_p(c.only_a as u64, c.only_b as u64);
    c
}

/// Median and 95th percentile of solve times given in seconds, in ms.
fn solve_ms(seconds: impl Iterator<Item = f64>) -> Result<(Option<f64>, Option<f64>), StudyError> {
    let ms: Vec<f64> = seconds.map(|s| s * 1e3).collect();
    if ms.is_empty() {
        return Ok((None, None));
    }
    let sorted = sorted_finite(&ms).map_err(StudyError::Stats)?;
    let at = |level| percentile_of_sorted(&sorted, level).map_err(StudyError::Stats);
    Ok((Some(at(50.0)?), Some(at(95.0)?)))
}

/// One scenario's summary from the study's lines (those with index below
/// `config.races`; one line per scenario and race, as [`super::unique_lines`]
/// leaves them).
pub fn scenario_summary(
    config: &StudyConfig,
    lines: &[RaceLine],
    scenario: usize,
) -> Result<ScenarioSummary, StudyError> {
    let sc = &config.scenarios[scenario];
    let (ego, opponent) = (config.race.ego, config.race.opponent());
    let mine: Vec<&RaceLine> = lines
        .iter()
        .filter(|l| l.scenario == sc.name && l.index < config.races)
        .collect();
    let count = |f: &dyn Fn(&RaceLine) -> bool| mine.iter().filter(|l| f(l)).count();
    let sum = |f: &dyn Fn(&RaceLine) -> usize| mine.iter().map(|l| f(l)).sum::<usize>();
    let races = mine.len();
    let wins = count(&|l| l.outcome.ego_wins);
    let (solve_median, solve_p95) = solve_ms(
        mine.iter()
            .flat_map(|l| l.outcome.solve_times_s.iter().flatten().copied()),
    )?;
    Ok(ScenarioSummary {
        name: sc.name.clone(),
        ego_alpha: sc.ego_alpha,
        races,
        wins,
        win_rate: if races == 0 {
            0.0
        } else {
            wins as f64 / races as f64
        },
        ci95: wilson_interval(wins as u64, races as u64, Z_95).map_err(StudyError::Stats)?,
        ahead_at_end: count(&|l| l.outcome.ego_ahead_at_end),
        collisions: count(&|l| l.outcome.collided()),
        off_track: count(&|l| l.outcome.off_track(ego)),
        opponent_off_track: count(&|l| l.outcome.off_track(opponent)),
        solver_failures: PerCar {
            opponent: sum(&|l| l.outcome.failures[opponent]),
            ego: sum(&|l| l.outcome.failures[ego]),
        },
        fallbacks: PerCar {
            opponent: sum(&|l| l.outcome.fallbacks[opponent]),
            ego: sum(&|l| l.outcome.fallbacks[ego]),
        },
        solves: sum(&|l| 2 * l.outcome.solve_times_s.len()),
        min_distance: mine.iter().map(|l| l.outcome.min_distance).reduce(f64::min),
        near_misses: count(&|l| l.outcome.near_miss(config.race.near_miss_distance)),
        min_distance_median: {
            // A race of no periods has no distance (infinite).
            let distances: Vec<f64> = mine
                .iter()
                .map(|l| l.outcome.min_distance)
                .filter(|d| d.is_finite())
                .collect();
            if distances.is_empty() {
                None
            } else {
                Some(median(&distances).map_err(StudyError::Stats)?)
            }
        },
        solve_ms_median: solve_median,
        solve_ms_p95: solve_p95,
        estimation: estimation(&mine, ego)?,
    })
}

/// The estimation errors of the lines whose ego estimated the opponent's `alpha`.
fn estimation(lines: &[&RaceLine], ego: usize) -> Result<Option<EstimationSummary>, StudyError> {
    /// One race: `|ln(estimate / true)|`, the same for the start, and
    /// whether the estimate moved from the start.
    struct Race {
        error: f64,
        prior: f64,
        moved: bool,
    }
    let pairs: Vec<Race> = lines
        .iter()
        .filter_map(|l| {
            let estimate = l.outcome.opponent_alpha_estimate[ego]?;
            Some(Race {
                error: (estimate / l.opponent_alpha).ln().abs(),
                prior: (l.ego_alpha / l.opponent_alpha).ln().abs(),
                moved: (estimate / l.ego_alpha).ln().abs() > 1e-6,
            })
        })
        .collect();
    if pairs.is_empty() {
        return Ok(None);
    }
    let median_of = |pick: &dyn Fn(&Race) -> Option<f64>| {
        let values: Vec<f64> = pairs.iter().filter_map(pick).collect();
        median(&values).map_err(StudyError::Stats)
    };
    let within = |v: &dyn Fn(&Race) -> f64| {
        pairs
            .iter()
            .filter(|p| v(p) <= std::f64::consts::LN_2)
            .count()
    };
    let moved = pairs.iter().filter(|p| p.moved).count();
    Ok(Some(EstimationSummary {
        races: pairs.len(),
        median_abs_log_error: median_of(&|p| Some(p.error))?,
        within_factor_2: within(&|p| p.error),
        prior_median_abs_log_error: median_of(&|p| Some(p.prior))?,
        prior_within_factor_2: within(&|p| p.prior),
        moved,
        moved_median_abs_log_error: if moved > 0 {
            Some(median_of(&|p| p.moved.then_some(p.error))?)
        } else {
            None
        },
    }))
}

/// The summary of a study's lines (one per scenario and race, as
/// [`super::unique_lines`] leaves them).
pub fn summarize(
    config: &StudyConfig,
    lines: &[RaceLine],
    wall_s: f64,
) -> Result<StudySummary, StudyError> {
    let scenarios = (0..config.scenarios.len())
        .map(|i| scenario_summary(config, lines, i))
        .collect::<Result<Vec<_>, _>>()?;
    let paired = match config.scenarios.as_slice() {
        [a, b, ..] => Some(paired_comparison(lines, &a.name, &b.name, config.races)),
        _ => None,
    };
    let names: Vec<&str> = config.scenarios.iter().map(|s| s.name.as_str()).collect();
    let (median, p95) = solve_ms(
        lines
            .iter()
            .filter(|l| l.index < config.races && names.contains(&l.scenario.as_str()))
            .flat_map(|l| l.outcome.solve_times_s.iter().flatten().copied()),
    )?;
    let versus_first = config
        .scenarios
        .iter()
        .skip(1)
        .map(|b| paired_comparison(lines, &config.scenarios[0].name, &b.name, config.races))
        .collect();
    Ok(StudySummary {
        races: config.races,
        scenarios,
        paired,
        versus_first,
        solve_ms_median: median,
        solve_ms_p95: p95,
        wall_s,
    })
}
