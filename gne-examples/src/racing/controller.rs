//! The closed-loop controller: each period a car solves its own racing game
//! with its own belief of `alpha`, warm started from its previous plan
//! shifted by one stage, and applies the first input of its plan.

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;
use std::time::Instant;

use gne_core::game::{
    GameError, GameSolution, GameSolver, SensitivitySettings, SharedWeights, Start,
};
use gne_core::solver::Restart;

use super::game::{RELAXED_PENALTY, RacingGame};
use super::plan::{first_input, shift_primal, shifted_start, zero_input_rollout};
use super::replay::{History, Replay, Replays};
use crate::sim::{CarController, ControlStep, ControllerError, JointState, SolveOutcome};

/// Iteration limit of every exact start but the last. A closed-loop start
/// that has not converged in 40 iterations rarely does: in `gne study
/// --races 100` (seed 0) 27 of 7 732 first starts that solved needed more,
/// against 268 that failed after up to 100 iterations. Moving on to the
/// next start sooner cut the study's closed-loop iterations by 15-17% over
/// seeds 0, 1 and 2, with no more failed solves (docs/performance.md). The
/// last start keeps the solver's own limit and its restarts.
pub const EARLY_START_ITERATIONS: usize = 40;

/// The exact game's nonmonotone line-search memory (the solver's default
/// is 5): each step may raise the merit up to the largest of the last 15
/// iterates'. Over `gne study --races 100` with seeds 0, 1 and 2 (8 000
/// controller calls each) it cut the closed-loop iterations by 9.5% in sum
/// (seed 0 +3.3%, seeds 1 and 2 -12% and -16%) and the failed solves from
/// 35 to 15; memories 10, 20 and 40 gave -6.7%, -7.6% and -3.7%
/// (docs/performance.md, eighth round).
pub const NONMONOTONE_MEMORY: usize = 15;

/// A car that plays the racing game each period.
///
/// Each period it shifts its previous plan by one stage (the zero-input
/// rollout the first time) and solves the exact game from it, with the
/// shifted multipliers too when the previous plan was an exact equilibrium;
/// failing that, from the plan alone and from the zero-input rollout, the
/// last with the solver's restarts.
/// If all fail it solves the relaxed game (the same game with the
/// collision constraints as a heavy penalty, [`RELAXED_PENALTY`]; from the
/// plan, then the rollout) and reports
/// [`SolveOutcome::Relaxed`]; if that fails too it keeps the shifted plan and
/// applies its first input — the next input of its last successful plan,
/// zero if it never had one — and reports [`SolveOutcome::Failed`].
///
/// Each controller compiles its game's two solvers, which costs about as
/// much as two cold solves; a [`ControllerTemplate`] compiles them once for
/// many controllers of the same game. A clone carries the plan and the
/// solvers' state along, and so controls exactly as the original would.
#[derive(Clone)]
pub struct GameController {
    car: usize,
    weights: SharedWeights,
    exact: GameSolver<RacingGame>,
    /// The same game with its shared rows softened (its own solver, so
    /// that its pivot history stays apart from the exact game's).
    relaxed: GameSolver<RacingGame>,
    /// The last exact solution, if the last period solved the exact game.
    last_exact: Option<GameSolution>,
    /// The current plan's primal point, if the car ever had one.
    plan: Option<Vec<f64>>,
    /// The exact solver's own iteration limit (its last start's).
    max_iterations: usize,
    /// What it has seen since it was made (or copied from its template).
    history: History,
    /// Equilibria solved in this race's scenarios, to replay.
    replays: Option<Arc<Replays>>,
}

