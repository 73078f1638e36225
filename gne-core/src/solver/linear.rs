//! The Newton matrix `H + mu I = diag(alpha) + diag(beta) J + mu I` in CSC
//! form and its sparse LU: symbolic analysis once per pattern, numeric
//! factorization per iteration in preallocated memory.

use faer::dyn_stack::StackReq;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::lu::{LuSymbolicParams, NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par};

use super::SolverError;
use super::pivoting::PivotingLu;
use super::refactor::{FactorValues, StaticLu};
use crate::float::{all_finite, max_abs};
use crate::mcp::JacobianPattern;
use crate::reserved::Reserved;

/// Why a Newton system gave no usable solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum LinearFailure {
    /// The LU found no nonzero pivot (the matrix is singular).
    Singular,
    /// The solution has NaN or infinite entries (e.g. a numerically
    /// singular matrix).
    NonFinite,
}

/// How a successful solve factorized the matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Factorization {
    /// Reused the previous pivot sequence ([`StaticLu::refactor`]).
    Refactored,
    /// A new pivoting factorization ([`PivotingLu`]).
    Pivoted,
}

/// Largest acceptable relative backward error `|H x - b| / (|H| |x| + |b|)`
/// of a solve with a reused pivot sequence; larger means the old pivots
/// have become unstable, and the matrix is factorized again with pivoting.
const REFACTOR_BACKWARD_ERROR: f64 = 1e-10;

/// Above this many multiply-adds per factor nonzero (and this size) the
/// factors are dense enough that faer's supernodal LU, with dense kernels,
/// beats the scalar refactorization (measured on the obstacle benchmark:
/// the ratio is about 4 at n = 100, 13 at n = 1 000 and 38 at n = 10 000,
/// where the supernodal LU was about 1.7x faster per iteration).
const SUPERNODAL_RATIO: f64 = 25.0;
const SUPERNODAL_MIN_DIM: usize = 2000;

/// faer's supernodal LU, pivoting at every factorization.
struct Supernodal {
    symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    memory: MemBuffer,
}

/// Which kind of matrix a factorization is for; each kind keeps its own
/// pivot sequence ([`NewtonMatrix::use_pivot_slot`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PivotSlot {
    /// Fischer-Burmeister Newton matrices (and the interior-point method's).
    Newton = 0,
    /// Active-set matrices: rows of the identity on the predicted bounds.
    ActiveSet = 1,
    /// The linearization at a solution, for sensitivities (kept apart so
    /// that computing sensitivities never changes a later solve's pivots).
    Linearization = 2,
}

/// One pivot sequence: the entries it covers and its refactorization.
#[derive(Clone)]
struct PivotSequence {
    /// Entries that have been nonzero since the pattern was built: the
    /// pivoting LU sees only these, so that the factors carry no fill from
    /// entries that are exactly zero (two thirds of the racing game's
    /// entries at a typical iterate: inactive constraints' rows and the
    /// Hessian terms of zero multipliers). A refactorization is valid only
    /// while every nonzero entry is active.
    active: Vec<bool>,
    /// The active entries in CSC form, for the pivoting LU, and their
    /// positions in `values`.
    active_ptr: Reserved<usize>,
    active_row: Reserved<usize>,
    active_val: Reserved<f64>,
    active_entry: Reserved<usize>,
    /// The entries outside the active set.
    inactive: Reserved<usize>,
    /// The entries outside the active set that are nonzero in the matrix
    /// being factorized (the refactorization's low-rank correction holds
    /// them).
    missing: Reserved<usize>,
    /// Columns of low-rank corrections summed over the refactorizations
    /// since the last pivoting one (see [`DEFERRED_PIVOTING_LIMIT`]).
    deferred: usize,
    /// Whether a solve with the current factors has passed the
    /// backward-error check (a pivoting factorization is trusted; a
    /// refactorization from [`NewtonMatrix::factor`] is checked by its
    /// first solve).
    checked: bool,
    pivoting: PivotingLu,
    refactor: StaticLu,
}

impl PivotSequence {
    fn new(n: usize, nnz: usize) -> Self {
        Self {
            active: vec![false; nnz],
            active_ptr: Reserved::with_capacity(n + 1),
            active_row: Reserved::with_capacity(nnz),
            active_val: Reserved::with_capacity(nnz),
            active_entry: Reserved::with_capacity(nnz),
            inactive: Reserved::with_capacity(nnz),
            missing: Reserved::with_capacity(nnz),
            deferred: 0,
            checked: false,
            pivoting: PivotingLu::with_dim(n, 4 * nnz),
            refactor: StaticLu::with_dim(n),
        }
    }
}

