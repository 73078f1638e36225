//! What a solve returns: status, solution, counts and an optional log.

use std::time::Duration;

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum SolveStatus {
    /// The natural residual is within the tolerance.
    Solved,
    /// `max_iterations` steps were taken without convergence.
    IterationLimit,
    /// The time limit passed without convergence.
    TimeLimit,
    /// Neither the Newton nor the gradient direction gave sufficient decrease
    /// of the merit function: the method stalled (typically near a local
    /// minimiser of the merit function that is not a solution).
    LineSearchFailed,
    /// Steps stayed short and the merit did not move: over
    /// [`stall_iterations`](super::SolverSettings::stall_iterations)
    /// consecutive iterations every step was shorter than
    /// [`stall_step`](super::SolverSettings::stall_step) and the merit fell by
    /// less than [`stall_decrease`](super::SolverSettings::stall_decrease) of
    /// its value. Ends an attempt that would otherwise run out the iteration
    /// budget creeping along a flat merit. Also the status of the progress
    /// watchdog ([`progress_iterations`](super::SolverSettings::progress_iterations)):
    /// the best natural residual did not fall by the required factor over
    /// that many iterations.
    Stalled,
    /// `F` or its Jacobian returned NaN or an infinity at an iterate (or at
    /// every trial point of a line search).
    NonFiniteEvaluation,
    /// The progress callback of
    /// [`Solver::solve_with_progress`](super::Solver::solve_with_progress)
    /// asked to stop.
    Interrupted,
}

impl SolveStatus {
    /// The snake_case name used in JSON output, e.g. `"solved"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            SolveStatus::Solved => "solved",
            SolveStatus::IterationLimit => "iteration_limit",
            SolveStatus::TimeLimit => "time_limit",
            SolveStatus::LineSearchFailed => "line_search_failed",
            SolveStatus::Stalled => "stalled",
            SolveStatus::NonFiniteEvaluation => "non_finite_evaluation",
            SolveStatus::Interrupted => "interrupted",
        }
    }
}

impl std::fmt::Display for SolveStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Which direction an iteration stepped along.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StepKind {
    /// No step: the record describes the starting point.
    Start,
    /// The (possibly regularised) semismooth Newton direction.
    Newton,
    /// The steepest-descent direction `-grad psi` of the merit function.
    Gradient,
    /// The natural-map (active-set) Newton step, taken in full
    /// (see [`SolverSettings::active_set_steps`](super::SolverSettings::active_set_steps)).
    ActiveSet,
    /// A predictor-corrector step of the interior-point method
    /// ([`Method::InteriorPoint`](super::Method::InteriorPoint)).
    InteriorPoint,
}

/// One iteration of the solver, recorded when `record_log` is set.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct IterationRecord {
    /// Iteration number; 0 is the starting point.
    pub iteration: usize,
    /// Merit `psi = |Phi|^2 / 2` at this iterate.
    pub merit: f64,
    /// Natural residual at this iterate.
    pub residual: f64,
    /// Step length `t` of the step that reached this iterate (0 at the start).
    pub step_length: f64,
    /// Proximal regularisation `mu` used for that step (0 if none).
    pub regularization: f64,
    /// Direction of that step.
    pub step: StepKind,
    /// Trial points of that step's line search, counting those rejected
    /// without evaluating `F` because the bounds alone put their merit
    /// above the Armijo threshold (so the trials can exceed the residual
    /// evaluations).
    pub line_search_trials: usize,
}

/// The outcome of [`Solver::solve`](super::Solver::solve).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SolveReport {
    /// How the solve ended.
    pub status: SolveStatus,
    /// The solution if `status` is `Solved`; otherwise the iterate with the
    /// smallest natural residual over all attempts.
    pub z: Vec<f64>,
    /// `F(z)`.
    pub f: Vec<f64>,
    /// Natural residual `|z - mid(l, u, z - F(z))|_inf` at `z`.
    pub residual: f64,
    /// Merit `|Phi(z)|^2 / 2` at `z` (with the row scaling of the attempt
    /// that reached it).
    pub merit: f64,
    /// Steps taken, over all attempts.
    pub iterations: usize,
    /// Evaluations of `F` (including those done together with the Jacobian).
    pub residual_evaluations: usize,
    /// Evaluations of the Jacobian.
    pub jacobian_evaluations: usize,
    /// Numeric LU factorizations of the Newton matrix.
    pub factorizations: usize,
    /// How many of those chose a new pivot sequence (the others reused the
    /// previous one and only recomputed the numbers).
    pub pivoted_factorizations: usize,
    /// How often the row scaling was recomputed inside an attempt because it
    /// had become stale ([`SolverSettings::rescale_ratio`](super::SolverSettings::rescale_ratio)).
    pub rescalings: usize,
    /// Wall-clock time of the solve; serialised as seconds (a float).
    #[serde(serialize_with = "serialize_seconds")]
    pub elapsed: Duration,
    /// Per-iteration records (empty unless `record_log` is set). A restart
    /// begins with a [`StepKind::Start`] record; iterations are numbered
    /// across attempts.
    pub log: Vec<IterationRecord>,
    /// Every attempt of the solve, in order: the first from the given start,
    /// then one per [`Restart`](super::Restart) tried after a failure (see
    /// [`SolverSettings::restarts`](super::SolverSettings::restarts)).
    pub attempts: Vec<Attempt>,
}

/// One attempt of a solve: the first, or a restart after a failure.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Attempt {
    /// The restart strategy (`None` for the first attempt).
    pub restart: Option<super::Restart>,
    /// How the attempt ended.
    pub status: SolveStatus,
    /// Steps it took.
    pub iterations: usize,
    /// Natural residual at its last iterate.
    pub residual: f64,
}

impl SolveReport {
    /// `true` if the natural residual is within the tolerance.
    pub fn is_solved(&self) -> bool {
        self.status == SolveStatus::Solved
    }
}

fn serialize_seconds<S: serde::Serializer>(d: &Duration, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_f64(d.as_secs_f64())
}
