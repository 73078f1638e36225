//! `gne`: the paper's games, sweeps, races and studies on the command line.
//!
//! Every command prints a human-readable summary, or JSON with `--json`.

mod output;
mod race;
mod reproduce;
mod select;
mod small;
mod study;
mod sweep;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Generalized Nash equilibria of racing games, normalized and non-normalized.
#[derive(Parser)]
#[command(name = "gne", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The paper's three-car example for car 3's weight `alpha`.
    ThreeCars(small::ThreeCarsArgs),
    /// Harker's game for player 2's weight `alpha` from a starting point.
    Harker(small::HarkerArgs),
    /// The racing game over a log-spaced alpha grid (paper figures 2 and 3).
    Sweep(sweep::SweepArgs),
    /// The alpha that minimises a car's own equilibrium cost on each certified branch.
    Select(select::SelectArgs),
    /// One closed-loop race from the study's distribution.
    Race(race::RaceArgs),
    /// The closed-loop Monte Carlo study (paper table I): scenario A vs B.
    Study(study::StudyArgs),
    /// The study over race lengths (2, 4, 6 s) and ego alphas (0.05, 0.2, 1, 5).
    StudyGrid(study::GridArgs),
    /// The built-in race scenarios of `gne study --scenario`.
    Scenarios(study::ScenariosArgs),
    /// Shards of one study (`gne study --shard I/N --out DIR`) into one.
    Merge(study::MergeArgs),
    /// A study's summary from its directory alone.
    Summarize(study::SummarizeArgs),
    /// The whole paper: tables, sweeps, a race and the study, as a report.
    Reproduce(reproduce::ReproduceArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::ThreeCars(args) => small::three_cars(&args),
        Command::Harker(args) => small::harker(&args),
        Command::Sweep(args) => sweep::sweep(&args),
        Command::Select(args) => select::select(&args),
        Command::Race(args) => race::race(&args),
        Command::Study(args) => study::study(&args),
        Command::StudyGrid(args) => study::grid(&args),
        Command::Scenarios(args) => study::scenarios(&args),
        Command::Merge(args) => study::merge_shards(&args),
        Command::Summarize(args) => study::summarize(&args),
        Command::Reproduce(args) => reproduce::reproduce(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gne: {e}");
            ExitCode::FAILURE
        }
    }
}
