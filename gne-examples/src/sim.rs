//! The closed-loop race: two cars, each driven by a [`CarController`],
//! advanced by the bicycle plant ([`crate::bicycle`]), with collisions,
//! minimum distance and track limits checked at every plant sub-step.
//!
//! Car index 0 is car 1 (the opponent in the study), index 1 is car 2 (the
//! ego); [`RaceConfig::ego`] says which one the win is judged for.
//!
//! Each period the sim hands both controllers the period index and the joint
//! state of both cars (taken at the start of the period, so neither sees the
//! other's new input), clips each returned input to
//! [`RaceConfig::input_bounds`], holds it for the period and integrates the
//! plant sub-step by sub-step.
//!
//! ```
//! use gne_examples::bicycle::initial_state;
//! use gne_examples::sim::{run_race, CarController, LaneKeeping, RaceConfig};
//! use gne_examples::track::Track;
//!
//! let track = Track::straight();
//! let config = RaceConfig::default();
//! let initial = [
//!     initial_state(&track, 2.0, 0.3, 1.5),  // car 1, ahead
//!     initial_state(&track, 0.0, -0.3, 2.5), // car 2 (ego), faster
//! ];
//! let mut car1 = LaneKeeping::new(&track, 0.3, 0.0);
//! let mut car2 = LaneKeeping::new(&track, -0.3, 1.0).for_car(1);
//! let record = run_race(&track, &config, initial, [&mut car1, &mut car2]).unwrap();
//! assert_eq!(record.states.len(), 21);
//! assert!(record.outcome.ego_wins);
//! ```

mod lane_keeping;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::bicycle::{self, ACCEL_LIMIT, STEER_LIMIT, index};
use crate::track::Track;

pub use lane_keeping::LaneKeeping;

/// Index of car 1, the opponent in the study.
pub const CAR_1: usize = 0;
/// Index of car 2, the ego in the study.
pub const CAR_2: usize = 1;

/// The states `[v, e_psi, s, e_y, X, Y]` of both cars, car 1 first.
pub type JointState = [[f64; 6]; 2];

/// What a car's game solve gave this period.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolveOutcome {
    /// The game was solved: the input is the first of an equilibrium plan.
    Solved,
    /// The exact game failed and a relaxed game (e.g. the shared constraint
    /// softened by a penalised slack) was solved instead: the input is the
    /// first of that plan, which is not an equilibrium of the exact game.
    Relaxed,
    /// No solve succeeded: the input is the controller's fallback (the next
    /// input of its last successful plan, or zero).
    Failed,
}

/// A controller's answer for one period.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ControlStep {
    /// `[a, delta]` to apply (the sim clips it to the input bounds).
    pub input: [f64; 2],
    /// How the input was obtained.
    pub outcome: SolveOutcome,
    /// Wall-clock seconds the controller spent (0 for controllers that do
    /// not solve anything).
    pub solve_time_s: f64,
    /// The controller's estimate of the opponent's `alpha` after this
    /// period's observation, if it estimates one (an adaptive controller).
    #[serde(default)]
    pub opponent_alpha_estimate: Option<f64>,
}

/// A controller that cannot continue the race (not a failed solve, which
/// is reported through [`SolveOutcome::Failed`], but e.g. a game that cannot
/// be built). The race stops with [`SimError::Controller`].
#[derive(Debug, Error)]
#[error("{0}")]
pub struct ControllerError(Box<dyn std::error::Error + Send + Sync>);

impl ControllerError {
    /// Wraps a message or any error.
    pub fn new(error: impl Into<Box<dyn std::error::Error + Send + Sync>>) -> Self {
        Self(error.into())
    }
}

/// A car's driver: called once per control period.
///
/// The controller owns whatever it carries between periods (its previous
/// plan for warm starts and for the fallback input, its game and solver
/// workspaces). It knows which car it drives from its construction (see
/// [`crate::study::ControllerFactory`]). The trait is object-safe, and
/// controllers are built per race, so they need not be `Send`.
pub trait CarController {
    /// The input for `period` (0-based; time `period * RaceConfig::period`)
    /// given the joint state of both cars at the start of the period
    /// (unrolled arc lengths), and how it was obtained.
    fn control(
        &mut self,
        period: usize,
        states: &JointState,
    ) -> Result<ControlStep, ControllerError>;
}

/// Box bounds of the plant's inputs: `lower[i] <= u[i] <= upper[i]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InputBounds {
    /// `[a_min, delta_min]`.
    pub lower: [f64; 2],
    /// `[a_max, delta_max]`.
    pub upper: [f64; 2],
}

