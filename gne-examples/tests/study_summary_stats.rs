//! The study's statistics and bookkeeping against independent truth, on
//! races whose outcome is known in closed form (lane keepers on separate
//! lanes of the straight, each car moving as `s0 + v0 t + a t^2 / 2`):
//! the summary's `ci95` is the Wilson interval of the wins counted by hand
//! (including 0 and all wins), the grid's p-values are the exact McNemar
//! test of the paired outcomes by an integer binomial sum, and a races file
//! with lines out of order, duplicated, foreign or beyond the race count,
//! and a cut-short last line, resumes to the uninterrupted summary.
//!
//! (`study_runs.rs` already pins wins, pairing, resume by extension and a
//! cut-short last line on its own.)

mod support;
use support::*;

use std::path::Path;

use gne_examples::sim::{CAR_1, CAR_2, JointState};
use std::sync::atomic::{AtomicUsize, Ordering};

use gne_examples::study::{
    GridConfig, RACES_FILE, RaceLine, RunOptions, StudyConfig, draw_initial, read_races, run_grid,
    run_study,
};

#[test]
fn summary_ci95_is_the_wilson_interval_of_the_wins_counted_by_hand() {
    // 1 s: nobody catches up (at most 0.75 + 0.12 m of the 1.5 m); 2 s:
    // some do; 8 s: everybody does (at least 0.25 * 8 = 2 > 1.75 m).
    let mut seen = [false; 3];
    for (duration, races) in [(1.0, 25), (2.0, 60), (8.0, 25)] {
        let mut config = straight_config(races, 21);
        config.race.duration = duration;
        config.scenarios[1].ego_alpha = 0.05;
        let calls = AtomicUsize::new(0);
        let results = run_study(&config, &lane_keepers(&calls), &RunOptions::default()).unwrap();
        for (sc, summary) in config.scenarios.iter().zip(&results.summary.scenarios) {
            let wins = (0..races)
                .filter(|&i| {
                    ego_ahead_by_hand(&draw_initial(&config, i), ego_accel(sc.ego_alpha), duration)
                })
                .count();
            assert_eq!((summary.races, summary.wins), (races, wins), "{duration} s");
            check_wilson(summary.ci95, wins, races);
            seen[if wins == 0 {
                0
            } else if wins == races {
                2
            } else {
                1
            }] = true;
        }
    }
    assert_eq!(seen, [true; 3], "none, some and all won");
}

/// The wins of every race of the scenario `name` in a races file.
fn wins_in(lines: &[RaceLine], name: &str, races: usize) -> Vec<bool> {
    (0..races)
        .map(|i| {
            let line: Vec<&RaceLine> = lines
                .iter()
                .filter(|l| l.scenario == name && l.index == i)
                .collect();
            assert_eq!(line.len(), 1, "{name} race {i}");
            line[0].outcome.ego_wins
        })
        .collect()
}

/// Discordant pairs: `(won with the reference only, won with the cell only)`.
fn discordant(reference: &[bool], cell: &[bool]) -> (u64, u64) {
    reference
        .iter()
        .zip(cell)
        .fold((0, 0), |(b, c), (&r, &x)| match (r, x) {
            (true, false) => (b + 1, c),
            (false, true) => (b, c + 1),
            _ => (b, c),
        })
}

