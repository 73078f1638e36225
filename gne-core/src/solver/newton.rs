//! The semismooth Newton iteration with line search, regularisation and the
//! gradient fallback.

use std::collections::VecDeque;
use std::ops::ControlFlow;
use std::time::Instant;

use super::fischer::{self, Bounds, DegenerateScratch, NcpFunction};
use super::interior::{InteriorCounts, InteriorRun, InteriorWork};
use super::linear::{Factorization, NewtonMatrix, PivotSlot};
use super::{
    Attempt, IterationRecord, Method, Restart, RestartPoint, SolveReport, SolveStatus, SolverError,
    SolverSettings, StepKind,
};
use crate::float::all_finite;
use crate::mcp::{JacobianPattern, Mcp, natural_residual, validate_bounds};
use crate::reserved::Reserved;

/// A semismooth Newton solver for MCPs with one fixed Jacobian pattern.
///
/// Building it runs the sparse LU symbolic analysis of `H = D_a + D_b J`
/// (pattern of `J` plus the diagonal) once and preallocates every vector, so
/// that [`Solver::solve`] does not allocate inside its iterations. Reuse one
/// solver for every problem with the same pattern (warm starts, parameter
/// sweeps, receding-horizon loops).
///
/// ```
/// use gne_core::mcp::{ClosureMcp, JacobianPattern};
/// use gne_core::solver::{Solver, SolverSettings};
/// // LCP: F(z) = M z + q on z >= 0, M = [[2, 1], [1, 2]], q = [-1, 1].
/// // Solution: z = (0.5, 0), F = (0, 1.5).
/// let mut problem = ClosureMcp::new(
///     vec![0.0, 0.0],
///     vec![f64::INFINITY; 2],
///     JacobianPattern::dense(2),
///     |z: &[f64], f: &mut [f64]| {
///         f[0] = 2.0 * z[0] + z[1] - 1.0;
///         f[1] = z[0] + 2.0 * z[1] + 1.0;
///     },
///     |_z: &[f64], jac: &mut [f64]| jac.copy_from_slice(&[2.0, 1.0, 1.0, 2.0]),
/// )
/// .unwrap();
/// let mut solver = Solver::new(&JacobianPattern::dense(2), SolverSettings::default()).unwrap();
/// let report = solver.solve(&mut problem, &[1.0, 1.0]).unwrap();
/// assert!(report.is_solved());
/// assert!((report.z[0] - 0.5).abs() < 1e-8 && report.z[1].abs() < 1e-8);
/// ```
#[derive(Debug, Clone)]
pub struct Solver {
    settings: SolverSettings,
    pattern: JacobianPattern,
    matrix: NewtonMatrix,
    work: Workspace,
    /// The interior-point method's vectors, from its first use.
    interior: Option<InteriorWork>,
}

/// Every vector an iteration needs, allocated once.
#[derive(Debug, Clone)]
struct Workspace {
    bounds: Bounds,
    z: Vec<f64>,
    f: Vec<f64>,
    jac: Vec<f64>,
    phi: Vec<f64>,
    alpha: Vec<f64>,
    beta: Vec<f64>,
    gradient: Vec<f64>,
    direction: Vec<f64>,
    /// The Newton direction while the gradient direction is tried.
    newton_direction: Vec<f64>,
    z_trial: Vec<f64>,
    f_trial: Vec<f64>,
    phi_trial: Vec<f64>,
    kinks: DegenerateScratch,
    merit_history: Reserved<f64>,
    /// The iterate with the smallest natural residual of the solve so far
    /// (over all attempts), with `F`, the residual and the merit there.
    best_z: Vec<f64>,
    best_f: Vec<f64>,
    best_residual: f64,
    best_merit: f64,
    /// The start of a restart from the best point.
    restart_z: Vec<f64>,
    /// Row norms of the Jacobian (the stale-scaling test).
    norms: Vec<f64>,
    /// The smallest natural residual of the attempt after each of its last
    /// `progress_iterations + 1` iterations (the progress watchdog).
    best_so_far: VecDeque<f64>,
    /// Active set (-1 lower, 1 upper, 0 off) of the factors of the last
    /// active-set step, and the one predicted at the current point.
    active_set: Vec<i8>,
    predicted_set: Vec<i8>,
}

impl Workspace {
    fn new(n: usize, nnz: usize) -> Self {
        Self {
            bounds: Bounds::with_dim(n),
            z: vec![0.0; n],
            f: vec![0.0; n],
            jac: vec![0.0; nnz],
            phi: vec![0.0; n],
            alpha: vec![0.0; n],
            beta: vec![0.0; n],
            gradient: vec![0.0; n],
            direction: vec![0.0; n],
            newton_direction: vec![0.0; n],
            z_trial: vec![0.0; n],
            f_trial: vec![0.0; n],
            phi_trial: vec![0.0; n],
            kinks: DegenerateScratch::with_dim(n),
            merit_history: Reserved::default(),
            best_z: vec![0.0; n],
            best_f: vec![0.0; n],
            best_residual: f64::INFINITY,
            best_merit: f64::INFINITY,
            restart_z: vec![0.0; n],
            norms: vec![0.0; n],
            best_so_far: VecDeque::new(),
            active_set: vec![0; n],
            predicted_set: vec![0; n],
        }
    }

    /// Keeps the current iterate as the best one if its natural residual is
    /// smaller (a NaN residual never is).
    fn note_if_best(&mut self, residual: f64, merit: f64) {
        if residual < self.best_residual {
            self.best_z.copy_from_slice(&self.z);
            self.best_f.copy_from_slice(&self.f);
            self.best_residual = residual;
            self.best_merit = merit;
        }
    }
}

/// Counters of one solve.
#[derive(Debug, Default)]
struct Counts {
    iterations: usize,
    residuals: usize,
    jacobians: usize,
    factorizations: usize,
    pivoted: usize,
    rescalings: usize,
}

