//! The two-car racing game: its definition, starting points, the closed-loop
//! controller and the `alpha` sweeps of the paper's figures 2 and 3.

pub mod adaptive;
pub mod closed_loop;
pub mod continuation;
pub mod controller;
pub mod game;
pub mod paired;
pub mod plan;
pub(crate) mod replay;
pub mod select;
pub mod sweep;

pub use adaptive::{AdaptiveController, AdaptiveSettings};
pub use closed_loop::GameControllers;
pub use continuation::{FirstRungStart, HorizonLadder, LadderSettings};
pub use controller::{ControllerTemplate, GameController, TwinController, twin_controllers};
pub use game::{RELAXED_PENALTY, RacingGame};
pub use paired::{PairedController, paired_controllers};
