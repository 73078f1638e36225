//! The study with the real game-solving controller plugged in through the
//! factory: the seam works end to end, and the closed loop is deterministic
//! (what the study's thread-count independence and resume rely on).

use gne_examples::racing::{GameController, RacingGame};
use gne_examples::sim::{CarController, ControllerError};
use gne_examples::study::{
    ControllerRequest, RaceLine, RunOptions, StudyConfig, controller_factory, run_study,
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