impl GameController {
    /// A controller for car `car` (0 or 1) that believes car 1 carries
    /// `sigma` and car 2 `alpha * sigma` (`alpha = 1`: normalized).
    ///
    /// # Errors
    /// [`GameError`] if the game cannot be built or `alpha` is not a positive
    /// finite number.
    pub fn new(game: RacingGame, car: usize, alpha: f64) -> Result<Self, GameError> {
        check_car(car)?;
        let mut relaxed = GameSolver::new(game.clone());
        relaxed.soften_shared(Some(RELAXED_PENALTY))?;
        let mut exact = GameSolver::new(game);
        exact.settings_mut().solver.nonmonotone_memory = NONMONOTONE_MEMORY;
        let weights = SharedWeights::per_player(exact.structure()?, &[1.0, alpha])?;
        let max_iterations = exact.settings().solver.max_iterations;
        Ok(Self {
            car,
            weights,
            exact,
            relaxed,
            last_exact: None,
            plan: None,
            max_iterations,
            history: History::default(),
            replays: None,
        })
    }

    /// The car this controller drives (0 or 1).
    pub fn car(&self) -> usize {
        self.car
    }

    /// The `alpha` this car solves its game with.
    pub fn alpha(&self) -> f64 {
        self.weights.weight(1, 0)
    }

    /// Solves with `alpha` from the next period on (an adaptive car's new
    /// belief).
    ///
    /// # Errors
    /// [`GameError::InvalidWeight`] if `alpha` is not positive and finite.
    pub fn set_alpha(&mut self, alpha: f64) -> Result<(), GameError> {
        self.weights = SharedWeights::per_player(self.exact.structure()?, &[1.0, alpha])?;
        Ok(())
    }

    /// What the last period's equilibrium predicts for car `car`'s state one
    /// period on, and its derivative with respect to `alpha` (by the
    /// sensitivities of that equilibrium); `None` if the last period did not
    /// solve the exact game or its derivative does not exist there.
    ///
    /// # Errors
    /// Errors of the game (not a failed derivative, which is `None`).
    pub fn predicted_state(&mut self, car: usize) -> Result<Option<Prediction>, GameError> {
        let Some(solution) = &self.last_exact else {
            return Ok(None);
        };
        let next = match solution.profile(self.exact.game())?.car.get(car) {
            Some(plan) => plan.x[1],
            None => return Ok(None),
        };
        let settings = SensitivitySettings::default();
        let derivative = match self.exact.sensitivities(solution, &settings) {
            Ok(mut sens) => match sens.weight(1) {
                Ok(d) => d,
                Err(GameError::Solver(_)) => return Ok(None),
                Err(e) => return Err(e),
            },
            Err(GameError::Solver(_)) => return Ok(None),
            Err(e) => return Err(e),
        };
        let d_next = self.exact.game().profile(&derivative.dx)?.car[car].x[1];
        Ok(Some(Prediction {
            next,
            d_next_d_alpha: d_next,
            degenerate: !derivative.degenerate.is_empty(),
        }))
    }

    /// Solves the exact game, then the relaxed one; updates the plan.
    fn replan(&mut self, states: &JointState) -> Result<SolveOutcome, GameError> {
        self.exact.update_params(|g| g.init = *states)?;
        self.relaxed.update_params(|g| g.init = *states)?;
        let full = match self.last_exact.take() {
            Some(prev) => Some(shifted_start(&mut self.exact, &prev)?),
            None => None,
        };
        let game = self.exact.game();
        let rollout = zero_input_rollout(game)?;
        let shifted_plan = match &self.plan {
            Some(plan) => {
                let mut x = plan.clone();
                shift_primal(game, &mut x)?;
                Some(x)
            }
            None => None,
        };
        // The exact game from the shifted plan (with its multipliers when it
        // was an equilibrium), then from the plan alone, then from the
        // zero-input rollout: a Newton method that fails from one start
        // often converges from another. Without a plan (the first period)
        // the rollout is the only start: it used to be tried twice, the
        // second time repeating the first attempt's iterations.
        let mut exact_starts = Vec::with_capacity(3);
        if let Some(z) = full.as_deref() {
            exact_starts.push(Start::Full(z));
        }
        if let Some(x) = shifted_plan.as_deref() {
            exact_starts.push(Start::Primal(x));
        }
        exact_starts.push(Start::Primal(&rollout));
        // The solver's own restarts (`SolverSettings::restarts`) only on the
        // last start of each game: the other starts are cheaper alternatives,
        // and the restarts from the origin would repeat for each of them.
        // The others also end sooner (`EARLY_START_ITERATIONS`).
        let last = exact_starts.len() - 1;
        for (k, start) in exact_starts.into_iter().enumerate() {
            set_restarts(&mut self.exact, k == last);
            self.exact.settings_mut().solver.max_iterations = if k == last {
                self.max_iterations
            } else {
                EARLY_START_ITERATIONS.min(self.max_iterations)
            };
            let solution = self.exact.solve(&self.weights, start)?;
            if solution.is_solved() {
                self.plan = Some(solution.x.clone());
                self.last_exact = Some(solution);
                return Ok(SolveOutcome::Solved);
            }
        }
        let normalized = SharedWeights::normalized(self.relaxed.structure()?);
        // The shifted plan (if any), then the rollout with restarts.
        let relaxed_starts = shifted_plan
            .iter()
            .map(Vec::as_slice)
            .chain([rollout.as_slice()]);
        let last = usize::from(shifted_plan.is_some());
        for (k, start) in relaxed_starts.enumerate() {
            set_restarts(&mut self.relaxed, k == last);
            let relaxed = self.relaxed.solve(&normalized, Start::Primal(start))?;
            if relaxed.is_solved() {
                self.plan = Some(relaxed.x);
                return Ok(SolveOutcome::Relaxed);
            }
        }
        if let Some(x) = shifted_plan {
            self.plan = Some(x);
        }
        Ok(SolveOutcome::Failed)
    }
}

