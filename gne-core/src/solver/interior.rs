//! A Mehrotra predictor-corrector interior-point method for the MCP
//! ([`Method::InteriorPoint`](super::Method::InteriorPoint)).
//!
//! With slacks `s = z - l`, `t = u - z` and multipliers `w >= 0` (finite
//! lower bounds), `v >= 0` (finite upper bounds), the MCP is
//! `F(z) - w + v = 0`, `s w = 0`, `t v = 0`. Each iteration takes one
//! Newton step on that system with the products aimed at `sigma mu` instead
//! of 0 (`mu` the mean product), after eliminating `dw` and `dv`:
//!
//! `(J + D) dz = r`, with `D = diag(w / s + v / t)`,
//!
//! a matrix with the pattern of the semismooth Newton matrix. The predictor
//! (`sigma = 0`) chooses `sigma = (mu_aff / mu)^3`; the corrector adds the
//! second-order term and reuses the predictor's factors. Steps stop at
//! `INTERIOR_STEP_FRACTION` of the way to the boundary, so `z` stays strictly
//! inside the bounds. There is no merit function: the method is meant for
//! monotone, LCP-like problems (obstacle problems, where the semismooth
//! Newton method's active set moves a few nodes per step and its iteration
//! count grows with the mesh).

use std::ops::ControlFlow;
use std::time::Instant;

use super::fischer::{self, BoundKind, NcpFunction};
use super::linear::{Factorization, NewtonMatrix, PivotSlot};
use super::{IterationRecord, SolveStatus, SolverSettings, StepKind};
use crate::float::all_finite;
use crate::mcp::{Mcp, natural_residual};

/// Fraction of the way to the boundary that a step may go.
const INTERIOR_STEP_FRACTION: f64 = 0.995;
/// Distance of the start from a bound it is closer to (at most a quarter of
/// the box when both bounds are finite), and the shift that makes the
/// starting multipliers positive: `w = max(F, 0) + 1`, `v = max(-F, 0) + 1`.
const INTERIOR_START_OFFSET: f64 = 1.0;
/// Halvings of a step whose end point has a non-finite `F` before the
/// iteration gives up.
const MAX_NON_FINITE_HALVINGS: usize = 30;

/// The vectors of the interior-point iteration, allocated at its first use.
#[derive(Debug, Clone)]
pub(crate) struct InteriorWork {
    /// Multipliers of the lower bounds (0 where there is none).
    w: Vec<f64>,
    /// Multipliers of the upper bounds (0 where there is none).
    v: Vec<f64>,
    dz: Vec<f64>,
    dw: Vec<f64>,
    dv: Vec<f64>,
    /// The predictor's steps, while the corrector is computed.
    dz_affine: Vec<f64>,
    dw_affine: Vec<f64>,
    dv_affine: Vec<f64>,
    /// Diagonal `D` of the matrix, or 1 on fixed variables.
    diagonal: Vec<f64>,
    /// Row weights of `J` in the matrix: 1, or 0 on fixed variables.
    row_weight: Vec<f64>,
    z_old: Vec<f64>,
    phi: Vec<f64>,
    /// The bounds, unscaled, for the merit.
    bounds: fischer::Bounds,
}

impl InteriorWork {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            w: vec![0.0; n],
            v: vec![0.0; n],
            dz: vec![0.0; n],
            dw: vec![0.0; n],
            dv: vec![0.0; n],
            dz_affine: vec![0.0; n],
            dw_affine: vec![0.0; n],
            dv_affine: vec![0.0; n],
            diagonal: vec![0.0; n],
            row_weight: vec![0.0; n],
            z_old: vec![0.0; n],
            phi: vec![0.0; n],
            bounds: fischer::Bounds::with_dim(n),
        }
    }
}

/// Called with every iterate: its record, `z` and `F` there.
pub(crate) type EachIterate<'a> =
    dyn FnMut(&IterationRecord, &[f64], &[f64]) -> ControlFlow<()> + 'a;

