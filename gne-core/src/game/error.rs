//! Errors of the game layer.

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
}