/// A compiled racing game to copy [`GameController`]s from, one per car
/// and race: a copy is what [`GameController::new`] builds for the same
/// game (it solves the same iterates to the last bit), without compiling
/// the two solvers again. The template itself never controls, so every
/// copy starts as new.
///
/// ```
/// use gne_examples::bicycle::initial_state;
/// use gne_examples::racing::{ControllerTemplate, GameController, RacingGame};
/// use gne_examples::sim::CarController;
/// use gne_examples::track::Track;
///
/// let track = Track::straight();
/// let init = [initial_state(&track, 1.0, 0.0, 1.5), initial_state(&track, 0.5, 0.1, 2.5)];
/// let template = ControllerTemplate::new(RacingGame::new(track.clone(), init, [2.85, 3.0], 6))?;
/// let mut copy = template.controller(1, 2.0, &init)?;
/// let mut new = GameController::new(RacingGame::new(track, init, [2.85, 3.0], 6), 1, 2.0)?;
/// let (a, b) = (copy.control(0, &init).unwrap(), new.control(0, &init).unwrap());
/// assert_eq!(a.input, b.input);
/// # Ok::<(), gne_core::game::GameError>(())
/// ```
#[derive(Clone)]
pub struct ControllerTemplate {
    controller: GameController,
}

impl ControllerTemplate {
    /// Compiles `game`'s exact and relaxed solvers.
    ///
    /// # Errors
    /// [`GameError`] if the game cannot be compiled.
    pub fn new(game: RacingGame) -> Result<Self, GameError> {
        let mut controller = GameController::new(game, 0, 1.0)?;
        controller.relaxed.structure()?;
        Ok(Self { controller })
    }

    /// The game the copies play (with the initial state it was built with).
    pub fn game(&self) -> &RacingGame {
        self.controller.exact.game()
    }

    /// A controller for car `car` that believes `alpha`, starting from the
    /// joint state `initial`: [`GameController::new`] of this game with
    /// that initial state.
    ///
    /// # Errors
    /// As [`GameController::new`].
    pub fn controller(
        &self,
        car: usize,
        alpha: f64,
        initial: &JointState,
    ) -> Result<GameController, GameError> {
        check_car(car)?;
        let mut controller = self.controller.clone();
        controller.car = car;
        controller.set_alpha(alpha)?;
        controller.exact.update_params(|g| g.init = *initial)?;
        controller.relaxed.update_params(|g| g.init = *initial)?;
        Ok(controller)
    }

