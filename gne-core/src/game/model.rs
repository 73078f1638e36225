//! The description of a game that generated code (or a hand-written model)
//! provides: players, their primal variables and bounds, and the elements
//! (cost terms and constraints) with the variables each one touches.
//!
//! The game layer turns a [`Game`] into a KKT system (a mixed
//! complementarity problem) with the shared-multiplier weights of the
//! non-normalized formulation; the model itself knows nothing of multipliers.
//!
//! Conventions:
//! - The primal vector `x` concatenates every player's variables; player `i`
//!   owns the contiguous range [`PlayerLayout::vars`].
//! - Equality elements mean `h(x) = 0`; inequality and shared elements mean
//!   `g(x) <= 0` (a user's `a >= b` arrives as `b - a <= 0`).
//! - Simple bounds `lower <= x <= upper` are not elements: they are box
//!   bounds of the MCP and carry no explicit multiplier.

use std::ops::Range;

use crate::element::{DerivativeOrder, ElementOutput, NonFiniteElement};

/// What an element means in the game.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum ElementKind {
    /// A term of player `player`'s cost (a scalar element; terms add up).
    Cost {
        /// Index of the player who minimises this term.
        player: usize,
    },
    /// Private equality constraints `h(x) = 0` of player `player`, one per output.
    Equality {
        /// Index of the player that holds the constraint.
        player: usize,
    },
    /// Private inequality constraints `g(x) <= 0` of player `player`, one per output.
    Inequality {
        /// Index of the player that holds the constraint.
        player: usize,
    },
    /// Shared inequality constraints `s(x) <= 0`, one per output, held by the
    /// players of [`ElementSpec::holders`] (by default every player whose
    /// variables the element touches).
    Shared,
}

/// Which players hold a shared constraint: have it in their own problem,
/// with the multiplier `A_i sigma`. A player who reads a shared constraint
/// without holding it may violate it in its own problem; the holders see
/// its variables as data.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Holders {
    /// Every player whose variables the element reads (Rosen's setting).
    #[default]
    Readers,
    /// Exactly these players (indices, increasing, no duplicates). At least
    /// one of them must read one of the element's variables.
    Players(Vec<usize>),
}

/// One element of a game: which kind, which variables, how many outputs.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementSpec<K> {
    /// What the element means.
    pub kind: ElementKind,
    /// The generated code's key for evaluating this element (which template,
    /// which stage).
    pub key: K,
    /// Global primal indices of the variables the element touches, in the
    /// order its function expects them. No duplicates.
    pub vars: Vec<usize>,
    /// Number of outputs (constraints) of the element; `1` for a cost term.
    pub outputs: usize,
    /// The last `linear_vars` of `vars` enter linearly with constant
    /// coefficients (no second derivative involves them), as in the next
    /// state of a dynamics constraint `x_{k+1} = f(x_k, u_k)`. The KKT
    /// Jacobian then leaves their Hessian entries out of its pattern, which
    /// makes the Newton matrix sparser. `0` claims nothing. An evaluation
    /// that reports a second derivative there anyway is an error
    /// ([`KktSystem::last_element_error`](super::KktSystem::last_element_error)).
    pub linear_vars: usize,
    /// A name for messages, such as `car1.dynamics[k=3]`.
    pub label: String,
    /// For a [`ElementKind::Shared`] element: who holds it. Must be
    /// [`Holders::Readers`] for every other kind (their one holder is the
    /// player in the kind).
    pub holders: Holders,
}

/// The contiguous block of primal variables of one player.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct PlayerLayout {
    /// The player's name as written in the game.
    pub name: String,
    /// Indices of the player's primal variables in `x`.
    pub vars: Range<usize>,
}

/// A named decision variable of a player: a scalar, a vector, or a vector per
/// stage of a horizon. Stored stage-major: component `j` at stage `k` sits at
/// `offset + (k - first_stage) * dim + j`.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct VariableBlock {
    /// Index of the player who decides this variable.
    pub player: usize,
    /// The variable's name as written in the game (`x`, `u`, `v`).
    pub name: String,
    /// Index of the first entry in `x`.
    pub offset: usize,
    /// Components per stage (`1` for a scalar).
    pub dim: usize,
    /// The stages that are decision variables, e.g. `1..11` for states
    /// `x_1 .. x_10` whose `x_0` is a parameter; `0..1` for an unstaged variable.
    pub stages: Range<usize>,
}

