//! Solver settings: tolerances, line search, regularisation, with defaults.

use std::time::Duration;

use super::SolverError;

/// Which NCP function builds the reformulation `Phi(z) = 0`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reformulation {
    /// The Fischer-Burmeister function `phi(a, b) = sqrt(a^2 + b^2) - a - b`.
    FischerBurmeister,
    /// The penalized Fischer-Burmeister function of Chen, Chen and Kanzow:
    /// `lambda * phi(a, b) - (1 - lambda) * max(a, 0) * max(b, 0)`, with
    /// `0 < lambda <= 1` (`lambda = 1` is plain Fischer-Burmeister). The
    /// penalty term makes the merit function grow faster away from the
    /// solution set, which often saves line-search steps far from it.
    PenalizedFischerBurmeister {
        /// Weight of the Fischer-Burmeister part, in `(0, 1]`; 0.95 is the
        /// value recommended by Chen, Chen and Kanzow.
        lambda: f64,
    },
}

impl Reformulation {
    /// The weight `lambda` of the Fischer-Burmeister part (1 for plain FB).
    pub fn lambda(&self) -> f64 {
        match *self {
            Reformulation::FischerBurmeister => 1.0,
            Reformulation::PenalizedFischerBurmeister { lambda } => lambda,
        }
    }
}

/// The iteration a [`Solver`](super::Solver) runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// The semismooth Newton method on the Fischer-Burmeister
    /// reformulation with a line search (the module documentation).
    #[default]
    SemismoothNewton,
    /// A Mehrotra predictor-corrector interior-point method: iterates stay
    /// strictly inside the bounds, each iteration factorizes a matrix with
    /// the Newton matrix's pattern once and solves with it twice. It has
    /// no merit function or line search, so it is meant for monotone,
    /// LCP-like problems; there its iteration count barely grows with the
    /// problem size (1-D obstacle LCP: 14 / 19 / 24 / 27 iterations at
    /// n = 1e2 .. 1e5, where the semismooth method needs 43 / 27 / 32 / 144
    /// without row scaling and fails from 1e4 on with it;
    /// `docs/solver.md`). If it fails, the [`restarts`](SolverSettings::restarts)
    /// follow, each with the method it names ([`Restart::InteriorPoint`]
    /// the interior-point method, the others the semismooth one), from the
    /// interior-point method's best point for the restarts that start
    /// there. Settings of the line search, scaling, reuse,
    /// active-set steps and stall test do not apply to it; `tolerance`,
    /// `max_iterations`, `time_limit`, `min_step_length` (a shorter step
    /// ends it as `Stalled`), the progress watchdog and `record_log` do.
    InteriorPoint,
}