/// The result of one line search.
enum LineSearch {
    /// Accepted step length, trials used, and whether the Jacobian was
    /// evaluated at the accepted point.
    Accepted {
        step: f64,
        trials: usize,
        merit: f64,
        jacobian_done: bool,
    },
    /// No acceptable step; `all_non_finite` if every trial point gave NaN/inf.
    Failed { all_non_finite: bool },
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm2(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

impl Solver {
    /// Builds a solver for problems with this Jacobian pattern.
    ///
    /// # Errors
    /// [`SolverError::InvalidSettings`] for out-of-range settings,
    /// [`SolverError::SymbolicAnalysis`] if faer's symbolic LU fails.
    pub fn new(pattern: &JacobianPattern, settings: SolverSettings) -> Result<Self, SolverError> {
        Self::build(pattern, None, settings)
    }

    /// As [`Solver::new`], but with the sparse LU's fill-reducing column order
    /// computed from `hint` instead of `pattern`: a pattern of the same
    /// dimension that groups the variables better, typically a superset.
    /// The game layer passes the pattern its elements would have if each
    /// were dense, because COLAMD then keeps each element's variables
    /// together; on the racing game at N = 10 that gave 24k multiply-adds per
    /// factorization, COLAMD on the exact pattern 33k.
    ///
    /// # Errors
    /// As [`Solver::new`], and [`SolverError::DimensionMismatch`] if `hint`
    /// has another dimension.
    pub fn with_ordering_hint(
        pattern: &JacobianPattern,
        hint: &JacobianPattern,
        settings: SolverSettings,
    ) -> Result<Self, SolverError> {
        if hint.dim() != pattern.dim() {
            return Err(SolverError::DimensionMismatch {
                expected: pattern.dim(),
                found: hint.dim(),
            });
        }
        Self::build(pattern, Some(hint), settings)
    }

    fn build(
        pattern: &JacobianPattern,
        hint: Option<&JacobianPattern>,
        settings: SolverSettings,
    ) -> Result<Self, SolverError> {
        settings.validate()?;
        let matrix = NewtonMatrix::new(pattern, hint)?;
        let mut work = Workspace::new(pattern.dim(), pattern.nnz());
        work.merit_history.reserve(settings.nonmonotone_memory);
        Ok(Self {
            settings,
            pattern: pattern.clone(),
            matrix,
            work,
            interior: None,
        })
    }

    /// The settings used by the next solve.
    pub fn settings(&self) -> &SolverSettings {
        &self.settings
    }

    /// Mutable access to the settings (validated at the start of each solve).
    pub fn settings_mut(&mut self) -> &mut SolverSettings {
        &mut self.settings
    }

    /// The Jacobian pattern this solver was built for.
    pub fn pattern(&self) -> &JacobianPattern {
        &self.pattern
    }

    /// Structural nonzeros of the Newton matrix (the Jacobian's plus any
    /// missing diagonal entries).
    pub fn newton_matrix_nnz(&self) -> usize {
        self.matrix.nnz()
    }

    /// Factorizes the linearization of an MCP at a point, for sensitivity
    /// analysis: row `i` of the matrix is row `i` of the Jacobian `jac`
    /// (pattern order) where `free[i]`, and row `i` of the identity
    /// elsewhere (a component held at its bound). Its solves
    /// ([`Solver::solve_linearization`]) then cost one triangular solve
    /// each; the first also checks the backward error of factors that
    /// reused an earlier pivot sequence (and factorizes with pivoting if it
    /// is too large), which is why no solve happens here. It has its own
    /// pivot sequence, so it never changes a later solve's factorizations.
    ///
    /// # Errors
    /// Wrong lengths ([`SolverError::DimensionMismatch`],
    /// [`SolverError::PatternMismatch`]), or [`SolverError::SingularLinearization`]
    /// if the matrix is singular (or, found by the first solve, singular
    /// once its reused pivots are given up).
    pub fn factor_linearization(&mut self, jac: &[f64], free: &[bool]) -> Result<(), SolverError> {
        let n = self.pattern.dim();
        if free.len() != n {
            return Err(SolverError::DimensionMismatch {
                expected: n,
                found: free.len(),
            });
        }
        if jac.len() != self.pattern.nnz() {
            return Err(SolverError::PatternMismatch {
                expected_nnz: self.pattern.nnz(),
                found_nnz: jac.len(),
            });
        }
        // The Newton iteration's weight vectors, free outside a solve.
        let w = &mut self.work;
        for ((a, b), &f) in w.alpha.iter_mut().zip(&mut w.beta).zip(free) {
            (*a, *b) = if f { (0.0, 1.0) } else { (1.0, 0.0) };
        }
        self.matrix.use_pivot_slot(PivotSlot::Linearization);
        self.matrix.assemble(&w.alpha, &w.beta, jac, 0.0);
        // A reused pivot sequence is checked by the first solve (its
        // backward error), which pivots if it lost accuracy.
        let result = self.matrix.factor();
        self.matrix.use_pivot_slot(PivotSlot::Newton);
        result
            .map(|_| ())
            .map_err(|_| SolverError::SingularLinearization)
    }

    /// Overwrites `rhs` with the solution of `M x = rhs` (or `M' x = rhs`
    /// with `transposed`, an adjoint solve) for the matrix of the last
    /// [`Solver::factor_linearization`].
    ///
    /// # Errors
    /// [`SolverError::DimensionMismatch`] for a wrong length;
    /// [`SolverError::SingularLinearization`] if nothing was factorized or
    /// the solution is not finite.
    pub fn solve_linearization(
        &mut self,
        rhs: &mut [f64],
        transposed: bool,
    ) -> Result<(), SolverError> {
        let n = self.pattern.dim();
        if rhs.len() != n {
            return Err(SolverError::DimensionMismatch {
                expected: n,
                found: rhs.len(),
            });
        }
        self.matrix.use_pivot_slot(PivotSlot::Linearization);
        let result = if transposed {
            self.matrix.solve_transposed_with_last_factors(rhs)
        } else {
            self.matrix.solve_with_last_factors(rhs, false)
        };
        self.matrix.use_pivot_slot(PivotSlot::Newton);
        result.map_err(|_| SolverError::SingularLinearization)
    }

    /// Solves the MCP from the warm start `z0`.
    ///
    /// `z0` is first projected onto the bounds (`z0_i` is replaced by
    /// `min(max(z0_i, l_i), u_i)`); any finite point is a valid start. Later
    /// iterates may leave the box (the Fischer-Burmeister reformulation is
    /// defined everywhere), but a `Solved` iterate is within `tolerance` of it.
    ///
    /// Numerical trouble (non-finite `F`, a stalled line search, limits) is
    /// reported in [`SolveReport::status`], never as a panic.
    ///
    /// # Errors
    /// A wrong-length or non-finite `z0`, a problem whose dimension or
    /// pattern differs from the solver's, malformed bounds, or invalid settings.
    pub fn solve<P: Mcp + ?Sized>(
        &mut self,
        problem: &mut P,
        z0: &[f64],
    ) -> Result<SolveReport, SolverError> {
        self.solve_with_progress(problem, z0, &mut |_| ControlFlow::Continue(()))
    }

    /// As [`Solver::solve`], calling `progress` after every iteration with
    /// its record (numbered across restarts, as in [`SolveReport::log`]);
    /// returning `ControlFlow::Break(())` stops the solve with status
    /// [`SolveStatus::Interrupted`], reporting the best point so far.
    ///
    /// ```
    /// use std::ops::ControlFlow;
    /// use gne_core::mcp::{ClosureMcp, JacobianPattern};
    /// use gne_core::solver::{SolveStatus, Solver, SolverSettings};
    /// // F(z) = atan(z) - 1 (free): a few damped Newton steps from z = 10.
    /// let mut p = ClosureMcp::new(
    ///     vec![f64::NEG_INFINITY],
    ///     vec![f64::INFINITY],
    ///     JacobianPattern::dense(1),
    ///     |z: &[f64], f: &mut [f64]| f[0] = z[0].atan() - 1.0,
    ///     |z: &[f64], j: &mut [f64]| j[0] = 1.0 / (1.0 + z[0] * z[0]),
    /// )
    /// .unwrap();
    /// let mut solver = Solver::new(&JacobianPattern::dense(1), SolverSettings::default()).unwrap();
    /// let mut seen = Vec::new();
    /// let report = solver
    ///     .solve_with_progress(&mut p, &[10.0], &mut |r| {
    ///         seen.push(r.residual);
    ///         if seen.len() == 2 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    ///     })
    ///     .unwrap();
    /// assert_eq!(report.status, SolveStatus::Interrupted);
    /// assert_eq!((report.iterations, seen.len()), (2, 2));
    /// ```
    ///
    /// # Errors
    /// As [`Solver::solve`].
    pub fn solve_with_progress<P: Mcp + ?Sized>(
        &mut self,
        problem: &mut P,
        z0: &[f64],
        progress: &mut dyn FnMut(&IterationRecord) -> ControlFlow<()>,
    ) -> Result<SolveReport, SolverError> {
        let start = Instant::now();
        self.check_problem(problem, z0)?;
        let base = self.settings.clone();
        let mut counts = Counts::default();
        let mut log = Vec::new();
        if base.record_log {
            log.reserve(base.max_iterations.min(1000) + 1);
        }
        self.work.best_residual = f64::INFINITY;
        let mut attempts = Vec::with_capacity(1 + base.restarts.len());
        let mut restarts = base.restarts.iter();
        let mut restart = None;
        let mut settings = base.clone();
        let mut given_non_finite = false;
        let (status, residual, merit) = loop {
            let before = counts.iterations;
            let point = match restart.map(Restart::start) {
                Some(RestartPoint::Best) if self.work.best_residual.is_finite() => {
                    RestartPoint::Best
                }
                Some(RestartPoint::Origin) => RestartPoint::Origin,
                _ => RestartPoint::Given,
            };
            let outcome = if point == RestartPoint::Given {
                self.attempt(
                    problem,
                    z0,
                    &settings,
                    start,
                    &mut counts,
                    &mut log,
                    progress,
                )
            } else {
                // The attempt may improve `best_z`: start from a copy (the
                // attempt projects the origin onto the bounds).
                let mut from = std::mem::take(&mut self.work.restart_z);
                if point == RestartPoint::Best {
                    from.copy_from_slice(&self.work.best_z);
                } else {
                    from.fill(0.0);
                }
                let outcome = self.attempt(
                    problem,
                    &from,
                    &settings,
                    start,
                    &mut counts,
                    &mut log,
                    progress,
                );
                self.work.restart_z = from;
                outcome
            };
            attempts.push(Attempt {
                restart,
                status: outcome.0,
                iterations: counts.iterations - before,
                residual: outcome.1,
            });
            let retry = matches!(
                outcome.0,
                SolveStatus::IterationLimit
                    | SolveStatus::Stalled
                    | SolveStatus::LineSearchFailed
                    | SolveStatus::NonFiniteEvaluation
            );
            // A start where F is not finite fails every attempt from it.
            given_non_finite |= point == RestartPoint::Given
                && outcome.0 == SolveStatus::NonFiniteEvaluation
                && counts.iterations == before;
            let next = restarts
                .by_ref()
                .find(|r| !(given_non_finite && r.start() == RestartPoint::Given));
            match next {
                Some(&next) if retry => {
                    restart = Some(next);
                    settings = next.apply(&base);
                }
                _ => break outcome,
            }
        };
        let w = &mut self.work;
        // A failed solve reports the best point it found, not the last.
        let best = status != SolveStatus::Solved && w.best_residual < residual;
        let (z, f, residual, merit) = if best {
            (
                w.best_z.clone(),
                w.best_f.clone(),
                w.best_residual,
                w.best_merit,
            )
        } else {
            (w.z.clone(), w.f.clone(), residual, merit)
        };
        Ok(SolveReport {
            status,
            z,
            f,
            residual,
            merit,
            iterations: counts.iterations,
            residual_evaluations: counts.residuals,
            jacobian_evaluations: counts.jacobians,
            factorizations: counts.factorizations,
            pivoted_factorizations: counts.pivoted,
            rescalings: counts.rescalings,
            elapsed: start.elapsed(),
            log,
            attempts,
        })
    }

    /// One attempt from `z0` with `settings`, leaving its last iterate in
    /// the workspace and the best one (smallest natural residual) in
    /// `best_*`: status, natural residual and merit at the last iterate.
    #[allow(clippy::too_many_arguments)]
    fn attempt<P: Mcp + ?Sized>(
        &mut self,
        problem: &mut P,
        z0: &[f64],
        settings: &SolverSettings,
        start: Instant,
        counts: &mut Counts,
        log: &mut Vec<IterationRecord>,
        progress: &mut dyn FnMut(&IterationRecord) -> ControlFlow<()>,
    ) -> (SolveStatus, f64, f64) {
        if settings.method == Method::InteriorPoint {
            return self.interior_attempt(problem, z0, settings, start, counts, log, progress);
        }
        let ncp = NcpFunction {
            lambda: settings.reformulation.lambda(),
        };
        let n = self.pattern.dim();
        let w = &mut self.work;
        w.bounds.set(problem.lower(), problem.upper());
        w.z.copy_from_slice(z0);
        w.bounds.project(&mut w.z);
        w.merit_history.clear();
        w.merit_history.reserve(settings.nonmonotone_memory);
        let first_iteration = counts.iterations;

        problem.residual_and_jacobian(&w.z, &mut w.f, &mut w.jac);
        counts.residuals += 1;
        counts.jacobians += 1;
        if let Some(floor) = settings.row_scaling_floor {
            w.bounds
                .scale_rows_by_jacobian(&self.pattern, &w.jac, floor);
        }
        let mut merit = fischer::evaluate_phi(ncp, &w.bounds, &w.z, &w.f, &mut w.phi);
        let mut residual = natural_residual(&w.bounds.lower, &w.bounds.upper, &w.z, &w.f);
        let mut jacobian_ok = all_finite(&w.jac);
        if settings.record_log {
            log.push(IterationRecord {
                iteration: counts.iterations,
                merit,
                residual,
                step_length: 0.0,
                regularization: 0.0,
                step: StepKind::Start,
                line_search_trials: 0,
            });
        }

        let mut mu = 0.0f64;
        let mut last_step_full_newton = false;
        let mut last_step_active_set = false;
        // Once a trial is rejected its active-set guess is wrong and the
        // attempt goes on without it: retrying after each later full step
        // cost the L-track warm solve 3 wasted factorizations, and the study
        // a failure and about 10% of its median (docs/solver.md). Only a
        // thousandfold decrease earns one retry.
        let mut active_rejected = false;
        // The merit when a trial was rejected, and whether the one retry
        // (`active_set_retry_after`) has been spent.
        let mut rejected_merit = f64::INFINITY;
        let mut retried = false;
        // Iterations since the Jacobian in `w.jac` was evaluated (at `w.z`
        // when 0). Only `jacobian_reuse_ratio` makes it positive.
        let mut jacobian_age = 0usize;
        let mut stall = StallWatch::new(merit);
        // In the scaling of the attempt's start (a rescaling changes the
        // merit's scale, not the progress made).
        let mut start_merit = merit;
        w.best_so_far.clear();
        w.best_so_far.reserve(settings.progress_iterations + 1);
        w.best_so_far.push_back(residual);
        let status = loop {
            // The natural residual decides, even if the merit overflowed or
            // the Jacobian (no longer needed) is not finite.
            if residual <= settings.tolerance {
                break SolveStatus::Solved;
            }
            if !merit.is_finite() || !jacobian_ok {
                break SolveStatus::NonFiniteEvaluation;
            }
            if counts.iterations - first_iteration >= settings.max_iterations {
                break SolveStatus::IterationLimit;
            }
            if settings
                .time_limit
                .is_some_and(|limit| start.elapsed() >= limit)
            {
                break SolveStatus::TimeLimit;
            }
            // After a step that was not a full Newton step (a scaling matters
            // when the globalisation struggles) and every 4th iteration: the
            // test is a pass over the Jacobian, 3% of a racing solve if done
            // at every step.
            let steps = counts.iterations - first_iteration;
            if jacobian_age == 0
                && steps > 0
                && (!last_step_full_newton || steps.is_multiple_of(4))
                && let (Some(floor), Some(ratio)) =
                    (settings.row_scaling_floor, settings.rescale_ratio)
                && w.bounds
                    .scaling_is_stale(&self.pattern, &w.jac, floor, ratio, &mut w.norms)
            {
                w.bounds
                    .scale_rows_by_jacobian(&self.pattern, &w.jac, floor);
                let unscaled = merit;
                merit = fischer::evaluate_phi(ncp, &w.bounds, &w.z, &w.f, &mut w.phi);
                w.merit_history.clear();
                // The run of short steps goes on: a rescaling is no progress.
                stall.rescale(unscaled, merit);
                if unscaled > 0.0 && unscaled.is_finite() && merit.is_finite() {
                    start_merit *= merit / unscaled;
                }
                counts.rescalings += 1;
            }
            push_merit(&mut w.merit_history, merit, settings.nonmonotone_memory);
            let reference = w.merit_history.iter().copied().fold(merit, f64::max);

            // A chord step: the Jacobian is reused, and so are the weights
            // and the factors of the last Newton matrix; only F is new.
            let chord = jacobian_age > 0 && settings.chord_steps && !last_step_active_set;

            // The active-set step is tried where it is likely to be taken:
            // at the start (a warm start may already know the active set)
            // and after a full step (the iterate is in Newton's region),
            // with the Jacobian of this point. It must cut the merit by
            // `ratio` outright: against the non-monotone reference it led
            // the cold racing solves astray.
            // Far below the merit of the rejection the iterate is in
            // Newton's region, where the guess is likely right: one more
            // trial (the L-track warm solve: 9 -> 8 iterations).
            if active_rejected
                && !retried
                && last_step_full_newton
                && settings
                    .active_set_retry_after
                    .is_some_and(|r| merit <= r * rejected_merit)
            {
                active_rejected = false;
                retried = true;
            }
            let try_active_set = jacobian_age == 0
                && (last_step_full_newton || counts.iterations == first_iteration)
                && !active_rejected
                && merit <= settings.active_set_after_decrease * start_merit;
            // After an active-set step whose Jacobian is kept, the same
            // active set at the new point means the same matrix: its factors
            // give the next step for one solve (a chord step on the natural
            // map), where a Fischer-Burmeister step would factorize.
            let chord_active_set = jacobian_age > 0 && last_step_active_set && !active_rejected;
            let active = match settings.active_set_steps {
                Some(ratio) if try_active_set || chord_active_set => {
                    let trial = if chord_active_set {
                        active_set_chord_trial(problem, &mut self.matrix, ncp, settings, w, counts)
                    } else {
                        active_set_trial(problem, &mut self.matrix, ncp, settings, w, counts)
                    }
                    .filter(|&m| m <= ratio * merit);
                    active_rejected = trial.is_none();
                    if active_rejected {
                        rejected_merit = merit;
                    }
                    trial.map(|m| LineSearch::Accepted {
                        step: 1.0,
                        trials: 1,
                        merit: m,
                        jacobian_done: false,
                    })
                }
                _ => None,
            };
            let mut used_mu = 0.0;
            let mut step_kind = StepKind::ActiveSet;
            let mut outcome;
            if let Some(accepted) = active {
                outcome = accepted;
            } else {
                self.matrix.use_pivot_slot(PivotSlot::Newton);
                // The Fischer-Burmeister step: its weights (also read by a
                // later chord step) and the merit's gradient.
                if !chord {
                    fischer::row_scalings(
                        ncp,
                        &w.bounds,
                        &w.z,
                        &w.f,
                        &self.pattern,
                        &w.jac,
                        &mut w.alpha,
                        &mut w.beta,
                        &mut w.kinks,
                    );
                }
                fischer::merit_gradient(
                    &self.pattern,
                    &w.jac,
                    &w.alpha,
                    &w.beta,
                    &w.phi,
                    &mut w.gradient,
                );
                // Newton direction, regularised when singular or not a descent direction.
                used_mu = mu;
                step_kind = StepKind::Gradient;
                if chord {
                    for (d, &p) in w.direction.iter_mut().zip(&w.phi) {
                        *d = -p;
                    }
                    // With the same matrix in the gradient, the slope is -|Phi|^2:
                    // a descent direction whenever the solve is finite.
                    if self
                        .matrix
                        .solve_with_last_factors(&mut w.direction, settings.supernodal_lu)
                        .is_ok()
                        && dot(&w.gradient, &w.direction) < 0.0
                    {
                        step_kind = StepKind::Newton;
                    }
                }
                if !chord {
                    loop {
                        self.matrix.assemble(&w.alpha, &w.beta, &w.jac, used_mu);
                        for (d, &p) in w.direction.iter_mut().zip(&w.phi) {
                            *d = -p;
                        }
                        counts.factorizations += 1;
                        let solved = self
                            .matrix
                            .factor_and_solve(&mut w.direction, settings.supernodal_lu);
                        if solved == Ok(Factorization::Pivoted) {
                            counts.pivoted += 1;
                        }
                        if solved.is_ok() {
                            let slope = dot(&w.gradient, &w.direction);
                            let size = norm2(&w.direction);
                            let absolute =
                                slope <= -settings.descent_rho * size.powf(settings.descent_power);
                            let angle = settings.descent_angle > 0.0
                                && slope <= -settings.descent_angle * norm2(&w.gradient) * size;
                            if absolute || angle {
                                step_kind = StepKind::Newton;
                                break;
                            }
                        }
                        used_mu = if used_mu == 0.0 {
                            settings.regularization_initial
                        } else {
                            used_mu * settings.regularization_increase
                        };
                        if used_mu > settings.regularization_max {
                            break;
                        }
                    }
                }
                if step_kind == StepKind::Gradient {
                    used_mu = 0.0;
                    for (d, &g) in w.direction.iter_mut().zip(&w.gradient) {
                        *d = -g;
                    }
                }
                // Keep a successful regularisation for the next iteration, smaller.
                mu = if step_kind == StepKind::Newton && used_mu > 0.0 {
                    let next = used_mu * settings.regularization_decrease;
                    if next < settings.regularization_initial {
                        0.0
                    } else {
                        next
                    }
                } else {
                    0.0
                };

                if jacobian_age > 0 && step_kind != StepKind::Newton {
                    // The stale Jacobian gave no Newton step: evaluate it here
                    // and redo the iteration.
                    refresh_jacobian(problem, ncp, w, counts, &mut merit);
                    jacobian_ok = all_finite(&w.jac);
                    jacobian_age = 0;
                    w.merit_history.pop();
                    continue;
                }
                // With reuse on, the Jacobian is evaluated after a step only if
                // the step turns out not to qualify for reuse.
                let try_jacobian_first = last_step_full_newton
                    && step_kind == StepKind::Newton
                    && settings.jacobian_reuse_ratio.is_none();
                let first_min_step = if step_kind == StepKind::Newton {
                    settings.newton_min_step_length
                } else {
                    settings.min_step_length
                };
                outcome = line_search(
                    problem,
                    ncp,
                    settings,
                    w,
                    (reference, merit),
                    first_min_step,
                    try_jacobian_first,
                    counts,
                );
                // A stale Jacobian must earn its keep: a full step that at least
                // halves the merit (the non-monotone Armijo test alone would let
                // it increase).
                let reuse_failed = jacobian_age > 0
                    && match outcome {
                        LineSearch::Accepted { step, merit: m, .. } => {
                            step < 1.0 || m.is_nan() || m > 0.5 * merit
                        }
                        LineSearch::Failed { .. } => true,
                    };
                if reuse_failed {
                    refresh_jacobian(problem, ncp, w, counts, &mut merit);
                    jacobian_ok = all_finite(&w.jac);
                    jacobian_age = 0;
                    w.merit_history.pop();
                    continue;
                }
                if matches!(outcome, LineSearch::Failed { .. }) && step_kind == StepKind::Newton {
                    // A Newton step that only works when very short is a poor
                    // direction (often near a kink of the merit): try the gradient.
                    std::mem::swap(&mut w.direction, &mut w.newton_direction);
                    for (d, &g) in w.direction.iter_mut().zip(&w.gradient) {
                        *d = -g;
                    }
                    outcome = line_search(
                        problem,
                        ncp,
                        settings,
                        w,
                        (reference, merit),
                        settings.min_step_length,
                        false,
                        counts,
                    );
                    if matches!(outcome, LineSearch::Failed { .. })
                        && settings.min_step_length < settings.newton_min_step_length
                    {
                        // Last resort: the Newton direction down to the smallest step.
                        std::mem::swap(&mut w.direction, &mut w.newton_direction);
                        outcome = line_search(
                            problem,
                            ncp,
                            settings,
                            w,
                            (reference, merit),
                            settings.min_step_length,
                            false,
                            counts,
                        );
                    } else {
                        step_kind = StepKind::Gradient;
                        used_mu = 0.0;
                    }
                }
            }
            let previous_merit = merit;
            let (step, trials, jacobian_done) = match outcome {
                LineSearch::Accepted {
                    step,
                    trials,
                    merit: m,
                    jacobian_done,
                } => {
                    merit = m;
                    (step, trials, jacobian_done)
                }
                LineSearch::Failed {
                    all_non_finite: true,
                } => break SolveStatus::NonFiniteEvaluation,
                LineSearch::Failed {
                    all_non_finite: false,
                } => break SolveStatus::LineSearchFailed,
            };
            std::mem::swap(&mut w.z, &mut w.z_trial);
            std::mem::swap(&mut w.f, &mut w.f_trial);
            std::mem::swap(&mut w.phi, &mut w.phi_trial);
            let reuse = !jacobian_done
                && matches!(step_kind, StepKind::Newton | StepKind::ActiveSet)
                && step == 1.0
                && jacobian_age < settings.max_jacobian_reuse
                && settings
                    .jacobian_reuse_ratio
                    .is_some_and(|r| merit <= r * previous_merit);
            // A point that meets the tolerance ends the solve: its Jacobian
            // would never be used. (Tested after full steps only: a damped
            // step rarely lands there, and the test is a pass over `z`.)
            let converged = !jacobian_done
                && !reuse
                && step == 1.0
                && natural_residual(&w.bounds.lower, &w.bounds.upper, &w.z, &w.f)
                    <= settings.tolerance;
            if jacobian_done {
                jacobian_age = 0;
            } else if reuse || converged {
                jacobian_age += 1;
            } else {
                refresh_jacobian(problem, ncp, w, counts, &mut merit);
                jacobian_age = 0;
            }
            residual = natural_residual(&w.bounds.lower, &w.bounds.upper, &w.z, &w.f);
            if jacobian_age == 0 {
                // A reused Jacobian was judged when it was evaluated.
                jacobian_ok = all_finite(&w.jac);
            }
            counts.iterations += 1;
            last_step_full_newton =
                matches!(step_kind, StepKind::Newton | StepKind::ActiveSet) && step == 1.0;
            // Its factors and weights are not those of a Fischer-Burmeister
            // matrix, which a chord step would reuse.
            last_step_active_set = step_kind == StepKind::ActiveSet;
            w.note_if_best(residual, merit);
            let stalled = residual > settings.tolerance
                && (stall.stalled(step, merit, settings)
                    || no_progress(&mut w.best_so_far, residual, settings));
            let record = IterationRecord {
                iteration: counts.iterations,
                merit,
                residual,
                step_length: step,
                regularization: used_mu,
                step: step_kind,
                line_search_trials: trials,
            };
            let interrupted = progress(&record).is_break();
            if settings.record_log {
                log.push(record);
            }
            if interrupted && residual > settings.tolerance {
                break SolveStatus::Interrupted;
            }
            if stalled {
                break SolveStatus::Stalled;
            }
        };
        debug_assert_eq!(w.z.len(), n);
        w.note_if_best(residual, merit);
        (status, residual, merit)
    }

    /// One attempt of the interior-point method
    /// ([`Method::InteriorPoint`]), with the same contract as `attempt`.
    #[allow(clippy::too_many_arguments)]
    fn interior_attempt<P: Mcp + ?Sized>(
        &mut self,
        problem: &mut P,
        z0: &[f64],
        settings: &SolverSettings,
        start: Instant,
        counts: &mut Counts,
        log: &mut Vec<IterationRecord>,
        progress: &mut dyn FnMut(&IterationRecord) -> ControlFlow<()>,
    ) -> (SolveStatus, f64, f64) {
        let n = self.pattern.dim();
        let Solver {
            matrix,
            work,
            interior,
            ..
        } = self;
        let interior = interior.get_or_insert_with(|| InteriorWork::new(n));
        let Workspace {
            bounds,
            z,
            f,
            jac,
            best_z,
            best_f,
            best_residual,
            best_merit,
            best_so_far,
            ..
        } = work;
        bounds.set(problem.lower(), problem.upper());
        z.copy_from_slice(z0);
        bounds.project(z);
        best_so_far.clear();
        best_so_far.reserve(settings.progress_iterations + 1);
        let first_iteration = counts.iterations;
        let mut ic = InteriorCounts::default();
        let mut run = InteriorRun {
            matrix,
            lower: &bounds.lower,
            upper: &bounds.upper,
            z,
            f,
            jac,
            settings,
            started: start,
        };
        let mut watchdog = false;
        let mut outcome = run.run(problem, interior, &mut ic, &mut |record, z, f| {
            let record = IterationRecord {
                iteration: first_iteration + record.iteration,
                ..record.clone()
            };
            if record.residual < *best_residual {
                best_z.copy_from_slice(z);
                best_f.copy_from_slice(f);
                *best_residual = record.residual;
                *best_merit = record.merit;
            }
            let start = record.step == StepKind::Start;
            let stalled = !start
                && record.residual > settings.tolerance
                && no_progress(best_so_far, record.residual, settings);
            if start {
                best_so_far.push_back(record.residual);
            }
            let flow = if start {
                ControlFlow::Continue(())
            } else {
                progress(&record)
            };
            if settings.record_log {
                log.push(record);
            }
            if stalled {
                watchdog = true;
                ControlFlow::Break(())
            } else {
                flow
            }
        });
        if watchdog && outcome.0 == SolveStatus::Interrupted {
            outcome.0 = SolveStatus::Stalled;
        }
        counts.iterations += ic.iterations;
        counts.residuals += ic.residuals;
        counts.jacobians += ic.jacobians;
        counts.factorizations += ic.factorizations;
        counts.pivoted += ic.pivoted;
        outcome
    }

    fn check_problem<P: Mcp + ?Sized>(&self, problem: &P, z0: &[f64]) -> Result<(), SolverError> {
        self.settings.validate()?;
        let n = self.pattern.dim();
        if problem.dim() != n {
            return Err(SolverError::DimensionMismatch {
                expected: n,
                found: problem.dim(),
            });
        }
        if problem.pattern() != &self.pattern {
            return Err(SolverError::PatternMismatch {
                expected_nnz: self.pattern.nnz(),
                found_nnz: problem.pattern().nnz(),
            });
        }
        let (lower, upper) = (problem.lower(), problem.upper());
        if lower.len() != n {
            return Err(crate::mcp::McpError::LengthMismatch {
                what: "lower bounds",
                expected: n,
                found: lower.len(),
            }
            .into());
        }
        validate_bounds(lower, upper)?;
        if z0.len() != n {
            return Err(SolverError::StartLength {
                expected: n,
                found: z0.len(),
            });
        }
        if let Some((index, &value)) = z0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SolverError::NonFiniteStart { index, value });
        }
        Ok(())
    }
}