/// The pattern of `H` (that of `J` plus the diagonal), its values and its LU.
///
/// The fill-reducing column order (COLAMD) is computed once, here. Each
/// numeric factorization first tries the previous pivot sequence
/// ([`StaticLu`]); when a pivot is too small or the solve is inaccurate, a
/// threshold partial pivoting LU ([`PivotingLu`]) chooses a new row order,
/// keeping the old pivot rows wherever they are still acceptable.
#[derive(Clone)]
pub(crate) struct NewtonMatrix {
    n: usize,
    structure: SymbolicSparseColMat<usize>,
    values: Vec<f64>,
    /// Position in `values` of each Jacobian entry, in the Jacobian's order.
    jac_to_h: Vec<usize>,
    /// Position in `values` of each diagonal entry.
    diagonal: Vec<usize>,
    /// Positions of the diagonal entries outside the Jacobian's pattern.
    diagonal_only: Vec<usize>,
    /// Row of each Jacobian entry (copied, so that assembly needs no pattern).
    jac_rows: Vec<usize>,
    /// Column of each entry of `H`.
    entry_col: Vec<usize>,
    /// The absolute row sums of the assembled matrix.
    row_norms: Vec<f64>,
    /// The infinity norm of the assembled matrix (the largest row norm).
    norm: f64,
    /// Fill-reducing column order (COLAMD): column `order[j]` is eliminated
    /// at step `j`.
    order: Vec<usize>,
    /// Pivot sequences with their factors: one per kind of matrix the
    /// solver alternates between ([`PivotSlot`]), so that a step of one kind
    /// does not make the other kind's next factorization pivot again.
    sequences: [PivotSequence; 3],
    /// The sequence that the next factorization and solve use.
    slot: usize,
    /// Set once the factors turn out dense (see [`SUPERNODAL_RATIO`]).
    supernodal: Option<Supernodal>,
    /// Relative pivot tolerance of a refactorization: small, because the
    /// backward-error check catches inaccurate solves; mostly it rejects
    /// pivots that vanished after an active-set change.
    pivot_tolerance: f64,
    rhs_copy: Vec<f64>,
    /// The right side of ones that checks factors before a transposed solve.
    probe: Vec<f64>,
    /// `b - H x` of the last [`backward_error`](Self::backward_error).
    residual: Vec<f64>,
    scratch: Vec<f64>,
}

impl std::fmt::Debug for NewtonMatrix {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NewtonMatrix")
            .field("n", &self.n)
            .field("nnz", &self.values.len())
            .field(
                "factor_nnz",
                &self.sequences[self.slot].refactor.factor_nnz(),
            )
            .field(
                "multiply_adds",
                &self.sequences[self.slot].refactor.multiply_adds(),
            )
            .finish_non_exhaustive()
    }
}

impl NewtonMatrix {
    /// Builds the pattern of `H` and runs the symbolic LU analysis, with the
    /// column order computed from `ordering` (a pattern of the same
    /// dimension, see [`Solver::with_ordering_hint`](super::Solver::with_ordering_hint);
    /// `pattern` itself if `None`).
    pub(crate) fn new(
        pattern: &JacobianPattern,
        ordering: Option<&JacobianPattern>,
    ) -> Result<Self, SolverError> {
        let n = pattern.dim();
        let (jp, jr) = (pattern.col_ptrs(), pattern.row_indices());
        let mut col_ptrs = Vec::with_capacity(n + 1);
        let mut rows = Vec::with_capacity(pattern.nnz() + n);
        let mut jac_to_h = Vec::with_capacity(pattern.nnz());
        let mut diagonal = vec![0usize; n];
        let mut diagonal_only = Vec::new();
        col_ptrs.push(0);
        for j in 0..n {
            let mut diagonal_done = false;
            for &i in &jr[jp[j]..jp[j + 1]] {
                if !diagonal_done && i >= j {
                    if i > j {
                        diagonal[j] = rows.len();
                        diagonal_only.push(rows.len());
                        rows.push(j);
                    }
                    diagonal_done = true;
                }
                if i == j {
                    diagonal[j] = rows.len();
                }
                jac_to_h.push(rows.len());
                rows.push(i);
            }
            if !diagonal_done {
                diagonal[j] = rows.len();
                diagonal_only.push(rows.len());
                rows.push(j);
            }
            col_ptrs.push(rows.len());
        }
        let nnz = rows.len();
        let entry_col = (0..n)
            .flat_map(|j| std::iter::repeat_n(j, col_ptrs[j + 1] - col_ptrs[j]))
            .collect();
        let structure = SymbolicSparseColMat::new_checked(n, n, col_ptrs, None, rows);
        let order = match ordering {
            Some(hint) => column_order(&with_diagonal(hint))?,
            None => column_order(&structure)?,
        };
        Ok(Self {
            n,
            structure,
            values: vec![0.0; nnz],
            jac_to_h,
            diagonal,
            diagonal_only,
            jac_rows: jr.to_vec(),
            entry_col,
            row_norms: vec![0.0; n],
            norm: 0.0,
            order,
            sequences: [
                PivotSequence::new(n, nnz),
                PivotSequence::new(n, nnz),
                PivotSequence::new(n, nnz),
            ],
            slot: PivotSlot::Newton as usize,
            supernodal: None,
            pivot_tolerance: 1e-6,
            rhs_copy: vec![0.0; n],
            probe: vec![0.0; n],
            residual: vec![0.0; n],
            scratch: vec![0.0; n],
        })
    }

