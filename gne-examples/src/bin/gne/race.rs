//! `gne race`: one closed-loop race drawn from the study's distribution.

use std::path::PathBuf;

use clap::Args;
use gne_examples::plot::{Figure, race_trajectory_figure};
use gne_examples::racing::GameControllers;
use gne_examples::study::{Scenario, StudyConfig, run_one};

use crate::output::{CliError, emit};

/// Arguments of `gne race`.
#[derive(Args)]
pub struct RaceArgs {
    /// Seed of the initial-condition draw (the study's race 0 of this seed).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The ego's (car 2's) alpha; the opponent plays alpha = 1.
    #[arg(long, default_value_t = 1.0)]
    ego_alpha: f64,
    /// Race length (s).
    #[arg(long, default_value_t = 2.0)]
    race_seconds: f64,
    /// Horizon N of both cars' games.
    #[arg(long, default_value_t = 10)]
    horizon: usize,
    /// Draw both cars on the L-track into this SVG file.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Print JSON (the whole race record).
    #[arg(long)]
    json: bool,
}

pub fn race(args: &RaceArgs) -> Result<(), CliError> {
    let mut config = StudyConfig::paper(1, args.seed);
    config.race.duration = args.race_seconds;
    config.scenarios = vec![Scenario {
        name: "race".into(),
        ego_alpha: args.ego_alpha,
        policy: Default::default(),
    }];
    config.validate()?;
    let factory = GameControllers::new(args.horizon);
    let record = run_one(&config, 0, 0, &factory)?;
    if let Some(path) = &args.plot {
        let ego = config.race.ego;
        let mut alphas = [config.opponent_alpha; 2];
        alphas[ego] = args.ego_alpha;
        let title = format!("race, seed {}, ego alpha {}", args.seed, args.ego_alpha);
        race_trajectory_figure(&record, &config.track, alphas, title).write_svg(path)?;
    }
    emit(args.json, &record, || {
        let o = &record.outcome;
        format!(
            "race seed {} ({} s), ego alpha {}: ego {} (ahead at end: {}, collision: {}, \
             min distance {:.3} m)\nfinal s: opponent {:.3}, ego {:.3}; failed solves {:?}, \
             relaxed fallbacks {:?}",
            args.seed,
            args.race_seconds,
            args.ego_alpha,
            if o.ego_wins { "wins" } else { "does not win" },
            o.ego_ahead_at_end,
            o.collided(),
            o.min_distance,
            o.final_s[0],
            o.final_s[1],
            o.failures,
            o.fallbacks,
        )
    })
}