/// Watches for runs of short steps that leave the merit where it was
/// (see [`SolverSettings::stall_iterations`]).
struct StallWatch {
    short_steps: usize,
    merit_at_start: f64,
}

impl StallWatch {
    fn new(merit: f64) -> Self {
        Self {
            short_steps: 0,
            merit_at_start: merit,
        }
    }

    /// The merit changed by a rescaling from `old` to `new` at the same
    /// point: measure the current run's decrease in the new scale.
    fn rescale(&mut self, old: f64, new: f64) {
        if old > 0.0 && old.is_finite() && new.is_finite() {
            self.merit_at_start *= new / old;
        } else {
            self.merit_at_start = new;
        }
    }

    /// Records an accepted step; `true` once the run of short steps is
    /// `stall_iterations` long and the merit fell by less than
    /// `stall_decrease` over it.
    fn stalled(&mut self, step: f64, merit: f64, settings: &SolverSettings) -> bool {
        if settings.stall_iterations == 0 || step >= settings.stall_step {
            self.short_steps = 0;
            self.merit_at_start = merit;
            return false;
        }
        self.short_steps += 1;
        if self.short_steps < settings.stall_iterations {
            return false;
        }
        let threshold = (1.0 - settings.stall_decrease) * self.merit_at_start;
        let stalled = merit.is_nan() || merit >= threshold;
        // Progress was made: watch the next run from here.
        self.short_steps = 0;
        self.merit_at_start = merit;
        stalled
    }
}

