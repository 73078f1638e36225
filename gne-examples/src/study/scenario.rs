//! Race scenarios as data: what a study draws (the initial-condition
//! ranges), on which track, how long each race is, and the cars' speed
//! limits and the opponent's `alpha`: everything but the ego's arms.
//!
//! The built-in ones live in `gne-examples/scenarios/*.json` (compiled in),
//! each with a description that says why a pass is possible in it or not;
//! any other file of the same form can be given by path
//! (`gne study --scenario FILE.json`).
//!
//! ```
//! use gne_examples::study::RaceScenario;
//!
//! let close = RaceScenario::load("close")?;
//! assert!(close.ranges.ego_s_relative[1] > -1.0); // the ego starts within a metre
//! let config = close.study_config(100, 0)?;
//! assert_eq!(config.race.duration, close.race_seconds);
//! assert_eq!(config.scenarios.len(), 2); // arms A (alpha 1) and B (alpha 0.05)
//! # Ok::<(), gne_examples::study::StudyError>(())
//! ```

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{InitialRanges, Scenario, StudyConfig, StudyError};
use crate::sim::RaceConfig;
use crate::track::Track;

/// The built-in scenarios: name and file contents.
const BUILTIN: [(&str, &str); 3] = [
    ("paper", include_str!("../../scenarios/paper.json")),
    ("close", include_str!("../../scenarios/close.json")),
    ("long", include_str!("../../scenarios/long.json")),
];

/// A track the scenario files can name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrackName {
    /// [`Track::l_track`], the study's closed circuit.
    LTrack,
    /// [`Track::straight`].
    Straight,
    /// [`Track::curve`].
    Curve,
}

impl TrackName {
    /// The track.
    pub fn track(self) -> Track {
        match self {
            Self::LTrack => Track::l_track(),
            Self::Straight => Track::straight(),
            Self::Curve => Track::curve(),
        }
    }
}

/// One race scenario (the contents of a scenario file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RaceScenario {
    /// Short name, as `--scenario` takes it.
    pub name: String,
    /// What the scenario is and why a pass is possible in it (or not): a
    /// short physical argument.
    pub description: String,
    /// The track.
    pub track: TrackName,
    /// Race length in seconds (a whole number of 0.1 s periods).
    pub race_seconds: f64,
    /// Ranges of the initial conditions (absolute units: m, m/s).
    pub ranges: InitialRanges,
    /// Speed limits of car 1 (the opponent) and car 2 (the ego).
    pub v_max: [f64; 2],
    /// The `alpha` the opponent solves its game with.
    pub opponent_alpha: f64,
}

