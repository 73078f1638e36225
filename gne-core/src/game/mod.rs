//! The game layer: games with private and shared constraints, their KKT
//! systems with shared-multiplier weights `A_i`, equilibria and certificates.
//!
//! - [`model`]: the [`Game`] trait and its [`GameStructure`].
//! - [`SharedWeights`]: the weights `A_i` that select a (non-)normalized GNE.
//! - [`KktSystem`]: the modified KKT conditions as an MCP, with [`KktLayout`]
//!   describing where everything lives in `z`.
//! - [`GameSolver`]: solves a game repeatedly (new parameters, weights, warm
//!   starts) with one symbolic analysis; returns a [`GameSolution`].

mod error;
mod kkt;
mod layout;
pub mod model;
mod reference;
mod solution;
mod solve;
mod validate;
mod weights;

pub use error::GameError;
pub use kkt::KktSystem;
pub use layout::{KktLayout, KktRow};
pub use model::{ElementKind, ElementSpec, Game, GameStructure, PlayerLayout, VariableBlock};
pub use solution::{BlockValues, GameSolution};
pub use solve::{GameSolver, GameSolverSettings, Start, solve_game};
pub use weights::SharedWeights;
