//! `gne study` and `gne study-grid`: the closed-loop Monte Carlo study
//! (paper table I) and its grid over race length and ego alpha.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::Args;
use gne_examples::plot::{Figure, monte_carlo_figure, win_rate_figure};
use gne_examples::racing::GameControllers;
use gne_examples::study::{GridConfig, RunOptions, StudyConfig, StudySummary, run_grid, run_study};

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
    /// Race length (s).
    #[arg(long, default_value_t = 2.0)]
    race_seconds: f64,
}

/// Arguments of `gne study-grid`.
#[derive(Args)]
pub struct GridArgs {
    #[command(flatten)]
    run: RunArgs,
}

fn options(jobs: Option<usize>, out: &Option<PathBuf>) -> Result<RunOptions, CliError> {
    if let Some(dir) = out {
        std::fs::create_dir_all(dir)?;
    }
    Ok(RunOptions {
        jobs,
        output_dir: out.clone(),
        progress: std::io::stderr().is_terminal(),
    })
}

/// The paper's study with `args`' overrides.
pub fn study_config(races: usize, seed: u64, ego_alpha: f64, race_seconds: f64) -> StudyConfig {
    let mut config = StudyConfig::paper(races, seed);
    config.race.duration = race_seconds;
    config.scenarios[1].ego_alpha = ego_alpha;
    config
}

/// A table of the summary for people.
pub fn summary_text(s: &StudySummary) -> String {
    let mut out = format!("{} paired races\n", s.races);
    out += "| scenario | ego alpha | wins | win rate | 95% CI | ahead at end | collisions | failed solves | fallbacks |\n";
    out += "|---|---|---|---|---|---|---|---|---|\n";
    for sc in &s.scenarios {
        out += &format!(
            "| {} | {} | {} | {:.3} | [{:.3}, {:.3}] | {} | {} | {} | {} |\n",
            sc.name,
            sc.ego_alpha,
            sc.wins,
            sc.win_rate,
            sc.ci95[0],
            sc.ci95[1],
            sc.ahead_at_end,
            sc.collisions,
            sc.solver_failures.opponent + sc.solver_failures.ego,
            sc.fallbacks.opponent + sc.fallbacks.ego,
        );
    }
    if let Some(p) = &s.paired {
        out += &format!(
            "paired: both {}, only {} {}, only {} {}, neither {}; exact McNemar p = {:.4}\n",
            p.both, p.a, p.only_a, p.b, p.only_b, p.neither, p.p_value
        );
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
    let config = study_config(run.races, run.seed, args.ego_alpha, args.race_seconds);
    let factory = GameControllers {
        horizon: run.horizon,
    };
    let results = run_study(&config, &factory, &options(run.jobs, &run.out)?)?;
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
    let grid = GridConfig::paper(run.races, run.seed);
    let factory = GameControllers {
        horizon: run.horizon,
    };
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