impl RaceScenario {
    /// The names of the built-in scenarios.
    pub fn builtin_names() -> impl Iterator<Item = &'static str> {
        BUILTIN.iter().map(|(name, _)| *name)
    }

    /// Every built-in scenario, in order.
    ///
    /// # Errors
    /// [`StudyError::Config`] if a built-in file does not parse (a bug,
    /// caught by the tests).
    pub fn builtins() -> Result<Vec<Self>, StudyError> {
        BUILTIN
            .iter()
            .map(|(name, text)| Self::from_json(text, name))
            .collect()
    }

    /// A built-in scenario by name, or a scenario file by path.
    ///
    /// # Errors
    /// [`StudyError::Config`] naming the built-in scenarios if `name_or_path`
    /// is neither one of them nor a readable file; a file that does not
    /// parse or whose scenario is invalid.
    pub fn load(name_or_path: &str) -> Result<Self, StudyError> {
        if let Some((name, text)) = BUILTIN.iter().find(|(name, _)| *name == name_or_path) {
            return Self::from_json(text, name);
        }
        let path = Path::new(name_or_path);
        if !path.is_file() {
            let names: Vec<&str> = Self::builtin_names().collect();
            return Err(StudyError::Config(format!(
                "no scenario {name_or_path:?}: give one of {} or the path of a scenario file",
                names.join(", ")
            )));
        }
        let text = std::fs::read_to_string(path).map_err(|e| {
            StudyError::Config(format!("cannot read scenario file {}: {e}", path.display()))
        })?;
        Self::from_json(&text, &path.display().to_string())
    }

    /// Parses and checks a scenario; `origin` names it in errors.
    ///
    /// # Errors
    /// [`StudyError::Config`] for malformed JSON, unknown fields, or a
    /// scenario that [`RaceScenario::study_config`] would refuse.
    pub fn from_json(text: &str, origin: &str) -> Result<Self, StudyError> {
        let scenario: Self = serde_json::from_str(text)
            .map_err(|e| StudyError::Config(format!("scenario {origin}: {e}")))?;
        scenario
            .study_config(1, 0)
            .map_err(|e| StudyError::Config(format!("scenario {origin}: {e}")))?;
        Ok(scenario)
    }

    /// The study of this scenario with `races` paired races drawn from
    /// `seed`, and the paper's two arms: A (ego `alpha = 1`) and B (ego
    /// `alpha = 0.05`).
    ///
    /// # Errors
    /// [`StudyError::Config`] if the study is invalid
    /// ([`StudyConfig::validate`]) or, on an open track, the drawn arc
    /// lengths can leave it.
    pub fn study_config(&self, races: usize, seed: u64) -> Result<StudyConfig, StudyError> {
        let track = self.track.track();
        if !track.description().closed {
            let r = &self.ranges;
            let lowest = r.opponent_s[0] + r.ego_s_relative[0].min(0.0);
            let highest = r.opponent_s[1] + r.ego_s_relative[1].max(0.0);
            if lowest < 0.0 || highest > track.length() {
                return Err(StudyError::Config(format!(
                    "arc lengths from {lowest} to {highest} can leave the open track {} (length {})",
                    track.name(),
                    track.length()
                )));
            }
        }
        let config = StudyConfig {
            races,
            seed,
            track,
            race: RaceConfig {
                duration: self.race_seconds,
                ..RaceConfig::default()
            },
            ranges: self.ranges,
            v_max: self.v_max,
            opponent_alpha: self.opponent_alpha,
            opponent_alpha_range: None,
            scenarios: Scenario::paper_arms(),
        };
        config.validate()?;
        Ok(config)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_scenario_is_the_paper_study() {
        let from_file = RaceScenario::load("paper")
            .unwrap()
            .study_config(7, 3)
            .unwrap();
        let paper = StudyConfig::paper(7, 3);
        // Bit for bit, so that the draws are the same races.
        assert_eq!(from_file.ranges, paper.ranges);
        assert_eq!(from_file.race, paper.race);
        assert_eq!(from_file.v_max, paper.v_max);
        assert_eq!(from_file.opponent_alpha, paper.opponent_alpha);
        assert_eq!(from_file.scenarios, paper.scenarios);
        assert_eq!(from_file.track.name(), paper.track.name());
        // And the paper's table (spec), independently of InitialRanges::paper.
        let r = from_file.ranges;
        assert_eq!(r.ego_s_relative, [-1.75, -1.5]);
        assert_eq!(r.ego_v_relative, [0.25, 0.75]);
        assert_eq!(r.opponent_v, [1.0, 2.0]);
        assert_eq!(r.opponent_s[1], paper.track.length());
    }

    #[test]
    fn every_builtin_parses_and_is_named_as_its_file() {
        let all = RaceScenario::builtins().unwrap();
        let names: Vec<&str> = RaceScenario::builtin_names().collect();
        assert_eq!(all.len(), names.len());
        for (s, name) in all.iter().zip(names) {
            assert_eq!(s.name, name);
            assert!(
                s.description.len() > 80,
                "{name}: say why a pass is possible"
            );
        }
    }

    #[test]
    fn close_starts_nearer_and_faster_and_long_races_longer() {
        let paper = RaceScenario::load("paper").unwrap();
        let close = RaceScenario::load("close").unwrap();
        let long = RaceScenario::load("long").unwrap();
        assert!(close.ranges.ego_s_relative[0] > paper.ranges.ego_s_relative[1]);
        assert!(close.ranges.ego_v_relative[0] >= paper.ranges.ego_v_relative[0]);
        assert!(close.ranges.ego_v_relative[1] > paper.ranges.ego_v_relative[1]);
        assert!((6.0..=10.0).contains(&long.race_seconds));
        assert_eq!(long.ranges, paper.ranges);
    }

    #[test]
    fn unknown_names_bad_files_and_invalid_scenarios_are_clear_errors() {
        let err = RaceScenario::load("nope").unwrap_err().to_string();
        assert!(err.contains("paper, close, long"), "{err}");
        let text = include_str!("../../scenarios/paper.json");
        let typo = text.replace("\"v_max\"", "\"vmax\"");
        assert!(RaceScenario::from_json(&typo, "typo").is_err());
        let odd = text.replace("\"race_seconds\": 2.0", "\"race_seconds\": 2.05");
        let err = RaceScenario::from_json(&odd, "odd")
            .unwrap_err()
            .to_string();
        assert!(err.contains("odd"), "{err}");
        let mut off = RaceScenario::load("paper").unwrap();
        off.track = TrackName::Straight;
        off.ranges.opponent_s = [0.0, 1.0e3];
        assert!(off.study_config(1, 0).is_err());
    }

    #[test]
    fn a_scenario_file_loads_by_path() {
        let dir = std::env::temp_dir().join(format!("gne-scenario-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("mine.json");
        let mut mine = RaceScenario::load("close").unwrap();
        mine.name = "mine".into();
        mine.race_seconds = 3.0;
        std::fs::write(&path, serde_json::to_string_pretty(&mine).unwrap()).unwrap();
        let loaded = RaceScenario::load(path.to_str().unwrap()).unwrap();
        assert_eq!(loaded, mine);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
