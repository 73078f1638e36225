//! Starting points of the racing game: the zero-input rollout (cold start)
//! and a previous solution shifted by one stage (the closed-loop warm start).

use gne_core::game::{GameError, GameSolution, GameSolver, VariableBlock};

use super::game::RacingGame;
use crate::bicycle::rk4_step;
use crate::track::Track;

/// What the starting points need to know of a racing game (exact or relaxed).
#[derive(Debug, Clone, Copy)]
pub struct RacingModel<'a> {
    /// The track.
    pub track: &'a Track,
    /// Number of stages `N`.
    pub horizon: usize,
    /// Time step of one stage.
    pub dt: f64,
    /// Top speed of each car.
    pub v_max: [f64; 2],
    /// Half-width of the corridor for the car's centre.
    pub half_width: f64,
    /// Current state of each car.
    pub init: [[f64; 6]; 2],
}

impl RacingGame {
    /// The model data the starting points need.
    pub fn model(&self) -> RacingModel<'_> {
        RacingModel {
            track: &self.track,
            horizon: self.horizon,
            dt: self.dt,
            v_max: self.v_max,
            half_width: self.half_width,
            init: self.init,
        }
    }
}

impl RacingModel<'_> {
    /// Clips a state to the game's bounds on speed and lateral offset.
    fn clip(&self, car: usize, mut x: [f64; 6]) -> [f64; 6] {
        x[0] = x[0].clamp(0.0, self.v_max[car]);
        x[3] = x[3].clamp(-self.half_width, self.half_width);
        x
    }

    fn step(&self, car: usize, x: &[f64; 6], u: &[f64; 2]) -> [f64; 6] {
        self.clip(car, rk4_step(self.track, x, u, self.dt))
    }
}

/// The state (`x`) and input (`u`) blocks of car `car`.
///
/// # Panics
/// If `blocks` does not come from a racing game (which declares both).
fn car_blocks(blocks: &[VariableBlock], car: usize) -> (&VariableBlock, &VariableBlock) {
    let find = |name: &str| {
        blocks
            .iter()
            .find(|b| b.player == car && b.name == name)
            .expect("the racing games declare x and u for every car")
    };
    (find("x"), find("u"))
}

fn write_stage(x: &mut [f64], block: &VariableBlock, k: usize, values: &[f64]) {
    if let Some(i) = block.index(k, 0) {
        x[i..i + values.len()].copy_from_slice(values);
    }
}

fn read_stage<const D: usize>(x: &[f64], block: &VariableBlock, k: usize) -> [f64; D] {
    let i = block.index(k, 0).expect("stage within the block");
    std::array::from_fn(|j| x[i + j])
}

/// The primal point of the zero-input rollout from the model's initial
/// states: `u = 0`, `x_{k+1} = f(x_k, 0)`, clipped to the state bounds.
/// `blocks` and `num_vars` come from the game's structure.
pub fn zero_input_rollout(
    model: &RacingModel<'_>,
    blocks: &[VariableBlock],
    num_vars: usize,
) -> Vec<f64> {
    let mut x = vec![0.0; num_vars];
    for car in 0..2 {
        let (xb, _) = car_blocks(blocks, car);
        let mut state = model.init[car];
        write_stage(&mut x, xb, 0, &state);
        for k in 1..=model.horizon {
            state = model.step(car, &state, &[0.0, 0.0]);
            write_stage(&mut x, xb, k, &state);
        }
    }
    x
}

/// The primal point of a lane-keeping rollout: each car follows the lane at
/// lateral offset `targets[car]` with the proportional steering law of
/// [`crate::sim::LaneKeeping`] at constant speed, integrated with the game's
/// model. Used as a start that puts a chosen car on the inside of a turn, so
/// that a solver finds the equilibria of both topologies.
pub fn lane_rollout(
    model: &RacingModel<'_>,
    blocks: &[VariableBlock],
    num_vars: usize,
    targets: [f64; 2],
) -> Vec<f64> {
    use crate::sim::{CarController, LaneKeeping};
    let mut x = vec![0.0; num_vars];
    let mut states = model.init;
    let mut drivers = [0, 1].map(|car| {
        let mut d = LaneKeeping::new(model.track, targets[car], 0.0).for_car(car);
        d.v_max = model.v_max[car];
        d
    });
    for (car, state) in states.iter().enumerate() {
        write_stage(&mut x, car_blocks(blocks, car).0, 0, state);
    }
    for k in 0..model.horizon {
        let joint = states;
        for (car, driver) in drivers.iter_mut().enumerate() {
            let (xb, ub) = car_blocks(blocks, car);
            let step = driver.control(k, &joint).map_or([0.0, 0.0], |s| s.input);
            let u = [
                step[0],
                step[1].clamp(-super::game::STEER_LIMIT, super::game::STEER_LIMIT),
            ];
            states[car] = model.step(car, &joint[car], &u);
            write_stage(&mut x, ub, k, &u);
            write_stage(&mut x, xb, k + 1, &states[car]);
        }
    }
    x
}

