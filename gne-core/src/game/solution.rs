//! The result of solving a game: the solver's report and the equilibrium
//! candidate split by player, multiplier kind and named variable block.

use std::ops::Range;
use std::sync::Arc;

use crate::solver::SolveReport;

use super::{KktLayout, PlayerLayout, SharedPenalty, SharedWeights, VariableBlock};

/// A solved (or attempted) game: the MCP solver's report and, at its last
/// iterate, the primal point, the multipliers, every player's actual shared
/// multipliers `A_i sigma` and every player's cost.
///
/// Check [`GameSolution::is_solved`] before trusting it as an equilibrium,
/// and [`certify_solution`](super::certify_solution) when the game is not
/// convex.
#[derive(Debug, Clone, serde::Serialize)]
pub struct GameSolution {
    /// The MCP solver's report (status, `z`, `F`, residual, counts, time).
    pub report: SolveReport,
    /// The weights the game was solved with.
    pub weights: SharedWeights,
    /// The primal point `x`, all players.
    pub x: Vec<f64>,
    /// Equality multipliers, grouped by player ([`GameSolution::player_mu`]).
    pub mu: Vec<f64>,
    /// Private inequality multipliers, grouped by player.
    pub lambda: Vec<f64>,
    /// The fictitious shared multipliers, one per shared row.
    pub sigma: Vec<f64>,
    /// `A_i sigma` for every player `i`: the actual multipliers of the shared
    /// constraints in player `i`'s Lagrangian.
    pub shared_multipliers: Vec<Vec<f64>>,
    /// Every player's cost `J_i(x)` (NaN if a cost term was not finite).
    pub costs: Vec<f64>,
    /// The players and their variable ranges in `x`.
    pub players: Vec<PlayerLayout>,
    /// The named variable blocks.
    pub blocks: Vec<VariableBlock>,
    /// Per player, its range in [`GameSolution::mu`].
    pub mu_ranges: Vec<Range<usize>>,
    /// Per player, its range in [`GameSolution::lambda`].
    pub lambda_ranges: Vec<Range<usize>>,
    /// When the solve ended [`NonFiniteEvaluation`](crate::solver::SolveStatus::NonFiniteEvaluation):
    /// the element that returned NaN or an infinity, named, with its
    /// variables' values (`None` otherwise, or if the non-finite value came
    /// from the solver's own arithmetic).
    pub evaluation_failure: Option<ElementFailure>,
    /// How each shared row bound in this solve (by shared row). With any
    /// row soft the solution is [relaxed](GameSolution::is_relaxed).
    pub shared_penalties: Vec<SharedPenalty>,
    #[serde(skip)]
    layout: Arc<KktLayout>,
}

/// An element that could not be evaluated: which one, which output, and at
/// which values of its variables.
///
/// ```text
/// element `cost of firm[0]` output 0 is not finite at firm[0].x = 0
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ElementFailure {
    /// Index of the element in the game's structure.
    pub element: usize,
    /// The element's label (player, constraint, stage).
    pub label: String,
    /// The output whose value or derivatives were not finite.
    pub output: usize,
    /// Every variable of the element, named (`car[1].x[3][4]`), with its value.
    pub inputs: Vec<(String, f64)>,
}

impl std::fmt::Display for ElementFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "element `{}` output {} is not finite at ",
            self.label, self.output
        )?;
        for (i, (name, value)) in self.inputs.iter().enumerate() {
            let sep = if i == 0 { "" } else { ", " };
            write!(f, "{sep}{name} = {value}")?;
        }
        Ok(())
    }
}

/// The values of one named variable block in a solution.
#[derive(Debug, Clone, Copy)]
pub struct BlockValues<'a> {
    block: &'a VariableBlock,
    values: &'a [f64],
}

impl<'a> BlockValues<'a> {
    /// The block's description (player, name, offset, dim, stages).
    pub fn block(&self) -> &'a VariableBlock {
        self.block
    }

    /// All entries, stage-major.
    pub fn values(&self) -> &'a [f64] {
        self.values
    }

    /// Component `j` at stage `k`, if the block has it.
    pub fn get(&self, k: usize, j: usize) -> Option<f64> {
        self.block
            .index(k, j)
            .map(|i| self.values[i - self.block.offset])
    }

    /// All components at stage `k`, if it is a stage of the block.
    pub fn stage(&self, k: usize) -> Option<&'a [f64]> {
        let start = self.block.index(k, 0)? - self.block.offset;
        Some(&self.values[start..start + self.block.dim])
    }

    /// The scalar value of an unstaged scalar block (component 0 at its first stage).
    pub fn scalar(&self) -> Option<f64> {
        self.get(self.block.stages.start, 0)
    }
}

