//! Continuation over a list of points — shared weights (a grid of
//! `alpha`, [`sweep`]) or values of any runtime parameter
//! ([`continuation`]) — warm-starting each solve from its neighbour's
//! solution, forward and backward, so that callers can follow and group
//! branches of equilibria; and [`multi_start`], the distinct points a list
//! of starts reaches.

use super::{
    Certificate, CertificateSettings, Game, GameError, GameSolution, GameSolver, SharedWeights,
    Start,
};

/// What a [`sweep`] does besides the forward pass.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SweepSettings {
    /// Also sweep from the last weights back to the first, starting from the
    /// forward pass's last solution (on a branch with a fold, the two
    /// passes end on different branches). Default `true`.
    pub both_directions: bool,
    /// Also solve every point from the cold start. Default `false`.
    pub cold_starts: bool,
    /// Certify every converged point with these settings; `None` skips
    /// certificates. Default `Some(CertificateSettings::default())`.
    pub certificate: Option<CertificateSettings>,
    /// Keep the game solver's active-set steps
    /// ([`GameSolverSettings::full_start_active_set_steps`](super::GameSolverSettings::full_start_active_set_steps),
    /// which also carries those from primal and cold starts) in the
    /// continuation passes. Default `false`: a continuation should
    /// stay on its branch, and an active-set step can jump to another
    /// equilibrium (on the racing curve sweep, one point of the car 1
    /// inside branch came out on the car 2 inside branch with it). The MCP
    /// solver's own `SolverSettings::active_set_steps`, if set, applies
    /// regardless.
    pub active_set_steps: bool,
}

impl Default for SweepSettings {
    fn default() -> Self {
        Self {
            both_directions: true,
            cold_starts: false,
            certificate: Some(CertificateSettings::default()),
            active_set_steps: false,
        }
    }
}

/// Which pass of a sweep a point belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepPass {
    /// First to last weights.
    Forward,
    /// Last to first weights.
    Backward,
    /// Every point from the cold start.
    Cold,
}

/// One solve of a sweep.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SweepPoint {
    /// Index into the list of weights.
    pub index: usize,
    /// The pass it belongs to.
    pub pass: SweepPass,
    /// The weight index of the solution this solve was warm-started from
    /// (`None`: the sweep's start, or the cold start).
    pub warm_start_from: Option<usize>,
    /// The solution (its `weights` are the point's weights).
    pub solution: GameSolution,
    /// The certificate, if requested and the solve converged.
    pub certificate: Option<Certificate>,
}

impl SweepPoint {
    /// Whether the solve converged.
    pub fn is_solved(&self) -> bool {
        self.solution.is_solved()
    }

    /// Whether the solve converged and the point was certified.
    pub fn is_certified(&self) -> bool {
        self.is_solved() && self.certificate.as_ref().is_some_and(|c| c.certified)
    }
}

/// Every solve of a sweep, in the order they ran.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Sweep {
    /// The points: the forward pass, then the backward pass, then the cold starts.
    pub points: Vec<SweepPoint>,
}

impl Sweep {
    /// The points of one pass, in the order they ran.
    pub fn pass(&self, pass: SweepPass) -> impl Iterator<Item = &SweepPoint> + '_ {
        self.points.iter().filter(move |p| p.pass == pass)
    }

    /// Every solve of the weights with index `index`.
    pub fn at(&self, index: usize) -> impl Iterator<Item = &SweepPoint> + '_ {
        self.points.iter().filter(move |p| p.index == index)
    }
}

/// Solves `solver`'s game for each weights in `weights`, forward from `start`
/// and warm-starting each solve from the last converged solution of the
/// same pass; then (by default) backward; then (optionally) cold.
///
/// # Errors
/// The first [`GameError`] of a solve or certificate (weights that do not fit
/// the game, a bad start); solves that do not converge are recorded, not errors.
pub fn sweep<G: Game>(
    solver: &mut GameSolver<G>,
    weights: &[SharedWeights],
    start: Start<'_>,
    settings: &SweepSettings,
) -> Result<Sweep, GameError> {
    let mut point = |_: &mut GameSolver<G>, i: usize| Ok(weights[i].clone());
    sweep_points(solver, weights.len(), &mut point, start, settings)
}