/// Settings of the semismooth Newton solver. Every field has a documented
/// default ([`SolverSettings::default`]); change fields with struct update
/// syntax:
///
/// ```
/// use gne_core::solver::SolverSettings;
/// let settings = SolverSettings { tolerance: 1e-10, max_iterations: 50, ..Default::default() };
/// assert_eq!(settings.nonmonotone_memory, SolverSettings::default().nonmonotone_memory);
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SolverSettings {
    /// Which iteration runs the first attempt. Default
    /// [`Method::SemismoothNewton`].
    pub method: Method,
    /// Stop when the natural residual `|z - mid(l, u, z - F(z))|_inf` is at
    /// most this. Default `1e-8`.
    pub tolerance: f64,
    /// Maximum number of Newton (or gradient) steps per attempt (each
    /// restart gets the same budget). Default `100`.
    pub max_iterations: usize,
    /// Wall-clock limit, checked once per iteration. Default `None`.
    pub time_limit: Option<Duration>,
    /// The NCP function. Default [`Reformulation::FischerBurmeister`].
    pub reformulation: Reformulation,
    /// Row scaling of `F` inside the reformulation: with `Some(floor)`, row
    /// `i` of `F` is divided by `max(floor, |J_i(z0)|_inf)` (the Jacobian's
    /// row norm at the start). The MCP's solutions do not change, but the
    /// Fischer-Burmeister function is not scale invariant, and badly scaled
    /// rows (e.g. a discretised PDE with `1/h^2` entries) otherwise force
    /// many short steps. The stopping test always uses the unscaled `F`.
    /// `None` disables scaling. Default `Some(1.0)` (only rows with entries
    /// larger than 1 are scaled down).
    pub row_scaling_floor: Option<f64>,
    /// Scaling that follows the iterate: when the Jacobian is fresh after a
    /// step that was not a full Newton step, or every 4th iteration, and
    /// some row's scale there (see `row_scaling_floor`) differs from the one
    /// in use by more than this factor, the rows are rescaled at that point
    /// and the non-monotone history starts afresh (the merit changes with
    /// the scaling). `None` keeps the scaling of the attempt's start.
    /// Default `Some(1000.0)`: only a clearly stale scaling is replaced.
    /// Measured on the MCP corpus (`gne-core/tests/mcp_corpus.rs`): 100
    /// changed 5 of 39 runs (3 faster, 2 slower, 20% more iterations over
    /// the five), 10 lost a solved pair, 1000 changed only a degenerate one;
    /// the racing solves never rescale at any of these.
    pub rescale_ratio: Option<f64>,
    /// Armijo constant `sigma` in `psi(z + t d) <= psi_ref + sigma t grad psi' d`,
    /// in `(0, 1/2)`. Default `1e-4`.
    pub armijo_sigma: f64,
    /// Smallest factor by which a rejected step length is shrunk, in `(0, 1)`;
    /// the actual factor comes from a safeguarded quadratic interpolation in
    /// `[backtrack_min, backtrack_max]`. Default `0.5`, i.e. plain halving:
    /// on the benchmark problems the interpolation (e.g. `0.1`) chose steps
    /// that were too short far from the solution.
    pub backtrack_min: f64,
    /// Largest shrink factor of a rejected step, in `[backtrack_min, 1)`.
    /// Default `0.5`.
    pub backtrack_max: f64,
    /// Give up a line search along the Newton direction below this step
    /// length and try the gradient direction instead (a Newton step that is
    /// only acceptable when tiny made the method stall on the racing game).
    /// Default `1e-4`.
    pub newton_min_step_length: f64,
    /// Give up a line search along the gradient direction below this step
    /// length; then the Newton direction is searched down to this length too,
    /// and if that fails the solve stops with
    /// [`SolveStatus::LineSearchFailed`](super::SolveStatus::LineSearchFailed).
    /// Default `1e-12`.
    pub min_step_length: f64,
    /// Maximum merit evaluations per line search. Default `40`.
    pub max_line_search_steps: usize,
    /// Non-monotone line search: the Armijo reference value is the largest
    /// merit of the last `nonmonotone_memory` iterates (Grippo, Lampariello,
    /// Lucidi). `1` is the classic monotone Armijo rule. Default `5`.
    pub nonmonotone_memory: usize,
    /// The Newton direction `d` is a sufficient descent direction if
    /// `grad psi' d <= -descent_rho |d|^descent_power` (De Luca, Facchinei,
    /// Kanzow) or if it passes the angle test of `descent_angle`; otherwise
    /// the solver regularises, then falls back to `-grad psi`. Default `1e-8`.
    pub descent_rho: f64,
    /// Exponent `p > 2` of the descent test (rejects the huge steps of a
    /// nearly singular system). Default `2.1`.
    pub descent_power: f64,
    /// Scale-invariant alternative to the test above: `d` is also accepted if
    /// `grad psi' d <= -descent_angle |grad psi| |d|`. An exact Newton step
    /// passes it unless `cond(H) > 1 / descent_angle`, whereas the absolute
    /// test also rejects good steps when `F` is small in magnitude (e.g. near
    /// a solution where `J` is singular). Default `1e-10`.
    pub descent_angle: f64,
    /// First proximal regularisation `mu` in `(H + mu I) d = -Phi` after a
    /// singular, non-finite or non-descent Newton system. Default `1e-8`.
    pub regularization_initial: f64,
    /// Factor by which `mu` grows after each failed attempt. Default `100`.
    pub regularization_increase: f64,
    /// Factor by which `mu` shrinks after a successful regularised step; `mu`
    /// is reset to zero once it drops below `regularization_initial`.
    /// Default `0.1`.
    pub regularization_decrease: f64,
    /// Largest `mu` tried before falling back to the gradient step.
    /// Default `1e2`.
    pub regularization_max: f64,
    /// Let problems whose LU factors are dense (more than 25 multiply-adds
    /// per factor nonzero, `n >= 2000`) use faer's supernodal LU instead of
    /// the allocation-free refactorization with a reused pivot sequence.
    /// It was 2.2x faster per solve on the 10 000-variable obstacle
    /// benchmark, but faer 0.24's supernodal factorization allocates inside
    /// every factorization (about 1 400 allocations at n = 4 096), which the
    /// project's no-allocation rule for Newton iterations forbids by default.
    /// Default `false`.
    pub supernodal_lu: bool,
    /// Jacobian reuse near a solution: after a full Newton step that cut the
    /// merit to at most this fraction of its value, the next iteration
    /// evaluates only `F` and keeps the Jacobian (the Newton matrix is still
    /// rebuilt from the new `z` and `F`). Any step that then backtracks, fails
    /// or decreases the merit less evaluates the Jacobian again and redoes
    /// the iteration with it, so only fast-converging steps use a stale
    /// Jacobian. `None` evaluates the Jacobian at every iterate. A solve from
    /// the shifted plan of a receding-horizon game typically needs 2 Jacobians
    /// instead of 6. Default `Some(0.01)` (a residual cut by about 10x).
    pub jacobian_reuse_ratio: Option<f64>,
    /// At most this many consecutive iterations reuse one Jacobian.
    /// Default `4`.
    pub max_jacobian_reuse: usize,
    /// An iteration that reuses the Jacobian also reuses the last Newton
    /// matrix's factors and Fischer-Burmeister weights (a chord step: one
    /// triangular solve instead of a factorization). The same safeguards
    /// apply: a step that is not a full step with a fast decrease brings a
    /// fresh Jacobian and factorization. Default `false`: measured on the
    /// racing game (medians of 100-200 solves, same run), chord steps saved
    /// 2% on the warm and 9% on the cold straight-track solve, but made the
    /// cold L-track solve 1.5x slower (6.6 vs 4.3 ms; more iterations that
    /// each cost more than the factorization saved).
    pub chord_steps: bool,
    /// Active-set steps: at the start and after each full step (until one
    /// is rejected), first try the Newton step of the scaled natural map
    /// `min(z - l, s F)` (a primal-dual active-set step), which puts the
    /// variables it predicts active exactly on their bounds and solves
    /// `J d = -F` in the other rows; take it if it cuts the merit to at most
    /// this fraction, otherwise take the Fischer-Burmeister step as usual
    /// (the trial costs one factorization and one residual). After an
    /// accepted step whose Jacobian is kept, a trial whose predicted active
    /// set is unchanged solves with the last factors instead of
    /// factorizing. `None` (the default) never tries it; [`GameSolverSettings::full_start_active_set_steps`]
    /// turns it on for a game's warm starts.
    ///
    /// From a point that knows the active set it converges in one or two
    /// steps where the Fischer-Burmeister step takes several; from far away
    /// it is rarely accepted, and on the racing study from primal starts it
    /// led more solves to fail (docs/performance.md). It does not make the
    /// iteration counts of obstacle problems mesh-independent: the active
    /// set there still moves by one node per step ([`Method::InteriorPoint`]
    /// does).
    ///
    /// [`GameSolverSettings::full_start_active_set_steps`]: crate::game::GameSolverSettings::full_start_active_set_steps
    pub active_set_steps: Option<f64>,
    /// With [`active_set_steps`](Self::active_set_steps) on: the first trial
    /// of an attempt waits until its merit has fallen to this fraction of
    /// the attempt's starting merit (`1` tries at the start). Far from the
    /// solution the active-set guess is usually wrong, and one rejected
    /// trial ends the trials of the attempt (but see
    /// [`active_set_retry_after`](Self::active_set_retry_after)). In
    /// `(0, 1]`; default `1`.
    pub active_set_after_decrease: f64,
    /// With [`active_set_steps`](Self::active_set_steps) on: after a
    /// rejected trial, try once more (after a full step) when the merit has
    /// fallen to this fraction of its value at the rejection; `None` never
    /// retries. On the racing study it cut the iterations of the
    /// closed-loop solves by 5-6% over seeds 0, 1 and 2 with no more failed
    /// solves (docs/performance.md). In `(0, 1)`; default `1e-3`.
    pub active_set_retry_after: Option<f64>,
    /// Stall detection: this many consecutive iterations with steps shorter
    /// than `stall_step` and a merit decrease below `stall_decrease` (as a
    /// fraction) end the solve as [`Stalled`](super::SolveStatus::Stalled).
    /// `0` disables it. Default `10`.
    pub stall_iterations: usize,
    /// See `stall_iterations`. Default `1e-3`.
    pub stall_step: f64,
    /// See `stall_iterations`. Default `0.1`.
    pub stall_decrease: f64,
    /// Progress watchdog: end an attempt as
    /// [`Stalled`](super::SolveStatus::Stalled) once the smallest natural
    /// residual of the attempt has not fallen by `progress_factor` over the
    /// last `progress_iterations` iterations, however long the steps (an
    /// attempt wandering with full or half steps is not caught by the
    /// short-step test of `stall_iterations`). Meant for callers with a
    /// cheaper alternative to a long attempt (another start, a restart).
    /// `0` disables it. Default `0`.
    pub progress_iterations: usize,
    /// See `progress_iterations`: the factor, `> 1`. Default `2`.
    pub progress_factor: f64,
    /// What to try, in order, after an attempt ends `IterationLimit`,
    /// `Stalled`, `LineSearchFailed` or `NonFiniteEvaluation` (as PATH does):
    /// each restart is a new attempt with up to `max_iterations` steps, and
    /// the solve stops at the first that succeeds or when the list (or
    /// `time_limit`) runs out. [`SolveReport::attempts`](super::SolveReport::attempts)
    /// lists them. A solve that succeeds at once never restarts, so the list
    /// costs nothing there. Default: [`Restart::DEFAULT`]; empty disables
    /// restarts.
    pub restarts: Vec<Restart>,
    /// Keep an [`IterationRecord`](super::IterationRecord) per iteration in
    /// [`SolveReport::log`](super::SolveReport::log). Default `false`.
    pub record_log: bool,
}