impl VariableBlock {
    /// Number of entries of the block in `x`.
    pub fn len(&self) -> usize {
        self.dim * self.stages.len()
    }

    /// Whether the block has no entries.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Index in `x` of component `j` at stage `k`, if the block has it.
    pub fn index(&self, k: usize, j: usize) -> Option<usize> {
        (self.stages.contains(&k) && j < self.dim)
            .then(|| self.offset + (k - self.stages.start) * self.dim + j)
    }
}

/// Everything the game layer needs to know about a game instance, computed
/// once from its parameters (sizes may depend on runtime parameters such as
/// the horizon).
#[derive(Debug, Clone, PartialEq)]
pub struct GameStructure<K> {
    /// The players, in order; their variable ranges tile `0..num_vars`.
    pub players: Vec<PlayerLayout>,
    /// The named variable blocks of all players.
    pub blocks: Vec<VariableBlock>,
    /// Lower bounds of the primal variables (`-inf` for none).
    pub lower: Vec<f64>,
    /// Upper bounds of the primal variables (`+inf` for none).
    pub upper: Vec<f64>,
    /// Cost terms and constraints.
    pub elements: Vec<ElementSpec<K>>,
}

impl<K> GameStructure<K> {
    /// The most variables and the most outputs of any element (for
    /// preallocated element buffers; `(0, 0)` without elements).
    pub fn max_element_size(&self) -> (usize, usize) {
        self.elements
            .iter()
            .fold((0, 0), |(k, m), e| (k.max(e.vars.len()), m.max(e.outputs)))
    }

    /// Number of primal variables.
    pub fn num_vars(&self) -> usize {
        self.lower.len()
    }

    /// The player who owns primal variable `v`.
    pub fn owner(&self, v: usize) -> Option<usize> {
        self.players.iter().position(|p| p.vars.contains(&v))
    }

    /// The block named `name` of the player named `player`.
    pub fn block(&self, player: &str, name: &str) -> Option<&VariableBlock> {
        let p = self.players.iter().position(|p| p.name == player)?;
        self.blocks.iter().find(|b| b.player == p && b.name == name)
    }

    /// A readable name for primal variable `v`: the player, block, stage and
    /// component it is (`car[1].x[3][4]`, `p1.x`), or `x[v]` if no block holds it.
    ///
    /// ```
    /// use gne_core::game::{GameStructure, PlayerLayout, VariableBlock};
    /// let s = GameStructure::<()> {
    ///     players: vec![PlayerLayout { name: "car".into(), vars: 0..12 }],
    ///     blocks: vec![VariableBlock { player: 0, name: "x".into(), offset: 0, dim: 6, stages: 1..3 }],
    ///     lower: vec![0.0; 12], upper: vec![1.0; 12], elements: vec![],
    /// };
    /// assert_eq!(s.describe_var(10), "car.x[2][4]");
    /// assert_eq!(s.describe_var(20), "x[20]");
    /// ```
    pub fn describe_var(&self, v: usize) -> String {
        let Some(b) = self
            .blocks
            .iter()
            .find(|b| (b.offset..b.offset + b.len()).contains(&v))
        else {
            return format!("x[{v}]");
        };
        let player = self.players.get(b.player).map_or("?", |p| p.name.as_str());
        let local = v - b.offset;
        let (stage, component) = (b.stages.start + local / b.dim, local % b.dim);
        let staged = b.stages != (0..1);
        match (staged, b.dim > 1) {
            (true, true) => format!("{player}.{}[{stage}][{component}]", b.name),
            (true, false) => format!("{player}.{}[{stage}]", b.name),
            (false, true) => format!("{player}.{}[{component}]", b.name),
            (false, false) => format!("{player}.{}", b.name),
        }
    }

    /// Whether player `p` holds element `e`: the player of a private
    /// constraint or cost term, a holder of a shared constraint (see
    /// [`Holders`]).
    ///
    /// # Panics
    /// If `e` is not an element index.
    pub fn holds(&self, e: usize, p: usize) -> bool {
        let el = &self.elements[e];
        match el.kind {
            ElementKind::Cost { player }
            | ElementKind::Equality { player }
            | ElementKind::Inequality { player } => player == p,
            ElementKind::Shared => match &el.holders {
                Holders::Readers => el
                    .vars
                    .iter()
                    .any(|&v| self.players.get(p).is_some_and(|pl| pl.vars.contains(&v))),
                Holders::Players(list) => list.contains(&p),
            },
        }
    }