/// Continuation in any runtime parameter: for each of `values` in turn,
/// `set(game, value)` changes the game (a parameter update of the compiled
/// game: an initial state, a limit, a penalty weight), and the game is
/// solved with `weights`, warm-started from the last converged point as in
/// [`sweep`] (whose settings apply; point `i` of the result is `values[i]`).
///
/// ```
/// use gne_core::game::*;
/// gne_macros::game! {
///     struct ThreeCars {
///         params { x0: [f64; 3] }
///         player car1 { var x; var v; minimize -x + car2.x + v * v / 2.0; subject_to { x == x0[0] + v; } }
///         player car2 { var x; var v; minimize -x + car1.x + v * v / 2.0; subject_to { x == x0[1] + v; } }
///         player car3 { var x; var v; minimize -car1.x + car2.x + v * v / 2.0; subject_to { x == x0[2] + v; } }
///         shared { car2.x <= car3.x; }
///     }
/// }
/// # fn main() -> Result<(), GameError> {
/// // Car 3 starting further ahead: the lane constraint binds less.
/// let mut solver = GameSolver::new(ThreeCars { x0: [0.0, 0.5, 0.75] });
/// let weights = SharedWeights::normalized(solver.structure()?);
/// let starts = [0.75, 0.9, 1.05];
/// let sweep = continuation(&mut solver, &starts, &weights, |g, &x3| g.x0[2] = x3,
///     Start::Cold, &SweepSettings::default())?;
/// for p in sweep.pass(SweepPass::Forward) {
///     // sigma = (x2(0) + 1 - x3(0)) / (1 + alpha), alpha = 1.
///     let sigma = (0.5 + 1.0 - starts[p.index]) / 2.0;
///     assert!((p.solution.sigma[0] - sigma).abs() < 1e-8 && p.is_certified());
/// }
/// # Ok(()) }
/// ```
///
/// # Errors
/// As [`sweep`], and errors of the parameter updates (a value that makes
/// the game invalid or changes its shape).
pub fn continuation<G: Game, V>(
    solver: &mut GameSolver<G>,
    values: &[V],
    weights: &SharedWeights,
    mut set: impl FnMut(&mut G, &V),
    start: Start<'_>,
    settings: &SweepSettings,
) -> Result<Sweep, GameError> {
    let mut point = |s: &mut GameSolver<G>, i: usize| {
        s.update_params(|g| set(g, &values[i]))?;
        Ok(weights.clone())
    };
    sweep_points(solver, values.len(), &mut point, start, settings)
}

/// Prepares point `i` of a sweep on the solver and returns its weights.
type PointSetup<'p, G> =
    dyn FnMut(&mut GameSolver<G>, usize) -> Result<SharedWeights, GameError> + 'p;

fn sweep_points<G: Game>(
    solver: &mut GameSolver<G>,
    count: usize,
    point: &mut PointSetup<'_, G>,
    start: Start<'_>,
    settings: &SweepSettings,
) -> Result<Sweep, GameError> {
    let own = solver.settings().full_start_active_set_steps;
    if !settings.active_set_steps {
        solver.settings_mut().full_start_active_set_steps = None;
    }
    let result = sweep_passes(solver, count, point, start, settings);
    solver.settings_mut().full_start_active_set_steps = own;
    result
}

fn sweep_passes<G: Game>(
    solver: &mut GameSolver<G>,
    count: usize,
    point: &mut PointSetup<'_, G>,
    start: Start<'_>,
    settings: &SweepSettings,
) -> Result<Sweep, GameError> {
    let mut points = Vec::new();
    let order: Vec<usize> = (0..count).collect();
    let forward_last = run_pass(
        solver,
        point,
        &order,
        SweepPass::Forward,
        start,
        None,
        settings,
        &mut points,
    )?;
    if settings.both_directions && count > 0 {
        let reverse: Vec<usize> = order.iter().rev().copied().collect();
        run_pass(
            solver,
            point,
            &reverse,
            SweepPass::Backward,
            start,
            forward_last,
            settings,
            &mut points,
        )?;
    }
    if settings.cold_starts {
        for i in 0..count {
            let w = point(solver, i)?;
            let solution = solver.solve(&w, Start::Cold)?;
            let certificate = certify(solver, &solution, settings)?;
            points.push(SweepPoint {
                index: i,
                pass: SweepPass::Cold,
                warm_start_from: None,
                solution,
                certificate,
            });
        }
    }
    Ok(Sweep { points })
}

