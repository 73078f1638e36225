//! The study machinery on races whose outcome is known in closed form
//! (lane keepers on separate lanes of the straight track, so every car
//! moves as s0 + v0 t + a t^2 / 2): draws, wins, pairing, summaries,
//! determinism across thread counts, resume after an interruption, and a
//! cut-short last line.

mod support;
use support::*;

use std::sync::atomic::{AtomicUsize, Ordering};

use gne_examples::sim::{
    CAR_1, CAR_2, CarController, ControlStep, ControllerError, JointState, SolveOutcome,
};
use gne_examples::study::{
    ControllerRequest, GridConfig, RACES_FILE, RunOptions, StudyConfig, StudyError,
    controller_factory, draw_initial, read_races, run_grid, run_study,
};

#[test]
fn draws_follow_the_ranges_and_depend_only_on_seed_and_index() {
    let config = StudyConfig::paper(0, 42);
    let (l, h) = (config.track.length(), config.track.half_width());
    let n = 2000;
    let mut mean_v = 0.0;
    for i in 0..n {
        let x = draw_initial(&config, i);
        let (opp, ego) = (&x[CAR_1], &x[CAR_2]);
        assert!((0.0..=l).contains(&opp[2]));
        assert!((-1.75..=-1.5).contains(&(ego[2] - opp[2])));
        assert!((1.0..=2.0).contains(&opp[0]));
        assert!((0.25..=0.75).contains(&(ego[0] - opp[0])));
        assert!(ego[3].abs() <= h / 3.0);
        assert!((opp[3] - ego[3]).abs() <= h / 8.0);
        assert_eq!((opp[1], ego[1]), (0.0, 0.0));
        for car in [opp, ego] {
            let p = config.track.to_global(car[2], car[3]);
            assert_eq!([car[4], car[5]], p);
        }
        mean_v += opp[0] / n as f64;
    }
    // Uniform on [1, 2]: mean 1.5, standard error 0.29 / sqrt(2000) = 0.0065.
    assert!((mean_v - 1.5).abs() < 0.03, "{mean_v}");
    assert_eq!(draw_initial(&config, 17), draw_initial(&config, 17));
    assert_ne!(draw_initial(&config, 17), draw_initial(&config, 18));
    assert_ne!(
        draw_initial(&config, 17),
        draw_initial(&StudyConfig::paper(0, 43), 17)
    );
    // The race count does not change a race's draw.
    assert_eq!(
        draw_initial(&StudyConfig::paper(5, 42), 3),
        draw_initial(&config, 3)
    );
}

#[test]
fn wins_and_pairs_match_the_closed_form_motion() {
    let config = straight_config(120, 3);
    let calls = AtomicUsize::new(0);
    let results = run_study(&config, &lane_keepers(&calls), &RunOptions::default()).unwrap();
    let s = &results.summary;
    assert_eq!(calls.load(Ordering::Relaxed), 2 * 2 * 120);
    assert_eq!(results.races.len(), 240);
    let mut expected = [0usize; 2];
    let (mut only_a, mut only_b, mut both) = (0, 0, 0);
    for race in 0..120 {
        let initial = draw_initial(&config, race);
        let [a, b] = [1.0, 0.05].map(|alpha| ego_ahead_by_hand(&initial, ego_accel(alpha), 2.0));
        expected[0] += a as usize;
        expected[1] += b as usize;
        match (a, b) {
            (true, true) => both += 1,
            (true, false) => only_a += 1,
            (false, true) => only_b += 1,
            _ => {}
        }
        for (sc, want) in [("A", a), ("B", b)] {
            let line = results
                .races
                .iter()
                .find(|l| l.scenario == sc && l.index == race)
                .unwrap();
            assert_eq!(line.outcome.ego_wins, want, "race {race} {sc}");
            assert_eq!(line.outcome.initial, initial);
        }
    }
    assert!(
        expected[0] > 5 && expected[1] > expected[0] + 10,
        "a useful test: {expected:?}"
    );
    for (i, sc) in s.scenarios.iter().enumerate() {
        assert_eq!(sc.races, 120);
        assert_eq!(sc.wins, expected[i]);
        assert_eq!(sc.ahead_at_end, expected[i]);
        assert_eq!(
            (sc.collisions, sc.off_track, sc.opponent_off_track),
            (0, 0, 0)
        );
        assert!((sc.win_rate - expected[i] as f64 / 120.0).abs() < 1e-15);
        assert!(sc.ci95[0] < sc.win_rate && sc.win_rate < sc.ci95[1]);
        assert_eq!(sc.solves, 120 * 20 * 2);
        assert!(sc.min_distance.unwrap() >= 0.45 - 1e-12);
    }
    let paired = s.paired.as_ref().unwrap();
    assert_eq!(
        (paired.both, paired.only_a, paired.only_b),
        (both, only_a, only_b)
    );
    assert_eq!(paired.neither, 120 - both - only_a - only_b);
    assert_eq!(
        only_a, 0,
        "the faster ego wins wherever the slower one does"
    );
    // Exact McNemar with no race won in A only: p = 2 / 2^only_b.
    assert!((paired.p_value - 2f64.powi(1 - only_b as i32)).abs() < 1e-15);
    // Lane keepers report no solve time.
    assert_eq!((s.solve_ms_median, s.solve_ms_p95), (Some(0.0), Some(0.0)));
}

