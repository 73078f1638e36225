//! A grid of studies: race lengths x ego `alpha`, every cell on the same
//! paired draws, answering "does the more aggressive car win more often,
//! and where?".

use std::fmt::Write;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::{
    ControllerFactory, PerCar, RunOptions, Scenario, StudyConfig, StudyError, paired_comparison,
    run_study,
};

/// The grid to run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct GridConfig {
    /// Everything but the race length and the scenarios.
    pub base: StudyConfig,
    /// Race lengths in seconds (whole numbers of periods).
    pub race_lengths: Vec<f64>,
    /// Ego `alpha` values, one scenario each.
    pub ego_alphas: Vec<f64>,
    /// The `alpha` each cell is compared with, race by race (McNemar), if
    /// it is one of `ego_alphas`.
    pub reference_alpha: f64,
}

impl GridConfig {
    /// The spec's grid on the paper's study: lengths 2, 4, 6 s and ego
    /// `alpha` 0.05, 0.2, 1, 5, compared with `alpha = 1`.
    pub fn paper(races: usize, seed: u64) -> Self {
        Self {
            base: StudyConfig::paper(races, seed),
            race_lengths: vec![2.0, 4.0, 6.0],
            ego_alphas: vec![0.05, 0.2, 1.0, 5.0],
            reference_alpha: 1.0,
        }
    }

    /// The study of one race length: one scenario per ego `alpha`.
    pub fn study(&self, race_length: f64) -> StudyConfig {
        let mut config = self.base.clone();
        config.race.duration = race_length;
        config.scenarios = self
            .ego_alphas
            .iter()
            .map(|&a| Scenario {
                name: scenario_name(a),
                ego_alpha: a,
                policy: Default::default(),
            })
            .collect();
        config
    }
}

fn scenario_name(alpha: f64) -> String {
    format!("alpha={alpha}")
}

/// One cell: one race length and one ego `alpha`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridCell {
    /// Race length (s).
    pub race_length: f64,
    /// Ego `alpha`.
    pub ego_alpha: f64,
    /// Races finished.
    pub races: usize,
    /// Races won.
    pub wins: usize,
    /// `wins / races`.
    pub win_rate: f64,
    /// Wilson 95% interval.
    pub ci95: [f64; 2],
    /// Races the ego ended ahead.
    pub ahead_at_end: usize,
    /// Races with a collision.
    pub collisions: usize,
    /// Races the ego left the track.
    pub off_track: usize,
    /// Races without a collision closer than the near-miss distance.
    #[serde(default)]
    pub near_misses: usize,
    /// Median of each race's smallest centre distance.
    #[serde(default)]
    pub min_distance_median: Option<f64>,
    /// Failed solves per car.
    pub solver_failures: PerCar<usize>,
    /// Relaxed fallbacks per car.
    pub fallbacks: PerCar<usize>,
    /// Exact McNemar p-value against the reference `alpha` at the same
    /// length (`None` for the reference itself, or without one).
    pub p_value_vs_reference: Option<f64>,
}

/// The grid's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridTable {
    /// Races per cell asked for.
    pub races: usize,
    /// Row order.
    pub race_lengths: Vec<f64>,
    /// Column order.
    pub ego_alphas: Vec<f64>,
    /// What the p-values compare with.
    pub reference_alpha: f64,
    /// Row-major cells.
    pub cells: Vec<GridCell>,
    /// Wall-clock seconds.
    pub wall_s: f64,
}

impl GridTable {
    fn cell(&self, length: f64, alpha: f64) -> Option<&GridCell> {
        self.cells
            .iter()
            .find(|c| c.race_length == length && c.ego_alpha == alpha)
    }

