//! Two cars of different beliefs in one race, where one car's equilibrium
//! can serve as the other's.
//!
//! Each car solves its own racing game: car 2 carries `alpha * sigma` on
//! the collision constraint, with the `alpha` that car believes. Where an
//! equilibrium's collision multipliers vanish (the cars' plans keep their
//! distance), `alpha` multiplies zero and the two beliefs' games have the
//! same KKT conditions at that point: one car's equilibrium is also the
//! other's. In the study's scenario B, where the ego believes 0.05 and the
//! opponent 1, that is so in most periods, and the two cars solved the
//! same game twice from nearly the same starts.
//!
//! [`paired_controllers`] lets the second car of a period check the first
//! car's equilibrium against its own game (the solver's convergence test
//! with its own weights, no Newton step) before it solves. The check is
//! the whole test: a point it accepts is an equilibrium of the second
//! car's game to the solver's tolerance, whatever the multipliers. What
//! changes is which equilibrium the second car plays where its own solve
//! would have found a different one within the tolerance (or a different
//! one altogether, where its game has several): the pair's inputs are
//! equilibrium inputs of each car's own game, not bit for bit those it
//! would compute alone. It also plays it where its own warm starts would
//! have failed: over the 10 000-race study scenario B's relaxed fallbacks
//! fell by a sixth (docs/performance.md, fifteenth round).

use std::cell::RefCell;
use std::rc::Rc;

use super::GameController;
use crate::sim::{CarController, ControlStep, ControllerError, JointState};

/// Both controllers of a race of cars with different beliefs, sharing
/// each period's first exact equilibrium (see the module documentation).
///
/// ```
/// use gne_examples::bicycle::initial_state;
/// use gne_examples::racing::{paired_controllers, GameController, RacingGame};
/// use gne_examples::sim::{CarController, SolveOutcome};
/// use gne_examples::track::Track;
///
/// // 2 m apart on lanes 0.6 m apart, car 2 behind: the collision
/// // constraint does not bind, car 2's belief changes nothing, and car 2
/// // plays car 1's equilibrium.
/// let track = Track::straight();
/// let init = [initial_state(&track, 3.0, 0.3, 1.5), initial_state(&track, 1.0, -0.3, 2.0)];
/// let game = RacingGame::new(track, init, [2.85, 3.0], 6);
/// let [mut a, mut b] = paired_controllers([
///     GameController::new(game.clone(), 0, 1.0)?,
///     GameController::new(game.clone(), 1, 0.05)?,
/// ]);
/// let mut alone = GameController::new(game, 1, 0.05)?;
/// let (_, shared) = (a.control(0, &init).unwrap(), b.control(0, &init).unwrap());
/// let own = alone.control(0, &init).unwrap();
/// assert_eq!((shared.outcome, a.adopted_periods(), b.adopted_periods()), (SolveOutcome::Solved, 0, 1));
/// assert!((0..2).all(|i| (shared.input[i] - own.input[i]).abs() < 1e-6));
/// # Ok::<(), gne_core::game::GameError>(())
/// ```
pub fn paired_controllers(controllers: [GameController; 2]) -> [PairedController; 2] {
    let board = Rc::new(RefCell::new(Board::default()));
    controllers.map(|controller| PairedController {
        board: Rc::clone(&board),
        controller,
        adopted: 0,
    })
}

/// One car of a [`paired_controllers`] pair.
pub struct PairedController {
    board: Rc<RefCell<Board>>,
    controller: GameController,
    adopted: usize,
}

impl PairedController {
    /// Periods in which this car played the other car's equilibrium.
    pub fn adopted_periods(&self) -> usize {
        self.adopted
    }
}

/// The first exact equilibrium of the current period, if any.
#[derive(Default)]
struct Board {
    posted: Option<Posted>,
}

/// An equilibrium one car of the pair solved.
struct Posted {
    period: usize,
    states: JointState,
    /// Its full KKT vector.
    z: Vec<f64>,
}

impl CarController for PairedController {
    fn control(
        &mut self,
        period: usize,
        states: &JointState,
    ) -> Result<ControlStep, ControllerError> {
        let mut board = self.board.borrow_mut();
        let candidate = board
            .posted
            .as_ref()
            .filter(|p| p.period == period && p.states == *states)
            .map(|p| p.z.as_slice());
        let first = candidate.is_none();
        let replanned = self.controller.timed_replan_with(states, candidate)?;
        self.adopted += usize::from(replanned.adopted);
        if first {
            board.posted = self.controller.exact_plan().map(|solution| Posted {
                period,
                states: *states,
                z: solution.z().to_vec(),
            });
        }
        Ok(ControlStep {
            input: self.controller.planned_input(self.controller.car())?,
            outcome: replanned.outcome,
            solve_time_s: replanned.solve_time_s,
            opponent_alpha_estimate: None,
        })
    }
}