/// Records `residual` in the attempt's running minimum `best_so_far`;
/// `true` if the progress watchdog
/// ([`SolverSettings::progress_iterations`]) ends the attempt: the minimum
/// has not fallen by `progress_factor` over the last `progress_iterations`
/// iterations. A NaN residual is no progress.
fn no_progress(best_so_far: &mut VecDeque<f64>, residual: f64, settings: &SolverSettings) -> bool {
    let window = settings.progress_iterations;
    if window == 0 {
        return false;
    }
    let last = best_so_far.back().copied().unwrap_or(f64::INFINITY);
    if best_so_far.len() > window {
        best_so_far.pop_front();
    }
    best_so_far.push_back(if residual < last { residual } else { last });
    best_so_far.len() > window && {
        // Not `>=`: an infinite residual then and now is no progress either.
        let now = best_so_far[window] * settings.progress_factor;
        now.partial_cmp(&best_so_far[0]) != Some(std::cmp::Ordering::Less)
    }
}

/// Evaluates `F` and the Jacobian at `w.z` and recomputes `Phi` and the
/// merit from that `F`.
fn refresh_jacobian<P: Mcp + ?Sized>(
    problem: &mut P,
    ncp: NcpFunction,
    w: &mut Workspace,
    counts: &mut Counts,
    merit: &mut f64,
) {
    problem.residual_and_jacobian(&w.z, &mut w.f, &mut w.jac);
    counts.residuals += 1;
    counts.jacobians += 1;
    // F is recomputed with the Jacobian; keep Phi consistent with it.
    *merit = fischer::evaluate_phi(ncp, &w.bounds, &w.z, &w.f, &mut w.phi);
}

