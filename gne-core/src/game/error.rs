//! Errors of the game layer.

use crate::mcp::McpError;
use crate::solver::SolverError;

use super::GameShape;

/// What went wrong when building or solving a game.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GameError {
    /// A parameter makes the game ill-posed.
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: String,
        /// What is wrong and what to do instead.
        reason: String,
    },
    /// The game's structure is inconsistent (wrong lengths, overlapping
    /// players, an element that touches a variable twice or out of range).
    #[error("inconsistent game structure: {0}")]
    Structure(String),
    /// A shared-multiplier weight is zero, negative, NaN or infinite.
    #[error(
        "shared weight of player {player} on shared constraint {row} is {value}; \
         weights scale the shared multipliers and must be positive and finite \
         (use 1 everywhere for the normalized GNE)"
    )]
    InvalidWeight {
        /// The player whose weight is wrong.
        player: usize,
        /// The shared-constraint row (`0` for a per-player scalar weight).
        row: usize,
        /// The value given.
        value: f64,
    },
    /// A vector or matrix given to the game layer has the wrong size.
    #[error("{what} has length {found}, expected {expected}")]
    LengthMismatch {
        /// Which input.
        what: &'static str,
        /// The length the game needs.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A numeric input (start point, candidate point) holds NaN or infinity.
    #[error("{what} has a non-finite entry at index {index}; give finite numbers")]
    NonFiniteInput {
        /// Which input.
        what: &'static str,
        /// The first bad index.
        index: usize,
    },
    /// A player index is out of range.
    #[error("player {player} does not exist: the game has {num_players} players")]
    UnknownPlayer {
        /// The index given.
        player: usize,
        /// Number of players of the game.
        num_players: usize,
    },
    /// The set of active players of a KKT system is empty or repeats a player.
    #[error("invalid set of active players: {0}")]
    ActivePlayers(String),
    /// An element evaluated to NaN or infinity where the game layer needs a
    /// finite number (a cost or a constraint value outside a solve).
    #[error("element `{label}` output {output} is not finite at the given point")]
    NonFiniteElement {
        /// The element's label.
        label: String,
        /// The first non-finite output.
        output: usize,
    },
    /// The game's shape (a horizon, a number of stages) changed after its
    /// solver compiled it.
    #[error(
        "the game's shape changed from {compiled} to {now} after its solver compiled it; \
         a compiled game keeps its shape: call `GameSolver::recompile` for the new shape, \
         or set the shape parameters back"
    )]
    ShapeChanged {
        /// The shape the solver compiled.
        compiled: GameShape,
        /// The game's shape now.
        now: GameShape,
    },
    /// A relaxed solution (a shared constraint as a penalty) was given where
    /// an equilibrium of the game is needed.
    #[error(
        "the solution is relaxed (some shared constraint was a penalty), so it is no \
         equilibrium of the game; certify a solve with hard shared constraints"
    )]
    Relaxed,
    /// A solved equilibrium was needed (for its sensitivities).
    #[error(
        "the solution's status is `{status}`, not solved: sensitivities exist only at a \
         solution; solve to convergence first"
    )]
    NotSolved {
        /// The solution's status.
        status: &'static str,
    },
    /// No parameter of that name and entry can be differentiated in.
    #[error(
        "no differentiable parameter `{name}` with entry {index}: the game's `f64`, \
         `[f64; n]` and `[[f64; n]; m]` parameters are {known}"
    )]
    UnknownParameter {
        /// The name given.
        name: String,
        /// The entry given.
        index: usize,
        /// The differentiable parameters with their valid entries.
        known: String,
    },
    /// A derivative in a parameter cannot be formed exactly.
    #[error(
        "the derivative in parameter `{name}` cannot be formed exactly: {reason}; \
         `Sensitivities::parameter` differentiates in any parameter by differences of `F`"
    )]
    ParameterNotDifferentiable {
        /// The parameter.
        name: String,
        /// Where and why.
        reason: String,
    },
    /// The KKT system could not be built as an MCP.
    #[error("building the KKT system failed: {0}")]
    Mcp(#[from] McpError),
    /// The MCP solver refused the problem (not a failure to converge: that is
    /// reported in the solution's status).
    #[error("the MCP solver refused the problem: {0}")]
    Solver(#[from] SolverError),
}