#[test]
fn grid_p_values_are_exact_mcnemar_tests_of_the_paired_races() {
    let races = 60;
    let mut grid = GridConfig::paper(races, 4);
    grid.base = straight_config(races, 4);
    grid.race_lengths = vec![2.0, 3.0];
    grid.ego_alphas = vec![0.05, 1.0, 5.0];
    grid.reference_alpha = 1.0;
    let dir = temp_dir("grid");
    let opts = RunOptions {
        output_dir: Some(dir.clone()),
        ..Default::default()
    };
    let calls = AtomicUsize::new(0);
    let table = run_grid(&grid, &lane_keepers(&calls), &opts).unwrap();
    assert_eq!(calls.load(Ordering::Relaxed), 2 * 3 * 2 * races);
    assert_eq!(table.cells.len(), 6);
    let mut small = 0;
    for &length in &grid.race_lengths {
        // Each length keeps its own races file, named by the length.
        let file = dir.join(format!("length-{length}s")).join(RACES_FILE);
        let lines = read_races(&file).unwrap();
        assert_eq!(lines.len(), 3 * races);
        let by_hand = |alpha: f64| -> Vec<bool> {
            (0..races)
                .map(|i| ego_ahead_by_hand(&draw_initial(&grid.base, i), ego_accel(alpha), length))
                .collect()
        };
        let reference = by_hand(1.0);
        assert_eq!(wins_in(&lines, "alpha=1", races), reference);
        for &alpha in &grid.ego_alphas {
            let cell = table
                .cells
                .iter()
                .find(|c| c.race_length == length && c.ego_alpha == alpha)
                .unwrap();
            let wins = by_hand(alpha);
            assert_eq!(wins_in(&lines, &format!("alpha={alpha}"), races), wins);
            let count = wins.iter().filter(|&&w| w).count();
            assert_eq!((cell.races, cell.wins), (races, count));
            assert_eq!(cell.win_rate, count as f64 / races as f64);
            check_wilson(cell.ci95, count, races);
            if alpha == grid.reference_alpha {
                assert_eq!(cell.p_value_vs_reference, None);
                continue;
            }
            let (b, c) = discordant(&reference, &wins);
            let exact = mcnemar_by_integers(b, c);
            let p = cell.p_value_vs_reference.unwrap();
            assert!(
                (p - exact).abs() <= 1e-12 * exact,
                "{length} s, alpha {alpha}: b = {b}, c = {c}: {p} vs {exact}"
            );
            if exact < 0.05 {
                small += 1;
            }
            // A p-value of 1 would not tell the cells apart: some are not.
            assert!(b + c > 0, "{length} s, alpha {alpha}");
        }
    }
    assert!(
        small >= 2,
        "{small} cells differ significantly from alpha = 1"
    );
    std::fs::remove_dir_all(&dir).unwrap();

    // Without the reference among the alphas there is nothing to compare.
    let mut other = grid.clone();
    other.base = straight_config(5, 4);
    other.reference_alpha = 2.0;
    let table = run_grid(&other, &lane_keepers(&calls), &RunOptions::default()).unwrap();
    assert!(table.cells.iter().all(|c| c.p_value_vs_reference.is_none()));
}

/// The raw lines of a races file with the `(scenario, index)` each holds.
fn raw_lines(path: &Path) -> Vec<(String, usize, String)> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| {
            let line: RaceLine = serde_json::from_str(l).unwrap();
            (line.scenario, line.index, l.to_string())
        })
        .collect()
}