/// Remembers the last `memory` merits (a small ring kept in order).
fn push_merit(history: &mut Vec<f64>, merit: f64, memory: usize) {
    if memory <= 1 {
        history.clear();
        return;
    }
    if history.len() >= memory {
        history.remove(0);
    }
    history.push(merit);
}

/// The active-set step of [`SolverSettings::active_set_steps`] from `w.z`
/// (a semismooth Newton step on the scaled natural map
/// `min(z - l, s F)`, in effect a primal-dual active-set step): variables
/// whose `z - s F` is at or beyond a bound are put on it, the others solve
/// their rows of `J d = -F`. The trial point `w.z + d` (not projected: the
/// line search does not project either) is left in `w.z_trial`,
/// `w.f_trial`, `w.phi_trial`; returns its merit if the step and the merit
/// are finite. Overwrites `w.alpha`, `w.beta` (the Fischer-Burmeister
/// weights, computed after it when the step is not taken).
fn active_set_trial<P: Mcp + ?Sized>(
    problem: &mut P,
    matrix: &mut NewtonMatrix,
    ncp: NcpFunction,
    settings: &SolverSettings,
    w: &mut Workspace,
    counts: &mut Counts,
) -> Option<f64> {
    predict_active_set(&w.bounds, &w.z, &w.f, &mut w.active_set);
    active_set_rhs(w);
    matrix.use_pivot_slot(PivotSlot::ActiveSet);
    for i in 0..w.z.len() {
        // Rows of H = diag(alpha) + diag(beta) J: e_i on a bound, s J_i off.
        (w.alpha[i], w.beta[i]) = if w.active_set[i] == 0 {
            (0.0, w.bounds.scale[i])
        } else {
            (1.0, 0.0)
        };
    }
    matrix.assemble(&w.alpha, &w.beta, &w.jac, 0.0);
    counts.factorizations += 1;
    let solved = matrix.factor_and_solve(&mut w.direction, settings.supernodal_lu);
    if solved == Ok(Factorization::Pivoted) {
        counts.pivoted += 1;
    }
    if solved.is_err() || !all_finite(&w.direction) {
        return None;
    }
    evaluate_trial(problem, ncp, w, counts)
}