impl GameSolution {
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        report: SolveReport,
        weights: SharedWeights,
        x: Vec<f64>,
        shared_multipliers: Vec<Vec<f64>>,
        costs: Vec<f64>,
        players: Vec<PlayerLayout>,
        blocks: Vec<VariableBlock>,
        layout: Arc<KktLayout>,
    ) -> Self {
        let z = &report.z;
        let mu_start = layout.mu_range().start;
        let lambda_start = layout.lambda_range().start;
        let shift = |r: Range<usize>, by: usize| r.start - by..r.end - by;
        let n = players.len();
        Self {
            mu: layout.mu(z).to_vec(),
            lambda: layout.lambda(z).to_vec(),
            sigma: layout.sigma(z).to_vec(),
            mu_ranges: (0..n)
                .map(|p| shift(layout.player_mu_range(p), mu_start))
                .collect(),
            lambda_ranges: (0..n)
                .map(|p| shift(layout.player_lambda_range(p), lambda_start))
                .collect(),
            evaluation_failure: None,
            shared_penalties: Vec::new(),
            report,
            weights,
            x,
            shared_multipliers,
            costs,
            players,
            blocks,
            layout,
        }
    }

    /// Whether the MCP solver converged. A relaxed solution
    /// ([`GameSolution::is_relaxed`]) can be solved without being an
    /// equilibrium of the game.
    pub fn is_solved(&self) -> bool {
        self.report.is_solved()
    }

    /// The solution's primal point as `game`'s typed profile (every
    /// player's variables by name and stage).
    ///
    /// # Errors
    /// As [`TypedGame::profile`](super::TypedGame::profile).
    pub fn profile<G: super::TypedGame>(&self, game: &G) -> Result<G::Profile, super::GameError> {
        game.profile(&self.x)
    }

    /// The solution's multipliers as `game`'s typed multipliers (every
    /// constraint statement's, per player, and the shared `sigma`).
    ///
    /// # Errors
    /// As [`TypedGame::multipliers`](super::TypedGame::multipliers).
    pub fn multipliers<G: super::TypedGame>(
        &self,
        game: &G,
    ) -> Result<G::Multipliers, super::GameError> {
        game.multipliers(self)
    }

    /// Whether some shared constraint was a penalty in this solve
    /// ([`SharedPenalty`]): the point is then an equilibrium of the
    /// penalised game at best, never reported as one of this game (a
    /// certificate refuses it).
    pub fn is_relaxed(&self) -> bool {
        self.shared_penalties.iter().any(SharedPenalty::is_soft)
    }

    /// The full KKT vector `z` (use as a warm start with
    /// [`Start::Full`](super::Start::Full)).
    pub fn z(&self) -> &[f64] {
        &self.report.z
    }

    /// Where everything lives in [`GameSolution::z`].
    pub fn layout(&self) -> &KktLayout {
        &self.layout
    }

    /// Index of the player named `name`.
    pub fn player_index(&self, name: &str) -> Option<usize> {
        self.players.iter().position(|p| p.name == name)
    }

    /// Player `p`'s primal variables.
    ///
    /// # Panics
    /// If `p` is out of range.
    pub fn player_x(&self, p: usize) -> &[f64] {
        &self.x[self.players[p].vars.clone()]
    }

    /// Player `p`'s equality multipliers, in element order.
    ///
    /// # Panics
    /// If `p` is out of range.
    pub fn player_mu(&self, p: usize) -> &[f64] {
        &self.mu[self.mu_ranges[p].clone()]
    }

    /// Player `p`'s private inequality multipliers, in element order.
    ///
    /// # Panics
    /// If `p` is out of range.
    pub fn player_lambda(&self, p: usize) -> &[f64] {
        &self.lambda[self.lambda_ranges[p].clone()]
    }

    /// Player `p`'s actual shared multipliers `A_p sigma`.
    ///
    /// # Panics
    /// If `p` is out of range.
    pub fn player_shared_multipliers(&self, p: usize) -> &[f64] {
        &self.shared_multipliers[p]
    }

    /// The values of the block `name` of the player named `player`, e.g.
    /// `solution.block("car1", "x")?.get(k, j)`.
    pub fn block(&self, player: &str, name: &str) -> Option<BlockValues<'_>> {
        let p = self.player_index(player)?;
        let block = self
            .blocks
            .iter()
            .find(|b| b.player == p && b.name == name)?;
        Some(BlockValues {
            block,
            values: &self.x[block.offset..block.offset + block.len()],
        })
    }
}
