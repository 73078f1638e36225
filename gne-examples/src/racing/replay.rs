//! Equilibria solved in one race's scenarios, replayed by the controllers
//! of a later scenario that come to the same period the same way.
//!
//! What a controller solves in a period follows from the compiled game and
//! what it has seen: the `alpha` it believed and the joint state of every
//! period so far (its warm start is its last plan, shifted). Two copies of
//! one [`ControllerTemplate`](super::ControllerTemplate) with the same
//! history solve the same game from the same start. In a study that is
//! common: scenario B's opponent believes what both cars of scenario A
//! believe, from the same draw, and while the ego's belief changes nothing
//! (its collision multipliers vanish, [`super::paired`]) the two races are
//! one race. The first controller to solve an exact equilibrium keeps it
//! here under its history; one with the same history takes it after the
//! solver's convergence test with its own weights (so even a digest
//! collision could only hand it an equilibrium of its own game) and
//! reports the time of the solve that found it.
//!
//! A replayed equilibrium is the one the controller would have solved, but
//! its solvers do not go through that solve, so its later solves can differ
//! in the last bits from those of a controller that did. The store is
//! therefore one race's ([`crate::study::RaceScratch`]): its scenarios run
//! on one worker, in order, and what is replayed does not depend on the
//! number of workers or their timing.

use std::collections::VecDeque;
use std::hash::Hasher;
use std::sync::{Arc, Mutex, PoisonError};

use crate::sim::JointState;

/// Entries kept per race: three solving controllers per period (scenario
/// A's pair and B's two cars) over races of up to 30 s at 0.1 s periods.
/// Forgetting is deterministic (the same race, the same order).
const CAPACITY: usize = 1024;

/// A digest of a controller's history: its belief and the joint state of
/// every period since it was copied from its template.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct History(u64);

impl History {
    /// The history one period longer: belief `alpha` at `states` (bitwise:
    /// `-0.0` and `0.0` are different starts for the solver's rounding).
    pub(crate) fn then(self, alpha: f64, states: &JointState) -> Self {
        // Fixed keys: the same digest in every run and worker.
        let mut hasher = std::hash::DefaultHasher::new();
        hasher.write_u64(self.0);
        hasher.write_u64(alpha.to_bits());
        for value in states.iter().flatten() {
            hasher.write_u64(value.to_bits());
        }
        Self(hasher.finish())
    }
}

/// An exact equilibrium one copy solved, and the time the solve took.
#[derive(Debug, Clone)]
pub(crate) struct Replay {
    /// Its full KKT vector.
    pub(crate) z: Arc<[f64]>,
    pub(crate) solve_time_s: f64,
}

/// The last [`CAPACITY`] exact equilibria solved in one race.
#[derive(Default)]
pub(crate) struct Replays(Mutex<VecDeque<(History, Replay)>>);

impl Replays {
    /// The equilibrium kept for `history`, if any.
    pub(crate) fn get(&self, history: History) -> Option<Replay> {
        // Entries are whole or absent (a push or a pop is the only change),
        // so a lock poisoned by a panicking worker is still usable.
        let list = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        list.iter()
            .rev()
            .find(|(h, _)| *h == history)
            .map(|(_, r)| r.clone())
    }

    /// Keeps `replay` for `history`, forgetting the oldest beyond
    /// [`CAPACITY`].
    pub(crate) fn insert(&self, history: History, replay: Replay) {
        let mut list = self.0.lock().unwrap_or_else(PoisonError::into_inner);
        if list.iter().any(|(h, _)| *h == history) {
            return;
        }
        if list.len() == CAPACITY {
            list.pop_front();
        }
        list.push_back((history, replay));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn states(s: f64) -> JointState {
        [
            [1.0, 0.0, s, 0.1, 2.0, 3.0],
            [1.5, 0.0, s + 1.0, -0.1, 2.0, 3.0],
        ]
    }

    #[test]
    fn histories_differ_in_any_period_belief_or_bit() {
        let a = History::default()
            .then(1.0, &states(0.5))
            .then(1.0, &states(0.6));
        assert_eq!(
            a,
            History::default()
                .then(1.0, &states(0.5))
                .then(1.0, &states(0.6))
        );
        assert_ne!(
            a,
            History::default()
                .then(1.0, &states(0.6))
                .then(1.0, &states(0.5))
        );
        assert_ne!(
            a,
            History::default()
                .then(1.0, &states(0.5))
                .then(0.5, &states(0.6))
        );
        let mut zero = states(0.6);
        zero[1][1] = -0.0;
        assert_ne!(
            a,
            History::default().then(1.0, &states(0.5)).then(1.0, &zero)
        );
        assert_ne!(a, History::default().then(1.0, &states(0.6)));
    }

    #[test]
    fn the_oldest_entries_are_forgotten_first() {
        let replays = Replays::default();
        let replay = |t| Replay {
            z: Arc::from(vec![t]),
            solve_time_s: t,
        };
        let history = |k: usize| History::default().then(1.0, &states(k as f64));
        for k in 0..=CAPACITY {
            replays.insert(history(k), replay(k as f64));
        }
        assert!(replays.get(history(0)).is_none());
        assert_eq!(replays.get(history(1)).unwrap().solve_time_s, 1.0);
        assert_eq!(
            replays.get(history(CAPACITY)).unwrap().z[0],
            CAPACITY as f64
        );
        // A second equilibrium for a kept history does not replace the first.
        replays.insert(history(1), replay(-1.0));
        assert_eq!(replays.get(history(1)).unwrap().solve_time_s, 1.0);
    }
}