    /// [`controller`](Self::controller), sharing `replays` (one race's
    /// equilibria) with the other controllers of the race's scenarios.
    pub(crate) fn controller_replaying(
        &self,
        car: usize,
        alpha: f64,
        initial: &JointState,
        replays: Arc<Replays>,
    ) -> Result<GameController, GameError> {
        let mut controller = self.controller(car, alpha, initial)?;
        controller.replays = Some(replays);
        Ok(controller)
    }
}

/// The racing game has cars 0 and 1.
fn check_car(car: usize) -> Result<(), GameError> {
    if car > 1 {
        return Err(GameError::InvalidParameter {
            name: "car".into(),
            reason: format!("the racing game has cars 0 and 1, not {car}"),
        });
    }
    Ok(())
}

/// A car's state one period on, as an equilibrium plan predicts it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prediction {
    /// The predicted state `[v, e_psi, s, e_y, X, Y]`.
    pub next: [f64; 6],
    /// Its derivative with respect to the game's `alpha`.
    pub d_next_d_alpha: [f64; 6],
    /// The equilibrium was degenerate (a one-sided derivative).
    pub degenerate: bool,
}

/// What one period's [`GameController::timed_replan_with`] did.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Replanned {
    pub(crate) outcome: SolveOutcome,
    pub(crate) solve_time_s: f64,
    /// The candidate solved this car's game and became its plan.
    pub(crate) adopted: bool,
}

impl Replanned {
    fn own(outcome: SolveOutcome, solve_time_s: f64) -> Self {
        Self {
            outcome,
            solve_time_s,
            adopted: false,
        }
    }
}

/// The solver's default restarts, or none.
fn set_restarts<G: gne_core::game::Game>(solver: &mut GameSolver<G>, on: bool) {
    solver.settings_mut().solver.restarts = if on {
        Restart::DEFAULT.to_vec()
    } else {
        Vec::new()
    };
}

impl CarController for GameController {
    fn control(
        &mut self,
        _period: usize,
        states: &JointState,
    ) -> Result<ControlStep, ControllerError> {
        let (outcome, solve_time_s) = self.timed_replan(states)?;
        Ok(ControlStep {
            input: self.planned_input(self.car)?,
            outcome,
            solve_time_s,
            opponent_alpha_estimate: None,
        })
    }
}

impl GameController {
    /// [`replan`](Self::replan), and the seconds it took.
    fn timed_replan(
        &mut self,
        states: &JointState,
    ) -> Result<(SolveOutcome, f64), ControllerError> {
        let period = self.timed_replan_with(states, None)?;
        Ok((period.outcome, period.solve_time_s))
    }

    /// [`timed_replan`](Self::timed_replan), first trying `candidate`,
    /// another car's exact equilibrium from the same `states` (a full KKT
    /// vector of the same game), as this car's own: it is taken if it
    /// already solves this car's exact game, with no Newton step.
    pub(crate) fn timed_replan_with(
        &mut self,
        states: &JointState,
        candidate: Option<&[f64]>,
    ) -> Result<Replanned, ControllerError> {
        self.history = self.history.then(self.alpha(), states);
        let replays = self.replays.clone();
        let began = Instant::now();
        if let Some(replay) = replays.as_ref().and_then(|r| r.get(self.history))
            && self
                .adopt(states, &replay.z)
                .map_err(ControllerError::new)?
        {
            return Ok(Replanned::own(SolveOutcome::Solved, replay.solve_time_s));
        }
        if let Some(z) = candidate
            && self.adopt(states, z).map_err(ControllerError::new)?
        {
            return Ok(Replanned {
                outcome: SolveOutcome::Solved,
                solve_time_s: began.elapsed().as_secs_f64(),
                adopted: true,
            });
        }
        let outcome = self.replan(states).map_err(ControllerError::new)?;
        let solve_time_s = began.elapsed().as_secs_f64();
        if let (Some(replays), Some(solution)) = (replays, &self.last_exact) {
            let replay = Replay {
                z: Arc::from(solution.z()),
                solve_time_s,
            };
            replays.insert(self.history, replay);
        }
        Ok(Replanned::own(outcome, solve_time_s))
    }