/// Where a [`Restart`] starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RestartPoint {
    /// The start given to the solve.
    Given,
    /// The iterate with the smallest natural residual so far.
    Best,
    /// Zero projected onto the bounds.
    Origin,
}

/// One restart strategy of a failed solve ([`SolverSettings::restarts`]):
/// where it starts, and what it changes in the settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Restart {
    /// From the best point so far (smallest natural residual), with the
    /// settings unchanged; the row scaling is recomputed there, since it is
    /// taken from the Jacobian at the start of every attempt (a scaling
    /// fixed far from the solution makes the merit flat where it matters).
    BestPoint,
    /// From the original start without row scaling.
    Unscaled,
    /// From the original start with the penalized Fischer-Burmeister
    /// function (`lambda = 0.95`) and no row scaling: its merit grows faster
    /// away from the solution set and has fewer flat regions.
    Penalized,
    /// From the origin projected onto the bounds (a cold start: zero
    /// multipliers, primal variables at zero or their nearest bound), with
    /// the settings unchanged: leaves the basin of a local minimiser of the
    /// merit that the given start sits in.
    Origin,
    /// From the best point so far with a monotone Armijo search (memory 1)
    /// and the penalized function, without row scaling: the most
    /// conservative globalisation.
    Monotone,
    /// From the original start with the interior-point method
    /// ([`Method::InteriorPoint`]): no merit function, so none of its
    /// local minimisers can hold it.
    InteriorPoint,
}