impl Default for InputBounds {
    /// The racing game's bounds: `a in [-2.1, 2.1]`, `delta in [-0.436, 0.436]`.
    fn default() -> Self {
        Self {
            lower: [-ACCEL_LIMIT, -STEER_LIMIT],
            upper: [ACCEL_LIMIT, STEER_LIMIT],
        }
    }
}

/// How a race is run and judged.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RaceConfig {
    /// Race length in seconds (a whole number of periods).
    pub duration: f64,
    /// Control period in seconds.
    pub period: f64,
    /// Plant RK4 sub-steps per period (checks happen at each).
    pub substeps: usize,
    /// Centre distance below which the cars collided.
    pub d_collide: f64,
    /// Centre distance below which a race without a collision counts as a
    /// near miss. Default [`NEAR_MISS_DISTANCE`]. At least `d_collide`.
    #[serde(default = "default_near_miss_distance")]
    pub near_miss_distance: f64,
    /// A car with `|e_y| > half_width + off_track_margin` left the track.
    pub off_track_margin: f64,
    /// Index of the ego car (whose win is judged); the other is the opponent.
    pub ego: usize,
    /// The plant saturates inputs to these bounds.
    pub input_bounds: InputBounds,
}

impl Default for RaceConfig {
    /// The study's race: 2.0 s of 0.1 s periods, 10 sub-steps, collision
    /// below 0.3, off-track margin 0.05, ego car 2.
    fn default() -> Self {
        Self {
            duration: 2.0,
            period: bicycle::GAME_DT,
            substeps: bicycle::PLANT_SUBSTEPS,
            d_collide: 0.3,
            near_miss_distance: default_near_miss_distance(),
            off_track_margin: 0.05,
            ego: CAR_2,
            input_bounds: InputBounds::default(),
        }
    }
}

/// The default [`RaceConfig::near_miss_distance`]: 0.35, halfway between
/// the collision distance (0.3) and the racing games' safety distance
/// (`racing::game::D_SAFE`, 0.4): a race closer than this lost more than
/// half of the margin the plans keep. (The plans keep 0.4 at their stage
/// points; between them, and with the plant's sub-steps, a closed loop
/// whose cars run side by side dips a little below it in most races, so
/// 0.4 itself would count nearly every close race.)
pub const NEAR_MISS_DISTANCE: f64 = 0.35;

fn default_near_miss_distance() -> f64 {
    NEAR_MISS_DISTANCE
}

impl RaceConfig {
    /// The number of control periods, after checking the configuration.
    pub fn periods(&self) -> Result<usize, SimError> {
        let bad = |reason: String| Err(SimError::Config(reason));
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !positive(self.period) {
            return bad(format!(
                "period {} must be finite and positive",
                self.period
            ));
        }
        if !(self.duration.is_finite() && self.duration >= 0.0) {
            return bad(format!(
                "duration {} must be finite and non-negative",
                self.duration
            ));
        }
        let periods = (self.duration / self.period).round();
        if (periods * self.period - self.duration).abs() > 1e-9 * self.duration.max(1.0) {
            return bad(format!(
                "duration {} is not a whole number of periods of {}",
                self.duration, self.period
            ));
        }
        if self.substeps == 0 {
            return bad("substeps must be at least 1".into());
        }
        if !(self.d_collide.is_finite() && self.d_collide >= 0.0) {
            return bad(format!(
                "d_collide {} must be finite and non-negative",
                self.d_collide
            ));
        }
        if !(self.near_miss_distance.is_finite() && self.near_miss_distance >= self.d_collide) {
            return bad(format!(
                "near_miss_distance {} must be finite and at least d_collide {}",
                self.near_miss_distance, self.d_collide
            ));
        }
        if !self.off_track_margin.is_finite() {
            return bad(format!(
                "off_track_margin {} must be finite",
                self.off_track_margin
            ));
        }
        if self.ego > 1 {
            return bad(format!(
                "ego index {} must be 0 (car 1) or 1 (car 2)",
                self.ego
            ));
        }
        let b = &self.input_bounds;
        for i in 0..2 {
            if !(b.lower[i].is_finite() && b.upper[i].is_finite() && b.lower[i] <= b.upper[i]) {
                return bad(format!(
                    "input bounds of component {i} [{}, {}] must be finite and ordered",
                    b.lower[i], b.upper[i]
                ));
            }
        }
        Ok(periods as usize)
    }

    /// Index of the opponent car.
    pub fn opponent(&self) -> usize {
        1 - self.ego
    }
}