#[test]
fn a_shuffled_duplicated_and_cut_short_races_file_resumes_to_the_same_summary() {
    let races = 20;
    let config = straight_config(races, 8);
    let uninterrupted = {
        let calls = AtomicUsize::new(0);
        run_study(&config, &lane_keepers(&calls), &RunOptions::default()).unwrap()
    };
    assert!(
        uninterrupted
            .summary
            .scenarios
            .iter()
            .all(|s| s.wins > 0 && s.wins < races),
        "a useful test: {:?}",
        uninterrupted.summary
    );
    let dir = temp_dir("resume");
    let opts = RunOptions {
        output_dir: Some(dir.clone()),
        jobs: Some(2),
        ..Default::default()
    };
    let calls = AtomicUsize::new(0);
    run_study(&config, &lane_keepers(&calls), &opts).unwrap();
    let path = dir.join(RACES_FILE);
    let original = raw_lines(&path);
    assert_eq!(original.len(), 2 * races);
    let find = |sc: &str, i: usize| -> String {
        original
            .iter()
            .find(|(s, j, _)| s == sc && *j == i)
            .map(|(_, _, l)| l.clone())
            .unwrap()
    };

    // Three races lost, one more cut short at the end.
    let lost = [("B", 3), ("A", 11), ("B", 11)];
    let cut = ("A", 15);
    let mut kept: Vec<&(String, usize, String)> = original
        .iter()
        .filter(|(s, i, _)| !lost.contains(&(s.as_str(), *i)) && (s.as_str(), *i) != cut)
        .collect();
    // Out of order: a fixed permutation of the race indices, B before A.
    kept.sort_by_key(|(s, i, _)| ((i * 7) % races, s != "B"));
    let mut text: Vec<String> = kept.iter().map(|(_, _, l)| l.clone()).collect();
    // Exact duplicates, one at the very start and one in the middle.
    text.insert(0, find("B", 19));
    text.insert(text.len() / 2, find("A", 0));
    // A second line of race A 5 later in the file that disagrees (as a rerun
    // with other solve times, and here another result): the first line of a
    // race counts.
    let mut altered: RaceLine = serde_json::from_str(&find("A", 5)).unwrap();
    altered.outcome.ego_wins = !altered.outcome.ego_wins;
    altered.outcome.ego_ahead_at_end = !altered.outcome.ego_ahead_at_end;
    altered.outcome.solve_times_s = vec![[0.5, 0.5]; altered.outcome.solve_times_s.len()];
    text.push(serde_json::to_string(&altered).unwrap());
    // A scenario the study does not have, and a race beyond its count (left
    // by a longer run): both ignored.
    let mut foreign: RaceLine = serde_json::from_str(&find("A", 2)).unwrap();
    foreign.scenario = "Z".into();
    text.push(serde_json::to_string(&foreign).unwrap());
    let mut beyond: RaceLine = serde_json::from_str(&find("B", 2)).unwrap();
    beyond.index = races + 5;
    beyond.outcome.ego_wins = !beyond.outcome.ego_wins;
    text.push(serde_json::to_string(&beyond).unwrap());
    let tail = find(cut.0, cut.1);
    let mut body = text.join("\n");
    body.push('\n');
    body.push_str(&tail[..tail.len() / 2]);
    std::fs::write(&path, &body).unwrap();
    let stored = read_races(&path).unwrap();
    assert_eq!(stored.len(), text.len(), "the fragment is not read");

    let calls = AtomicUsize::new(0);
    let resumed = run_study(&config, &lane_keepers(&calls), &opts).unwrap();
    // Four scenarios of races rerun, and race 3's stored A before its lost
    // B (for what a race's scenarios share; not written again).
    assert_eq!(
        calls.load(Ordering::Relaxed),
        2 * 5,
        "the lost and the cut races rerun"
    );
    assert_eq!(resumed.races, uninterrupted.races);
    assert_eq!(
        without_wall_time(resumed.summary.clone()),
        without_wall_time(uninterrupted.summary.clone())
    );
    // The file now parses throughout and holds the four new lines.
    let after = std::fs::read_to_string(&path).unwrap();
    assert!(after.ends_with('\n'));
    assert_eq!(read_races(&path).unwrap().len(), text.len() + 4);

    // Fewer races asked for later: nothing runs, and the summary is that of
    // an uninterrupted run of the first ten.
    let ten = StudyConfig {
        races: 10,
        ..config.clone()
    };
    let calls = AtomicUsize::new(0);
    let shorter = run_study(&ten, &lane_keepers(&calls), &opts).unwrap();
    assert_eq!(calls.load(Ordering::Relaxed), 0);
    let fresh = run_study(&ten, &lane_keepers(&calls), &RunOptions::default()).unwrap();
    assert_eq!(shorter.races, fresh.races);
    assert_eq!(
        without_wall_time(shorter.summary),
        without_wall_time(fresh.summary)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The smallest centre distance of a race by the closed-form motion (on the
/// straight, `X = s` and `Y = e_y`; lanes are held), sampled finely.
fn min_distance_by_hand(initial: &JointState, ego_a: f64, t: f64) -> f64 {
    let (ego, opp) = (&initial[CAR_2], &initial[CAR_1]);
    let dy = ego[3] - opp[3];
    (0..=20_000)
        .map(|k| {
            let tk = t * k as f64 / 20_000.0;
            let ds = (ego[2] + ego[0] * tk + 0.5 * ego_a * tk * tk) - (opp[2] + opp[0] * tk);
            ds.hypot(dy)
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn near_misses_and_the_median_distance_match_the_closed_form_motion() {
    // Lanes 0.45-0.5 apart: a car that draws level passes within half a
    // metre, one that does not stays more than 0.6 m away.
    let races = 40;
    let mut config = straight_config(races, 5);
    config.race.duration = 2.0;
    config.race.near_miss_distance = 0.6;
    let calls = AtomicUsize::new(0);
    let results = run_study(&config, &lane_keepers(&calls), &RunOptions::default()).unwrap();
    let mut seen_both = [false; 2];
    for (sc, summary) in config.scenarios.iter().zip(&results.summary.scenarios) {
        let mut distances: Vec<f64> = (0..races)
            .map(|i| min_distance_by_hand(&draw_initial(&config, i), ego_accel(sc.ego_alpha), 2.0))
            .collect();
        let near = distances.iter().filter(|&&d| d < 0.6).count();
        assert_eq!(summary.near_misses, near, "{}", sc.name);
        assert_eq!(summary.collisions, 0);
        seen_both[usize::from(near > 0 && near < races)] = true;
        distances.sort_by(f64::total_cmp);
        let median = 0.5 * (distances[races / 2 - 1] + distances[races / 2]);
        let got = summary.min_distance_median.unwrap();
        assert!(
            (got - median).abs() < 2e-3,
            "{}: {got} vs {median}",
            sc.name
        );
    }
    assert!(seen_both[1], "some races are near misses and some are not");
}
