//! `gne reproduce`: the paper end to end, as a markdown report with its
//! tables, JSON results and SVG figures in one directory.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use gne_examples::games::{harker, three_cars};
use gne_examples::plot::{Figure, monte_carlo_figure, race_trajectory_figure, write_sweep_figures};
use gne_examples::racing::GameControllers;
use gne_examples::racing::sweep::{SweepConfig, SweepReport, SweepTrack, run_sweep};
use gne_examples::study::{RunOptions, Scenario, StudyConfig, run_one, run_study};

use crate::output::CliError;
use crate::study::{study_config, summary_text};

/// Arguments of `gne reproduce`.
#[derive(Args)]
pub struct ReproduceArgs {
    /// Output directory (created if needed).
    #[arg(long, default_value = "results")]
    out: PathBuf,
    /// Paired races of the Monte Carlo study.
    #[arg(long, default_value_t = 100)]
    races: usize,
    /// Number of alpha values of each sweep.
    #[arg(long, default_value_t = 13)]
    sweep_count: usize,
    /// Seed of the study's draws and of the example race.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Worker threads of the study (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
}

fn write_json<T: serde::Serialize>(dir: &Path, name: &str, value: &T) -> Result<(), CliError> {
    std::fs::write(dir.join(name), serde_json::to_string_pretty(value)?)?;
    Ok(())
}

fn section_three_cars(report: &mut String, dir: &Path) -> Result<(), CliError> {
    let alphas = [0.01, 0.1, 0.5, 1.0, 2.0, 10.0, 100.0];
    let results = alphas
        .iter()
        .map(|&a| three_cars::solve(a))
        .collect::<Result<Vec<_>, _>>()?;
    writeln!(
        report,
        "## Three cars (paper section \"A simple example\")\n"
    )?;
    writeln!(
        report,
        "Car 3 carries `alpha * sigma`, car 2 `sigma`. Closed form: `x2 = x3 = 1.5 - 0.75 / (1 + alpha)`.\n"
    )?;
    writeln!(
        report,
        "| alpha | status | x1 | x2 = x3 | closed form | sigma | certified |\n|---|---|---|---|---|---|---|"
    )?;
    for r in &results {
        writeln!(
            report,
            "| {} | {:?} | {:.6} | {:.6} | {:.6} | {:.6} | {} |",
            r.alpha, r.status, r.x[0], r.x[1], r.closed_form_x[1], r.sigma, r.certified
        )?;
    }
    write_json(dir, "three-cars.json", &results)?;
    Ok(())
}

fn section_harker(report: &mut String, dir: &Path) -> Result<(), CliError> {
    let cases = [
        (1.0, [0.0, 0.0]),
        (1.0, [10.0, 0.0]),
        (1.0, [0.0, 10.0]),
        (20.0, [0.0, 15.0]),
        (20.0, [10.0, 5.0]),
        (20.0, [9.0, 6.0]),
    ];
    let results = cases
        .iter()
        .map(|&(a, s)| harker::solve(a, s))
        .collect::<Result<Vec<_>, _>>()?;
    writeln!(report, "\n## Harker's game\n")?;
    writeln!(
        report,
        "`(5, 9)` is the only solution at `alpha = 1`; at `alpha = 20` there are three: `(5, 9)`, `(10, 5)` and `(t, 15 - t)` with `t = {:.4}`.\n",
        harker::segment_point(20.0).unwrap_or(f64::NAN)
    )?;
    writeln!(
        report,
        "| alpha | start | status | x | sigma | certified |\n|---|---|---|---|---|---|"
    )?;
    for r in &results {
        writeln!(
            report,
            "| {} | ({}, {}) | {:?} | ({:.4}, {:.4}) | {:.4} | {} |",
            r.alpha, r.start[0], r.start[1], r.status, r.x[0], r.x[1], r.sigma, r.certified
        )?;
    }
    write_json(dir, "harker.json", &results)?;
    Ok(())
}

fn sweep_table(report: &mut String, sweep: &SweepReport) -> std::fmt::Result {
    writeln!(
        report,
        "| alpha | branch | J1 | J2 | s1 | s2 |\n|---|---|---|---|---|---|"
    )?;
    let mut eq = sweep.equilibria();
    eq.sort_by(|a, b| a.branch.cmp(&b.branch).then(a.alpha.total_cmp(&b.alpha)));
    for p in eq {
        writeln!(
            report,
            "| {:.4} | {} | {:.4} | {:.4} | {:.4} | {:.4} |",
            p.alpha, p.branch, p.cost[0], p.cost[1], p.s_final[0], p.s_final[1]
        )?;
    }
    Ok(())
}

