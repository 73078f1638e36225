//! The closed-loop Monte Carlo study (paper table I): many races from
//! random initial conditions, each scenario (ego `alpha`) on the same
//! draws, run in parallel, resumable, summarised with intervals and a
//! paired test; and a grid of such studies over race lengths and ego
//! `alpha`.
//!
//! Controllers are made per race by a caller-supplied
//! [`ControllerFactory`]: the game-solving controller plugs in there, and so
//! does any baseline.
//!
//! ```
//! use gne_examples::sim::LaneKeeping;
//! use gne_examples::study::{controller_factory, run_study, RunOptions, StudyConfig};
//!
//! let mut config = StudyConfig::paper(4, 7);
//! config.race.duration = 0.5;
//! // Lane keepers that ignore alpha: each car holds its starting lane.
//! let factory = controller_factory(|request| {
//!     let car = request.car;
//!     let lane = request.initial[car][3];
//!     Ok(Box::new(LaneKeeping::new(&request.config.track, lane, 1.0).for_car(car)))
//! });
//! let results = run_study(&config, &factory, &RunOptions::default()).unwrap();
//! assert_eq!(results.summary.scenarios.len(), 2);
//! assert_eq!(results.summary.scenarios[0].races, 4);
//! // Same draws and alpha-blind drivers: both scenarios win the same races.
//! let paired = results.summary.paired.unwrap();
//! assert_eq!(paired.only_a + paired.only_b, 0);
//! ```

mod config;
mod draw;
mod grid;
mod scenario;
mod scratch;
mod shard;
mod store;
mod summary;

use std::collections::HashSet;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use thiserror::Error;

use crate::sim::{CarController, ControllerError, JointState, RaceRecord, SimError, run_race};
use crate::stats::StatsError;

pub use config::{EgoPolicy, InitialRanges, Scenario, StudyConfig};
pub use draw::{draw_initial, draw_opponent_alpha};
pub use grid::{GridCell, GridConfig, GridTable, run_grid};
pub use scenario::{RaceScenario, TrackName};
pub use scratch::RaceScratch;
pub use shard::{Merged, Shard, StoredStudy, merge, read_study, summarize_dir};
pub use store::{MANIFEST_FILE, RACES_FILE, RaceLine, read_races};
pub use summary::{
    EstimationSummary, PairedComparison, PerCar, ScenarioSummary, StudySummary, paired_comparison,
    scenario_summary, summarize,
};

use store::Store;

/// Why a study could not run or be summarised.
#[derive(Debug, Error)]
pub enum StudyError {
    /// The study configuration is invalid.
    #[error("invalid study configuration: {0}")]
    Config(String),
    /// A race failed.
    #[error("race {race} of scenario {scenario}: {source}")]
    Race {
        /// Scenario name.
        scenario: String,
        /// Race index.
        race: usize,
        /// What went wrong.
        source: SimError,
    },
    /// The factory could not make a controller.
    #[error("cannot make the controller of car {} for race {race} of scenario {scenario}: {source}", car + 1)]
    Factory {
        /// Scenario name.
        scenario: String,
        /// Race index.
        race: usize,
        /// Car index.
        car: usize,
        /// What the factory reported.
        source: ControllerError,
    },
    /// Reading or writing the output directory failed.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A stored line does not parse (and is not a cut-short last line).
    #[error("{path}, line {line}: not a valid record ({source}); move the file away to start over")]
    Corrupt {
        /// The file.
        path: String,
        /// 1-based line number.
        line: usize,
        /// The parse error.
        source: serde_json::Error,
    },
    /// The output directory holds a different study.
    #[error(
        "{dir} holds a study with a different configuration (only the race count may change between runs); use another output directory"
    )]
    DifferentStudy {
        /// The directory.
        dir: String,
    },
    /// A record could not be encoded.
    #[error("cannot encode a record as JSON: {0}")]
    Encode(serde_json::Error),
    /// A statistic could not be computed (e.g. a non-finite solve time).
    #[error("summary statistics: {0}")]
    Stats(StatsError),
    /// Shard directories that cannot be merged.
    #[error("cannot merge: {0}")]
    Merge(String),
    /// The worker threads could not be started.
    #[error("cannot start {jobs} worker threads: {reason}")]
    ThreadPool {
        /// Threads asked for.
        jobs: usize,
        /// Why not.
        reason: String,
    },
}

/// What a factory is asked for: the controller of one car in one race.
#[derive(Debug, Clone, Copy)]
pub struct ControllerRequest<'a> {
    /// Car index (0 = car 1, 1 = car 2).
    pub car: usize,
    /// The `alpha` this car solves its game with (the opponent's fixed one,
    /// or the ego's scenario value).
    pub alpha: f64,
    /// The study (track, race, both speed limits, ...).
    pub config: &'a StudyConfig,
    /// The scenario being run.
    pub scenario: &'a Scenario,
    /// Race index.
    pub race: usize,
    /// The race's initial joint state.
    pub initial: JointState,
    /// What the controllers of this race's scenarios share.
    pub scratch: &'a RaceScratch,
}

