//! Errors in the definition of an MCP.

/// A malformed MCP: what is wrong, and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum McpError {
    /// A vector has the wrong length.
    #[error("{what} has length {found}, expected {expected}")]
    LengthMismatch {
        /// Which vector.
        what: &'static str,
        /// The length the problem needs.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A bound is NaN.
    #[error("bound {index} is NaN; use -inf or +inf for a missing bound")]
    NanBound {
        /// Index of the variable.
        index: usize,
    },
    /// `lower > upper`, or a lower bound of `+inf` / upper bound of `-inf`.
    #[error(
        "bounds of variable {index} are empty: lower {lower} > upper {upper} (or infinite on the wrong side)"
    )]
    InvertedBounds {
        /// Index of the variable.
        index: usize,
        /// The lower bound given.
        lower: f64,
        /// The upper bound given.
        upper: f64,
    },
    /// A pattern entry lies outside the `n x n` matrix.
    #[error("Jacobian pattern entry ({row}, {col}) is outside the {n} x {n} matrix")]
    PatternIndexOutOfRange {
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// Dimension of the problem.
        n: usize,
    },
    /// A pattern entry is listed twice.
    #[error("Jacobian pattern entry ({row}, {col}) is listed twice; list each entry once")]
    DuplicatePatternEntry {
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
    },
}
