//! `gne sweep`: the racing game over a log-spaced `alpha` grid.

use std::path::PathBuf;

use clap::Args;
use gne_examples::plot::write_sweep_figures;
use gne_examples::racing::sweep::{SweepConfig, SweepTrack, run_sweep};

use crate::output::{CliError, emit};

/// Arguments of `gne sweep`.
#[derive(Args)]
pub struct SweepArgs {
    /// The track.
    #[arg(long, value_enum, default_value_t = SweepTrack::Straight)]
    track: SweepTrack,
    /// Smallest alpha (car 2 most aggressive).
    #[arg(long, default_value_t = 0.05)]
    alpha_min: f64,
    /// Largest alpha.
    #[arg(long, default_value_t = 20.0)]
    alpha_max: f64,
    /// Number of log-spaced alpha values.
    #[arg(long, default_value_t = 25)]
    count: usize,
    /// Horizon N.
    #[arg(long, default_value_t = 10)]
    horizon: usize,
    /// Write the figures to this SVG file (plus `-profiles` and `-costs` siblings).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn sweep(args: &SweepArgs) -> Result<(), CliError> {
    let config = SweepConfig {
        alpha_min: args.alpha_min,
        alpha_max: args.alpha_max,
        count: args.count,
        horizon: args.horizon,
        ..SweepConfig::paper(args.track)
    };
    let report = run_sweep(&config)?;
    if let Some(path) = &args.plot {
        for written in write_sweep_figures(&report, path)? {
            eprintln!("wrote {}", written.display());
        }
    }
    emit(args.json, &report, || {
        let mut out = format!(
            "{:?} track, {} alphas in [{}, {}], N = {}\n{:>9} {:>9} {:>12} {:>6} {:>9} {:>9} {:>8} {:>8} {:>5} {:>8}\n",
            args.track,
            args.count,
            args.alpha_min,
            args.alpha_max,
            args.horizon,
            "alpha",
            "pass",
            "branch",
            "cert",
            "J1",
            "J2",
            "s1",
            "s2",
            "iter",
            "ms"
        );
        for p in &report.points {
            out += &format!(
                "{:>9.4} {:>9} {:>12} {:>6} {:>9.4} {:>9.4} {:>8.4} {:>8.4} {:>5} {:>8.3}\n",
                p.alpha,
                format!("{:?}", p.pass),
                p.branch,
                p.certified,
                p.cost[0],
                p.cost[1],
                p.s_final[0],
                p.s_final[1],
                p.iterations,
                p.solve_ms
            );
        }
        out += &format!(
            "{:.2} s in all, {:.2} s ({:.0}%) certifying\n",
            report.wall_s,
            report.certify_s,
            100.0 * report.certify_s / report.wall_s.max(f64::MIN_POSITIVE)
        );
        out
    })
}
