//! What a study runs: the track, the race, the initial-condition ranges,
//! each car's `alpha` and speed limit, and the scenarios.

use serde::{Deserialize, Serialize};

use super::StudyError;
use crate::sim::RaceConfig;
use crate::track::Track;

/// Uniform ranges `[lo, hi]` of the random initial conditions (spec table;
/// "relative" ranges are added to the other car's drawn value). Both cars
/// start aligned with the centerline (`e_psi = 0`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialRanges {
    /// Opponent arc length.
    pub opponent_s: [f64; 2],
    /// Ego arc length minus the opponent's.
    pub ego_s_relative: [f64; 2],
    /// Opponent speed.
    pub opponent_v: [f64; 2],
    /// Ego speed minus the opponent's.
    pub ego_v_relative: [f64; 2],
    /// Ego lateral offset.
    pub ego_e_y: [f64; 2],
    /// Opponent lateral offset minus the ego's.
    pub opponent_e_y_relative: [f64; 2],
}

impl InitialRanges {
    /// The paper's table on `track` (length `L`, half-width `H`): opponent
    /// `s` in `[0, L]`, ego `s` relative `[-1.75, -1.5]`, opponent `v` in
    /// `[1, 2]`, ego `v` relative `[0.25, 0.75]`, ego `e_y` in
    /// `[-H/3, H/3]`, opponent `e_y` relative `[-H/8, H/8]`.
    pub fn paper(track: &Track) -> Self {
        let h = track.half_width();
        Self {
            opponent_s: [0.0, track.length()],
            ego_s_relative: [-1.75, -1.5],
            opponent_v: [1.0, 2.0],
            ego_v_relative: [0.25, 0.75],
            ego_e_y: [-h / 3.0, h / 3.0],
            opponent_e_y_relative: [-h / 8.0, h / 8.0],
        }
    }

    fn named(&self) -> [(&'static str, [f64; 2]); 6] {
        [
            ("opponent_s", self.opponent_s),
            ("ego_s_relative", self.ego_s_relative),
            ("opponent_v", self.opponent_v),
            ("ego_v_relative", self.ego_v_relative),
            ("ego_e_y", self.ego_e_y),
            ("opponent_e_y_relative", self.opponent_e_y_relative),
        ]
    }
}

/// One arm of the study: the ego's `alpha` and how it uses it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// Short name ("A", "B", "alpha=0.2"), unique within the study.
    pub name: String,
    /// The `alpha` the ego solves its game with (an adaptive ego's start).
    pub ego_alpha: f64,
    /// Fixed, or estimated from the opponent's moves.
    #[serde(default)]
    pub policy: EgoPolicy,
}

impl Scenario {
    /// The paper's two arms: A (ego `alpha = 1`, normalized) and B (ego
    /// `alpha = 0.05`, aggressive), both fixed.
    pub fn paper_arms() -> Vec<Self> {
        [("A", 1.0), ("B", 0.05)]
            .into_iter()
            .map(|(name, ego_alpha)| Self {
                name: name.into(),
                ego_alpha,
                policy: EgoPolicy::Fixed,
            })
            .collect()
    }
}

/// How the ego chooses its `alpha`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EgoPolicy {
    /// The scenario's `ego_alpha` throughout.
    #[default]
    Fixed,
    /// Starts at `ego_alpha`, estimates the opponent's `alpha` each period
    /// from its moves and plays the estimate
    /// ([`crate::racing::AdaptiveController`]).
    Adaptive,
}

/// A Monte Carlo study: every scenario runs on the same random draws, race
/// `i` drawn from a ChaCha stream seeded by `(seed, i)`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StudyConfig {
    /// Number of races per scenario.
    pub races: usize,
    /// Seed of the initial-condition draws.
    pub seed: u64,
    /// The track.
    pub track: Track,
    /// Race length (`race.duration`), period, checks, who is the ego.
    pub race: RaceConfig,
    /// Ranges of the initial conditions.
    pub ranges: InitialRanges,
    /// Speed limit per car index (both cars know both).
    pub v_max: [f64; 2],
    /// The `alpha` the opponent solves its game with.
    pub opponent_alpha: f64,
    /// If set, each race's opponent `alpha` is drawn log-uniformly from
    /// `[lo, hi]` instead (a function of `(seed, race)`), so that an
    /// estimate of it can be checked.
    #[serde(default)]
    pub opponent_alpha_range: Option<[f64; 2]>,
    /// The arms; the first two are compared pairwise (McNemar).
    pub scenarios: Vec<Scenario>,
}

impl StudyConfig {
    /// The paper's study: `races` races on the L-track, 2.0 s each,
    /// opponent car 1 with `v_max = 2.85` and `alpha = 1`, ego car 2 with
    /// `v_max = 3.0`, scenario A (ego `alpha = 1`) and B (ego `alpha = 0.05`).
    pub fn paper(races: usize, seed: u64) -> Self {
        let track = Track::l_track();
        Self {
            races,
            seed,
            ranges: InitialRanges::paper(&track),
            track,
            race: RaceConfig::default(),
            v_max: [2.85, 3.0],
            opponent_alpha: 1.0,
            opponent_alpha_range: None,
            scenarios: Scenario::paper_arms(),
        }
    }

    /// Checks ranges, `alpha`, speed limits, scenario names and the race.
    pub fn validate(&self) -> Result<(), StudyError> {
        let bad = |reason: String| Err(StudyError::Config(reason));
        self.race
            .periods()
            .map_err(|e| StudyError::Config(e.to_string()))?;
        for (name, [lo, hi]) in self.ranges.named() {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return bad(format!(
                    "range {name} = [{lo}, {hi}] must be finite with lo <= hi"
                ));
            }
        }
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !positive(self.opponent_alpha) {
            return bad(format!(
                "opponent alpha {} must be finite and positive",
                self.opponent_alpha
            ));
        }
        if let Some([lo, hi]) = self.opponent_alpha_range
            && !(positive(lo) && positive(hi) && lo <= hi)
        {
            return bad(format!(
                "opponent alpha range [{lo}, {hi}] must be finite and positive with lo <= hi"
            ));
        }
        for (car, v) in self.v_max.iter().enumerate() {
            if !positive(*v) {
                return bad(format!(
                    "v_max of car {} = {v} must be finite and positive",
                    car + 1
                ));
            }
        }
        if self.scenarios.is_empty() {
            return bad("a study needs at least one scenario".into());
        }
        for (i, s) in self.scenarios.iter().enumerate() {
            if !positive(s.ego_alpha) {
                return bad(format!(
                    "scenario {} has ego alpha {}: it must be finite and positive",
                    s.name, s.ego_alpha
                ));
            }
            if self.scenarios[..i].iter().any(|t| t.name == s.name) {
                return bad(format!("scenario name {:?} is used twice", s.name));
            }
        }
        Ok(())
    }
}
