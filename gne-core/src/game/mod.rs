//! The game layer: games with private and shared constraints, their KKT
//! systems with shared-multiplier weights `A_i`, equilibria and certificates.

mod error;
pub mod model;

pub use error::GameError;
pub use model::{ElementKind, ElementSpec, Game, GameStructure, PlayerLayout, VariableBlock};