impl Restart {
    /// The default sequence: penalized, unscaled, origin, interior point.
    /// The first three were chosen on the racing study (100 races, 317
    /// failed first attempts): restarts from the origin solved 60,
    /// penalized 42, unscaled 32, but from the best point 4 and monotone 1,
    /// each at up to `max_iterations` steps. The interior-point restart,
    /// last, cut the study's unsolved replans from 85 to 62 over seeds
    /// 0 / 1 / 2 (100 / 300 / 300 races) at no measurable cost in wall
    /// time; first in the list it cost 8-13% wall time.
    pub const DEFAULT: [Restart; 4] = [
        Restart::Penalized,
        Restart::Unscaled,
        Restart::Origin,
        Restart::InteriorPoint,
    ];

    /// Where the restart's attempt starts.
    pub fn start(self) -> RestartPoint {
        match self {
            Restart::BestPoint | Restart::Monotone => RestartPoint::Best,
            Restart::Unscaled | Restart::Penalized | Restart::InteriorPoint => RestartPoint::Given,
            Restart::Origin => RestartPoint::Origin,
        }
    }

    /// The settings of the restart's attempt, derived from `base`.
    pub fn apply(self, base: &SolverSettings) -> SolverSettings {
        let penalized = Reformulation::PenalizedFischerBurmeister { lambda: 0.95 };
        let mut s = base.clone();
        s.method = Method::SemismoothNewton;
        match self {
            Restart::BestPoint | Restart::Origin => {}
            Restart::Unscaled => s.row_scaling_floor = None,
            Restart::Penalized => {
                s.row_scaling_floor = None;
                s.reformulation = penalized;
            }
            Restart::Monotone => {
                s.row_scaling_floor = None;
                s.reformulation = penalized;
                s.nonmonotone_memory = 1;
            }
            Restart::InteriorPoint => s.method = Method::InteriorPoint,
        }
        s
    }
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            method: Method::SemismoothNewton,
            tolerance: 1e-8,
            max_iterations: 100,
            time_limit: None,
            reformulation: Reformulation::FischerBurmeister,
            row_scaling_floor: Some(1.0),
            rescale_ratio: Some(1000.0),
            armijo_sigma: 1e-4,
            backtrack_min: 0.5,
            backtrack_max: 0.5,
            newton_min_step_length: 1e-4,
            min_step_length: 1e-12,
            max_line_search_steps: 40,
            nonmonotone_memory: 5,
            descent_rho: 1e-8,
            descent_power: 2.1,
            descent_angle: 1e-10,
            regularization_initial: 1e-8,
            regularization_increase: 100.0,
            regularization_decrease: 0.1,
            regularization_max: 1e2,
            supernodal_lu: false,
            jacobian_reuse_ratio: Some(0.01),
            max_jacobian_reuse: 4,
            chord_steps: false,
            active_set_steps: None,
            active_set_after_decrease: 1.0,
            active_set_retry_after: Some(1e-3),
            stall_iterations: 10,
            stall_step: 1e-3,
            stall_decrease: 0.1,
            progress_iterations: 0,
            progress_factor: 2.0,
            restarts: Restart::DEFAULT.to_vec(),
            record_log: false,
        }
    }
}

