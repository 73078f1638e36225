//! Starting points of the racing game: the zero-input rollout (cold start),
//! a lane-keeping rollout, and a previous solution shifted by one stage (the
//! closed-loop warm start), built as the game's typed profile
//! ([`RacingGameProfile`]) and written out with [`RacingGame::primal`].

use gne_core::game::{GameError, GameSolution, GameSolver, SharedTail};

use super::game::{RacingGame, RacingGameCarProfile, RacingGameProfile};
use crate::bicycle::rk4_step;

impl RacingGame {
    /// Clips a state to the game's bounds on speed and lateral offset.
    fn clip(&self, car: usize, mut x: [f64; 6]) -> [f64; 6] {
        x[0] = x[0].clamp(0.0, self.v_max[car]);
        x[3] = x[3].clamp(-self.half_width, self.half_width);
        x
    }

    /// One stage of the game's model, clipped to its state bounds.
    fn step(&self, car: usize, x: &[f64; 6], u: &[f64; 2]) -> [f64; 6] {
        self.clip(car, rk4_step(&self.track, x, u, self.dt))
    }

    /// The states of `car` from its initial state under `inputs`.
    fn roll_out(&self, car: usize, inputs: Vec<[f64; 2]>) -> RacingGameCarProfile {
        let mut x = Vec::with_capacity(inputs.len() + 1);
        x.push(self.init[car]);
        for u in &inputs {
            let next = self.step(car, x.last().expect("the initial state"), u);
            x.push(next);
        }
        RacingGameCarProfile { x, u: inputs }
    }
}

/// The primal point of the zero-input rollout from the game's initial
/// states: `u = 0`, `x_{k+1} = f(x_k, 0)`, clipped to the state bounds.
///
/// # Errors
/// Errors of the game's parameters (a zero horizon).
pub fn zero_input_rollout(game: &RacingGame) -> Result<Vec<f64>, GameError> {
    let car = |c| game.roll_out(c, vec![[0.0, 0.0]; game.horizon]);
    game.primal(&RacingGameProfile {
        car: [car(0), car(1)],
    })
}

/// The primal point of a lane-keeping rollout: each car follows the lane at
/// lateral offset `targets[car]` with the proportional steering law of
/// [`crate::sim::LaneKeeping`] at constant speed, integrated with the game's
/// model. Used as a start that puts a chosen car on the inside of a turn, so
/// that a solver finds the equilibria of both topologies.
///
/// # Errors
/// As [`zero_input_rollout`].
pub fn lane_rollout(game: &RacingGame, targets: [f64; 2]) -> Result<Vec<f64>, GameError> {
    use crate::sim::{CarController, LaneKeeping};
    let mut drivers = [0, 1].map(|car| {
        let mut d = LaneKeeping::new(&game.track, targets[car], 0.0).for_car(car);
        d.v_max = game.v_max[car];
        d
    });
    let mut states = game.init;
    let mut inputs = [Vec::new(), Vec::new()];
    for k in 0..game.horizon {
        let joint = states;
        for (car, driver) in drivers.iter_mut().enumerate() {
            let step = driver.control(k, &joint).map_or([0.0, 0.0], |s| s.input);
            let u = [step[0], step[1].clamp(-game.steer_limit, game.steer_limit)];
            states[car] = game.step(car, &joint[car], &u);
            inputs[car].push(u);
        }
    }
    let [a, b] = inputs;
    game.primal(&RacingGameProfile {
        car: [game.roll_out(0, a), game.roll_out(1, b)],
    })
}

/// Shifts a primal plan `x` by one stage in place, for a game whose
/// initial states are the new ones: states and inputs move one stage
/// earlier, the last input repeats, the last state is propagated with the
/// model and clipped to the bounds, and stage 0 takes the new initial state.
///
/// # Errors
/// As [`RacingGame::profile`] (a plan of another horizon).
pub fn shift_primal(game: &RacingGame, x: &mut [f64]) -> Result<(), GameError> {
    let mut plan = game.profile(x)?;
    for (car, p) in plan.car.iter_mut().enumerate() {
        let last_u = *p.u.last().expect("a horizon of at least one stage");
        p.u.rotate_left(1);
        *p.u.last_mut().expect("a stage") = last_u;
        p.x.rotate_left(1);
        let n = p.x.len() - 1;
        p.x[n] = game.step(car, &p.x[n - 1], &last_u);
        p.x[0] = game.init[car];
    }
    x.copy_from_slice(&game.primal(&plan)?);
    Ok(())
}

/// The primal point of `long` (the same race with a longer horizon) that
/// follows `x_short`, a plan of `short`: each car keeps the short plan's
/// inputs, repeats its last input over the added stages, and its states
/// are integrated from the initial state with the game's model, clipped to
/// the bounds (the short plan's states where the model reproduces them).
///
/// # Errors
/// As [`RacingGame::profile`] (a plan of another horizon).
pub fn extended_primal(
    long: &RacingGame,
    short: &RacingGame,
    x_short: &[f64],
) -> Result<Vec<f64>, GameError> {
    let plan = short.profile(x_short)?;
    let car = |c: usize| {
        let mut u = plan.car[c].u.clone();
        let last = u.last().copied().unwrap_or([0.0, 0.0]);
        u.resize(long.horizon, last);
        long.roll_out(c, u)
    };
    long.primal(&RacingGameProfile {
        car: [car(0), car(1)],
    })
}

/// Car `car`'s first planned input `[a, delta]` in the primal point `x`.
///
/// # Errors
/// As [`RacingGame::profile`]; [`GameError::UnknownPlayer`] for a car
/// other than 0 and 1.
pub fn first_input(game: &RacingGame, x: &[f64], car: usize) -> Result<[f64; 2], GameError> {
    let plan = game.profile(x)?;
    let p = plan.car.get(car).ok_or(GameError::UnknownPlayer {
        player: car,
        num_players: 2,
    })?;
    Ok(p.u[0])
}

/// A previous exact solution shifted by one stage, as the full warm start
/// (primal and multipliers) of the next period's exact game: gne-core's
/// receding-horizon shift ([`GameSolver::shifted_start`]: every stage and
/// every element's multipliers one stage earlier, the last repeating), with
/// the primal part as in [`shift_primal`] (the last state propagated with
/// the model), and the collision constraint's last stage kept at the
/// terminal ([`SharedTail::KeepTerminal`]). Its multiplier there is
/// about zero where the stages before carry 0.5-1; shifted, that zero
/// landed on an interior stage, and the L-track bench's warm solve took 8
/// iterations and 18 residuals instead of 5 and 7.
///
/// # Errors
/// As [`GameSolver::shifted_start`].
pub fn shifted_start(
    solver: &mut GameSolver<RacingGame>,
    previous: &GameSolution,
) -> Result<Vec<f64>, GameError> {
    let mut z = solver.shifted_start_with(previous, SharedTail::KeepTerminal)?;
    let primal = previous.layout().primal_range();
    let mut x = previous.x.clone();
    shift_primal(solver.game(), &mut x)?;
    z[primal].copy_from_slice(&x);
    Ok(z)
}