    /// Number of shared constraints (the sum of the outputs of shared elements),
    /// i.e. the length of the fictitious multiplier `sigma`.
    pub fn num_shared(&self) -> usize {
        self.elements
            .iter()
            .filter(|e| e.kind == ElementKind::Shared)
            .map(|e| e.outputs)
            .sum()
    }
}

/// A game: its structure and the evaluation of its elements.
///
/// Implemented by the code that `game!` generates; it can also be written by
/// hand. Parameters (initial states, limits, weights, tracks) live in the
/// implementing value, so changing one needs no recompilation.
pub trait Game {
    /// The key that identifies an element to [`Game::eval_element`]
    /// (generated code uses an enum of templates with their stage indices).
    type Key: Clone + std::fmt::Debug;

    /// The game's players, variables, bounds and elements for the current
    /// parameters.
    ///
    /// # Errors
    /// [`crate::game::GameError`] when a parameter makes the game ill-posed
    /// (a NaN bound, a lower bound above the upper bound, a zero horizon).
    fn structure(&self) -> Result<GameStructure<Self::Key>, crate::game::GameError>;

    /// The values of the parameters that fix the game's shape (its sizes
    /// and sparsity). A compiled [`GameSolver`](crate::game::GameSolver)
    /// compares it after a parameter update to tell a data update from a
    /// change of shape.
    ///
    /// The default fingerprints [`Game::structure`] (always right, as
    /// costly as building the structure); `game!` returns the parameters its
    /// indices and ranges read, which costs next to nothing.
    ///
    /// # Errors
    /// As [`Game::structure`].
    fn shape(&self) -> Result<crate::game::GameShape, crate::game::GameError> {
        Ok(crate::game::GameShape::of_structure(&self.structure()?))
    }

    /// Writes the simple bounds for the current parameters into `lower` and
    /// `upper` (one entry per primal variable, `-inf`/`+inf` for none):
    /// what [`Game::structure`] would put in [`GameStructure::lower`] and
    /// [`GameStructure::upper`], without building the rest.
    ///
    /// The default builds the structure and copies its bounds; `game!`
    /// evaluates only its bound statements.
    ///
    /// # Errors
    /// As [`Game::structure`]; [`GameError::LengthMismatch`](crate::game::GameError::LengthMismatch)
    /// if the slices do not have one entry per variable.
    fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) -> Result<(), crate::game::GameError> {
        let structure = self.structure()?;
        crate::game::copy_bounds(&structure.lower, &structure.upper, lower, upper)
    }

    /// How each shared constraint row binds for the current parameters, one
    /// entry per row (in the order of [`GameStructure::num_shared`]'s
    /// count: shared elements in order, their outputs in order). A game can
    /// declare rows soft (a penalty in its holders' costs, see
    /// [`SharedPenalty`](crate::game::SharedPenalty)); a solution solved
    /// with any soft row is [relaxed](crate::game::GameSolution::is_relaxed).
    ///
    /// The default: every row hard.
    ///
    /// # Errors
    /// [`GameError::InvalidParameter`](crate::game::GameError::InvalidParameter)
    /// for a parameter that makes a weight invalid.
    fn shared_penalties(
        &self,
        out: &mut [crate::game::SharedPenalty],
    ) -> Result<(), crate::game::GameError> {
        out.fill(crate::game::SharedPenalty::Hard);
        Ok(())
    }

    /// Evaluates element `key` at `x_local`, the values of the element's
    /// variables in [`ElementSpec::vars`] order, to the requested order.
    ///
    /// # Errors
    /// [`NonFiniteElement`] when a value or derivative is not finite.
    fn eval_element(
        &self,
        key: &Self::Key,
        x_local: &[f64],
        order: DerivativeOrder,
        out: &mut ElementOutput,
    ) -> Result<(), NonFiniteElement>;

    /// The parameters the elements can be differentiated in
    /// ([`Game::eval_element_parameter`]), for their current values. `game!`
    /// lists every `f64`, `[f64; n]` and `[[f64; n]; m]` parameter; the
    /// default, none.
    fn parameters(&self) -> Vec<ParameterInfo> {
        Vec::new()
    }

    /// The current value of a parameter entry; `None` if there is no such
    /// entry. The default: none.
    fn parameter_value(&self, entry: ParameterEntry) -> Option<f64> {
        let _ = entry;
        None
    }

    /// Sets a parameter entry; `false` (and nothing changed) if there is no
    /// such entry. The default: none.
    fn set_parameter_value(&mut self, entry: ParameterEntry, value: f64) -> bool {
        let _ = (entry, value);
        false
    }

    /// Differentiates element `key` at `x_local` in one parameter entry:
    /// on [`ParameterRead::Read`], `out` holds `d g_c / dp` as output `c`'s
    /// value and `d2 g_c / dx_j dp` as its Jacobian entry `(c, j)` (see
    /// [`crate::parameter`]). The default: [`ParameterRead::Unsupported`].
    ///
    /// # Errors
    /// [`NonFiniteElement`] when a derivative is not finite.
    fn eval_element_parameter(
        &self,
        key: &Self::Key,
        x_local: &[f64],
        entry: ParameterEntry,
        out: &mut ElementOutput,
    ) -> Result<ParameterRead, NonFiniteElement> {
        let _ = (key, x_local, entry, out);
        Ok(ParameterRead::Unsupported)
    }
}

