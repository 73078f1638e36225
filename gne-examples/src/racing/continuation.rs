//! Cold solves at long horizons by continuation in the horizon: solve the
//! race over a short horizon, start the solve over twice that horizon from
//! its solution, and so on up to the horizon wanted.
//!
//! From the zero-input rollout, the Newton iterations a cold solve needs
//! grow with the horizon (straight track: 8 at N = 10, 15 at N = 80, most of
//! them damped), and on curved tracks the solves at N = 40 and beyond fail
//! more often than not. A solution at a shorter horizon, its inputs kept
//! and its last input repeated, is a start that already knows the first
//! stages' active constraints and multipliers: on the benchmark instance
//! the solve at N = 80 then takes one iteration from the solution at
//! N = 40, and the whole ladder 10, 20, 40, 80 costs less than half of the
//! plain cold solve (docs/performance.md, sixteenth round). The first rung
//! starts from a lane-keeping rollout ([`FirstRungStart`]), which follows
//! a curved track where the zero-input rollout runs off it. Where a rung
//! does not solve within [`LadderSettings::rung_iterations`], the ladder
//! falls back to the plain cold solve at the horizon wanted (on the hard
//! instances of the curved tracks, whose long damped solves depend on
//! rounding, it can then end elsewhere than a fresh solver's plain solve).
//!
//! On curved tracks the game has several equilibria and the ladder often
//! finds another one than the plain solve would: certify what it finds.

use gne_core::game::{
    GameError, GameSolution, GameSolver, GameSolverSettings, HorizonExtension, SharedWeights, Start,
};

use super::game::RacingGame;
use super::plan::{extended_primal, lane_rollout, zero_input_rollout};

/// How a [`HorizonLadder`] climbs.
///
/// ```
/// use gne_examples::racing::continuation::LadderSettings;
/// let s = LadderSettings::default();
/// assert_eq!((s.base_horizon, s.rung_iterations), (10, 40));
/// ```
#[derive(Debug, Clone)]
pub struct LadderSettings {
    /// The least horizon of the first rung, solved cold from
    /// [`first_start`](Self::first_start): the rungs are the horizon wanted
    /// halved while the half is at least this (10, 20, 40, 80 for 80). A
    /// horizon below twice this one is solved cold from that start, without
    /// a ladder. Default 10.
    pub base_horizon: usize,
    /// Iteration limit of every rung above the first (restarts off): a rung
    /// that needs more starts the fallback instead. Default 40 (the rungs
    /// that solve take at most 33 on the straight and curve tracks up to
    /// N = 80).
    pub rung_iterations: usize,
    /// The start of the first rung. Default [`FirstRungStart::LaneKeeping`].
    pub first_start: FirstRungStart,
    /// The solver settings of every rung (and of the fallback, in full).
    pub solver: GameSolverSettings,
}

impl Default for LadderSettings {
    fn default() -> Self {
        Self {
            base_horizon: 10,
            rung_iterations: 40,
            first_start: FirstRungStart::default(),
            solver: GameSolverSettings::default(),
        }
    }
}

/// Where a [`HorizonLadder`]'s first rung starts.
///
/// ```
/// use gne_examples::racing::continuation::FirstRungStart;
/// assert_eq!(FirstRungStart::default(), FirstRungStart::LaneKeeping);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FirstRungStart {
    /// Each car keeps its current lateral offset at its current speed
    /// ([`lane_rollout`] with the cars' own offsets as targets): a start
    /// that follows the track. On the straight track it is the zero-input
    /// rollout. On the curve it is what lets the ladder climb: over 12
    /// instances at N = 40 and 80 it solved 12 and 8, where the ladder from
    /// the zero-input rollout solved 9 and 2 and the plain cold solve 4 and
    /// 0 (docs/performance.md, sixteenth round). On curved tracks it often
    /// reaches another equilibrium than the zero-input rollout.
    #[default]
    LaneKeeping,
    /// The zero-input rollout, the start of the plain cold solve.
    ZeroInput,
}

impl FirstRungStart {
    /// The primal start of `game` this names.
    fn primal(self, game: &RacingGame) -> Result<Vec<f64>, GameError> {
        match self {
            FirstRungStart::LaneKeeping => lane_rollout(game, [game.init[0][3], game.init[1][3]]),
            FirstRungStart::ZeroInput => zero_input_rollout(game),
        }
    }
}

/// One rung's solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rung {
    /// The rung's horizon.
    pub horizon: usize,
    /// Newton iterations of its solve.
    pub iterations: usize,
    /// Whether it solved.
    pub solved: bool,
}

/// What [`HorizonLadder::solve`] found.
#[derive(Debug, Clone)]
pub struct LadderSolution {
    /// The solve at the horizon wanted: the last rung's, or the fallback's.
    pub solution: GameSolution,
    /// The rungs climbed, in order, up to the first that failed if one
    /// did (the fallback not included).
    pub rungs: Vec<Rung>,
    /// Whether the solution is the plain cold solve's, after a rung failed.
    pub fell_back: bool,
}