/// Scripted solve outcomes and times: ego fails at period 3 and falls back
/// at period 5; solve times are 2 ms (opponent) and 4 ms (ego).
struct Scripted {
    car: usize,
}

impl CarController for Scripted {
    fn control(&mut self, period: usize, _: &JointState) -> Result<ControlStep, ControllerError> {
        let outcome = match (self.car, period) {
            (CAR_2, 3) => SolveOutcome::Failed,
            (CAR_2, 5) => SolveOutcome::Relaxed,
            _ => SolveOutcome::Solved,
        };
        let solve_time_s = if self.car == CAR_2 { 0.004 } else { 0.002 };
        Ok(ControlStep {
            input: [0.0, 0.0],
            outcome,
            solve_time_s,
            opponent_alpha_estimate: None,
        })
    }
}

#[test]
fn failures_fallbacks_and_solve_times_add_up() {
    let config = straight_config(10, 5);
    let factory = controller_factory(|r: &ControllerRequest<'_>| {
        Ok(Box::new(Scripted { car: r.car }) as Box<dyn CarController>)
    });
    let s = run_study(&config, &factory, &RunOptions::default())
        .unwrap()
        .summary;
    for sc in &s.scenarios {
        assert_eq!(sc.solver_failures.ego, 10);
        assert_eq!(sc.solver_failures.opponent, 0);
        assert_eq!(sc.fallbacks.ego, 10);
        assert_eq!(sc.fallbacks.opponent, 0);
        // Half the calls at 2 ms, half at 4 ms.
        assert!((sc.solve_ms_median.unwrap() - 3.0).abs() < 1e-12);
        assert!((sc.solve_ms_p95.unwrap() - 4.0).abs() < 1e-12);
    }
    assert!((s.solve_ms_median.unwrap() - 3.0).abs() < 1e-12);
}

#[test]
fn results_do_not_depend_on_the_number_of_threads() {
    let config = straight_config(40, 11);
    let calls = AtomicUsize::new(0);
    let factory = lane_keepers(&calls);
    let run = |jobs| {
        run_study(
            &config,
            &factory,
            &RunOptions {
                jobs: Some(jobs),
                ..Default::default()
            },
        )
        .unwrap()
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.races, two.races);
    assert_eq!(
        without_wall_time(one.summary.clone()),
        without_wall_time(two.summary)
    );
    // And a second run with one thread repeats the first.
    assert_eq!(run(1).races, one.races);
}

