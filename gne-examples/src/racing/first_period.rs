//! First-period solves shared by controllers copied from one template.
//!
//! A controller's first period solves its game from the zero-input rollout
//! with fresh solvers, so what it computes depends only on the compiled
//! game, the `alpha` it believes and the joint state: two copies of one
//! [`ControllerTemplate`](super::ControllerTemplate) with the same belief
//! and state end their first period in the same state, bit for bit. In a
//! study that happens in every race: scenario B's opponent believes what
//! both cars of scenario A believe, from the same draw, and its first
//! solve repeated A's (3.7% of the 10 000-race study). The first copy to
//! solve keeps its state here; the others start from a clone of it.

use std::collections::VecDeque;
use std::sync::{Mutex, PoisonError};

use crate::sim::{JointState, SolveOutcome};

use super::GameController;

/// Entries kept: the study's workers run the scenarios of one race one
/// after the other, so an entry is asked for shortly after it is made.
const CAPACITY: usize = 16;

/// What a first period is solved from besides the template.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) struct FirstPeriodKey {
    alpha: u64,
    states: [[u64; 6]; 2],
}

impl FirstPeriodKey {
    /// The key of a first period at `states` with belief `alpha` (bitwise:
    /// `-0.0` and `0.0` are different starts for the solver's rounding).
    pub(crate) fn new(alpha: f64, states: &JointState) -> Self {
        Self {
            alpha: alpha.to_bits(),
            states: states.map(|s| s.map(f64::to_bits)),
        }
    }
}

/// A controller at the end of its first period, and what that period
/// reported.
#[derive(Clone)]
pub(crate) struct FirstPeriod {
    pub(crate) controller: GameController,
    pub(crate) outcome: SolveOutcome,
    /// The time the solve took when it ran.
    pub(crate) solve_time_s: f64,
}

/// The last [`CAPACITY`] first periods solved from one template.
#[derive(Default)]
pub(crate) struct FirstPeriods(Mutex<VecDeque<(FirstPeriodKey, FirstPeriod)>>);

impl FirstPeriods {
    /// A copy of the first period solved for `key`, if one is kept.
    pub(crate) fn get(&self, key: &FirstPeriodKey) -> Option<FirstPeriod> {
        // Entries are whole or absent (a push or a pop is the only change),
        // so a lock poisoned by a panicking worker is still usable.
        let list = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        list.iter().find(|(k, _)| k == key).map(|(_, e)| e.clone())
    }

    /// Keeps `entry` for `key`, forgetting the oldest beyond [`CAPACITY`].
    pub(crate) fn insert(&self, key: FirstPeriodKey, entry: FirstPeriod) {
        let mut list = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        if list.iter().any(|(k, _)| *k == key) {
            return;
        }
        if list.len() == CAPACITY {
            list.pop_front();
        }
        list.push_back((key, entry));
    }
}