/// Everything the iteration reads and writes besides its own vectors.
pub(crate) struct InteriorRun<'a> {
    pub(crate) matrix: &'a mut NewtonMatrix,
    pub(crate) lower: &'a [f64],
    pub(crate) upper: &'a [f64],
    /// In: the start (projected onto the bounds). Out: the last iterate.
    pub(crate) z: &'a mut [f64],
    /// Out: `F` at the last iterate.
    pub(crate) f: &'a mut [f64],
    pub(crate) jac: &'a mut [f64],
    pub(crate) settings: &'a SolverSettings,
    pub(crate) started: Instant,
}

/// Counters the iteration adds to.
#[derive(Debug, Default)]
pub(crate) struct InteriorCounts {
    pub(crate) iterations: usize,
    pub(crate) residuals: usize,
    pub(crate) jacobians: usize,
    pub(crate) factorizations: usize,
    pub(crate) pivoted: usize,
}

impl InteriorRun<'_> {
    /// Runs the iteration; calls `each` with every iterate (start included,
    /// with its record and `F` there) so that the caller can keep the best
    /// one, log, and stop (`ControlFlow::Break`). Returns the status, and the
    /// natural residual and Fischer-Burmeister merit of the last iterate.
    pub(crate) fn run<P: Mcp + ?Sized>(
        &mut self,
        problem: &mut P,
        work: &mut InteriorWork,
        counts: &mut InteriorCounts,
        each: &mut EachIterate<'_>,
    ) -> (SolveStatus, f64, f64) {
        let settings = self.settings;
        let n = self.z.len();
        let first_iteration = counts.iterations;
        work.bounds.set(self.lower, self.upper);
        self.start_point(&work.bounds.kinds);
        problem.residual_and_jacobian(self.z, self.f, self.jac);
        counts.residuals += 1;
        counts.jacobians += 1;
        for i in 0..n {
            let k = work.bounds.kinds[i];
            work.w[i] = if k.has_lower() {
                self.f[i].max(0.0) + INTERIOR_START_OFFSET
            } else {
                0.0
            };
            work.v[i] = if k.has_upper() {
                (-self.f[i]).max(0.0) + INTERIOR_START_OFFSET
            } else {
                0.0
            };
        }
        let mut residual = natural_residual(self.lower, self.upper, self.z, self.f);
        let mut merit = self.merit(work);
        let record = IterationRecord {
            iteration: counts.iterations,
            merit,
            residual,
            step_length: 0.0,
            regularization: 0.0,
            step: StepKind::Start,
            line_search_trials: 0,
        };
        let mut interrupted = each(&record, self.z, self.f).is_break();
        loop {
            if residual <= settings.tolerance {
                return (SolveStatus::Solved, residual, merit);
            }
            if interrupted {
                return (SolveStatus::Interrupted, residual, merit);
            }
            if !residual.is_finite() || !all_finite(self.jac) {
                return (SolveStatus::NonFiniteEvaluation, residual, merit);
            }
            if counts.iterations - first_iteration >= settings.max_iterations {
                return (SolveStatus::IterationLimit, residual, merit);
            }
            if settings
                .time_limit
                .is_some_and(|limit| self.started.elapsed() >= limit)
            {
                return (SolveStatus::TimeLimit, residual, merit);
            }
            // No finite direction even with the largest regularisation.
            let Some(step) = self.direction(work, counts) else {
                return (SolveStatus::Stalled, residual, merit);
            };
            if step < settings.min_step_length {
                return (SolveStatus::Stalled, residual, merit);
            }
            // Take the step; halve it while F is not finite at its end.
            work.z_old.copy_from_slice(self.z);
            let mut length = step;
            let mut trials = 0;
            loop {
                trials += 1;
                for i in 0..n {
                    self.z[i] = work.z_old[i] + length * work.dz[i];
                }
                problem.residual_and_jacobian(self.z, self.f, self.jac);
                counts.residuals += 1;
                counts.jacobians += 1;
                if all_finite(self.f) {
                    break;
                }
                if trials > MAX_NON_FINITE_HALVINGS {
                    return (SolveStatus::NonFiniteEvaluation, f64::INFINITY, f64::NAN);
                }
                length *= 0.5;
            }
            for i in 0..n {
                work.w[i] += length * work.dw[i];
                work.v[i] += length * work.dv[i];
            }
            counts.iterations += 1;
            residual = natural_residual(self.lower, self.upper, self.z, self.f);
            merit = self.merit(work);
            let record = IterationRecord {
                iteration: counts.iterations,
                merit,
                residual,
                step_length: length,
                regularization: 0.0,
                step: StepKind::InteriorPoint,
                line_search_trials: trials,
            };
            interrupted = each(&record, self.z, self.f).is_break();
        }
    }

    /// Moves the start strictly inside the bounds.
    fn start_point(&mut self, kinds: &[BoundKind]) {
        for (i, &k) in kinds.iter().enumerate() {
            let (l, u) = (self.lower[i], self.upper[i]);
            let z = &mut self.z[i];
            match k {
                BoundKind::Free => {}
                BoundKind::Fixed => *z = l,
                BoundKind::Lower => *z = z.max(l + INTERIOR_START_OFFSET),
                BoundKind::Upper => *z = z.min(u - INTERIOR_START_OFFSET),
                BoundKind::Both => {
                    let offset = INTERIOR_START_OFFSET.min(0.25 * (u - l));
                    *z = z.clamp(l + offset, u - offset);
                }
            }
        }
    }

    /// The unscaled Fischer-Burmeister merit at the current iterate (what
    /// the report's `merit` means for the other method too).
    fn merit(&self, work: &mut InteriorWork) -> f64 {
        fischer::evaluate_phi(
            NcpFunction { lambda: 1.0 },
            &work.bounds,
            self.z,
            self.f,
            &mut work.phi,
        )
    }

    /// The predictor-corrector direction in `work.dz`, `work.dw`,
    /// `work.dv`; returns the step length (fraction to the boundary), or
    /// `None` if the linear system gave no finite solution, regularised or
    /// not.
    fn direction(&mut self, work: &mut InteriorWork, counts: &mut InteriorCounts) -> Option<f64> {
        let n = self.z.len();
        let (lower, upper, z, f) = (self.lower, self.upper, &*self.z, &*self.f);
        let slack_l = |i: usize| z[i] - lower[i];
        let slack_u = |i: usize| upper[i] - z[i];
        let mut products = 0.0;
        let mut bounded = 0usize;
        for i in 0..n {
            let k = work.bounds.kinds[i];
            let (has_l, has_u) = (k.has_lower(), k.has_upper());
            let mut d = 0.0;
            if has_l {
                d += work.w[i] / slack_l(i);
                products += slack_l(i) * work.w[i];
                bounded += 1;
            }
            if has_u {
                d += work.v[i] / slack_u(i);
                products += slack_u(i) * work.v[i];
                bounded += 1;
            }
            (work.diagonal[i], work.row_weight[i]) = if k == BoundKind::Fixed {
                (1.0, 0.0)
            } else {
                (d, 1.0)
            };
        }
        let mu = if bounded > 0 {
            products / bounded as f64
        } else {
            0.0
        };
        // Predictor: products aimed at 0, which makes the right side -F. A
        // singular matrix is regularised (`+ mu I`), as in the semismooth
        // method; past `regularization_max` the attempt ends.
        let settings = self.settings;
        self.matrix.use_pivot_slot(PivotSlot::Newton);
        let mut regularization = 0.0;
        loop {
            self.matrix
                .assemble(&work.diagonal, &work.row_weight, self.jac, regularization);
            for ((d, &k), &fi) in work.dz.iter_mut().zip(&work.bounds.kinds).zip(f) {
                *d = if k == BoundKind::Fixed { 0.0 } else { -fi };
            }
            counts.factorizations += 1;
            match self.matrix.factor_and_solve(&mut work.dz, false) {
                Ok(Factorization::Pivoted) => {
                    counts.pivoted += 1;
                    break;
                }
                Ok(Factorization::Refactored) => break,
                Err(_) => {
                    regularization = if regularization == 0.0 {
                        settings.regularization_initial
                    } else {
                        regularization * settings.regularization_increase
                    };
                    if regularization > settings.regularization_max {
                        return None;
                    }
                }
            }
        }
        self.multiplier_steps(work, None);
        let affine = self.max_step(work).min(1.0);
        let mut affine_products = 0.0;
        for i in 0..n {
            let k = work.bounds.kinds[i];
            if k.has_lower() {
                affine_products +=
                    (slack_l(i) + affine * work.dz[i]) * (work.w[i] + affine * work.dw[i]);
            }
            if k.has_upper() {
                affine_products +=
                    (slack_u(i) - affine * work.dz[i]) * (work.v[i] + affine * work.dv[i]);
            }
        }
        let sigma = if mu > 0.0 {
            (affine_products / bounded as f64 / mu)
                .clamp(0.0, 1.0)
                .powi(3)
        } else {
            0.0
        };

        // Corrector: products aimed at sigma mu minus the predictor's
        // second-order term, same matrix.
        let target = sigma * mu;
        std::mem::swap(&mut work.dz, &mut work.dz_affine);
        std::mem::swap(&mut work.dw, &mut work.dw_affine);
        std::mem::swap(&mut work.dv, &mut work.dv_affine);
        for (i, &fi) in f.iter().enumerate() {
            let k = work.bounds.kinds[i];
            if k == BoundKind::Fixed {
                work.dz[i] = 0.0;
                continue;
            }
            let mut r = -(fi - work.w[i] + work.v[i]);
            if k.has_lower() {
                let goal = target - work.dz_affine[i] * work.dw_affine[i];
                r += (goal - slack_l(i) * work.w[i]) / slack_l(i);
            }
            if k.has_upper() {
                let goal = target + work.dz_affine[i] * work.dv_affine[i];
                r -= (goal - slack_u(i) * work.v[i]) / slack_u(i);
            }
            work.dz[i] = r;
        }
        self.matrix
            .solve_with_last_factors(&mut work.dz, false)
            .ok()?;
        self.multiplier_steps(work, Some(target));
        let step = (INTERIOR_STEP_FRACTION * self.max_step(work)).min(1.0);
        step.is_finite().then_some(step)
    }

    /// `dw`, `dv` from `dz`: with the products aimed at 0 (predictor,
    /// `None`) or at `target` minus the predictor's second-order terms.
    fn multiplier_steps(&self, work: &mut InteriorWork, target: Option<f64>) {
        for i in 0..self.z.len() {
            let k = work.bounds.kinds[i];
            work.dw[i] = if k.has_lower() {
                let s = self.z[i] - self.lower[i];
                let goal = target.map_or(0.0, |t| t - work.dz_affine[i] * work.dw_affine[i]);
                (goal - s * work.w[i] - work.w[i] * work.dz[i]) / s
            } else {
                0.0
            };
            work.dv[i] = if k.has_upper() {
                let t = self.upper[i] - self.z[i];
                let goal = target.map_or(0.0, |g| g + work.dz_affine[i] * work.dv_affine[i]);
                (goal - t * work.v[i] + work.v[i] * work.dz[i]) / t
            } else {
                0.0
            };
        }
    }

    /// The longest step keeping slacks and multipliers nonnegative
    /// (infinite if nothing limits it).
    fn max_step(&self, work: &InteriorWork) -> f64 {
        let mut step = f64::INFINITY;
        let mut limit = |x: f64, dx: f64| {
            if dx < 0.0 {
                step = step.min(-x / dx);
            }
        };
        for i in 0..self.z.len() {
            let k = work.bounds.kinds[i];
            if k.has_lower() {
                limit(self.z[i] - self.lower[i], work.dz[i]);
                limit(work.w[i], work.dw[i]);
            }
            if k.has_upper() {
                limit(self.upper[i] - self.z[i], -work.dz[i]);
                limit(work.v[i], work.dv[i]);
            }
        }
        step
    }
}