/// One entry of a parameter the elements can be differentiated in: `field`
/// indexes [`Game::parameters`], `index` the entry (`0` for a scalar).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ParameterEntry {
    /// Position in [`Game::parameters`].
    pub field: usize,
    /// The entry of an array parameter, row by row for an array of arrays
    /// (`[r][c]` of `[[f64; n]; m]` is `r n + c`); `0` for a scalar.
    pub index: usize,
}

/// A parameter of a game that its elements can be differentiated in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParameterInfo {
    /// Its name (the field of the game).
    pub name: &'static str,
    /// Number of entries: `1` for a scalar, `n` for `[f64; n]`, `m n` for
    /// `[[f64; n]; m]` (entry `r n + c` is `[r][c]`).
    pub len: usize,
    /// Whether a penalty weight of a `shared soft(..)` block reads it (that
    /// dependence is not an element's, so it has no exact derivative).
    pub penalty_weight: bool,
    /// Whether a bound reads it (`x <= lim`, `x[0] = x0`): the bounds'
    /// derivatives in it are then differenced; otherwise they are zero.
    pub in_bounds: bool,
}

/// How an element depends on a parameter ([`Game::eval_element_parameter`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParameterRead {
    /// It does not read the parameter: its derivative is zero.
    NotRead,
    /// It reads the parameter; the output holds the derivatives.
    Read,
    /// It passes the parameter to a function, a cast or another expression
    /// whose derivative the generated code cannot follow, or it takes a `%`
    /// of its variables or of a parameter (the hyper-dual numbers of the
    /// parameter derivatives have no remainder).
    Opaque,
    /// The game provides no derivatives in parameters.
    Unsupported,
}

/// A game whose vectors read as typed values: its decision variables player
/// by player and variable by variable (a *profile*), and its multipliers
/// statement by statement. `game!` implements it; see its generated
/// `{Game}Profile` and `{Game}Multipliers` types.
pub trait TypedGame: Game {
    /// Every player's decision variables.
    type Profile;
    /// Every constraint statement's multipliers.
    type Multipliers;

    /// Reads a primal vector `x`.
    ///
    /// # Errors
    /// [`GameError::Structure`](crate::game::GameError::Structure) for a
    /// vector of the wrong length; errors of the game's parameters.
    fn profile(&self, x: &[f64]) -> Result<Self::Profile, crate::game::GameError>;

    /// Writes a profile into a primal vector (an initial guess).
    ///
    /// # Errors
    /// As [`TypedGame::profile`].
    fn primal(&self, profile: &Self::Profile) -> Result<Vec<f64>, crate::game::GameError>;

    /// Reads the multipliers of a solution of this game.
    ///
    /// # Errors
    /// [`GameError::Structure`](crate::game::GameError::Structure) for a
    /// solution of another shape.
    fn multipliers(
        &self,
        solution: &crate::game::GameSolution,
    ) -> Result<Self::Multipliers, crate::game::GameError>;
}