/// Runs one pass; `seed` is `(weight index, point index)` of a converged
/// solution to start from. Returns the last converged point of the pass.
#[allow(clippy::too_many_arguments)]
fn run_pass<G: Game>(
    solver: &mut GameSolver<G>,
    point: &mut PointSetup<'_, G>,
    order: &[usize],
    pass: SweepPass,
    start: Start<'_>,
    seed: Option<(usize, usize)>,
    settings: &SweepSettings,
    points: &mut Vec<SweepPoint>,
) -> Result<Option<(usize, usize)>, GameError> {
    let mut previous = seed;
    for &i in order {
        let weights = point(solver, i)?;
        let solution = match previous {
            Some((_, k)) => {
                let z = points[k].solution.z().to_vec();
                solver.solve(&weights, Start::Full(&z))?
            }
            None => solver.solve(&weights, start)?,
        };
        let certificate = certify(solver, &solution, settings)?;
        let solved = solution.is_solved();
        points.push(SweepPoint {
            index: i,
            pass,
            warm_start_from: previous.map(|(w, _)| w),
            solution,
            certificate,
        });
        if solved {
            previous = Some((i, points.len() - 1));
        }
    }
    Ok(previous)
}

fn certify<G: Game>(
    solver: &mut GameSolver<G>,
    solution: &GameSolution,
    settings: &SweepSettings,
) -> Result<Option<Certificate>, GameError> {
    match &settings.certificate {
        Some(cs) if solution.is_solved() => Ok(Some(solver.certify(solution, cs, &[])?)),
        _ => Ok(None),
    }
}

/// One distinct point found by [`multi_start`].
#[derive(Debug, Clone, serde::Serialize)]
pub struct FoundPoint {
    /// The first solve that reached it.
    pub solution: GameSolution,
    /// Indices of every start that reached it.
    pub starts: Vec<usize>,
    /// Its certificate, if asked for.
    pub certificate: Option<Certificate>,
}

/// Solves `solver`'s game with `weights` from each of `starts` and keeps
/// the distinct converged points (primal points within
/// `1e-6 (1 + |x|)` of each other are one), in order of discovery, each
/// with the starts that reached it and, with `certificate` settings, its
/// certificate: a non-convex game's several equilibria, and the stationary
/// points that are none (docs/starts.md).
///
/// # Errors
/// The first [`GameError`] of a solve or certificate (a start of the wrong
/// length); solves that do not converge are left out, not errors.
pub fn multi_start<G: Game>(
    solver: &mut GameSolver<G>,
    weights: &SharedWeights,
    starts: &[Start<'_>],
    certificate: Option<&CertificateSettings>,
) -> Result<Vec<FoundPoint>, GameError> {
    let mut found: Vec<FoundPoint> = Vec::new();
    for (k, start) in starts.iter().enumerate() {
        let solution = solver.solve(weights, *start)?;
        if !solution.is_solved() {
            continue;
        }
        if let Some(known) = found
            .iter_mut()
            .find(|f| same_point(&f.solution.x, &solution.x))
        {
            known.starts.push(k);
            continue;
        }
        let certificate = match certificate {
            Some(cs) => Some(solver.certify(&solution, cs, &[])?),
            None => None,
        };
        found.push(FoundPoint {
            solution,
            starts: vec![k],
            certificate,
        });
    }
    Ok(found)
}

/// Whether two primal points are the same point to solver accuracy: equal
/// lengths and every entry within `1e-6 (1 + |a_i|)` (how [`multi_start`]
/// tells distinct equilibria apart).
///
/// ```
/// use gne_core::game::same_point;
/// assert!(same_point(&[1.0, 2.0], &[1.0 + 1e-8, 2.0]));
/// assert!(!same_point(&[1.0, 2.0], &[1.0, 2.1]));
/// ```
pub fn same_point(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= 1e-6 * (1.0 + x.abs()))
}
