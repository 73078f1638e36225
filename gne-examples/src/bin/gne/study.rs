//! `gne study` and `gne study-grid`: the closed-loop Monte Carlo study
//! (paper table I) and its grid over race length and ego alpha.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::Args;
use gne_examples::plot::{Figure, monte_carlo_figure, win_rate_figure};
use gne_examples::racing::GameControllers;
use gne_examples::study::{
    EgoPolicy, GridConfig, RaceScenario, RunOptions, Scenario, Shard, StudyConfig, StudySummary,
    merge, read_study, run_grid, run_study, summarize as summarize_stored, summarize_dir,
};

use crate::output::{CliError, emit};

/// Options shared by `gne study` and `gne study-grid`.
#[derive(Args)]
pub struct RunArgs {
    /// Paired races per scenario (per cell of the grid).
    #[arg(long, default_value_t = 100)]
    races: usize,
    /// Seed of the initial-condition draws.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Directory for the race logs (resumable), tables and figures.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Horizon N of both cars' games.
    #[arg(long, default_value_t = 10)]
    horizon: usize,
    /// What is drawn, on which track, for how long: a built-in scenario
    /// (`paper`, `close`, `long`; `gne scenarios` describes them) or the
    /// path of a scenario file of the same form.
    #[arg(long, default_value = "paper")]
    scenario: String,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Arguments of `gne study`.
#[derive(Args)]
pub struct StudyArgs {
    #[command(flatten)]
    run: RunArgs,
    /// The ego's alpha in scenario B (scenario A plays 1).
    #[arg(long, default_value_t = 0.05)]
    ego_alpha: f64,
    /// Race length (s); default: the scenario's.
    #[arg(long)]
    race_seconds: Option<f64>,
    /// `adaptive`: add a scenario whose ego estimates the opponent's alpha
    /// from its moves and plays the estimate (starting from 1), and draw the
    /// opponent's alpha per race from `--opponent-alpha-range`.
    #[arg(long, value_enum, default_value_t = PolicyArg::Fixed)]
    ego_policy: PolicyArg,
    /// `LO,HI`: each race's opponent alpha drawn log-uniformly from it
    /// (default with `--ego-policy adaptive`: 0.1,10; otherwise the
    /// opponent plays 1).
    #[arg(long, value_parser = parse_range)]
    opponent_alpha_range: Option<[f64; 2]>,
    /// `I/N`: run only races `r` with `r % N == I` (one job of a study
    /// spread over N; combine the N `--out` directories with `gne merge`).
    #[arg(long, value_parser = parse_shard)]
    shard: Option<Shard>,
}

fn parse_shard(text: &str) -> Result<Shard, String> {
    Shard::parse(text).map_err(|e| e.to_string())
}

/// Arguments of `gne merge`.
#[derive(Args)]
pub struct MergeArgs {
    /// The `--out` directories of shards 0/N .. N-1/N of one study.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Write the merged study here (an empty or new directory).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Arguments of `gne summarize`.
#[derive(Args)]
pub struct SummarizeArgs {
    /// A study directory (`gne study --out`, a shard's, or a merged one).
    dir: PathBuf,
    /// Judge near misses at this centre distance instead of the study's
    /// own (the races are not run again).
    #[arg(long)]
    near_miss_distance: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// `gne merge`: shard directories into one study.
pub fn merge_shards(args: &MergeArgs) -> Result<(), CliError> {
    let merged = merge(&args.dirs, args.out.as_deref())?;
    emit(args.json, &merged.summary, || summary_text(&merged.summary))
}

/// `gne summarize`: a study's summary from its directory alone.
pub fn summarize(args: &SummarizeArgs) -> Result<(), CliError> {
    let summary = match args.near_miss_distance {
        None => summarize_dir(&args.dir)?,
        Some(d) => {
            let mut study = read_study(&args.dir)?;
            study.config.race.near_miss_distance = d;
            study.config.validate()?;
            summarize_stored(&study.config, &study.races, 0.0)?
        }
    };
    emit(args.json, &summary, || summary_text(&summary))
}

/// `--ego-policy`.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PolicyArg {
    /// Scenarios A (alpha 1) and B (`--ego-alpha`).
    Fixed,
    /// A, B and `adaptive`.
    Adaptive,
}

fn parse_range(text: &str) -> Result<[f64; 2], String> {
    let parts: Vec<&str> = text.split(',').collect();
    let [lo, hi] = parts.as_slice() else {
        return Err(format!("expected LO,HI, got {text:?}"));
    };
    let num = |s: &str| s.trim().parse::<f64>().map_err(|e| format!("{s:?}: {e}"));
    Ok([num(lo)?, num(hi)?])
}

/// Arguments of `gne study-grid`.
#[derive(Args)]
pub struct GridArgs {
    #[command(flatten)]
    run: RunArgs,
    /// Race lengths (s), comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [2.0, 4.0, 6.0])]
    race_lengths: Vec<f64>,
    /// Ego alphas, comma-separated (one column each).
    #[arg(long, value_delimiter = ',', default_values_t = [0.05, 0.2, 1.0, 5.0])]
    alphas: Vec<f64>,
    /// The alpha every column is compared with, race by race (McNemar).
    #[arg(long, default_value_t = 1.0)]
    reference_alpha: f64,
}

/// Arguments of `gne scenarios`.
#[derive(Args)]
pub struct ScenariosArgs {
    /// Print JSON (the scenario files themselves).
    #[arg(long)]
    json: bool,
}

/// `gne scenarios`: the built-in race scenarios and why a pass is possible in each.
pub fn scenarios(args: &ScenariosArgs) -> Result<(), CliError> {
    let all = RaceScenario::builtins()?;
    emit(args.json, &all, || {
        let mut out = String::new();
        for s in &all {
            let r = &s.ranges;
            out += &format!(
                "{}: {} s races on the {}; ego {}..{} m behind, {}..{} m/s faster\n  {}\n",
                s.name,
                s.race_seconds,
                s.track.track().name(),
                -r.ego_s_relative[1],
                -r.ego_s_relative[0],
                r.ego_v_relative[0],
                r.ego_v_relative[1],
                s.description
            );
        }
        out
    })
}

fn options(jobs: Option<usize>, out: &Option<PathBuf>) -> Result<RunOptions, CliError> {
    if let Some(dir) = out {
        std::fs::create_dir_all(dir)?;
    }
    Ok(RunOptions {
        jobs,
        output_dir: out.clone(),
        progress: std::io::stderr().is_terminal(),
        shard: None,
    })
}

/// The study of race scenario `scenario` (a name or a file) with arms A
/// (ego alpha 1) and B (`ego_alpha`), and the race length `race_seconds`
/// if given.
pub fn study_config(
    scenario: &str,
    races: usize,
    seed: u64,
    ego_alpha: f64,
    race_seconds: Option<f64>,
) -> Result<StudyConfig, CliError> {
    let mut config = RaceScenario::load(scenario)?.study_config(races, seed)?;
    if let Some(t) = race_seconds {
        config.race.duration = t;
    }
    config.scenarios[1].ego_alpha = ego_alpha;
    config.validate()?;
    Ok(config)
}

/// A table of the summary for people.
pub fn summary_text(s: &StudySummary) -> String {
    let mut out = format!("{} paired races\n", s.races);
    out += "| scenario | ego alpha | wins | win rate | 95% CI | ahead at end | collisions | near misses | failed solves | fallbacks |\n";
    out += "|---|---|---|---|---|---|---|---|---|---|\n";
    for sc in &s.scenarios {
        out += &format!(
            "| {} | {} | {} | {:.3} | [{:.3}, {:.3}] | {} | {} | {} | {} | {} |\n",
            sc.name,
            sc.ego_alpha,
            sc.wins,
            sc.win_rate,
            sc.ci95[0],
            sc.ci95[1],
            sc.ahead_at_end,
            sc.collisions,
            sc.near_misses,
            sc.solver_failures.opponent + sc.solver_failures.ego,
            sc.fallbacks.opponent + sc.fallbacks.ego,
        );
    }
    for p in &s.versus_first {
        out += &format!(
            "paired: both {}, only {} {}, only {} {}, neither {}; exact McNemar p = {:.4}\n",
            p.both, p.a, p.only_a, p.b, p.only_b, p.neither, p.p_value
        );
    }
    for sc in &s.scenarios {
        if let Some(e) = &sc.estimation {
            out += &format!(
                "{}: opponent alpha estimated within a factor 2 in {} of {} races \
                 (median |ln error| {:.3}; the starting guess: {} races, {:.3}); \
                 the estimate moved in {} races, median |ln error| there {}\n",
                sc.name,
                e.within_factor_2,
                e.races,
                e.median_abs_log_error,
                e.prior_within_factor_2,
                e.prior_median_abs_log_error,
                e.moved,
                e.moved_median_abs_log_error
                    .map_or("-".into(), |m| format!("{m:.3}")),
            );
        }
    }
    if let (Some(m), Some(p95)) = (s.solve_ms_median, s.solve_ms_p95) {
        out += &format!(
            "solve time: median {m:.3} ms, p95 {p95:.3} ms; wall {:.1} s\n",
            s.wall_s
        );
    }
    out
}

pub fn study(args: &StudyArgs) -> Result<(), CliError> {
    let run = &args.run;
    let mut config = study_config(
        &run.scenario,
        run.races,
        run.seed,
        args.ego_alpha,
        args.race_seconds,
    )?;
    if args.ego_policy == PolicyArg::Adaptive {
        config.scenarios.push(Scenario {
            name: "adaptive".into(),
            ego_alpha: 1.0,
            policy: EgoPolicy::Adaptive,
        });
        config.opponent_alpha_range = Some(args.opponent_alpha_range.unwrap_or([0.1, 10.0]));
    } else {
        config.opponent_alpha_range = args.opponent_alpha_range;
    }
    let factory = GameControllers::new(run.horizon);
    let mut run_options = options(run.jobs, &run.out)?;
    run_options.shard = args.shard;
    let results = run_study(&config, &factory, &run_options)?;
    if let Some(dir) = &run.out {
        monte_carlo_figure(&results, &config).write_svg(&dir.join("study.svg"))?;
        let summary = serde_json::to_string_pretty(&results.summary)?;
        std::fs::write(dir.join("summary.json"), summary)?;
    }
    emit(run.json, &results.summary, || {
        summary_text(&results.summary)
    })
}

pub fn grid(args: &GridArgs) -> Result<(), CliError> {
    let run = &args.run;
    let grid = GridConfig {
        base: RaceScenario::load(&run.scenario)?.study_config(run.races, run.seed)?,
        race_lengths: args.race_lengths.clone(),
        ego_alphas: args.alphas.clone(),
        reference_alpha: args.reference_alpha,
    };
    let factory = GameControllers::new(run.horizon);
    let table = run_grid(&grid, &factory, &options(run.jobs, &run.out)?)?;
    if let Some(dir) = &run.out {
        win_rate_figure(&table).write_svg(&dir.join("study-grid.svg"))?;
        std::fs::write(dir.join("study-grid.md"), table.markdown())?;
        std::fs::write(
            dir.join("study-grid.json"),
            serde_json::to_string_pretty(&table)?,
        )?;
    }
    emit(run.json, &table, || table.markdown())
}