/// Makes a fresh controller per car and race. Shared by the worker
/// threads, hence `Sync`; the controllers themselves live on one thread and
/// may borrow from the request's configuration (e.g. the track).
pub trait ControllerFactory: Sync {
    /// The controller for `request.car` in race `request.race`.
    fn make<'a>(
        &self,
        request: &ControllerRequest<'a>,
    ) -> Result<Box<dyn CarController + 'a>, ControllerError>;

    /// Both cars' controllers for one race (`requests[car]`), which
    /// [`run_one`] asks for. The default makes each with
    /// [`make`](Self::make); a factory may instead return two controllers
    /// that share work, as long as each plays what it would play alone: the
    /// same inputs, or (where a car's game has several solutions to its
    /// solver's tolerance) another solution of that car's own game, checked
    /// as such. `Err((car, error))` names the car whose controller failed.
    fn make_pair<'a>(
        &self,
        requests: [&ControllerRequest<'a>; 2],
    ) -> Result<[Box<dyn CarController + 'a>; 2], (usize, ControllerError)> {
        make_each(self, requests)
    }
}

/// Each of `requests`' controllers made on its own (the default
/// [`ControllerFactory::make_pair`]).
///
/// # Errors
/// The first car whose controller `factory` cannot make, with its error.
pub fn make_each<'a, F: ControllerFactory + ?Sized>(
    factory: &F,
    requests: [&ControllerRequest<'a>; 2],
) -> Result<[Box<dyn CarController + 'a>; 2], (usize, ControllerError)> {
    Ok([
        factory.make(requests[0]).map_err(|e| (0, e))?,
        factory.make(requests[1]).map_err(|e| (1, e))?,
    ])
}

impl<F> ControllerFactory for F
where
    F: for<'a> Fn(&ControllerRequest<'a>) -> Result<Box<dyn CarController + 'a>, ControllerError>
        + Sync,
{
    fn make<'a>(
        &self,
        request: &ControllerRequest<'a>,
    ) -> Result<Box<dyn CarController + 'a>, ControllerError> {
        self(request)
    }
}

/// Returns the closure unchanged; it only pins down the closure's signature
/// (a lifetime-generic `Fn`) so that it is a [`ControllerFactory`].
pub fn controller_factory<F>(factory: F) -> F
where
    F: for<'a> Fn(&ControllerRequest<'a>) -> Result<Box<dyn CarController + 'a>, ControllerError>
        + Sync,
{
    factory
}

/// How to run a study (none of it changes the results).
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Worker threads (`None`: rayon's default, one per core).
    pub jobs: Option<usize>,
    /// Where to keep finished races, to resume an interrupted study (`None`:
    /// nothing is written).
    pub output_dir: Option<PathBuf>,
    /// Show a progress bar (only if stderr is a terminal).
    pub progress: bool,
    /// Run only this shard's races (`race % count == index`); merge the
    /// shards' directories with [`merge`].
    pub shard: Option<Shard>,
}

/// A study's races and summary.
#[derive(Debug, Clone)]
pub struct StudyResults {
    /// The numbers.
    pub summary: StudySummary,
    /// One line per scenario and race (index below `races`), sorted by
    /// scenario (in the configuration's order) then race index.
    pub races: Vec<RaceLine>,
}

/// The lines kept for a study: scenarios of the configuration, indices
/// below its race count, the first line of each (scenario, race), sorted by
/// scenario order then index.
pub fn unique_lines(config: &StudyConfig, lines: Vec<RaceLine>) -> Vec<RaceLine> {
    let order = |name: &str| config.scenarios.iter().position(|s| s.name == name);
    let mut seen = HashSet::new();
    let mut kept: Vec<(usize, RaceLine)> = lines
        .into_iter()
        .filter_map(|l| order(&l.scenario).map(|o| (o, l)))
        .filter(|(o, l)| l.index < config.races && seen.insert((*o, l.index)))
        .collect();
    kept.sort_by_key(|(o, l)| (*o, l.index));
    kept.into_iter().map(|(_, l)| l).collect()
}

/// Runs race `race` of scenario `scenario` (an index into
/// `config.scenarios`) and returns its full record: how to look at one
/// race in detail. The study runs each line with [`run_one_in`].
pub fn run_one(
    config: &StudyConfig,
    scenario: usize,
    race: usize,
    factory: &dyn ControllerFactory,
) -> Result<RaceRecord, StudyError> {
    run_one_in(config, scenario, race, factory, &RaceScratch::default())
}