    /// Structural nonzeros of `H`.
    pub(crate) fn nnz(&self) -> usize {
        self.values.len()
    }

    /// Selects the pivot sequence of the next factorizations and solves.
    pub(crate) fn use_pivot_slot(&mut self, slot: PivotSlot) {
        self.slot = slot as usize;
    }

    /// Nonzeros of `L` and `U` of the current pivot sequence (0 before the
    /// first factorization).
    pub(crate) fn factor_nnz(&self) -> usize {
        if self.sequences[self.slot].refactor.is_loaded() {
            self.sequences[self.slot].refactor.factor_nnz()
        } else {
            0
        }
    }

    /// Multiply-adds of one refactorization with the current pivot sequence.
    pub(crate) fn multiply_adds(&self) -> usize {
        if self.sequences[self.slot].refactor.is_loaded() {
            self.sequences[self.slot].refactor.multiply_adds()
        } else {
            0
        }
    }

    /// Writes `diag(alpha) + diag(beta) J + mu I` into the values.
    pub(crate) fn assemble(&mut self, alpha: &[f64], beta: &[f64], jac: &[f64], mu: f64) {
        let n = self.n;
        assert!(alpha.len() == n && beta.len() == n && jac.len() == self.jac_to_h.len());
        let values = self.values.as_mut_slice();
        // Every position is a Jacobian entry (overwritten below) or a
        // diagonal outside the Jacobian's pattern.
        for &pos in &self.diagonal_only {
            values[pos] = 0.0;
        }
        for ((&pos, &row), &v) in self.jac_to_h.iter().zip(&self.jac_rows).zip(jac) {
            // SAFETY: `pos < values.len()` and `row < n` by construction in
            // `new` (positions of `H`, rows of the pattern); `beta.len() == n`.
            unsafe { *values.get_unchecked_mut(pos) = *beta.get_unchecked(row) * v };
        }
        for (&pos, &a) in self.diagonal.iter().zip(alpha) {
            values[pos] += a + mu;
        }
        let row_norms = self.row_norms.as_mut_slice();
        assert_eq!(row_norms.len(), n);
        row_norms.fill(0.0);
        for (&row, &v) in self.structure.row_idx().iter().zip(values.iter()) {
            // SAFETY: the structure's rows are `< n` (checked when built).
            unsafe { *row_norms.get_unchecked_mut(row) += v.abs() };
        }
        self.norm = max_abs(row_norms);
    }

    /// Factorizes the assembled matrix and overwrites `rhs` with the
    /// solution of `(H + mu I) x = rhs`.
    ///
    /// With `allow_supernodal`, matrices with dense factors go to faer's
    /// supernodal LU, which is faster there but allocates inside faer.
    pub(crate) fn factor_and_solve(
        &mut self,
        rhs: &mut [f64],
        allow_supernodal: bool,
    ) -> Result<Factorization, LinearFailure> {
        if self.n == 0 {
            return Ok(Factorization::Refactored);
        }
        if let Some(supernodal) = self.supernodal.as_mut().filter(|_| allow_supernodal) {
            return supernodal.factor_and_solve(self.structure.as_ref(), &self.values, rhs);
        }
        if self.refactor() && self.solve_and_check(rhs) {
            return Ok(Factorization::Refactored);
        }
        self.pivot()?;
        if allow_supernodal
            && self.n >= SUPERNODAL_MIN_DIM
            && self.sequences[self.slot].refactor.multiply_adds() as f64
                > SUPERNODAL_RATIO * self.sequences[self.slot].refactor.factor_nnz() as f64
        {
            if self.supernodal.is_none() {
                self.supernodal = Supernodal::new(self.structure.as_ref());
            }
            if let Some(supernodal) = self.supernodal.as_mut() {
                return supernodal.factor_and_solve(self.structure.as_ref(), &self.values, rhs);
            }
        }
        self.sequences[self.slot]
            .refactor
            .solve(rhs, &mut self.scratch);
        if all_finite(rhs) {
            Ok(Factorization::Pivoted)
        } else {
            Err(LinearFailure::NonFinite)
        }
    }

    /// Factorizes the assembled matrix without solving: with the previous
    /// pivot sequence where it refactorizes, else by pivoting. A
    /// refactorization is checked by the first solve with it
    /// ([`solve_with_last_factors`](Self::solve_with_last_factors) or the
    /// transposed one), which pivots if its backward error is too large.
    pub(crate) fn factor(&mut self) -> Result<Factorization, LinearFailure> {
        if self.n == 0 {
            return Ok(Factorization::Refactored);
        }
        if self.refactor() {
            self.sequences[self.slot].checked = false;
            return Ok(Factorization::Refactored);
        }
        self.pivot()?;
        Ok(Factorization::Pivoted)
    }

    /// Solves with the refactorized factors and checks the backward error
    /// (after refinement); `false`, with `rhs` restored, if it is too large.
    fn solve_and_check(&mut self, rhs: &mut [f64]) -> bool {
        self.rhs_copy.copy_from_slice(rhs);
        let sequence = &mut self.sequences[self.slot];
        sequence.refactor.solve(rhs, &mut self.scratch);
        if self.refine(rhs) <= REFACTOR_BACKWARD_ERROR {
            let sequence = &mut self.sequences[self.slot];
            sequence.deferred += sequence.refactor.correction_rank();
            sequence.checked = true;
            return true;
        }
        rhs.copy_from_slice(&self.rhs_copy);
        false
    }

