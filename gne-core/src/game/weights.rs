//! Shared-multiplier weights `A_i`: the knob that selects a non-normalized
//! equilibrium.
//!
//! Player `i`'s Lagrangian carries `(A_i sigma)' s(x)`, where `sigma` is one
//! fictitious multiplier vector shared by all players and `A_i` is a positive
//! diagonal matrix, one entry per shared constraint row. Equal weights give
//! the normalized (variational) GNE; only ratios matter, so player 0's
//! weights are usually 1.

use super::{GameError, GameStructure};

/// The positive diagonals of the weight matrices `A_i`, one row per player and
/// one column per shared constraint row (the outputs of the `Shared` elements
/// in element order, [`GameStructure::num_shared`] of them).
///
/// ```
/// use gne_core::game::{GameStructure, PlayerLayout, SharedWeights};
/// # let structure = GameStructure::<()> {
/// #     players: vec![
/// #         PlayerLayout { name: "a".into(), vars: 0..1 },
/// #         PlayerLayout { name: "b".into(), vars: 1..2 },
/// #     ],
/// #     blocks: vec![], lower: vec![0.0; 2], upper: vec![1.0; 2], elements: vec![],
/// # };
/// // Player `b` carries `alpha = 0.05` times player `a`'s shared multipliers.
/// let w = SharedWeights::per_player(&structure, &[1.0, 0.05]).unwrap();
/// assert_eq!(w.num_players(), 2);
/// assert!(SharedWeights::per_player(&structure, &[1.0, 0.0]).is_err());
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SharedWeights {
    num_players: usize,
    num_shared: usize,
    /// Row-major: `values[player * num_shared + row]`.
    values: Vec<f64>,
}

impl SharedWeights {
    /// All weights 1: the normalized GNE.
    pub fn normalized<K>(structure: &GameStructure<K>) -> Self {
        Self::uniform(structure.players.len(), structure.num_shared())
    }

    /// All weights 1 for `num_players` players and `num_shared` shared rows.
    pub fn uniform(num_players: usize, num_shared: usize) -> Self {
        Self {
            num_players,
            num_shared,
            values: vec![1.0; num_players * num_shared],
        }
    }

    /// One scalar per player, applied to all its shared rows
    /// (`A_i = alpha_i I`); racing uses `[1.0, alpha]`.
    ///
    /// # Errors
    /// [`GameError::LengthMismatch`] unless there is one scalar per player;
    /// [`GameError::InvalidWeight`] for a scalar that is not positive and finite.
    pub fn per_player<K>(structure: &GameStructure<K>, alphas: &[f64]) -> Result<Self, GameError> {
        let players = structure.players.len();
        if alphas.len() != players {
            return Err(GameError::LengthMismatch {
                what: "per-player shared weights",
                expected: players,
                found: alphas.len(),
            });
        }
        if let Some((player, &value)) = alphas.iter().enumerate().find(|(_, a)| !is_valid(**a)) {
            return Err(GameError::InvalidWeight {
                player,
                row: 0,
                value,
            });
        }
        let m = structure.num_shared();
        let values = alphas
            .iter()
            .flat_map(|&a| std::iter::repeat_n(a, m))
            .collect();
        Ok(Self {
            num_players: players,
            num_shared: m,
            values,
        })
    }

    /// The full form: `rows[i][r]` is player `i`'s weight on shared row `r`.
    ///
    /// # Errors
    /// [`GameError::LengthMismatch`] unless there is one row per player with
    /// one entry per shared row; [`GameError::InvalidWeight`] for an entry
    /// that is not positive and finite.
    pub fn from_rows<K>(
        structure: &GameStructure<K>,
        rows: &[Vec<f64>],
    ) -> Result<Self, GameError> {
        let players = structure.players.len();
        let m = structure.num_shared();
        if rows.len() != players {
            return Err(GameError::LengthMismatch {
                what: "shared weight matrix (rows = players)",
                expected: players,
                found: rows.len(),
            });
        }
        if let Some(bad) = rows.iter().find(|r| r.len() != m) {
            return Err(GameError::LengthMismatch {
                what: "shared weight row (entries = shared constraints)",
                expected: m,
                found: bad.len(),
            });
        }
        Self::from_row_major(players, m, rows.concat())
    }

    /// The full form from a row-major vector of `num_players * num_shared`
    /// entries.
    ///
    /// # Errors
    /// As [`SharedWeights::from_rows`].
    pub fn from_row_major(
        num_players: usize,
        num_shared: usize,
        values: Vec<f64>,
    ) -> Result<Self, GameError> {
        if values.len() != num_players * num_shared {
            return Err(GameError::LengthMismatch {
                what: "shared weight matrix (players x shared constraints)",
                expected: num_players * num_shared,
                found: values.len(),
            });
        }
        if let Some((k, &value)) = values.iter().enumerate().find(|(_, a)| !is_valid(**a)) {
            return Err(GameError::InvalidWeight {
                player: k / num_shared,
                row: k % num_shared,
                value,
            });
        }
        Ok(Self {
            num_players,
            num_shared,
            values,
        })
    }

    /// Number of players.
    pub fn num_players(&self) -> usize {
        self.num_players
    }

    /// Number of shared constraint rows.
    pub fn num_shared(&self) -> usize {
        self.num_shared
    }

    /// Player `player`'s weight on shared row `row`.
    ///
    /// # Panics
    /// If either index is out of range.
    pub fn weight(&self, player: usize, row: usize) -> f64 {
        assert!(
            player < self.num_players && row < self.num_shared,
            "weight index out of range"
        );
        self.values[player * self.num_shared + row]
    }

    /// The diagonal of `A_player`.
    ///
    /// # Panics
    /// If `player` is out of range.
    pub fn player(&self, player: usize) -> &[f64] {
        &self.values[player * self.num_shared..(player + 1) * self.num_shared]
    }

    /// Whether all weights are equal (the normalized GNE).
    pub fn is_normalized(&self) -> bool {
        self.values.windows(2).all(|w| w[0] == w[1])
    }

    /// The actual multipliers `A_player sigma` of a fictitious `sigma`.
    ///
    /// # Panics
    /// If `player` is out of range or `sigma` has the wrong length.
    pub fn actual_multipliers(&self, player: usize, sigma: &[f64]) -> Vec<f64> {
        assert_eq!(sigma.len(), self.num_shared, "sigma length");
        self.player(player)
            .iter()
            .zip(sigma)
            .map(|(a, s)| a * s)
            .collect()
    }

    /// Checks that the weights fit `structure` (same players, same shared rows).
    ///
    /// # Errors
    /// [`GameError::LengthMismatch`] for a different number of players or rows.
    pub fn check_shape<K>(&self, structure: &GameStructure<K>) -> Result<(), GameError> {
        if self.num_players != structure.players.len() {
            return Err(GameError::LengthMismatch {
                what: "shared weights (players)",
                expected: structure.players.len(),
                found: self.num_players,
            });
        }
        if self.num_shared != structure.num_shared() {
            return Err(GameError::LengthMismatch {
                what: "shared weights (shared constraint rows)",
                expected: structure.num_shared(),
                found: self.num_shared,
            });
        }
        Ok(())
    }

    /// Row-major values (`player * num_shared + row`).
    pub(crate) fn values(&self) -> &[f64] {
        &self.values
    }
}

fn is_valid(w: f64) -> bool {
    w.is_finite() && w > 0.0
}