/// Shifts a primal plan `x` by one stage in place, for a model whose
/// initial states are the new ones: states and inputs move one stage
/// earlier, the last input repeats, the last state is propagated with the
/// model and clipped to the bounds, and stage 0 takes the new initial state.
pub fn shift_primal(model: &RacingModel<'_>, blocks: &[VariableBlock], x: &mut [f64]) {
    let n = model.horizon;
    for car in 0..2 {
        let (xb, ub) = car_blocks(blocks, car);
        let last_u: [f64; 2] = read_stage(x, ub, n - 1);
        let last_x: [f64; 6] = read_stage(x, xb, n);
        // Stage 0 (if stored) is the fixed initial state: shift stages 1..=N only.
        let first_free = xb.index(1, 0).expect("states over 0..=N");
        shift_stages(&mut x[first_free..xb.offset + xb.len()], xb.dim);
        shift_stages(&mut x[ub.offset..ub.offset + ub.len()], ub.dim);
        write_stage(x, xb, n, &model.step(car, &last_x, &last_u));
        write_stage(x, xb, 0, &model.init[car]);
    }
}

/// Car `car`'s first planned input `[a, delta]` in the primal point `x`
/// (blocks as in the game's structure), or `None` if the game has no input
/// block `u` for that car.
pub fn first_input(blocks: &[VariableBlock], x: &[f64], car: usize) -> Option<[f64; 2]> {
    blocks
        .iter()
        .find(|b| b.player == car && b.name == "u")
        .and_then(|b| b.index(0, 0))
        .map(|i| [x[i], x[i + 1]])
}

/// A previous exact solution shifted by one stage, as the full warm start
/// (primal and multipliers) of the next period's exact game: gne-core's
/// receding-horizon shift ([`GameSolver::shifted_start`]: every stage and
/// every element's multipliers one stage earlier, the last repeating), with
/// each car's last state propagated with the model under its last input and
/// stage 0 at the new initial state, as in [`shift_primal`].
///
/// # Errors
/// As [`GameSolver::shifted_start`].
pub fn shifted_start(
    solver: &mut GameSolver<RacingGame>,
    previous: &GameSolution,
) -> Result<Vec<f64>, GameError> {
    let mut z = solver.shifted_start(previous)?;
    let model = solver.game().model();
    let x = &mut z[previous.layout().primal_range()];
    for car in 0..2 {
        let (xb, ub) = car_blocks(&previous.blocks, car);
        let n = model.horizon;
        let last_u: [f64; 2] = read_stage(x, ub, n - 1);
        let last_x: [f64; 6] = read_stage(x, xb, n);
        write_stage(x, xb, n, &model.step(car, &last_x, &last_u));
        write_stage(x, xb, 0, &model.init[car]);
    }
    Ok(z)
}

/// Moves every stage of `values` (stages of `stride` entries) one stage
/// earlier; the last stage keeps its values (it repeats).
fn shift_stages(values: &mut [f64], stride: usize) {
    if values.len() > stride {
        values.copy_within(stride.., 0);
    }
}

#[cfg(test)]
mod tests {
    use super::shift_stages;

    #[test]
    fn shifting_moves_stages_and_repeats_the_last() {
        let mut v = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        shift_stages(&mut v, 2);
        assert_eq!(v, [3.0, 4.0, 5.0, 6.0, 5.0, 6.0]);
        let mut one = [7.0];
        shift_stages(&mut one, 1);
        assert_eq!(one, [7.0]);
    }
}
