//! Soft shared constraints: a shared row `s(x) <= 0` replaced by a penalty
//! in its holders' costs, over the same KKT pattern.
//!
//! The row keeps its multiplier `sigma >= 0` and its weights `A_i`; only
//! the complementarity changes:
//! - quadratic, weight `w`: `0 <= sigma ⊥ -s(x) + sigma / w >= 0`, i.e.
//!   `sigma = w max(s, 0)`: holder `i` pays `A_i w / 2 max(s, 0)^2`;
//! - exact, weight `w`: `0 <= sigma <= w` boxed against `-s(x)`: holder `i`
//!   pays `A_i w max(s, 0)`, which equals the hard constraint wherever its
//!   multiplier would stay below `w`.
//!
//! Either is a value change (a diagonal entry, a bound), not a new pattern,
//! so a compiled game switches between hard and soft without a rebuild.

use super::GameError;

/// How a shared constraint row `s(x) <= 0` binds.
///
/// ```
/// use gne_core::game::SharedPenalty;
/// assert!(!SharedPenalty::Hard.is_soft());
/// assert!(SharedPenalty::Quadratic { weight: 2e3 }.validate().is_ok());
/// assert!(SharedPenalty::Exact { weight: -1.0 }.validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub enum SharedPenalty {
    /// A constraint: an equilibrium satisfies it.
    #[default]
    Hard,
    /// Quadratic penalty: holder `i` pays `A_i weight / 2 max(s, 0)^2`
    /// instead (smooth; the violation shrinks like `1 / weight`).
    Quadratic {
        /// The penalty weight, finite and positive.
        weight: f64,
    },
    /// Exact (L1) penalty: holder `i` pays `A_i weight max(s, 0)` instead
    /// (no violation where the hard game's multiplier is below `weight`).
    Exact {
        /// The penalty weight, finite and positive: the bound on `sigma`.
        weight: f64,
    },
}

impl SharedPenalty {
    /// Whether the row is a penalty rather than a constraint.
    pub fn is_soft(&self) -> bool {
        !matches!(self, Self::Hard)
    }

    /// Checks the weight.
    ///
    /// # Errors
    /// [`GameError::InvalidParameter`] for a weight that is not finite and
    /// positive.
    pub fn validate(&self) -> Result<(), GameError> {
        match *self {
            Self::Hard => Ok(()),
            Self::Quadratic { weight } | Self::Exact { weight } => {
                if weight.is_finite() && weight > 0.0 {
                    Ok(())
                } else {
                    Err(GameError::InvalidParameter {
                        name: "shared penalty weight".into(),
                        reason: format!(
                            "the weight is {weight}; a penalty weight must be finite and positive"
                        ),
                    })
                }
            }
        }
    }
}