    /// Checks factors from [`factor`](Self::factor) that no solve has
    /// checked yet, pivoting if they fail: with `rhs` itself (then solved,
    /// `true`) or, for a transposed solve, a right side of ones (`false`).
    /// Ones rather than zeros, because `x = 0` passes any check.
    fn check_factors(&mut self, rhs: &mut [f64], transposed: bool) -> Result<bool, LinearFailure> {
        if self.sequences[self.slot].checked {
            return Ok(false);
        }
        if transposed {
            let mut probe = std::mem::take(&mut self.probe);
            probe.fill(1.0);
            let checked = self.solve_and_check(&mut probe);
            self.probe = probe;
            if !checked {
                self.pivot()?;
            }
            return Ok(false);
        }
        if self.solve_and_check(rhs) {
            return Ok(true);
        }
        self.pivot()?;
        Ok(false)
    }

    /// Overwrites `rhs` with the solution for the matrix of the last
    /// successful [`factor_and_solve`](Self::factor_and_solve), without
    /// factorizing again (a chord step). `Err` if there are no reusable
    /// factors (none yet, or the supernodal LU holds them) or the solution
    /// is not finite.
    pub(crate) fn solve_with_last_factors(
        &mut self,
        rhs: &mut [f64],
        allow_supernodal: bool,
    ) -> Result<(), LinearFailure> {
        if self.n == 0 {
            return Ok(());
        }
        if !self.sequences[self.slot].refactor.is_loaded()
            || (allow_supernodal && self.supernodal.is_some())
        {
            return Err(LinearFailure::Singular);
        }
        if self.check_factors(rhs, false)? {
            return Ok(());
        }
        self.sequences[self.slot]
            .refactor
            .solve(rhs, &mut self.scratch);
        if all_finite(rhs) {
            Ok(())
        } else {
            Err(LinearFailure::NonFinite)
        }
    }

    /// Overwrites `rhs` with the solution of `H' x = rhs` for the matrix of
    /// the last successful [`factor_and_solve`](Self::factor_and_solve)
    /// without the supernodal LU (an adjoint solve). `Err` as
    /// [`solve_with_last_factors`](Self::solve_with_last_factors).
    pub(crate) fn solve_transposed_with_last_factors(
        &mut self,
        rhs: &mut [f64],
    ) -> Result<(), LinearFailure> {
        if self.n == 0 {
            return Ok(());
        }
        if !self.sequences[self.slot].refactor.is_loaded() {
            return Err(LinearFailure::Singular);
        }
        self.check_factors(rhs, true)?;
        self.sequences[self.slot]
            .refactor
            .solve_transposed(rhs, &mut self.scratch);
        if all_finite(rhs) {
            Ok(())
        } else {
            Err(LinearFailure::NonFinite)
        }
    }

    /// Refactorizes with the current pivot sequence, replacing small pivots
    /// and taking nonzero entries outside the active set into the low-rank
    /// correction; `false` if the sequence cannot (or should no longer) be
    /// used and a pivoting factorization is due.
    fn refactor(&mut self) -> bool {
        let sequence = &mut self.sequences[self.slot];
        if !sequence.refactor.is_loaded() {
            return false;
        }
        // NaN counts as nonzero: the correction then fails to prepare.
        sequence.missing.clear();
        sequence.missing.extend(
            sequence
                .inactive
                .iter()
                .copied()
                .filter(|&k| self.values[k] != 0.0),
        );
        if sequence
            .refactor
            .refactor(&self.values, self.pivot_tolerance)
            .is_err()
        {
            return false;
        }
        let rows = self.structure.row_idx();
        for &k in &sequence.missing {
            if sequence
                .refactor
                .add_missing_entry(rows[k], self.entry_col[k], self.values[k])
                .is_err()
            {
                return false;
            }
        }
        sequence.deferred + sequence.refactor.correction_rank() <= DEFERRED_PIVOTING_LIMIT
            && sequence.refactor.prepare_correction().is_ok()
    }