/// [`run_one`] with `scratch` shared with the controllers of the race's
/// other scenarios (run one after the other with the same `scratch`).
pub fn run_one_in(
    config: &StudyConfig,
    scenario: usize,
    race: usize,
    factory: &dyn ControllerFactory,
    scratch: &RaceScratch,
) -> Result<RaceRecord, StudyError> {
    let sc = config.scenarios.get(scenario).ok_or_else(|| {
        StudyError::Config(format!(
            "scenario index {scenario} is out of range ({} scenarios)",
            config.scenarios.len()
        ))
    })?;
    let initial = draw_initial(config, race);
    let opponent_alpha = draw_opponent_alpha(config, race);
    let ego = config.race.ego;
    let request = |car: usize| ControllerRequest {
        car,
        alpha: if car == ego {
            sc.ego_alpha
        } else {
            opponent_alpha
        },
        config,
        scenario: sc,
        race,
        initial,
        scratch,
    };
    let requests = [request(0), request(1)];
    let [mut car1, mut car2] =
        factory
            .make_pair([&requests[0], &requests[1]])
            .map_err(|(car, source)| StudyError::Factory {
                scenario: sc.name.clone(),
                race,
                car,
                source,
            })?;
    run_race(
        &config.track,
        &config.race,
        initial,
        [car1.as_mut(), car2.as_mut()],
    )
    .map_err(|source| StudyError::Race {
        scenario: sc.name.clone(),
        race,
        source,
    })
}

fn progress_bar(options: &RunOptions, total: usize) -> ProgressBar {
    if !(options.progress && std::io::stderr().is_terminal()) {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total as u64);
    if let Ok(style) = ProgressStyle::with_template(
        "{bar:40} {pos}/{len} races, {per_sec}, {elapsed} elapsed, ~{eta} left",
    ) {
        bar.set_style(style);
    }
    bar
}

/// Runs every race of every scenario not already in the output directory,
/// appending each as it finishes, and summarises all of them.
///
/// Races are independent and drawn from `(seed, index)`, so the results do
/// not depend on the number of threads, on the order races finish in, or on
/// how often the study was interrupted and resumed (solve times aside). A
/// race's scenarios run on one worker, in the configuration's order, with
/// one [`RaceScratch`] for what their controllers share; a race whose
/// later scenarios were not stored runs its stored ones again first
/// (without writing them) so that they leave the same scratch.
pub fn run_study(
    config: &StudyConfig,
    factory: &dyn ControllerFactory,
    options: &RunOptions,
) -> Result<StudyResults, StudyError> {
    config.validate()?;
    if let Some(shard) = &options.shard {
        shard.validate()?;
    }
    let in_shard = |race: usize| options.shard.is_none_or(|s| s.contains(race));
    let started = Instant::now();
    let (store, done) = match &options.output_dir {
        Some(dir) => {
            let (store, done) = Store::open(dir, config, options.shard)?;
            (Some(store), unique_lines(config, done))
        }
        None => (None, Vec::new()),
    };
    let finished: HashSet<(&str, usize)> = done
        .iter()
        .map(|l| (l.scenario.as_str(), l.index))
        .collect();
    // Race-major order: an interrupted study holds complete pairs. A
    // race's scenarios run on one worker, in order, sharing one scratch;
    // in a race interrupted between its scenarios the stored ones run
    // again (their lines are not written twice), so that the rest find
    // the scratch they would have found.
    let todo: Vec<(usize, Vec<(usize, bool)>)> = (0..config.races)
        .filter(|&race| in_shard(race))
        .filter_map(|race| {
            let missing =
                |sc: usize| !finished.contains(&(config.scenarios[sc].name.as_str(), race));
            let last = (0..config.scenarios.len()).rev().find(|&sc| missing(sc))?;
            Some((race, (0..=last).map(|sc| (sc, missing(sc))).collect()))
        })
        .collect();

    let shard_races = (0..config.races).filter(|&r| in_shard(r)).count();
    let bar = progress_bar(options, shard_races * config.scenarios.len());
    bar.inc(done.len() as u64);
    let run = |(race, scenarios): &(usize, Vec<(usize, bool)>)| {
        let scratch = RaceScratch::default();
        let mut lines = Vec::with_capacity(scenarios.len());
        for &(sc, missing) in scenarios {
            let record = run_one_in(config, sc, *race, factory, &scratch)?;
            if !missing {
                continue;
            }
            let line = RaceLine {
                scenario: config.scenarios[sc].name.clone(),
                index: *race,
                ego_alpha: config.scenarios[sc].ego_alpha,
                opponent_alpha: draw_opponent_alpha(config, *race),
                outcome: record.outcome,
            };
            if let Some(store) = &store {
                store.append(&line)?;
            }
            bar.inc(1);
            lines.push(line);
        }
        Ok::<_, StudyError>(lines)
    };
    let new: Vec<Vec<RaceLine>> = match options.jobs {
        Some(jobs) => rayon::ThreadPoolBuilder::new()
            .num_threads(jobs)
            .build()
            .map_err(|e| StudyError::ThreadPool {
                jobs,
                reason: e.to_string(),
            })?
            .install(|| todo.par_iter().map(run).collect::<Result<_, _>>())?,
        None => todo.par_iter().map(run).collect::<Result<_, _>>()?,
    };
    bar.finish_and_clear();

    let races = unique_lines(
        config,
        done.into_iter().chain(new.into_iter().flatten()).collect(),
    );
    let summary = summarize(config, &races, started.elapsed().as_secs_f64())?;
    Ok(StudyResults { summary, races })
}