    /// Takes `z` as this period's plan if it solves the exact game at
    /// `states` with this car's weights as it stands (the solver's
    /// convergence test at the start, no step).
    fn adopt(&mut self, states: &JointState, z: &[f64]) -> Result<bool, GameError> {
        self.exact.update_params(|g| g.init = *states)?;
        set_restarts(&mut self.exact, false);
        self.exact.settings_mut().solver.max_iterations = 0;
        let solution = self.exact.solve(&self.weights, Start::Full(z))?;
        if !solution.is_solved() {
            return Ok(false);
        }
        self.plan = Some(solution.x.clone());
        self.last_exact = Some(solution);
        Ok(true)
    }

    /// The last period's exact equilibrium (its full KKT vector), if the
    /// last period solved the exact game.
    pub(crate) fn exact_plan(&self) -> Option<&GameSolution> {
        self.last_exact.as_ref()
    }

    /// Car `car`'s first input of the current plan, zero without one.
    pub(crate) fn planned_input(&self, car: usize) -> Result<[f64; 2], ControllerError> {
        match self.plan.as_deref() {
            Some(x) => first_input(self.exact.game(), x, car).map_err(ControllerError::new),
            None => Ok([0.0, 0.0]),
        }
    }
}

/// Both cars of a race driven by one [`GameController`], for two cars that
/// believe the same `alpha`: each period they would solve the same game
/// from the same start (their plans never differ), so one solve serves
/// both. The first car to ask in a period solves; the other applies its
/// own first input of the same plan. Each car's [`ControlStep`] is the one
/// its own controller would return, with the shared solve's time as its
/// `solve_time_s`.
///
/// ```
/// use gne_examples::bicycle::initial_state;
/// use gne_examples::racing::{twin_controllers, GameController, RacingGame};
/// use gne_examples::sim::CarController;
/// use gne_examples::track::Track;
///
/// let track = Track::straight();
/// let init = [initial_state(&track, 1.0, 0.0, 1.5), initial_state(&track, 0.5, 0.1, 2.5)];
/// let game = RacingGame::new(track, init, [2.85, 3.0], 6);
/// let [mut a, mut b] = twin_controllers(GameController::new(game.clone(), 0, 1.0)?);
/// let mut alone = GameController::new(game, 1, 1.0)?;
/// let (_, twin) = (a.control(0, &init).unwrap(), b.control(0, &init).unwrap());
/// assert_eq!(twin.input, alone.control(0, &init).unwrap().input);
/// # Ok::<(), gne_core::game::GameError>(())
/// ```
pub fn twin_controllers(controller: GameController) -> [TwinController; 2] {
    let shared = Rc::new(RefCell::new(SharedPlan {
        controller,
        last: None,
    }));
    [0, 1].map(|car| TwinController {
        shared: Rc::clone(&shared),
        car,
    })
}

/// One car of a [`twin_controllers`] pair.
pub struct TwinController {
    shared: Rc<RefCell<SharedPlan>>,
    car: usize,
}

/// The pair's controller and the last period it solved.
struct SharedPlan {
    controller: GameController,
    last: Option<SharedSolve>,
}

/// What one period's solve gave both cars.
#[derive(Clone, Copy)]
struct SharedSolve {
    period: usize,
    states: JointState,
    outcome: SolveOutcome,
    solve_time_s: f64,
}

impl CarController for TwinController {
    fn control(
        &mut self,
        period: usize,
        states: &JointState,
    ) -> Result<ControlStep, ControllerError> {
        let mut shared = self.shared.borrow_mut();
        let solve = match shared.last {
            Some(s) if s.period == period && s.states == *states => s,
            _ => {
                let (outcome, solve_time_s) = shared.controller.timed_replan(states)?;
                let solve = SharedSolve {
                    period,
                    states: *states,
                    outcome,
                    solve_time_s,
                };
                shared.last = Some(solve);
                solve
            }
        };
        Ok(ControlStep {
            input: shared.controller.planned_input(self.car)?,
            outcome: solve.outcome,
            solve_time_s: solve.solve_time_s,
            opponent_alpha_estimate: None,
        })
    }
}