impl LadderSolution {
    /// Newton iterations over every rung and the fallback.
    pub fn total_iterations(&self) -> usize {
        let fallback = if self.fell_back {
            self.solution.report.iterations
        } else {
            0
        };
        self.rungs.iter().map(|r| r.iterations).sum::<usize>() + fallback
    }
}

/// One solver per rung of horizons, kept between solves (each compiled
/// once), for cold solves of a racing game at a long horizon.
///
/// ```
/// use gne_examples::racing::RacingGame;
/// use gne_examples::racing::continuation::{HorizonLadder, LadderSettings};
/// use gne_examples::racing::sweep::qualitative_initial_states;
/// use gne_examples::track::Track;
///
/// let track = Track::straight();
/// let init = qualitative_initial_states(&track);
/// let game = RacingGame::new(track, init, [2.85, 3.0], 20);
/// let mut ladder = HorizonLadder::new(game, LadderSettings::default()).unwrap();
/// assert_eq!(ladder.horizons(), vec![10, 20]);
/// let found = ladder.solve(&[1.0, 1.0]).unwrap();
/// assert!(found.solution.is_solved());
/// assert_eq!(found.rungs.len(), 2);
/// ```
pub struct HorizonLadder {
    rungs: Vec<GameSolver<RacingGame>>,
    /// `extensions[i]` carries rung `i`'s solutions to rung `i + 1`.
    extensions: Vec<HorizonExtension>,
    settings: LadderSettings,
}

/// The horizons of a ladder up to `horizon`: `horizon` halved (rounding
/// down) while the half is at least `base`, in increasing order: 10, 20,
/// 40, 80 for 80 with base 10; 15, 30 for 30; only `horizon` if it is below
/// twice `base`.
fn ladder_horizons(horizon: usize, base: usize) -> Vec<usize> {
    let mut horizons = vec![horizon];
    while horizons[0] / 2 >= base {
        horizons.insert(0, horizons[0] / 2);
    }
    horizons
}

/// Solvers of `game` at the horizons of a ladder below `game`'s own (none
/// if it is below twice `base`), each with `settings` and compiled.
///
/// # Errors
/// [`GameError::Structure`] for a zero base horizon; errors of compiling
/// a rung's game.
fn rungs_below(
    game: &RacingGame,
    base: usize,
    settings: &GameSolverSettings,
) -> Result<Vec<GameSolver<RacingGame>>, GameError> {
    if base == 0 {
        return Err(GameError::Structure(
            "a horizon ladder needs a base horizon of at least one stage".into(),
        ));
    }
    let mut horizons = ladder_horizons(game.horizon, base);
    horizons.pop();
    horizons
        .into_iter()
        .map(|h| {
            let mut g = game.clone();
            g.horizon = h;
            let mut solver = GameSolver::with_settings(g, settings.clone());
            solver.structure()?;
            Ok(solver)
        })
        .collect()
}

/// The full start of `long` from `short`, a solution of the same race at
/// a shorter horizon (`short_game`): multipliers by `extension` (from
/// [`GameSolver::horizon_extension`]), the primal part the short plan's
/// inputs rolled out ([`extended_primal`]).
///
/// # Errors
/// As [`HorizonExtension::apply`] and [`extended_primal`].
pub fn extended_full_start(
    long: &RacingGame,
    short_game: &RacingGame,
    extension: &HorizonExtension,
    short: &GameSolution,
) -> Result<Vec<f64>, GameError> {
    let mut z = extension.apply(short)?;
    let x = extended_primal(long, short_game, &short.x)?;
    // Both cars play: the primal part of `z` is `x`, in order.
    z[..x.len()].copy_from_slice(&x);
    Ok(z)
}

/// Solves `solver` from `start` with at most `iterations` iterations and
/// no restarts, then puts its solver settings back.
fn capped_solve(
    solver: &mut GameSolver<RacingGame>,
    weights: &SharedWeights,
    start: &[f64],
    iterations: usize,
) -> Result<GameSolution, GameError> {
    let full = solver.settings().solver.clone();
    let capped = &mut solver.settings_mut().solver;
    capped.max_iterations = iterations;
    capped.restarts.clear();
    let found = solver.solve(weights, Start::Full(start));
    solver.settings_mut().solver = full;
    found
}