/// Why a race could not be run.
#[derive(Debug, Error)]
pub enum SimError {
    /// The race configuration is invalid.
    #[error("invalid race configuration: {0}")]
    Config(String),
    /// An initial state holds NaN or an infinity.
    #[error("initial state of car {} is not finite: {state:?}", car + 1)]
    InitialState {
        /// Car index.
        car: usize,
        /// The state.
        state: [f64; 6],
    },
    /// A controller gave up.
    #[error("controller of car {} failed at period {period}: {source}", car + 1)]
    Controller {
        /// Car index.
        car: usize,
        /// Period index.
        period: usize,
        /// What it reported.
        source: ControllerError,
    },
    /// A controller returned a NaN or infinite input or solve time.
    #[error("controller of car {} returned a non-finite step at period {period}: {step:?}", car + 1)]
    BadControl {
        /// Car index.
        car: usize,
        /// Period index.
        period: usize,
        /// What it returned.
        step: ControlStep,
    },
    /// The plant state became NaN or infinite (e.g. a car far off the track
    /// reached the centre of curvature, where the Frenet frame is singular).
    #[error("the plant state of car {} diverged at t = {time}: {state:?}", car + 1)]
    PlantDiverged {
        /// Car index.
        car: usize,
        /// Time of the sub-step.
        time: f64,
        /// The state.
        state: [f64; 6],
    },
}

/// What a race came to: the compact result kept for every race of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RaceOutcome {
    /// Initial states of both cars.
    pub initial: JointState,
    /// Unrolled arc length of both cars at the end.
    pub final_s: [f64; 2],
    /// Smallest centre distance over all sub-steps (and the start).
    pub min_distance: f64,
    /// When it occurred.
    pub min_distance_time: f64,
    /// First sub-step time with a centre distance below `d_collide`.
    pub collision_time: Option<f64>,
    /// Per car, the first sub-step time with `|e_y|` beyond the margin.
    pub off_track_time: [Option<f64>; 2],
    /// The ego's final arc length exceeds the opponent's.
    pub ego_ahead_at_end: bool,
    /// Ahead at the end, never collided, and the ego never left the track.
    pub ego_wins: bool,
    /// Per car, periods whose solve failed ([`SolveOutcome::Failed`]).
    pub failures: [usize; 2],
    /// Per car, periods that fell back to a relaxed game
    /// ([`SolveOutcome::Relaxed`]).
    pub fallbacks: [usize; 2],
    /// Per period, both cars' solve times in seconds (the time of the solve
    /// that gave the car its input: for two cars that share one solve,
    /// [`twin_controllers`](crate::racing::twin_controllers), that solve's
    /// time for both).
    pub solve_times_s: Vec<[f64; 2]>,
    /// Per car, its last estimate of the opponent's `alpha`, if its
    /// controller estimates one.
    #[serde(default)]
    pub opponent_alpha_estimate: [Option<f64>; 2],
}

impl RaceOutcome {
    /// Whether the cars collided.
    pub fn collided(&self) -> bool {
        self.collision_time.is_some()
    }

    /// Whether car `car` left the track.
    pub fn off_track(&self, car: usize) -> bool {
        self.off_track_time[car].is_some()
    }

    /// Whether the cars came closer than `distance` without colliding.
    pub fn near_miss(&self, distance: f64) -> bool {
        !self.collided() && self.min_distance < distance
    }
}

/// Everything about one race: the outcome and the per-period history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RaceRecord {
    /// How the race was run.
    pub config: RaceConfig,
    /// The result.
    pub outcome: RaceOutcome,
    /// Joint state at the start of every period and at the end
    /// (`periods + 1` entries; the first is `outcome.initial`).
    pub states: Vec<JointState>,
    /// Inputs applied (after clipping) in every period.
    pub inputs: Vec<[[f64; 2]; 2]>,
    /// How each car's input was obtained in every period.
    pub solves: Vec<[SolveOutcome; 2]>,
}

impl RaceRecord {
    /// Each car's inertial path `[X, Y]` at the period instants.
    pub fn paths(&self) -> [Vec<[f64; 2]>; 2] {
        let path = |car: usize| {
            self.states
                .iter()
                .map(|s| [s[car][index::X], s[car][index::Y]])
                .collect()
        };
        [path(0), path(1)]
    }
}

/// Tracks the checks done at every sub-step.
struct Watch {
    d_collide: f64,
    e_y_limit: f64,
    min_distance: f64,
    min_distance_time: f64,
    collision_time: Option<f64>,
    off_track_time: [Option<f64>; 2],
}

impl Watch {
    fn observe(&mut self, time: f64, states: [&[f64; 6]; 2]) {
        let dx = states[0][index::X] - states[1][index::X];
        let dy = states[0][index::Y] - states[1][index::Y];
        let distance = dx.hypot(dy);
        if distance < self.min_distance {
            self.min_distance = distance;
            self.min_distance_time = time;
        }
        if distance < self.d_collide && self.collision_time.is_none() {
            self.collision_time = Some(time);
        }
        for (car, state) in states.iter().enumerate() {
            if state[index::E_Y].abs() > self.e_y_limit && self.off_track_time[car].is_none() {
                self.off_track_time[car] = Some(time);
            }
        }
    }
}