    /// A pivoting factorization, whose pivot order and factor patterns the
    /// refactorization then reuses.
    fn pivot(&mut self) -> Result<(), LinearFailure> {
        self.sequences[self.slot].deferred = 0;
        self.sequences[self.slot].checked = true;
        self.sequences[self.slot].missing.clear();
        let (cp, ri) = (self.structure.col_ptr(), self.structure.row_idx());
        // NaN counts as nonzero, so that the pivoting LU sees it and fails.
        for (a, &v) in self.sequences[self.slot]
            .active
            .iter_mut()
            .zip(&self.values)
        {
            *a |= v != 0.0;
        }
        self.sequences[self.slot].active_ptr.clear();
        self.sequences[self.slot].active_row.clear();
        self.sequences[self.slot].active_val.clear();
        self.sequences[self.slot].active_entry.clear();
        self.sequences[self.slot].inactive.clear();
        self.sequences[self.slot].active_ptr.push(0);
        for j in 0..self.n {
            for (k, &row) in ri.iter().enumerate().take(cp[j + 1]).skip(cp[j]) {
                if self.sequences[self.slot].active[k] {
                    self.sequences[self.slot].active_row.push(row);
                    self.sequences[self.slot].active_val.push(self.values[k]);
                    self.sequences[self.slot].active_entry.push(k);
                } else {
                    self.sequences[self.slot].inactive.push(k);
                }
            }
            self.sequences[self.slot]
                .active_ptr
                .push(self.sequences[self.slot].active_row.len());
        }
        self.sequences[self.slot]
            .pivoting
            .factor(
                &self.sequences[self.slot].active_ptr,
                &self.sequences[self.slot].active_row,
                &self.sequences[self.slot].active_val,
                &self.order,
                PIVOT_PREFERENCE,
            )
            .map_err(|_| LinearFailure::Singular)?;
        let p = &self.sequences[self.slot].pivoting;
        // The pivoting LU's own numbers: no second factorization.
        self.sequences[self.slot].refactor.load_structure(
            &p.row_step,
            &self.order,
            (
                &self.sequences[self.slot].active_ptr,
                &self.sequences[self.slot].active_entry,
                &self.sequences[self.slot].active_row,
            ),
            (&p.l_ptr, &p.l_row),
            (&p.u_ptr, &p.u_row),
            Some(FactorValues {
                l: &p.l_val,
                u: &p.u_val,
                pivots: &p.u_diag,
            }),
        );
        Ok(())
    }

    /// The backward error of the solution `x` of a refactorization, after
    /// up to [`MAX_REFINEMENTS`] steps of iterative refinement while it is
    /// above [`REFACTOR_BACKWARD_ERROR`] but shrinking.
    fn refine(&mut self, x: &mut [f64]) -> f64 {
        let mut error = self.backward_error(x);
        for _ in 0..MAX_REFINEMENTS {
            if error <= REFACTOR_BACKWARD_ERROR || error > REFINABLE_BACKWARD_ERROR {
                break;
            }
            let sequence = &mut self.sequences[self.slot];
            sequence
                .refactor
                .solve(&mut self.residual, &mut self.scratch);
            for (xi, &d) in x.iter_mut().zip(&self.residual) {
                *xi += d;
            }
            let refined = self.backward_error(x);
            // A NaN error is not smaller: the loop ends, and the check rejects it.
            let improved = refined < error;
            error = refined;
            if !improved {
                break;
            }
        }
        error
    }

    /// `|H x - b|_inf / (|H|_inf |x|_inf + |b|_inf)` with `b` in `rhs_copy`;
    /// leaves `b - H x` in `residual`.
    fn backward_error(&mut self, x: &[f64]) -> f64 {
        let r = &mut self.residual;
        r.copy_from_slice(&self.rhs_copy);
        // The other entries are zero.
        let sequence = &self.sequences[self.slot];
        let (cp, ri, entry) = (
            &sequence.active_ptr,
            &sequence.active_row,
            &sequence.active_entry,
        );
        assert!(r.len() == self.n && x.len() == self.n && cp.len() == self.n + 1);
        debug_assert!(ri.iter().all(|&i| i < self.n));
        debug_assert!(entry.iter().all(|&k| k < self.values.len()));
        for (j, &xj) in x.iter().enumerate() {
            let range = cp[j]..cp[j + 1];
            for (&i, &k) in ri[range.clone()].iter().zip(&entry[range]) {
                // SAFETY: the active rows are rows of the structure (`< n`)
                // and the active entries positions in `values`, both taken
                // from the structure in `pivot`.
                unsafe { *r.get_unchecked_mut(i) -= *self.values.get_unchecked(k) * xj };
            }
        }
        let rows = self.structure.row_idx();
        for &k in &sequence.missing {
            r[rows[k]] -= self.values[k] * x[self.entry_col[k]];
        }
        // `f64::max` drops a NaN operand; these maxima must keep it.
        let residual = max_abs(r);
        let h_norm = self.norm;
        let x_norm = max_abs(x);
        let b_norm = max_abs(&self.rhs_copy);
        let scale = h_norm * x_norm + b_norm;
        if residual.is_nan() || scale.is_nan() {
            return f64::INFINITY;
        }
        if scale == 0.0 { 0.0 } else { residual / scale }
    }
}

/// The pattern of `pattern` plus the diagonal, as a faer structure.
fn with_diagonal(pattern: &JacobianPattern) -> SymbolicSparseColMat<usize> {
    let n = pattern.dim();
    let (cp, ri) = (pattern.col_ptrs(), pattern.row_indices());
    let mut col_ptrs = Vec::with_capacity(n + 1);
    let mut rows = Vec::with_capacity(pattern.nnz() + n);
    col_ptrs.push(0);
    for j in 0..n {
        let column = &ri[cp[j]..cp[j + 1]];
        let at = column.partition_point(|&i| i < j);
        rows.extend_from_slice(&column[..at]);
        if column.get(at) != Some(&j) {
            rows.push(j);
        }
        rows.extend_from_slice(&column[at..]);
        col_ptrs.push(rows.len());
    }
    SymbolicSparseColMat::new_checked(n, n, col_ptrs, None, rows)
}

