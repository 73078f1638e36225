//! Shared fixtures of gne-examples' integration tests: closed-form lane
//! keepers for studies, and the statistics worked out by hand (exact
//! binomial sums, the Wilson score equation) that summaries are checked
//! against. Each test file uses only some of them.
#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use gne_examples::sim::{CAR_1, CAR_2, CarController, JointState, LaneKeeping};
use gne_examples::stats::{Z_95, wilson_interval};
use gne_examples::study::{
    ControllerFactory, ControllerRequest, InitialRanges, StudyConfig, StudySummary,
    controller_factory,
};
use gne_examples::track::Track;

/// Ego acceleration as a function of its alpha: more aggressive, faster.
pub fn ego_accel(alpha: f64) -> f64 {
    0.1 * alpha.powf(-0.3)
}

/// The paper's study moved to the straight track, with the cars on lanes at
/// least 0.45 apart (so they never collide).
pub fn straight_config(races: usize, seed: u64) -> StudyConfig {
    let mut config = StudyConfig::paper(races, seed);
    config.track = Track::straight();
    config.ranges = InitialRanges {
        opponent_s: [0.0, 5.0],
        ego_s_relative: [-1.75, -1.5],
        opponent_v: [1.0, 2.0],
        ego_v_relative: [0.25, 0.75],
        ego_e_y: [-0.3, -0.2],
        opponent_e_y_relative: [0.45, 0.5],
    };
    config
}

/// Lane keepers: each car holds its starting lane; the opponent coasts,
/// the ego accelerates by `ego_accel(alpha)`.
pub fn lane_keepers(calls: &AtomicUsize) -> impl ControllerFactory + '_ {
    controller_factory(move |request: &ControllerRequest<'_>| {
        calls.fetch_add(1, Ordering::Relaxed);
        let car = request.car;
        let a = if car == request.config.race.ego {
            ego_accel(request.alpha)
        } else {
            0.0
        };
        let mut driver =
            LaneKeeping::new(&request.config.track, request.initial[car][3], a).for_car(car);
        driver.v_max = 100.0;
        Ok(Box::new(driver) as Box<dyn CarController>)
    })
}

/// Whether the ego ends ahead, by the closed-form motion.
pub fn ego_ahead_by_hand(initial: &JointState, ego_a: f64, t: f64) -> bool {
    let s = |x: &[f64; 6], a: f64| x[2] + x[0] * t + 0.5 * a * t * t;
    s(&initial[CAR_2], ego_a) > s(&initial[CAR_1], 0.0)
}

pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gne-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

pub fn without_wall_time(mut s: StudySummary) -> StudySummary {
    s.wall_s = 0.0;
    s
}

/// `C(n, k)` exactly, in integers.
pub fn choose(n: u64, k: u64) -> u128 {
    (0..k).fold(1u128, |c, i| c * (n - i) as u128 / (i + 1) as u128)
}

/// Exact two-sided McNemar p-value by an integer binomial sum:
/// `min(1, 2 sum_{k <= min(b, c)} C(b + c, k) / 2^(b + c))`.
pub fn mcnemar_by_integers(b: u64, c: u64) -> f64 {
    let n = b + c;
    let tail: u128 = (0..=b.min(c)).map(|k| choose(n, k)).sum();
    (2.0 * tail as f64 / 2f64.powi(n as i32)).min(1.0)
}

/// `ci` is the Wilson interval of `wins / races`, and each end inside
/// (0, 1) solves the score equation `(p_hat - p)^2 = z^2 p (1 - p) / n`.
pub fn check_wilson(ci: [f64; 2], wins: usize, races: usize) {
    assert_eq!(
        ci,
        wilson_interval(wins as u64, races as u64, Z_95).unwrap(),
        "{wins}/{races}"
    );
    let (n, p_hat) = (races as f64, wins as f64 / races as f64);
    assert_eq!(ci[0] == 0.0, wins == 0, "{wins}/{races}: {ci:?}");
    assert_eq!(ci[1] == 1.0, wins == races, "{wins}/{races}: {ci:?}");
    for p in ci.into_iter().filter(|p| 0.0 < *p && *p < 1.0) {
        let lhs = (p_hat - p).powi(2);
        let rhs = Z_95 * Z_95 * p * (1.0 - p) / n;
        assert!((lhs - rhs).abs() < 1e-14, "{wins}/{races}: {p}");
    }
}