/// The chord variant of [`active_set_trial`]: if the active set predicted
/// at `w.z` is the one of the last active-set factors (whose Jacobian `w.jac`
/// still is), the step solves with those factors, without factorizing.
/// `None` if the set changed or the step is not finite.
fn active_set_chord_trial<P: Mcp + ?Sized>(
    problem: &mut P,
    matrix: &mut NewtonMatrix,
    ncp: NcpFunction,
    settings: &SolverSettings,
    w: &mut Workspace,
    counts: &mut Counts,
) -> Option<f64> {
    predict_active_set(&w.bounds, &w.z, &w.f, &mut w.predicted_set);
    if w.predicted_set != w.active_set {
        return None;
    }
    active_set_rhs(w);
    matrix.use_pivot_slot(PivotSlot::ActiveSet);
    matrix
        .solve_with_last_factors(&mut w.direction, settings.supernodal_lu)
        .ok()?;
    evaluate_trial(problem, ncp, w, counts)
}

/// The bound that `z - s F` predicts active per variable: -1 lower, 1
/// upper, 0 none.
fn predict_active_set(b: &Bounds, z: &[f64], f: &[f64], set: &mut [i8]) {
    for i in 0..z.len() {
        let predicted = z[i] - b.scale[i] * f[i];
        set[i] = if predicted <= b.lower[i] {
            -1
        } else if predicted >= b.upper[i] {
            1
        } else {
            0
        };
    }
}