/// Refactorizations with the same pivot sequence may carry low-rank
/// corrections of at most this many columns in total (each a triangular
/// solve, a pivoting factorization about 25-35 of them) before the next
/// one pivots again: a pivot or an entry that stays bad is then repaired
/// once instead of corrected for ever. Measured on the racing game with
/// 16, 64, 100, 200 and 1000 (docs/performance.md, twelfth round): 16 and
/// 64 pivoted again too early at N = 80, 100-1000 were alike.
const DEFERRED_PIVOTING_LIMIT: usize = 1000;

/// At most this many steps of iterative refinement for a refactorization's
/// solve, and only from a backward error below [`REFINABLE_BACKWARD_ERROR`]:
/// each step costs a solve and a residual, a new pivoting factorization
/// about 30 solves.
const MAX_REFINEMENTS: usize = 2;
const REFINABLE_BACKWARD_ERROR: f64 = 1e-4;

/// A pivoting factorization keeps a column's previous pivot row while it is
/// at least this fraction of the largest candidate: the pivot sequence, its
/// fill and the refactorization's acceptance then change little between
/// factorizations (measured on the racing game at N = 10..80: 0.1 gave the
/// least fill and the fewest rejected refactorizations among 1, 0.5, 0.1,
/// 0.01; the backward-error check of each solve guards the accuracy).
const PIVOT_PREFERENCE: f64 = 0.1;

/// COLAMD (from faer's symbolic LU analysis): a column order whose LU fill
/// under any row pivoting is bounded by the Cholesky factor of `H' H`,
/// which for a stage-structured game grows linearly with the horizon.
fn column_order(structure: &SymbolicSparseColMat<usize>) -> Result<Vec<usize>, SolverError> {
    if structure.nrows() == 0 {
        return Ok(Vec::new());
    }
    let params = LuSymbolicParams {
        supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SIMPLICIAL,
        ..Default::default()
    };
    let symbolic = factorize_symbolic_lu(structure.as_ref(), params).map_err(|e| {
        SolverError::SymbolicAnalysis {
            message: format!("{e:?}"),
        }
    })?;
    Ok(symbolic.col_perm().arrays().0.to_vec())
}

impl Clone for Supernodal {
    /// The analysis and the factors are copied; the scratch space is
    /// allocated anew (its contents do not outlive a call, and like any
    /// clone's allocation, a failure aborts).
    fn clone(&self) -> Self {
        Self {
            symbolic: self.symbolic.clone(),
            numeric: self.numeric.clone(),
            memory: MemBuffer::new(Self::scratch(&self.symbolic)),
        }
    }
}

impl Supernodal {
    /// The symbolic analysis for the supernodal LU; `None` if faer fails
    /// (then the solver keeps the refactorization).
    fn new(structure: faer::sparse::SymbolicSparseColMatRef<'_, usize>) -> Option<Self> {
        let params = LuSymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let symbolic = factorize_symbolic_lu(structure, params).ok()?;
        Some(Self {
            memory: MemBuffer::try_new(Self::scratch(&symbolic)).ok()?,
            symbolic,
            numeric: NumericLu::new(),
        })
    }

    /// The scratch space the numeric LU and its solve need.
    fn scratch(symbolic: &SymbolicLu<usize>) -> StackReq {
        StackReq::any_of(&[
            symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
        ])
    }

