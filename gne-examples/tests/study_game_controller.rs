//! The study with the real game-solving controller plugged in through the
//! factory: the seam works end to end, and the closed loop is deterministic
//! (what the study's thread-count independence and resume rely on).

use gne_examples::racing::{GameController, GameControllers, RacingGame};
use gne_examples::sim::{CarController, ControllerError};
use gne_examples::study::{
    ControllerRequest, RACES_FILE, RaceLine, RunOptions, StudyConfig, controller_factory,
    read_races, run_one, run_study,
};

/// The lines without the solve times (wall-clock, so never reproducible).
fn without_times(mut lines: Vec<RaceLine>) -> Vec<RaceLine> {
    for l in &mut lines {
        l.outcome.solve_times_s.clear();
    }
    lines
}

#[test]
fn game_controllers_race_deterministically_through_the_study() {
    let mut config = StudyConfig::paper(2, 1);
    config.race.duration = 0.5;
    let factory = controller_factory(|r: &ControllerRequest<'_>| {
        let game = RacingGame::new(r.config.track.clone(), r.initial, r.config.v_max, 10);
        let controller = GameController::new(game, r.car, r.alpha).map_err(ControllerError::new)?;
        Ok(Box::new(controller) as Box<dyn CarController>)
    });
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
    assert_eq!(without_times(one.races.clone()), without_times(two.races));
    let s = &one.summary;
    for sc in &s.scenarios {
        assert_eq!(sc.races, 2);
        assert_eq!(sc.solves, 2 * 5 * 2);
        // The games keep d_safe = 0.4 at their stages: no collision this early.
        assert_eq!(sc.collisions, 0);
    }
    // Real solves take time, and every one is timed.
    assert!(s.solve_ms_median.unwrap() > 0.0);
    for line in &one.races {
        assert_eq!(line.outcome.solve_times_s.len(), 5);
        assert!(
            line.outcome
                .solve_times_s
                .iter()
                .flatten()
                .all(|t| *t > 0.0)
        );
    }
}

/// A race interrupted between its scenarios resumes to the records of the
/// uninterrupted study: its stored scenario runs again, unwritten, so that
/// the later one finds the equilibria to replay that it found the first
/// time (`GameControllers`, `RaceScratch`).
#[test]
fn a_race_interrupted_between_its_scenarios_resumes_to_the_same_records() {
    let mut config = StudyConfig::paper(8, 0);
    config.race.duration = 2.0;
    let factory = GameControllers::new(6);
    let dir = std::env::temp_dir().join(format!("gne-resume-scratch-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let opts = RunOptions {
        output_dir: Some(dir.clone()),
        jobs: Some(1),
        ..Default::default()
    };
    let full = run_study(&config, &factory, &opts).unwrap();
    // "Interrupted" after scenario A of every race.
    let file = dir.join(RACES_FILE);
    let kept: String = read_races(&file)
        .unwrap()
        .iter()
        .filter(|l| l.scenario == "A")
        .map(|l| serde_json::to_string(l).unwrap() + "\n")
        .collect();
    std::fs::write(&file, kept).unwrap();
    let resumed = run_study(&config, &GameControllers::new(6), &opts).unwrap();
    assert_eq!(
        without_times(resumed.races),
        without_times(full.races.clone())
    );
    // The test can tell: scenario B run without scenario A before it (no
    // equilibria to replay) is another race in some of them.
    let stored_b: Vec<&RaceLine> = full.races.iter().filter(|l| l.scenario == "B").collect();
    let differs = stored_b.iter().any(|line| {
        let alone = run_one(&config, 1, line.index, &factory).unwrap();
        alone.outcome.final_s != line.outcome.final_s
            || alone.outcome.min_distance != line.outcome.min_distance
    });
    assert!(differs, "no race depends on what scenario A left");
    std::fs::remove_dir_all(&dir).unwrap();
}