#[test]
fn an_interrupted_study_resumes_to_the_same_summary() {
    let config = straight_config(30, 8);
    let uninterrupted = {
        let calls = AtomicUsize::new(0);
        run_study(&config, &lane_keepers(&calls), &RunOptions::default()).unwrap()
    };
    let dir = temp_dir("resume");
    let opts = RunOptions {
        output_dir: Some(dir.clone()),
        jobs: Some(2),
        ..Default::default()
    };
    // "Interrupted" after 12 races per scenario...
    let first = StudyConfig {
        races: 12,
        ..config.clone()
    };
    let calls = AtomicUsize::new(0);
    run_study(&first, &lane_keepers(&calls), &opts).unwrap();
    assert_eq!(calls.load(Ordering::Relaxed), 2 * 2 * 12);
    assert_eq!(read_races(&dir.join(RACES_FILE)).unwrap().len(), 24);
    // ... then run to the end: only the missing races run.
    let calls = AtomicUsize::new(0);
    let resumed = run_study(&config, &lane_keepers(&calls), &opts).unwrap();
    assert_eq!(calls.load(Ordering::Relaxed), 2 * 2 * 18);
    assert_eq!(resumed.races, uninterrupted.races);
    assert_eq!(
        without_wall_time(resumed.summary.clone()),
        without_wall_time(uninterrupted.summary.clone())
    );
    // Running again does nothing and changes nothing.
    let calls = AtomicUsize::new(0);
    let again = run_study(&config, &lane_keepers(&calls), &opts).unwrap();
    assert_eq!(calls.load(Ordering::Relaxed), 0);
    assert_eq!(
        without_wall_time(again.summary),
        without_wall_time(uninterrupted.summary)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_cut_short_last_line_is_dropped_and_its_race_rerun() {
    let config = straight_config(10, 9);
    let dir = temp_dir("truncated");
    let opts = RunOptions {
        output_dir: Some(dir.clone()),
        ..Default::default()
    };
    let calls = AtomicUsize::new(0);
    let full = run_study(&config, &lane_keepers(&calls), &opts).unwrap();
    let path = dir.join(RACES_FILE);
    let text = std::fs::read_to_string(&path).unwrap();
    // Cut the last line in the middle, as a killed process would.
    let last_start = text[..text.len() - 1].rfind('\n').unwrap() + 1;
    let cut = last_start + (text.len() - last_start) / 2;
    std::fs::write(&path, &text[..cut]).unwrap();
    assert_eq!(
        read_races(&path).unwrap().len(),
        19,
        "the fragment is not read"
    );
    let calls = AtomicUsize::new(0);
    let resumed = run_study(&config, &lane_keepers(&calls), &opts).unwrap();
    // The cut line is the last scenario of its race (a race's scenarios
    // run in order): that race reran, its stored first scenario too (for
    // what the scenarios share, not written again).
    assert_eq!(calls.load(Ordering::Relaxed), 4, "one race reran");
    assert_eq!(
        without_wall_time(resumed.summary),
        without_wall_time(full.summary)
    );
    // The fragment is gone: every line of the file parses again.
    let after = std::fs::read_to_string(&path).unwrap();
    assert!(after.ends_with('\n'));
    assert_eq!(read_races(&path).unwrap().len(), 20);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn corrupt_lines_and_foreign_directories_are_errors() {
    let config = straight_config(4, 1);
    let dir = temp_dir("corrupt");
    let opts = RunOptions {
        output_dir: Some(dir.clone()),
        ..Default::default()
    };
    let calls = AtomicUsize::new(0);
    run_study(&config, &lane_keepers(&calls), &opts).unwrap();
    // A different study in the same directory.
    let other = StudyConfig {
        seed: 2,
        ..config.clone()
    };
    let err = run_study(&other, &lane_keepers(&calls), &opts).unwrap_err();
    assert!(matches!(err, StudyError::DifferentStudy { .. }), "{err}");
    // A damaged line in the middle (not a cut-short last line).
    let path = dir.join(RACES_FILE);
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, format!("{{\"broken\n{text}")).unwrap();
    let err = run_study(&config, &lane_keepers(&calls), &opts).unwrap_err();
    assert!(matches!(err, StudyError::Corrupt { line: 1, .. }), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn invalid_configurations_and_factories_are_errors() {
    let calls = AtomicUsize::new(0);
    let mut dup = straight_config(2, 1);
    dup.scenarios[1].name = "A".into();
    let mut bad_range = straight_config(2, 1);
    bad_range.ranges.opponent_v = [2.0, 1.0];
    let mut bad_alpha = straight_config(2, 1);
    bad_alpha.scenarios[0].ego_alpha = 0.0;
    for config in [dup, bad_range, bad_alpha] {
        let err = run_study(&config, &lane_keepers(&calls), &RunOptions::default()).unwrap_err();
        assert!(matches!(err, StudyError::Config(_)), "{err}");
    }
    let refuses = controller_factory(|r: &ControllerRequest<'_>| {
        if r.car == CAR_2 && r.race == 1 {
            Err(ControllerError::new("no game for you"))
        } else {
            Ok(Box::new(Scripted { car: r.car }) as Box<dyn CarController>)
        }
    });
    let err = run_study(&straight_config(3, 1), &refuses, &RunOptions::default()).unwrap_err();
    assert!(
        matches!(
            err,
            StudyError::Factory {
                car: CAR_2,
                race: 1,
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn the_grid_pairs_every_cell_on_the_same_draws() {
    let mut grid = GridConfig::paper(60, 4);
    grid.base = straight_config(60, 4);
    grid.race_lengths = vec![2.0, 3.0];
    grid.ego_alphas = vec![0.05, 1.0, 5.0];
    let calls = AtomicUsize::new(0);
    let table = run_grid(&grid, &lane_keepers(&calls), &RunOptions::default()).unwrap();
    assert_eq!(table.cells.len(), 6);
    for cell in &table.cells {
        let wins = (0..60)
            .filter(|&i| {
                let initial = draw_initial(&grid.base, i);
                ego_ahead_by_hand(&initial, ego_accel(cell.ego_alpha), cell.race_length)
            })
            .count();
        assert_eq!(
            cell.wins, wins,
            "{} s, alpha {}",
            cell.race_length, cell.ego_alpha
        );
        assert_eq!(cell.races, 60);
        assert_eq!(cell.p_value_vs_reference.is_none(), cell.ego_alpha == 1.0);
    }
    let md = table.markdown();
    assert_eq!(
        md.lines()
            .filter(|l| l.starts_with("| 2 s |") || l.starts_with("| 3 s |"))
            .count(),
        6,
        "win rates, p-values, and collisions / near misses / failures"
    );
    // Lanes at least 0.45 apart (beyond the 0.4 near-miss distance): no
    // collisions, no near misses, and lane keepers do not fail.
    assert_eq!(md.matches(" 0 / 0 / 0 |").count(), 6, "{md}");
    assert!(md.contains("alpha = 0.05"));
    let figure = gne_examples::plot::win_rate_figure(&table);
    assert_eq!(figure.series.len(), 2);
    assert_eq!(figure.series[1].points.len(), 3);
    let json = serde_json::to_string(&table).unwrap();
    assert!(json.contains("\"p_value_vs_reference\""));
}

#[test]
fn the_monte_carlo_figure_has_a_start_per_race_and_scenario() {
    let config = straight_config(7, 2);
    let calls = AtomicUsize::new(0);
    let results = run_study(&config, &lane_keepers(&calls), &RunOptions::default()).unwrap();
    let figure = gne_examples::plot::monte_carlo_figure(&results, &config);
    assert_eq!(figure.panels.len(), 2);
    for (panel, summary) in figure.panels.iter().zip(&results.summary.scenarios) {
        assert_eq!(panel.starts.len(), 7);
        assert_eq!(panel.starts.iter().filter(|s| s.win).count(), summary.wins);
    }
    let first = draw_initial(&config, 0)[CAR_2];
    assert_eq!(figure.panels[0].starts[0].position, [first[4], first[5]]);
}

#[test]
fn summaries_serialize_with_the_documented_fields() {
    let config = straight_config(5, 1);
    let calls = AtomicUsize::new(0);
    let s = run_study(&config, &lane_keepers(&calls), &RunOptions::default())
        .unwrap()
        .summary;
    let v: serde_json::Value = serde_json::to_value(&s).unwrap();
    for key in [
        "races",
        "scenarios",
        "paired",
        "solve_ms_median",
        "solve_ms_p95",
        "wall_s",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    for key in [
        "ego_alpha",
        "wins",
        "win_rate",
        "ci95",
        "ahead_at_end",
        "collisions",
        "off_track",
        "solver_failures",
        "fallbacks",
        "solves",
    ] {
        assert!(v["scenarios"][0].get(key).is_some(), "{key}");
    }
    for key in ["both", "only_a", "only_b", "neither", "p_value"] {
        assert!(v["paired"].get(key).is_some(), "{key}");
    }
}