    fn factor_and_solve(
        &mut self,
        structure: faer::sparse::SymbolicSparseColMatRef<'_, usize>,
        values: &[f64],
        rhs: &mut [f64],
    ) -> Result<Factorization, LinearFailure> {
        let n = rhs.len();
        let matrix = SparseColMatRef::new(structure, values);
        let lu = self
            .symbolic
            .factorize_numeric_lu(
                &mut self.numeric,
                matrix,
                Par::Seq,
                MemStack::new(&mut self.memory),
                Default::default(),
            )
            .map_err(|_| LinearFailure::Singular)?;
        lu.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(rhs, n, 1),
            Par::Seq,
            MemStack::new(&mut self.memory),
        );
        if all_finite(rhs) {
            Ok(Factorization::Pivoted)
        } else {
            Err(LinearFailure::NonFinite)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::refactor::MAX_CORRECTION_RANK;

    /// Solves with `H = J` (alpha = 0, beta = 1) and checks `|H x - b|`.
    fn solve_and_check(
        matrix: &mut NewtonMatrix,
        pattern: &JacobianPattern,
        jac: &[f64],
    ) -> Factorization {
        let n = pattern.dim();
        matrix.assemble(&vec![0.0; n], &vec![1.0; n], jac, 0.0);
        let b: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
        let mut x = b.clone();
        let factorization = matrix.factor_and_solve(&mut x, false).unwrap();
        let mut r = b;
        for (k, (i, j)) in pattern.entries().enumerate() {
            r[i] -= jac[k] * x[j];
        }
        assert!(max_abs(&r) < 1e-12, "residual {r:?}");
        factorization
    }

    /// A dense 3 x 3 pattern, and values with `corner` on the diagonal of
    /// the first column eliminated (`first`), 4 elsewhere on it.
    fn corner_pattern() -> JacobianPattern {
        let entries: Vec<(usize, usize)> =
            (0..3).flat_map(|i| (0..3).map(move |j| (i, j))).collect();
        JacobianPattern::from_entries(3, &entries).unwrap()
    }

    fn corner_values(pattern: &JacobianPattern, first: usize, corner: f64) -> Vec<f64> {
        pattern
            .entries()
            .map(|(i, j)| match (i, j) {
                _ if i == j && i == first => corner,
                _ if i == j => 4.0,
                _ => 1.0 + 0.5 * (i + 2 * j) as f64,
            })
            .collect()
    }

    /// `|b - J x|_inf`, or `|b - J' x|_inf` with `transposed`.
    fn residual_norm(
        pattern: &JacobianPattern,
        jac: &[f64],
        x: &[f64],
        b: &[f64],
        transposed: bool,
    ) -> f64 {
        let mut r = b.to_vec();
        for (k, (i, j)) in pattern.entries().enumerate() {
            if transposed {
                r[j] -= jac[k] * x[i];
            } else {
                r[i] -= jac[k] * x[j];
            }
        }
        max_abs(&r)
    }

    /// Entries that were zero when the pivot sequence was chosen, and so
    /// left out of the factors' patterns, are not lost when they become
    /// nonzero: in a few columns the refactorization's low-rank correction
    /// takes them, in more a new pivoting factorization.
    #[test]
    fn entries_that_become_nonzero_are_not_lost() {
        let n = MAX_CORRECTION_RANK + 4;
        let entries: Vec<(usize, usize)> =
            (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).collect();
        let pattern = JacobianPattern::from_entries(n, &entries).unwrap();
        let mut matrix = NewtonMatrix::new(&pattern, None).unwrap();
        let values = |nonzero: &dyn Fn(usize, usize) -> bool| -> Vec<f64> {
            pattern
                .entries()
                .map(|(i, j)| match (i, j) {
                    _ if i == j => 5.0 + i as f64,
                    _ if nonzero(i, j) => 1.0 / (1 + i + 2 * j) as f64,
                    _ => 0.0,
                })
                .collect()
        };
        // Diagonal with one off-diagonal pair, then three more entries in
        // two columns, then dense.
        let pair = |i, j| matches!((i, j), (0, 3) | (3, 0));
        let sparse = values(&pair);
        let few = values(&|i, j| pair(i, j) || matches!((i, j), (5, 1) | (7, 1) | (2, 6)));
        let dense = values(&|_, _| true);
        assert_eq!(
            solve_and_check(&mut matrix, &pattern, &sparse),
            Factorization::Pivoted
        );
        let sparse_nnz = matrix.factor_nnz();
        assert_eq!(
            solve_and_check(&mut matrix, &pattern, &few),
            Factorization::Refactored
        );
        assert_eq!(matrix.factor_nnz(), sparse_nnz, "corrected, not pivoted");
        assert_eq!(
            solve_and_check(&mut matrix, &pattern, &dense),
            Factorization::Pivoted
        );
        assert!(matrix.factor_nnz() > sparse_nnz);
        // The active set only grows: the sparse matrix refactorizes.
        assert_eq!(
            solve_and_check(&mut matrix, &pattern, &sparse),
            Factorization::Refactored
        );
    }

    /// A pivot of the old sequence that vanishes is replaced and corrected,
    /// not pivoted again, and the solves (plain, chord and transposed) are
    /// those of the matrix itself; a pivot that stays bad is repaired by a
    /// new pivoting factorization once the corrections add up to
    /// [`DEFERRED_PIVOTING_LIMIT`] columns.
    #[test]
    fn vanishing_pivots_are_corrected_then_repaired() {
        let pattern = corner_pattern();
        let mut matrix = NewtonMatrix::new(&pattern, None).unwrap();
        let first = matrix.order[0];
        let values = |corner: f64| corner_values(&pattern, first, corner);
        // The first column eliminated keeps its diagonal pivot while it is
        // large; then it vanishes.
        assert_eq!(
            solve_and_check(&mut matrix, &pattern, &values(4.0)),
            Factorization::Pivoted
        );
        let vanishing = values(1e-13);
        assert_eq!(
            solve_and_check(&mut matrix, &pattern, &vanishing),
            Factorization::Refactored
        );
        assert_eq!(matrix.sequences[matrix.slot].refactor.correction_rank(), 1);
        let b = [0.5, -1.0, 2.0];
        let residual =
            |x: &[f64], transposed: bool| residual_norm(&pattern, &vanishing, x, &b, transposed);
        let mut x = b;
        matrix.solve_with_last_factors(&mut x, false).unwrap();
        assert!(residual(&x, false) < 1e-12);
        let mut y = b;
        matrix.solve_transposed_with_last_factors(&mut y).unwrap();
        assert!(residual(&y, true) < 1e-12);
        // The same matrix again and again: corrected until the limit, then
        // pivoted, and the new sequence needs no correction.
        let mut kinds = Vec::new();
        for _ in 0..DEFERRED_PIVOTING_LIMIT + 2 {
            kinds.push(solve_and_check(&mut matrix, &pattern, &vanishing));
        }
        let first_pivot = kinds.iter().position(|&k| k == Factorization::Pivoted);
        assert_eq!(first_pivot, Some(DEFERRED_PIVOTING_LIMIT - 1), "{kinds:?}");
        assert_eq!(kinds.last(), Some(&Factorization::Refactored));
        assert_eq!(matrix.sequences[matrix.slot].refactor.correction_rank(), 0);
    }

    /// Factors from [`NewtonMatrix::factor`] that reused a pivot sequence
    /// are checked by their first solve (plain or transposed): where the
    /// reused pivots lost accuracy, that solve pivots and still solves the
    /// matrix itself; factors that pass stay.
    #[test]
    fn unchecked_factors_are_checked_by_their_first_solve() {
        let n = 3;
        let pattern = corner_pattern();
        let b = [0.5, -1.0, 2.0];
        for transposed in [false, true] {
            let mut matrix = NewtonMatrix::new(&pattern, None).unwrap();
            // Any nonzero pivot is accepted, so that only the check sees
            // the loss of accuracy.
            matrix.pivot_tolerance = 0.0;
            let first = matrix.order[0];
            let values = |corner: f64| corner_values(&pattern, first, corner);
            let residual = |jac: &[f64], x: &[f64]| residual_norm(&pattern, jac, x, &b, transposed);
            let solve = |matrix: &mut NewtonMatrix, x: &mut [f64]| {
                if transposed {
                    matrix.solve_transposed_with_last_factors(x).unwrap();
                } else {
                    matrix.solve_with_last_factors(x, false).unwrap();
                }
            };
            let (n1, b1) = (vec![0.0; n], vec![1.0; n]);
            matrix.assemble(&n1, &b1, &values(4.0), 0.0);
            assert_eq!(matrix.factor(), Ok(Factorization::Pivoted));
            // Accurate reused pivots: refactorized, and kept by the check.
            let good = values(3.0);
            matrix.assemble(&n1, &b1, &good, 0.0);
            assert_eq!(matrix.factor(), Ok(Factorization::Refactored));
            let mut x = b;
            solve(&mut matrix, &mut x);
            assert!(residual(&good, &x) < 1e-12);
            assert!(matrix.sequences[matrix.slot].checked);
            // A vanished pivot, accepted: the factors alone are wrong...
            let bad = values(1e-13);
            matrix.assemble(&n1, &b1, &bad, 0.0);
            assert_eq!(matrix.factor(), Ok(Factorization::Refactored));
            assert!(!matrix.sequences[matrix.slot].checked);
            let mut unchecked = b;
            let mut scratch = vec![0.0; n];
            let lu = &mut matrix.sequences[matrix.slot].refactor;
            if transposed {
                lu.solve_transposed(&mut unchecked, &mut scratch);
            } else {
                lu.solve(&mut unchecked, &mut scratch);
            }
            assert!(
                residual(&bad, &unchecked) > 1e-6,
                "the test needs bad factors"
            );
            // ...and the first solve finds out, pivots, and solves.
            let mut x = b;
            solve(&mut matrix, &mut x);
            assert!(residual(&bad, &x) < 1e-12, "{transposed}");
            assert!(matrix.sequences[matrix.slot].checked);
        }
    }

    /// The transposed solve with the factors of a matrix that needs row
    /// pivoting (a zero diagonal) and a column order: `|H' x - b|` small.
    #[test]
    fn transposed_solves_invert_the_transpose() {
        let n = 5;
        let entries: Vec<(usize, usize)> = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .filter(|&(i, j)| i == j || (i + 2 * j) % 3 == 0 || j == (i + 1) % n)
            .collect();
        let pattern = JacobianPattern::from_entries(n, &entries).unwrap();
        let mut matrix = NewtonMatrix::new(&pattern, None).unwrap();
        let jac: Vec<f64> = pattern
            .entries()
            .map(|(i, j)| match (i, j) {
                (0, 0) => 0.0,
                _ if i == j => 1.0 + i as f64,
                _ => 0.7 + 0.1 * (i * n + j) as f64,
            })
            .collect();
        matrix.assemble(&vec![0.0; n], &vec![1.0; n], &jac, 0.0);
        let mut x = vec![0.0; n];
        matrix.factor_and_solve(&mut x, false).unwrap();
        let b: Vec<f64> = (0..n).map(|i| 1.0 - 0.3 * i as f64).collect();
        let mut y = b.clone();
        matrix.solve_transposed_with_last_factors(&mut y).unwrap();
        let mut r = b;
        for (k, (i, j)) in pattern.entries().enumerate() {
            r[j] -= jac[k] * y[i];
        }
        assert!(max_abs(&r) < 1e-12, "residual {r:?}");
    }
}