impl SolverSettings {
    /// Checks every field's range.
    ///
    /// # Errors
    /// [`SolverError::InvalidSettings`] naming the first bad field.
    pub fn validate(&self) -> Result<(), SolverError> {
        let bad = |name: &'static str, value: f64, requirement: &'static str| {
            Err(SolverError::InvalidSettings {
                name,
                value,
                requirement,
            })
        };
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if let Some(r) = self.jacobian_reuse_ratio
            && !(r > 0.0 && r < 1.0)
        {
            return bad("jacobian_reuse_ratio", r, "in (0, 1)");
        }
        if let Some(r) = self.active_set_steps
            && !(r > 0.0 && r < 1.0)
        {
            return bad("active_set_steps", r, "in (0, 1)");
        }
        if let Some(r) = self.active_set_retry_after
            && !(r > 0.0 && r < 1.0)
        {
            return bad("active_set_retry_after", r, "in (0, 1)");
        }
        if !(self.stall_step > 0.0 && self.stall_step <= 1.0) {
            return bad("stall_step", self.stall_step, "in (0, 1]");
        }
        if !(self.stall_decrease > 0.0 && self.stall_decrease < 1.0) {
            return bad("stall_decrease", self.stall_decrease, "in (0, 1)");
        }
        if !(self.active_set_after_decrease > 0.0 && self.active_set_after_decrease <= 1.0) {
            return bad(
                "active_set_after_decrease",
                self.active_set_after_decrease,
                "in (0, 1]",
            );
        }
        if !(self.progress_factor > 1.0 && self.progress_factor.is_finite()) {
            return bad(
                "progress_factor",
                self.progress_factor,
                "a finite number > 1",
            );
        }
        if !positive(self.tolerance) {
            return bad("tolerance", self.tolerance, "a finite number > 0");
        }
        if !(self.armijo_sigma > 0.0 && self.armijo_sigma < 0.5) {
            return bad("armijo_sigma", self.armijo_sigma, "in (0, 0.5)");
        }
        if !(self.backtrack_min > 0.0 && self.backtrack_min < 1.0) {
            return bad("backtrack_min", self.backtrack_min, "in (0, 1)");
        }
        if !(self.backtrack_max >= self.backtrack_min && self.backtrack_max < 1.0) {
            return bad("backtrack_max", self.backtrack_max, "in [backtrack_min, 1)");
        }
        if !(self.min_step_length > 0.0 && self.min_step_length < 1.0) {
            return bad("min_step_length", self.min_step_length, "in (0, 1)");
        }
        if !(self.newton_min_step_length >= self.min_step_length
            && self.newton_min_step_length < 1.0)
        {
            return bad(
                "newton_min_step_length",
                self.newton_min_step_length,
                "in [min_step_length, 1)",
            );
        }
        if self.max_line_search_steps == 0 {
            return bad("max_line_search_steps", 0.0, "at least 1");
        }
        if self.nonmonotone_memory == 0 {
            return bad("nonmonotone_memory", 0.0, "at least 1 (1 = monotone)");
        }
        if !positive(self.descent_rho) {
            return bad("descent_rho", self.descent_rho, "a finite number > 0");
        }
        if !(self.descent_power.is_finite() && self.descent_power > 1.0) {
            return bad(
                "descent_power",
                self.descent_power,
                "finite and > 1 (2.1 is usual)",
            );
        }
        if !(self.descent_angle >= 0.0 && self.descent_angle < 1.0) {
            return bad(
                "descent_angle",
                self.descent_angle,
                "in [0, 1) (0 disables the angle test)",
            );
        }
        if !positive(self.regularization_initial) {
            return bad(
                "regularization_initial",
                self.regularization_initial,
                "a finite number > 0",
            );
        }
        if !(self.regularization_increase.is_finite() && self.regularization_increase > 1.0) {
            return bad(
                "regularization_increase",
                self.regularization_increase,
                "finite and > 1",
            );
        }
        if !(self.regularization_decrease > 0.0 && self.regularization_decrease < 1.0) {
            return bad(
                "regularization_decrease",
                self.regularization_decrease,
                "in (0, 1)",
            );
        }
        if !(self.regularization_max.is_finite()
            && self.regularization_max >= self.regularization_initial)
        {
            return bad(
                "regularization_max",
                self.regularization_max,
                "finite and >= regularization_initial",
            );
        }
        if let Some(r) = self.rescale_ratio
            && !(r.is_finite() && r > 1.0)
        {
            return bad("rescale_ratio", r, "finite and > 1 (or None)");
        }
        if let Some(floor) = self.row_scaling_floor
            && !positive(floor)
        {
            return bad("row_scaling_floor", floor, "a finite number > 0 (or None)");
        }
        let lambda = self.reformulation.lambda();
        if !(lambda > 0.0 && lambda <= 1.0) {
            return bad("reformulation lambda", lambda, "in (0, 1]");
        }
        Ok(())
    }
}
