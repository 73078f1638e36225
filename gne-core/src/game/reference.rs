//! A game borrowed is a game: lets a [`super::GameSolver`] or a certificate
//! work on `&G` without taking ownership.

use crate::element::{DerivativeOrder, ElementOutput, NonFiniteElement};

use super::{Game, GameError, GameShape, GameStructure, SharedPenalty};

impl<G: Game + ?Sized> Game for &G {
    type Key = G::Key;

    fn structure(&self) -> Result<GameStructure<Self::Key>, GameError> {
        (**self).structure()
    }

    fn shape(&self) -> Result<GameShape, GameError> {
        (**self).shape()
    }

    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) -> Result<(), GameError> {
        (**self).bounds(lower, upper)
    }

    fn shared_penalties(&self, out: &mut [SharedPenalty]) -> Result<(), GameError> {
        (**self).shared_penalties(out)
    }

    fn eval_element(
        &self,
        key: &Self::Key,
        x_local: &[f64],
        order: DerivativeOrder,
        out: &mut ElementOutput,
    ) -> Result<(), NonFiniteElement> {
        (**self).eval_element(key, x_local, order, out)
    }
}