fn section_sweeps(report: &mut String, dir: &Path, count: usize) -> Result<(), CliError> {
    writeln!(report, "\n## Alpha sweeps (paper figures 2 and 3)\n")?;
    for track in [SweepTrack::Straight, SweepTrack::Curve] {
        let config = SweepConfig {
            count,
            ..SweepConfig::paper(track)
        };
        let sweep = run_sweep(&config)?;
        let name = format!("sweep-{}", format!("{track:?}").to_lowercase());
        write_sweep_figures(&sweep, &dir.join(format!("{name}.svg")))?;
        write_json(dir, &format!("{name}.json"), &sweep)?;
        let solved = sweep
            .points
            .iter()
            .filter(|p| p.branch != "unsolved")
            .count();
        let certified = sweep.points.iter().filter(|p| p.certified).count();
        let solved_not_certified: Vec<String> = sweep
            .points
            .iter()
            .filter(|p| p.branch != "unsolved" && !p.certified)
            .map(|p| format!("{:.3}", p.alpha))
            .collect();
        writeln!(report, "### {track:?}\n")?;
        writeln!(
            report,
            "{} solves over {count} alphas in [{}, {}]: {solved} converged, {certified} certified; branches: {}. \
             Converged but not certified (KKT points that are not equilibria), at alpha: {}.\n",
            sweep.points.len(),
            config.alpha_min,
            config.alpha_max,
            sweep.branches().join(", "),
            if solved_not_certified.is_empty() {
                "none".to_string()
            } else {
                solved_not_certified.join(", ")
            },
        )?;
        writeln!(
            report,
            "![trajectories]({name}.svg)\n![costs]({name}-costs.svg)\n![profiles]({name}-profiles.svg)\n"
        )?;
        sweep_table(report, &sweep)?;
        writeln!(report)?;
    }
    Ok(())
}

fn section_race(report: &mut String, dir: &Path, seed: u64) -> Result<(), CliError> {
    let mut config = StudyConfig::paper(1, seed);
    config.scenarios = vec![Scenario {
        name: "race".into(),
        ego_alpha: 0.05,
        policy: Default::default(),
    }];
    let record = run_one(&config, 0, 0, &GameControllers::default())?;
    race_trajectory_figure(
        &record,
        &config.track,
        [1.0, 0.05],
        format!("example race, seed {seed}"),
    )
    .write_svg(&dir.join("race.svg"))?;
    write_json(dir, "race.json", &record)?;
    let o = &record.outcome;
    writeln!(
        report,
        "\n## One closed-loop race (seed {seed}, ego alpha 0.05)\n"
    )?;
    writeln!(
        report,
        "Final s: opponent {:.3}, ego {:.3}; ego wins: {}; collision: {}; minimum distance {:.3} m; \
         failed solves {:?}, relaxed fallbacks {:?}.\n\n![race](race.svg)",
        o.final_s[0],
        o.final_s[1],
        o.ego_wins,
        o.collided(),
        o.min_distance,
        o.failures,
        o.fallbacks
    )?;
    Ok(())
}

fn section_study(report: &mut String, dir: &Path, args: &ReproduceArgs) -> Result<(), CliError> {
    let config = study_config("paper", args.races, args.seed, 0.05, None)?;
    let study_dir = dir.join("study");
    std::fs::create_dir_all(&study_dir)?;
    let options = RunOptions {
        jobs: args.jobs,
        output_dir: Some(study_dir),
        progress: std::io::IsTerminal::is_terminal(&std::io::stderr()),
        shard: None,
    };
    let results = run_study(&config, &GameControllers::default(), &options)?;
    monte_carlo_figure(&results, &config).write_svg(&dir.join("study.svg"))?;
    write_json(dir, "study.json", &results.summary)?;
    writeln!(
        report,
        "\n## Closed-loop Monte Carlo study (paper table I)\n"
    )?;
    writeln!(
        report,
        "The paper reports 43% (A) and 54% (B) ego wins over 100 races. This is exactly the spec's setup; \
         see `docs/racing-study.md` for why a 2 s race from 1.5-1.75 m behind leaves little room to overtake.\n"
    )?;
    writeln!(
        report,
        "{}\n![study](study.svg)",
        summary_text(&results.summary)
    )?;
    Ok(())
}

pub fn reproduce(args: &ReproduceArgs) -> Result<(), CliError> {
    let dir = &args.out;
    std::fs::create_dir_all(dir)?;
    let started = Instant::now();
    let mut report =
        String::from("# gne: the paper, reproduced\n\nGenerated by `gne reproduce`.\n\n");
    let mut timings = Vec::new();
    let mut timed = |name: &str,
                     report: &mut String,
                     f: &mut dyn FnMut(&mut String) -> Result<(), CliError>| {
        let t = Instant::now();
        eprintln!("gne reproduce: {name} ...");
        let r = f(report);
        timings.push((name.to_string(), t.elapsed().as_secs_f64()));
        r
    };
    timed("three cars", &mut report, &mut |r| {
        section_three_cars(r, dir)
    })?;
    timed("Harker", &mut report, &mut |r| section_harker(r, dir))?;
    timed("sweeps", &mut report, &mut |r| {
        section_sweeps(r, dir, args.sweep_count)
    })?;
    timed("example race", &mut report, &mut |r| {
        section_race(r, dir, args.seed)
    })?;
    timed("study", &mut report, &mut |r| section_study(r, dir, args))?;
    writeln!(report, "\n## Timings\n\n| part | wall (s) |\n|---|---|")?;
    for (name, secs) in &timings {
        writeln!(report, "| {name} | {secs:.2} |")?;
    }
    writeln!(report, "| total | {:.2} |", started.elapsed().as_secs_f64())?;
    std::fs::write(dir.join("report.md"), &report)?;
    println!("wrote {}", dir.join("report.md").display());
    Ok(())
}