    /// Three markdown tables: win rate with its 95% interval, the paired
    /// p-value against the reference `alpha`, and collisions, near misses
    /// and failed solves.
    pub fn markdown(&self) -> String {
        let mut out = String::new();
        self.table(
            &mut out,
            &format!(
                "Ego win rate [95% Wilson interval], {} races per cell",
                self.races
            ),
            |c| {
                Some(format!(
                    "{:.1}% [{:.1}, {:.1}]",
                    100.0 * c.win_rate,
                    100.0 * c.ci95[0],
                    100.0 * c.ci95[1]
                ))
            },
        );
        self.table(
            &mut out,
            &format!(
                "Exact McNemar p-value against ego alpha = {}",
                self.reference_alpha
            ),
            |c| c.p_value_vs_reference.map(|p| format!("{p:.3}")),
        );
        self.table(
            &mut out,
            "Collisions / near misses (no collision, closer than the near-miss distance) / failed solves (both cars)",
            |c| {
                Some(format!(
                    "{} / {} / {}",
                    c.collisions,
                    c.near_misses,
                    c.solver_failures.ego + c.solver_failures.opponent
                ))
            },
        );
        out
    }

    /// One table: a row per race length, a column per ego `alpha`.
    fn table(&self, out: &mut String, title: &str, text: impl Fn(&GridCell) -> Option<String>) {
        if !out.is_empty() {
            out.push('\n');
        }
        let _ = writeln!(out, "{title}\n");
        out.push_str("| race length |");
        for a in &self.ego_alphas {
            let _ = write!(out, " alpha = {a} |");
        }
        out.push_str("\n|---|");
        out.push_str(&"---|".repeat(self.ego_alphas.len()));
        out.push('\n');
        for &length in &self.race_lengths {
            let _ = write!(out, "| {length} s |");
            for &alpha in &self.ego_alphas {
                let cell = self.cell(length, alpha).and_then(&text);
                let _ = write!(out, " {} |", cell.as_deref().unwrap_or("-"));
            }
            out.push('\n');
        }
    }
}

/// Runs the grid: one study per race length (kept in a subdirectory
/// `length-<L>s` of the output directory, so each resumes on its own), all
/// on the same draws.
pub fn run_grid(
    grid: &GridConfig,
    factory: &dyn ControllerFactory,
    options: &RunOptions,
) -> Result<GridTable, StudyError> {
    if grid.race_lengths.is_empty() || grid.ego_alphas.is_empty() {
        return Err(StudyError::Config(
            "a grid needs at least one race length and one ego alpha".into(),
        ));
    }
    let started = Instant::now();
    let mut cells = Vec::new();
    for &length in &grid.race_lengths {
        let config = grid.study(length);
        let mut opts = options.clone();
        opts.output_dir = options
            .output_dir
            .as_ref()
            .map(|d| d.join(format!("length-{length}s")));
        let results = run_study(&config, factory, &opts)?;
        let reference = grid
            .ego_alphas
            .contains(&grid.reference_alpha)
            .then(|| scenario_name(grid.reference_alpha));
        for s in &results.summary.scenarios {
            let p_value_vs_reference = reference
                .as_ref()
                .filter(|r| **r != s.name)
                .map(|r| paired_comparison(&results.races, r, &s.name, config.races).p_value);
            cells.push(GridCell {
                race_length: length,
                ego_alpha: s.ego_alpha,
                races: s.races,
                wins: s.wins,
                win_rate: s.win_rate,
                ci95: s.ci95,
                ahead_at_end: s.ahead_at_end,
                collisions: s.collisions,
                off_track: s.off_track,
                near_misses: s.near_misses,
                min_distance_median: s.min_distance_median,
                solver_failures: s.solver_failures,
                fallbacks: s.fallbacks,
                p_value_vs_reference,
            });
        }
    }
    Ok(GridTable {
        races: grid.base.races,
        race_lengths: grid.race_lengths.clone(),
        ego_alphas: grid.ego_alphas.clone(),
        reference_alpha: grid.reference_alpha,
        cells,
        wall_s: started.elapsed().as_secs_f64(),
    })
}