/// Climbs `rungs` (solvers of the same race at increasing horizons;
/// `extensions[i]` carries rung `i`'s solutions to rung `i + 1`): the
/// first from `first_start` with its own settings, each next one
/// from the solution below with at most `rung_iterations` iterations and
/// no restarts, up to the first that fails. Returns the rungs solved (in
/// order) and the last solve's solution (`None` only without rungs): the
/// top rung's if every rung solved.
///
/// # Errors
/// Errors of a rung's solve or start, or of its weights `alphas`
/// ([`SharedWeights::per_player`]).
fn climb(
    rungs: &mut [GameSolver<RacingGame>],
    extensions: &[HorizonExtension],
    alphas: &[f64],
    first_start: FirstRungStart,
    rung_iterations: usize,
) -> Result<(Vec<Rung>, Option<GameSolution>), GameError> {
    let mut solved = Vec::with_capacity(rungs.len());
    let mut below: Option<GameSolution> = None;
    for i in 0..rungs.len() {
        let (done, rest) = rungs.split_at_mut(i);
        let solver = &mut rest[0];
        let weights = SharedWeights::per_player(solver.structure()?, alphas)?;
        let solution = match (&below, done.last_mut()) {
            (Some(short), Some(short_solver)) => {
                let z = extended_full_start(
                    solver.game(),
                    short_solver.game(),
                    &extensions[i - 1],
                    short,
                )?;
                capped_solve(solver, &weights, &z, rung_iterations)?
            }
            _ => {
                let start = first_start.primal(solver.game())?;
                solver.solve(&weights, Start::Primal(&start))?
            }
        };
        solved.push(Rung {
            horizon: solver.game().horizon,
            iterations: solution.report.iterations,
            solved: solution.is_solved(),
        });
        let failed = !solution.is_solved();
        below = Some(solution);
        if failed {
            break;
        }
    }
    Ok((solved, below))
}

impl HorizonLadder {
    /// The ladder up to `game`'s horizon: `game` at its horizon halved
    /// (rounding down) as long as the half is at least the base horizon
    /// (10, 20, 40 below 80; 15 below 30), then `game` itself.
    ///
    /// # Errors
    /// [`GameError::Structure`] for a zero base horizon; errors of
    /// compiling a rung's game.
    pub fn new(game: RacingGame, settings: LadderSettings) -> Result<Self, GameError> {
        let mut rungs = rungs_below(&game, settings.base_horizon, &settings.solver)?;
        let mut target = GameSolver::with_settings(game, settings.solver.clone());
        target.structure()?;
        rungs.push(target);
        let extensions = (1..rungs.len())
            .map(|i| {
                let (below, above) = rungs.split_at_mut(i);
                let short = below[i - 1].structure()?;
                above[0].horizon_extension(short)
            })
            .collect::<Result<Vec<_>, GameError>>()?;
        Ok(Self {
            rungs,
            extensions,
            settings,
        })
    }

    /// The rungs' horizons, the last the game's.
    pub fn horizons(&self) -> Vec<usize> {
        self.rungs.iter().map(|s| s.game().horizon).collect()
    }

    /// The game at the horizon wanted.
    pub fn game(&self) -> &RacingGame {
        self.rungs.last().expect("at least one rung").game()
    }

    /// Changes every rung's game the same way (new initial states, say);
    /// each rung keeps its horizon (a ladder to another horizon is a new
    /// [`HorizonLadder`]).
    ///
    /// # Errors
    /// As [`GameSolver::update_params`] on any rung; the rungs before it
    /// keep the change.
    pub fn update_params(&mut self, f: impl Fn(&mut RacingGame)) -> Result<(), GameError> {
        for rung in &mut self.rungs {
            let h = rung.game().horizon;
            rung.update_params(|g| {
                f(g);
                g.horizon = h;
            })?;
        }
        Ok(())
    }

    /// Solves the game at the horizon wanted with the weights `alphas`
    /// (one per car, [`SharedWeights::per_player`]): each rung from the one
    /// below, the first from [`LadderSettings::first_start`]; after a rung
    /// that fails, the plain cold solve (from the zero-input rollout).
    ///
    /// # Errors
    /// Errors of a rung's solve or start (non-finite values, a weight
    /// that is not positive).
    pub fn solve(&mut self, alphas: &[f64]) -> Result<LadderSolution, GameError> {
        let (rungs, last) = climb(
            &mut self.rungs,
            &self.extensions,
            alphas,
            self.settings.first_start,
            self.settings.rung_iterations,
        )?;
        let last = last.expect("a ladder has at least one rung");
        // Every rung solved, or the one rung was the plain cold solve.
        let plain = rungs.len() == 1 && self.settings.first_start == FirstRungStart::ZeroInput;
        if rungs.len() == self.rungs.len() && (last.is_solved() || plain) {
            return Ok(LadderSolution {
                solution: last,
                rungs,
                fell_back: false,
            });
        }
        let solver = self.rungs.last_mut().expect("at least one rung");
        let weights = SharedWeights::per_player(solver.structure()?, alphas)?;
        let rollout = zero_input_rollout(solver.game())?;
        let solution = solver.solve(&weights, Start::Primal(&rollout))?;
        Ok(LadderSolution {
            solution,
            rungs,
            fell_back: true,
        })
    }
}