/// The right side of an active-set step for `w.active_set` in
/// `w.direction`: the distance to the bound on active rows, `-s F` off.
fn active_set_rhs(w: &mut Workspace) {
    let b = &w.bounds;
    for i in 0..w.z.len() {
        w.direction[i] = match w.active_set[i] {
            -1 => b.lower[i] - w.z[i],
            1 => b.upper[i] - w.z[i],
            _ => -b.scale[i] * w.f[i],
        };
    }
}

/// Evaluates the trial point `w.z + w.direction` into `w.z_trial`,
/// `w.f_trial`, `w.phi_trial`; its merit if finite.
fn evaluate_trial<P: Mcp + ?Sized>(
    problem: &mut P,
    ncp: NcpFunction,
    w: &mut Workspace,
    counts: &mut Counts,
) -> Option<f64> {
    for ((zt, &z), &d) in w.z_trial.iter_mut().zip(&w.z).zip(&w.direction) {
        *zt = z + d;
    }
    problem.residual(&w.z_trial, &mut w.f_trial);
    counts.residuals += 1;
    let merit = fischer::evaluate_phi(ncp, &w.bounds, &w.z_trial, &w.f_trial, &mut w.phi_trial);
    merit.is_finite().then_some(merit)
}

/// Backtracking Armijo search along `w.direction` from `w.z`, with a
/// safeguarded quadratic interpolation of the merit. Leaves the accepted
/// point in `w.z_trial`, `w.f_trial`, `w.phi_trial`.
#[allow(clippy::too_many_arguments)]
fn line_search<P: Mcp + ?Sized>(
    problem: &mut P,
    ncp: NcpFunction,
    settings: &SolverSettings,
    w: &mut Workspace,
    (reference, merit): (f64, f64),
    min_step: f64,
    jacobian_first: bool,
    counts: &mut Counts,
) -> LineSearch {
    let slope = dot(&w.gradient, &w.direction);
    if slope.is_nan() || slope >= 0.0 {
        return LineSearch::Failed {
            all_non_finite: false,
        };
    }
    let mut step = 1.0f64;
    let mut evaluated_any = false;
    let mut all_non_finite = true;
    for trial in 1..=settings.max_line_search_steps {
        for ((zt, &z), &d) in w.z_trial.iter_mut().zip(&w.z).zip(&w.direction) {
            *zt = z + step * d;
        }
        let floor = fischer::merit_floor(ncp, &w.bounds, &w.z_trial);
        if certainly_rejected(settings, (reference, merit), slope, step, floor) {
            // The evaluation would reject this point and shrink the step
            // by `backtrack_min`: do that without it.
            step *= settings.backtrack_min;
            if step < min_step {
                break;
            }
            continue;
        }
        evaluated_any = true;
        let with_jacobian = jacobian_first && trial == 1;
        if with_jacobian {
            problem.residual_and_jacobian(&w.z_trial, &mut w.f_trial, &mut w.jac);
            counts.jacobians += 1;
        } else {
            problem.residual(&w.z_trial, &mut w.f_trial);
        }
        counts.residuals += 1;
        let trial_merit =
            fischer::evaluate_phi(ncp, &w.bounds, &w.z_trial, &w.f_trial, &mut w.phi_trial);
        if trial_merit.is_finite() {
            all_non_finite = false;
            if trial_merit <= reference + settings.armijo_sigma * step * slope {
                return LineSearch::Accepted {
                    step,
                    trials: trial,
                    merit: trial_merit,
                    jacobian_done: with_jacobian,
                };
            }
            // Minimiser of the quadratic through psi(0), psi'(0), psi(step).
            let curvature = trial_merit - merit - slope * step;
            let t = if curvature > 0.0 {
                -slope * step * step / (2.0 * curvature)
            } else {
                0.0
            };
            step = t.clamp(settings.backtrack_min * step, settings.backtrack_max * step);
        } else {
            step *= settings.backtrack_min;
        }
        if step < min_step {
            break;
        }
    }
    LineSearch::Failed {
        all_non_finite: evaluated_any && all_non_finite,
    }
}

/// Whether a trial point at `step` whose merit is at least `floor`
/// ([`fischer::merit_floor`]) would certainly be rejected by the Armijo
/// test of [`line_search`], with `backtrack_min * step` as the next step:
/// then the search skips its evaluation and takes the same next step, so
/// the iterates are those of a search that evaluates every trial. The
/// next step is certain when the shrink factor is fixed
/// (`backtrack_min == backtrack_max`, the default) or when even the floor's
/// quadratic interpolation falls below `backtrack_min * step` (a larger
/// merit only shortens the interpolated step).
fn certainly_rejected(
    settings: &SolverSettings,
    (reference, merit): (f64, f64),
    slope: f64,
    step: f64,
    floor: f64,
) -> bool {
    if floor.is_nan() || floor <= reference + settings.armijo_sigma * step * slope {
        return false;
    }
    if settings.backtrack_min == settings.backtrack_max {
        return true;
    }
    let curvature = floor - merit - slope * step;
    curvature > 0.0 && -slope * step * step / (2.0 * curvature) <= settings.backtrack_min * step
}