/// Runs one closed-loop race from `initial` with `controllers[i]` driving
/// car index `i`.
///
/// # Errors
/// [`SimError`] for an invalid configuration or initial state, a controller
/// that gives up or returns non-finite numbers, or a diverging plant.
pub fn run_race(
    track: &Track,
    config: &RaceConfig,
    initial: JointState,
    mut controllers: [&mut dyn CarController; 2],
) -> Result<RaceRecord, SimError> {
    let periods = config.periods()?;
    for (car, state) in initial.iter().enumerate() {
        if state.iter().any(|v| !v.is_finite()) {
            return Err(SimError::InitialState { car, state: *state });
        }
    }
    let substep_dt = config.period / config.substeps as f64;
    let mut watch = Watch {
        d_collide: config.d_collide,
        e_y_limit: track.half_width() + config.off_track_margin,
        min_distance: f64::INFINITY,
        min_distance_time: 0.0,
        collision_time: None,
        off_track_time: [None; 2],
    };
    watch.observe(0.0, [&initial[0], &initial[1]]);

    let mut states = Vec::with_capacity(periods + 1);
    let mut inputs = Vec::with_capacity(periods);
    let mut solves = Vec::with_capacity(periods);
    let mut solve_times_s = Vec::with_capacity(periods);
    let mut failures = [0usize; 2];
    let mut fallbacks = [0usize; 2];
    let mut estimates = [None; 2];
    let mut paths = [
        Vec::with_capacity(config.substeps),
        Vec::with_capacity(config.substeps),
    ];
    let mut current = initial;
    states.push(current);

    for period in 0..periods {
        let mut input = [[0.0; 2]; 2];
        let mut outcome = [SolveOutcome::Solved; 2];
        let mut times = [0.0; 2];
        for (car, controller) in controllers.iter_mut().enumerate() {
            // Both controllers see the same joint state: the start of the period.
            let step =
                controller
                    .control(period, &current)
                    .map_err(|source| SimError::Controller {
                        car,
                        period,
                        source,
                    })?;
            let finite = step.input.iter().all(|v| v.is_finite())
                && step.solve_time_s.is_finite()
                && step.solve_time_s >= 0.0
                && step
                    .opponent_alpha_estimate
                    .is_none_or(|a| a.is_finite() && a > 0.0);
            if !finite {
                return Err(SimError::BadControl { car, period, step });
            }
            let b = &config.input_bounds;
            input[car] = [0, 1].map(|i| step.input[i].clamp(b.lower[i], b.upper[i]));
            outcome[car] = step.outcome;
            times[car] = step.solve_time_s;
            if step.opponent_alpha_estimate.is_some() {
                estimates[car] = step.opponent_alpha_estimate;
            }
            match step.outcome {
                SolveOutcome::Solved => {}
                SolveOutcome::Relaxed => fallbacks[car] += 1,
                SolveOutcome::Failed => failures[car] += 1,
            }
        }
        for (car, path) in paths.iter_mut().enumerate() {
            bicycle::simulate_substeps_into(
                track,
                current[car],
                input[car],
                config.period,
                config.substeps,
                path,
            );
        }
        let t0 = period as f64 * config.period;
        for j in 0..config.substeps {
            let time = t0 + (j + 1) as f64 * substep_dt;
            for (car, path) in paths.iter().enumerate() {
                if path[j].iter().any(|v| !v.is_finite()) {
                    return Err(SimError::PlantDiverged {
                        car,
                        time,
                        state: path[j],
                    });
                }
            }
            watch.observe(time, [&paths[0][j], &paths[1][j]]);
        }
        current = [paths[0][config.substeps - 1], paths[1][config.substeps - 1]];
        states.push(current);
        inputs.push(input);
        solves.push(outcome);
        solve_times_s.push(times);
    }

    let (ego, opponent) = (config.ego, config.opponent());
    let final_s = [current[0][index::S], current[1][index::S]];
    let ego_ahead_at_end = final_s[ego] > final_s[opponent];
    let ego_wins =
        ego_ahead_at_end && watch.collision_time.is_none() && watch.off_track_time[ego].is_none();
    Ok(RaceRecord {
        config: *config,
        outcome: RaceOutcome {
            initial,
            final_s,
            min_distance: watch.min_distance,
            min_distance_time: watch.min_distance_time,
            collision_time: watch.collision_time,
            off_track_time: watch.off_track_time,
            ego_ahead_at_end,
            ego_wins,
            failures,
            fallbacks,
            solve_times_s,
            opponent_alpha_estimate: estimates,
        },
        states,
        inputs,
        solves,
    })
}
