//! Solving a game: compiled once (structure, KKT pattern, the MCP solver's
//! sparse symbolic analysis), then solved again and again with new
//! parameters, weights and warm starts.

use std::ops::ControlFlow;

use crate::solver::{IterationRecord, SolveStatus, Solver, SolverSettings};

use super::kkt::KktAssembly;
use super::shift::{SharedTail, StageShift};
use super::{
    Game, GameError, GameShape, GameSolution, GameStructure, KktSystem, SharedPenalty,
    SharedWeights, validate_bounds,
};

/// Where a solve starts.
#[derive(Debug, Clone, Copy)]
pub enum Start<'a> {
    /// Primal variables at zero projected onto their bounds, multipliers zero.
    Cold,
    /// A full primal point `x` (length `num_vars`), projected onto the
    /// bounds; multipliers zero.
    Primal(&'a [f64]),
    /// A full KKT vector `z` of the same structure, e.g.
    /// [`GameSolution::z`] of a previous solve.
    Full(&'a [f64]),
    /// A previous solution of this game moved one stage earlier, for a
    /// receding horizon: every staged variable takes its next stage's value
    /// and every element's multipliers those of the element that reads the
    /// next stage (the dynamics and shared constraints of stage `k + 1`);
    /// the last stage repeats, and fixed stages (an initial state) take
    /// their new bounds. See [`GameSolver::shifted_start`].
    Shifted(&'a GameSolution),
}

/// Settings of a [`GameSolver`].
///
/// ```
/// use gne_core::game::GameSolverSettings;
/// // Active-set steps from every start, not only from full warm starts.
/// let mut settings = GameSolverSettings::default();
/// settings.solver.active_set_steps = Some(0.5);
/// settings.full_start_active_set_steps = None;
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GameSolverSettings {
    /// Settings of the MCP solver. Default: [`SolverSettings::default`]
    /// (natural residual `1e-8`, 100 iterations).
    pub solver: SolverSettings,
    /// [`SolverSettings::active_set_steps`] for solves from
    /// [`Start::Full`] (a previous solution, e.g. a shifted plan), in place
    /// of `solver.active_set_steps`; `None` uses `solver.active_set_steps`
    /// for every start. Default `Some(0.5)`. A [`sweep`](super::sweep)
    /// turns it off in its passes (see
    /// [`SweepSettings::active_set_steps`](super::SweepSettings::active_set_steps)).
    ///
    /// A full start usually knows the active set already, and the
    /// active-set step then takes it in one step: on the racing benches the
    /// warm straight solve goes from 6 to 3 iterations (about half the
    /// time), and `gne study --races 100` takes 0.7-0.85x the median solve
    /// time, with 8 failed solves of 8 000 instead of 9. From primal and
    /// cold starts, tried from the start it raised the study's failures to
    /// 19-23 (docs/performance.md); there it waits
    /// ([`primal_start_active_set_after`](Self::primal_start_active_set_after)).
    pub full_start_active_set_steps: Option<f64>,
    /// Active-set steps for solves from [`Start::Primal`] and
    /// [`Start::Cold`], in place of `solver.active_set_steps`, with the
    /// same ratio as `full_start_active_set_steps` (off when that is
    /// `None`): tried once the merit has fallen to this fraction of the
    /// start's ([`SolverSettings::active_set_after_decrease`]). `None`
    /// leaves `solver` as it is for these starts. Default `Some(1e-2)`.
    ///
    /// From a start far from the solution the first active-set guesses
    /// are wrong; once the merit has fallen a hundredfold they are
    /// usually right: the racing game's cold straight solve at N = 10 then
    /// takes 8 iterations and 5 factorizations instead of 10 and 10
    /// (docs/performance.md).
    pub primal_start_active_set_after: Option<f64>,
}

impl Default for GameSolverSettings {
    fn default() -> Self {
        Self {
            solver: SolverSettings::default(),
            full_start_active_set_steps: Some(0.5),
            primal_start_active_set_after: Some(1e-2),
        }
    }
}

#[derive(Clone)]
struct Cache<K> {
    structure: GameStructure<K>,
    /// The shape `structure` was built for.
    shape: GameShape,
    asm: KktAssembly<K>,
    solver: Solver,
    /// Elements kept dense in the pattern: their probed sparsity missed an
    /// entry in an earlier solve.
    dense: Vec<usize>,
    /// Bounds being read after a parameter update, kept apart until valid.
    next_lower: Vec<f64>,
    next_upper: Vec<f64>,
    /// The shared penalties in force, by shared row.
    penalties: Vec<SharedPenalty>,
    /// Variables and elements one stage on (built at the first shifted start).
    shift: Option<StageShift>,
}

impl<K: Clone> Cache<K> {
    fn new<G: Game<Key = K>>(
        game: &G,
        structure: GameStructure<K>,
        shape: GameShape,
        settings: &SolverSettings,
        dense: Vec<usize>,
    ) -> Result<Self, GameError> {
        let all: Vec<usize> = (0..structure.players.len()).collect();
        let zeros = vec![0.0; structure.num_vars()];
        let weights = SharedWeights::normalized(&structure);
        let asm = KktAssembly::new(game, &structure, &weights, &all, &zeros, &dense)?;
        let solver = asm.solver(settings)?;
        Ok(Self {
            structure,
            shape,
            asm,
            solver,
            dense,
            next_lower: Vec::new(),
            next_upper: Vec::new(),
            penalties: Vec::new(),
            shift: None,
        })
    }

    /// Runs `f` on the KKT system of this cache's assembly (moved into a
    /// system borrowing `game`, and back), its solver and structure.
    fn with_system<G: Game<Key = K>, R>(
        &mut self,
        game: &G,
        f: impl FnOnce(&mut KktSystem<'_, G>, &mut Solver, &GameStructure<K>) -> R,
    ) -> R {
        let asm = std::mem::replace(&mut self.asm, KktAssembly::placeholder());
        let mut system = KktSystem::from_assembly(game, asm);
        let out = f(&mut system, &mut self.solver, &self.structure);
        self.asm = system.into_assembly();
        out
    }

    /// `previous` (a solution of this shape) moved one stage earlier.
    fn shifted(
        &mut self,
        previous: &GameSolution,
        tail: SharedTail,
    ) -> Result<Vec<f64>, GameError> {
        let layout = self.asm.layout();
        let z = previous.z();
        super::kkt::check_finite("shifted start z", z, layout.dim())?;
        if previous.players != self.structure.players {
            return Err(GameError::Structure(
                "the solution to shift belongs to another game or shape; shift a solution of \
                 this solver's game"
                    .into(),
            ));
        }
        let structure = &self.structure;
        let shift = self.shift.get_or_insert_with(|| StageShift::new(structure));
        let mut out = vec![0.0; z.len()];
        shift.apply(layout, z, &mut out, tail);
        Ok(out)
    }

    /// Re-reads the game's declared shared penalties, or puts `all` on
    /// every shared row.
    fn update_penalties<G: Game<Key = K>>(
        &mut self,
        game: &G,
        all: Option<SharedPenalty>,
    ) -> Result<(), GameError> {
        self.penalties
            .resize(self.structure.num_shared(), SharedPenalty::Hard);
        match all {
            Some(p) => self.penalties.fill(p),
            None => game.shared_penalties(&mut self.penalties)?,
        }
        self.asm.set_penalties(&self.penalties)
    }

    /// Re-reads the game's bounds for its current parameters; on an error
    /// the old bounds stay.
    fn update_bounds<G: Game<Key = K>>(&mut self, game: &G) -> Result<(), GameError> {
        let n = self.structure.num_vars();
        self.next_lower.resize(n, 0.0);
        self.next_upper.resize(n, 0.0);
        game.bounds(&mut self.next_lower, &mut self.next_upper)?;
        validate_bounds(&self.next_lower, &self.next_upper)?;
        std::mem::swap(&mut self.structure.lower, &mut self.next_lower);
        std::mem::swap(&mut self.structure.upper, &mut self.next_upper);
        self.asm.update_bounds(&self.structure);
        Ok(())
    }
}

/// Solves a game for given shared weights: compiles it once (its
/// structure, KKT pattern and the solver's symbolic analysis) and reuses
/// that across solves with new parameters, weights and warm starts.
///
/// Parameters live in the game value: change them with
/// [`GameSolver::update_params`] (or [`GameSolver::game_mut`]) and solve
/// again. After a change the solver re-reads only the game's bounds
/// ([`Game::bounds`]) and checks that its [shape](Game::shape) is the one
/// it compiled; a changed shape (a new horizon) is
/// [`GameError::ShapeChanged`] until [`GameSolver::recompile`] is called.
///
/// See the [module example](crate::game) for a complete round trip.
pub struct GameSolver<G: Game> {
    game: G,
    settings: GameSolverSettings,
    cache: Option<Cache<G::Key>>,
    /// The game's parameters may have changed since the cache last read
    /// its bounds.
    params_changed: bool,
    /// Every shared row's penalty, instead of the game's own
    /// ([`GameSolver::soften_shared`]).
    shared_override: Option<SharedPenalty>,
    /// The penalties in force must be re-read or re-set.
    penalties_changed: bool,
    rebuilds: usize,
}

/// A copy with everything compiled so far, for solving games of the same
/// shape without compiling again (a compilation sorts the KKT pattern and
/// runs the symbolic analysis; a copy is a few memory copies). The copy
/// also carries the solver's state, such as the pivot sequences its LU
/// reuses, so it solves exactly as the original would from here: to make
/// many solvers that each behave like a new one, compile one, never solve
/// with it, and copy it.
///
/// ```
/// use gne_core::game::*;
/// gne_macros::game! {
///     #[derive(Clone)]
///     struct ThreeCars {
///         params { x0: [f64; 3] }
///         player car1 { var x; var v; minimize -x + car2.x + v * v / 2.0; subject_to { x == x0[0] + v; } }
///         player car2 { var x; var v; minimize -x + car1.x + v * v / 2.0; subject_to { x == x0[1] + v; } }
///         player car3 { var x; var v; minimize -car1.x + car2.x + v * v / 2.0; subject_to { x == x0[2] + v; } }
///         shared { car2.x <= car3.x; }
///     }
/// }
/// # fn main() -> Result<(), GameError> {
/// let mut template = GameSolver::new(ThreeCars { x0: [0.0, 0.5, 0.75] });
/// let weights = SharedWeights::normalized(template.structure()?); // compiles
/// for x3 in [0.75, 0.9] {
///     let mut copy = template.clone();
///     copy.update_params(|g| g.x0[2] = x3)?;
///     let mut fresh = GameSolver::new(ThreeCars { x0: [0.0, 0.5, x3] });
///     let (a, b) = (copy.solve(&weights, Start::Cold)?, fresh.solve(&weights, Start::Cold)?);
///     assert_eq!(a.x, b.x); // the same iterations, to the last bit
/// }
/// assert_eq!(template.rebuilds(), 1); // compiled once for both copies
/// # Ok(()) }
/// ```
impl<G> Clone for GameSolver<G>
where
    G: Game + Clone,
    G::Key: Clone,
{
    fn clone(&self) -> Self {
        Self {
            game: self.game.clone(),
            settings: self.settings.clone(),
            cache: self.cache.clone(),
            params_changed: self.params_changed,
            shared_override: self.shared_override,
            penalties_changed: self.penalties_changed,
            rebuilds: self.rebuilds,
        }
    }
}

impl<G: Game> GameSolver<G> {
    /// A solver for `game` with default settings (compiled at the first
    /// solve or [`GameSolver::structure`] call).
    pub fn new(game: G) -> Self {
        Self::with_settings(game, GameSolverSettings::default())
    }

    /// A solver for `game` with `settings`.
    pub fn with_settings(game: G, settings: GameSolverSettings) -> Self {
        Self {
            game,
            settings,
            cache: None,
            params_changed: false,
            shared_override: None,
            penalties_changed: false,
            rebuilds: 0,
        }
    }

    /// The game.
    pub fn game(&self) -> &G {
        &self.game
    }

    /// The game, to change its parameters before the next solve, which
    /// re-reads the bounds and checks the shape (as
    /// [`GameSolver::update_params`] does at once).
    pub fn game_mut(&mut self) -> &mut G {
        self.params_changed = true;
        &mut self.game
    }

    /// Changes the game's parameters with `update` and re-reads its bounds,
    /// keeping everything compiled.
    ///
    /// ```
    /// # use gne_core::game::*;
    /// # use gne_core::element::{evaluate, DerivativeOrder, ElementFn, ElementOutput, NonFiniteElement};
    /// # use num_dual::DualNum;
    /// /// One player, `min (x - target)^2` over `x in [0, cap]`.
    /// struct Target { target: f64, cap: f64 }
    /// struct Cost(f64);
    /// impl ElementFn<1, 1> for Cost {
    ///     fn eval<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D; 1]) -> [D; 1] {
    ///         [(x[0] - self.0).powi(2)]
    ///     }
    /// }
    /// impl Game for Target {
    ///     type Key = ();
    ///     fn structure(&self) -> Result<GameStructure<()>, GameError> {
    ///         Ok(GameStructure {
    ///             players: vec![PlayerLayout { name: "p".into(), vars: 0..1 }],
    ///             blocks: vec![],
    ///             lower: vec![0.0],
    ///             upper: vec![self.cap],
    ///             elements: vec![ElementSpec {
    ///                 kind: ElementKind::Cost { player: 0 }, key: (), vars: vec![0],
    ///                 outputs: 1, linear_vars: 0, label: "cost".into(),
    ///                 holders: Default::default(),
    ///             }],
    ///         })
    ///     }
    ///     fn shape(&self) -> Result<GameShape, GameError> {
    ///         Ok(GameShape::new()) // one variable, one element, always
    ///     }
    ///     fn bounds(&self, lower: &mut [f64], upper: &mut [f64]) -> Result<(), GameError> {
    ///         (lower[0], upper[0]) = (0.0, self.cap);
    ///         Ok(())
    ///     }
    ///     fn eval_element(&self, _: &(), x: &[f64], order: DerivativeOrder, out: &mut ElementOutput)
    ///         -> Result<(), NonFiniteElement> {
    ///         evaluate(&Cost(self.target), x, order, out)
    ///     }
    /// }
    /// let mut solver = GameSolver::new(Target { target: 2.0, cap: 1.0 });
    /// let weights = SharedWeights::normalized(solver.structure()?);
    /// assert!((solver.solve(&weights, Start::Cold)?.x[0] - 1.0).abs() < 1e-9);
    /// solver.update_params(|g| g.cap = 3.0)?;
    /// assert!((solver.solve(&weights, Start::Cold)?.x[0] - 2.0).abs() < 1e-9);
    /// assert_eq!(solver.rebuilds(), 1);
    /// // An empty box is refused, and the old bounds stay.
    /// assert!(solver.update_params(|g| g.cap = -1.0).is_err());
    /// assert_eq!(solver.structure().map(|s| s.upper[0]).ok(), None);
    /// solver.update_params(|g| g.cap = 3.0)?;
    /// assert_eq!(solver.structure()?.upper[0], 3.0);
    /// # Ok::<(), GameError>(())
    /// ```
    ///
    /// # Errors
    /// [`GameError::ShapeChanged`] if the update changed the game's shape
    /// (then every solve returns it until the shape is set back or
    /// [`GameSolver::recompile`] is called); errors of [`Game::bounds`] and
    /// invalid bounds (the old bounds stay, and the next solve tries again).
    pub fn update_params(&mut self, update: impl FnOnce(&mut G)) -> Result<(), GameError> {
        update(&mut self.game);
        self.params_changed = true;
        self.refresh()
    }

    /// Compiles the game again for its current parameters: the way to a new
    /// shape (a new horizon). Weights and starts of the old shape no longer
    /// fit.
    ///
    /// # Errors
    /// As [`GameSolver::structure`].
    pub fn recompile(&mut self) -> Result<(), GameError> {
        self.cache = None;
        self.refresh()
    }

    /// Puts `penalty` on every shared constraint from the next solve on:
    /// a soft one, or [`SharedPenalty::Hard`] to make declared-soft rows
    /// hard (`None`: as the game declares them, by default hard). The
    /// compilation stays: a relaxed fallback is the same game with its
    /// shared rows softened, and its solutions say so
    /// ([`GameSolution::is_relaxed`]).
    ///
    /// # Errors
    /// [`GameError::InvalidParameter`] for a weight that is not finite and
    /// positive (nothing changes then).
    pub fn soften_shared(&mut self, penalty: Option<SharedPenalty>) -> Result<(), GameError> {
        if let Some(p) = penalty {
            p.validate()?;
        }
        if self.shared_override != penalty {
            self.shared_override = penalty;
            self.penalties_changed = true;
        }
        Ok(())
    }

    /// The penalty [`GameSolver::soften_shared`] puts on every shared row,
    /// if any.
    pub fn shared_override(&self) -> Option<SharedPenalty> {
        self.shared_override
    }

    /// `previous` moved one stage earlier, as [`Start::Shifted`] uses it:
    /// a full KKT vector to adjust before solving from it with
    /// [`Start::Full`] (for instance its last state propagated with a
    /// model instead of repeated).
    ///
    /// # Errors
    /// As [`GameSolver::structure`]; a solution of another shape.
    pub fn shifted_start(&mut self, previous: &GameSolution) -> Result<Vec<f64>, GameError> {
        self.shifted_start_with(previous, SharedTail::Shift)
    }

    /// [`GameSolver::shifted_start`] with the shared constraints' last
    /// stages filled as `tail` says.
    ///
    /// # Errors
    /// As [`GameSolver::shifted_start`].
    pub fn shifted_start_with(
        &mut self,
        previous: &GameSolution,
        tail: SharedTail,
    ) -> Result<Vec<f64>, GameError> {
        self.refresh()?;
        self.cache
            .as_mut()
            .expect("refreshed")
            .shifted(previous, tail)
    }

    /// A full start (primal and multipliers) for this solver's game from
    /// `shorter`, a solution of the same game with a shorter horizon whose
    /// structure is `shorter_structure` (`shorter_solver.structure()`):
    /// every variable and every element's multipliers take those of the
    /// same one at the same stage, and the stages after the shorter
    /// horizon's last repeat its last, so that a cold solve at a long
    /// horizon can start from a solve at a short one (a continuation in the
    /// horizon). It builds the map each time; for many solutions of one
    /// shorter game, build it once with
    /// [`horizon_extension`](Self::horizon_extension).
    ///
    /// # Errors
    /// As [`GameSolver::horizon_extension`] and
    /// [`HorizonExtension::apply`](super::HorizonExtension::apply).
    pub fn extended_start(
        &mut self,
        shorter_structure: &GameStructure<G::Key>,
        shorter: &GameSolution,
    ) -> Result<Vec<f64>, GameError> {
        self.extension_over(shorter_structure, shorter.layout())?
            .apply(shorter)
    }

    /// The map that carries solutions of the same game at a shorter
    /// horizon (structure `shorter_structure`, every player active, as
    /// [`GameSolver::solve`] finds them) over to this solver's game:
    /// [`extended_start`](Self::extended_start) built once.
    ///
    /// # Errors
    /// As [`GameSolver::structure`]; [`GameError::Structure`] for a
    /// structure of another game.
    pub fn horizon_extension(
        &mut self,
        shorter_structure: &GameStructure<G::Key>,
    ) -> Result<super::HorizonExtension, GameError> {
        let all: Vec<usize> = (0..shorter_structure.players.len()).collect();
        let layout = super::KktLayout::new(shorter_structure, &all)?;
        self.extension_over(shorter_structure, &layout)
    }

    /// [`horizon_extension`](Self::horizon_extension) for shorter solutions
    /// over `shorter_layout`.
    fn extension_over(
        &mut self,
        shorter_structure: &GameStructure<G::Key>,
        shorter_layout: &super::KktLayout,
    ) -> Result<super::HorizonExtension, GameError> {
        self.refresh()?;
        let cache = self.cache.as_ref().expect("refreshed");
        super::HorizonExtension::new(
            shorter_structure,
            shorter_layout,
            &cache.structure,
            cache.asm.layout(),
        )
    }

    /// [`certify_solution`](super::certify_solution) on the compiled
    /// structure (with the current parameters' bounds), without building
    /// the structure again.
    ///
    /// # Errors
    /// As [`certify_solution`](super::certify_solution), and as
    /// [`GameSolver::structure`].
    pub fn certify(
        &mut self,
        solution: &GameSolution,
        settings: &super::CertificateSettings,
        extra_starts: &[Vec<f64>],
    ) -> Result<super::Certificate, GameError> {
        self.refresh()?;
        let cache = self.cache.as_ref().expect("refreshed");
        super::certificate::certify_with_structure(
            &self.game,
            &cache.structure,
            solution,
            settings,
            extra_starts,
        )
    }

    /// The settings.
    pub fn settings(&self) -> &GameSolverSettings {
        &self.settings
    }

    /// Mutable settings (used from the next solve on).
    pub fn settings_mut(&mut self) -> &mut GameSolverSettings {
        &mut self.settings
    }

    /// How many times the game was compiled: once, plus once per
    /// [`GameSolver::recompile`] and per element found denser than its probe.
    pub fn rebuilds(&self) -> usize {
        self.rebuilds
    }

    /// The compiled structure, with the bounds of the current parameters.
    ///
    /// # Errors
    /// Errors of [`Game::structure`], [`GameStructure::validate`] or of
    /// building the solver at the first call; afterwards as
    /// [`GameSolver::update_params`].
    pub fn structure(&mut self) -> Result<&GameStructure<G::Key>, GameError> {
        self.refresh()?;
        Ok(&self.cache.as_ref().expect("refreshed").structure)
    }

    /// The KKT system of the whole game for its current parameters, to
    /// inspect its layout or evaluate it.
    ///
    /// # Errors
    /// As [`GameSolver::structure`], and weight shape errors.
    pub fn kkt_system(&mut self, weights: &SharedWeights) -> Result<KktSystem<'_, G>, GameError> {
        self.refresh()?;
        let cache = self.cache.as_ref().expect("refreshed");
        let mut asm = cache.asm.clone();
        asm.set_weights(weights)?;
        Ok(KktSystem::from_assembly(&self.game, asm))
    }

    /// Compiles the game if it is not yet; after a parameter change checks
    /// its shape and re-reads its bounds.
    fn refresh(&mut self) -> Result<(), GameError> {
        let Some(cache) = self.cache.as_mut() else {
            let structure = self.game.structure()?;
            structure.validate()?;
            let shape = self.game.shape()?;
            self.cache = Some(Cache::new(
                &self.game,
                structure,
                shape,
                &self.settings.solver,
                Vec::new(),
            )?);
            self.rebuilds += 1;
            self.params_changed = false;
            // The assembly read the game's own penalties.
            self.penalties_changed = self.shared_override.is_some();
            return self.refresh_penalties();
        };
        if self.params_changed {
            let now = self.game.shape()?;
            if now != cache.shape {
                return Err(GameError::ShapeChanged {
                    compiled: cache.shape.clone(),
                    now,
                });
            }
            cache.update_bounds(&self.game)?;
            self.params_changed = false;
            // Declared penalties may read parameters.
            self.penalties_changed |= self.shared_override.is_none();
        }
        self.refresh_penalties()
    }

    fn refresh_penalties(&mut self) -> Result<(), GameError> {
        if self.penalties_changed
            && let Some(cache) = self.cache.as_mut()
        {
            cache.update_penalties(&self.game, self.shared_override)?;
            self.penalties_changed = false;
        }
        Ok(())
    }

    /// Runs `f` on the compiled KKT system of all players, with `weights`,
    /// and the compiled solver (for sensitivities).
    pub(crate) fn with_compiled<R>(
        &mut self,
        weights: &SharedWeights,
        f: impl FnOnce(&mut KktSystem<'_, G>, &mut Solver) -> Result<R, GameError>,
    ) -> Result<R, GameError> {
        self.refresh()?;
        let cache = self.cache.as_mut().expect("refreshed");
        weights.check_shape(&cache.structure)?;
        cache.asm.set_weights(weights)?;
        cache.with_system(&self.game, |system, solver, _| f(system, solver))
    }

    /// Solves the game with shared weights `weights` from `start`.
    ///
    /// A solve that does not converge is not an error: the solution's
    /// [`report`](GameSolution::report) says how it ended.
    ///
    /// # Errors
    /// Structure errors, weights that do not fit the game, a start of the
    /// wrong length or with non-finite entries, invalid solver settings.
    pub fn solve(
        &mut self,
        weights: &SharedWeights,
        start: Start<'_>,
    ) -> Result<GameSolution, GameError> {
        self.solve_with_progress(weights, start, &mut |_| ControlFlow::Continue(()))
    }

    /// As [`GameSolver::solve`], calling `progress` after every iteration
    /// (see [`Solver::solve_with_progress`]); `ControlFlow::Break(())` stops
    /// the solve with status `Interrupted` and the best point so far.
    ///
    /// # Errors
    /// As [`GameSolver::solve`].
    pub fn solve_with_progress(
        &mut self,
        weights: &SharedWeights,
        start: Start<'_>,
        progress: &mut dyn FnMut(&IterationRecord) -> ControlFlow<()>,
    ) -> Result<GameSolution, GameError> {
        self.refresh()?;
        let mut cache = self.cache.take().expect("refreshed");
        let mut result = Self::solve_cached(
            &self.game,
            &self.settings,
            &mut cache,
            weights,
            start,
            &mut *progress,
        );
        if !cache.asm.probe_violations().is_empty() {
            // An element took a branch its probe did not see: keep it dense
            // from now on, and redo a solve that the inexact Jacobian may
            // have spoiled.
            let mut dense = cache.dense.clone();
            dense.extend_from_slice(cache.asm.probe_violations());
            dense.sort_unstable();
            dense.dedup();
            let structure = cache.structure.clone();
            let shape = cache.shape.clone();
            // The structure built a cache before, so this cannot fail; if it
            // did, the old pattern (with its inexact entries) stays.
            let rebuilt = Cache::new(&self.game, structure, shape, &self.settings.solver, dense)
                .and_then(|mut c| {
                    c.update_penalties(&self.game, self.shared_override)?;
                    Ok(c)
                });
            if let Ok(rebuilt) = rebuilt {
                cache = rebuilt;
                self.rebuilds += 1;
                let redo = result.as_ref().is_ok_and(|s| {
                    !s.report.is_solved() && s.report.status != SolveStatus::Interrupted
                });
                if redo {
                    result = Self::solve_cached(
                        &self.game,
                        &self.settings,
                        &mut cache,
                        weights,
                        start,
                        progress,
                    );
                }
            }
        }
        self.cache = Some(cache);
        result
    }

    fn solve_cached(
        game: &G,
        settings: &GameSolverSettings,
        cache: &mut Cache<G::Key>,
        weights: &SharedWeights,
        start: Start<'_>,
        progress: &mut dyn FnMut(&IterationRecord) -> ControlFlow<()>,
    ) -> Result<GameSolution, GameError> {
        weights.check_shape(&cache.structure)?;
        cache.asm.set_weights(weights)?;
        let solver_settings = cache.solver.settings_mut();
        solver_settings.clone_from(&settings.solver);
        match (start, settings.full_start_active_set_steps) {
            (Start::Full(_) | Start::Shifted(_), Some(ratio)) => {
                solver_settings.active_set_steps = Some(ratio);
            }
            (Start::Primal(_) | Start::Cold, Some(ratio)) => {
                if let Some(after) = settings.primal_start_active_set_after {
                    solver_settings.active_set_steps = Some(ratio);
                    solver_settings.active_set_after_decrease = after;
                }
            }
            _ => {}
        }
        let shifted = match start {
            Start::Shifted(previous) => Some(cache.shifted(previous, SharedTail::Shift)?),
            _ => None,
        };
        cache.with_system(game, |system, solver, structure| {
            let z0 = match start {
                Start::Cold => system.cold_start(),
                Start::Primal(x) => system.start_from_primal(x)?,
                Start::Full(z) => {
                    super::kkt::check_finite("full start z", z, system.layout().dim())?;
                    z.to_vec()
                }
                Start::Shifted(_) => shifted.expect("computed above"),
            };
            let report = solver.solve_with_progress(system, &z0, progress)?;
            let x = system.full_primal(&report.z);
            let costs = system
                .player_costs(&x)
                .unwrap_or_else(|_| vec![f64::NAN; structure.players.len()]);
            let shared = system.actual_shared_multipliers(&report.z);
            let failure = (report.status == SolveStatus::NonFiniteEvaluation)
                .then(|| system.last_element_failure(structure))
                .flatten();
            let mut solution = GameSolution::new(
                report,
                weights.clone(),
                x,
                shared,
                costs,
                structure.players.clone(),
                structure.blocks.clone(),
                system.shared_layout(),
            );
            solution.evaluation_failure = failure;
            solution.shared_penalties = system.penalties().to_vec();
            Ok(solution)
        })
    }
}

/// Solves `game` once from `start` (a convenience for one-off solves; use a
/// [`GameSolver`] to solve the same structure repeatedly).
///
/// # Errors
/// As [`GameSolver::solve`].
pub fn solve_game<G: Game>(
    game: &G,
    weights: &SharedWeights,
    start: Start<'_>,
    settings: &GameSolverSettings,
) -> Result<GameSolution, GameError> {
    GameSolver::with_settings(game, settings.clone()).solve(weights, start)
}
