//! Sparse LU refactorization with a fixed pivot sequence.
//!
//! The Newton matrices of one solve share a pattern and usually have
//! similar values, so the row and column order chosen by one pivoting
//! factorization (faer's) is usually good for the next ones too. This module
//! keeps that order and the resulting structure of `L` and `U`, and
//! recomputes only the numbers: a left-looking LU over a fixed pattern, with
//! no graph search and no allocation.
//!
//! A pivot that became too small relative to its column is replaced by the
//! largest entry below it, and a few entries that are nonzero outside the
//! patterns are left out; the difference is a low-rank correction
//! ([`super::lowrank`]) that the solves apply, so that they are exact for
//! the matrix itself. With too many such columns, or a non-finite value,
//! the refactorization is rejected and the caller pivots again.

use super::lowrank::{LowRank, RankExceeded, SingularCapacitance};
use crate::float::max_keep_nan;
use crate::reserved::Reserved;

/// Most columns of a refactorization's low-rank correction: replaced
/// pivots plus columns with entries outside the patterns. Each costs one
/// triangular solve when the factors are computed; a pivoting
/// factorization costs about 25-35 of them on the racing game (measured
/// with 8, 16, 32 and 64 columns: 16 was as fast as any, docs/performance.md).
pub(crate) const MAX_CORRECTION_RANK: usize = 16;

/// `P A Q = L U` with fixed `P`, `Q` and fixed patterns of `L` and `U`;
/// with a few pivots replaced or entries missing from the patterns,
/// `P A Q = L U + (low-rank correction)` (see [`StaticLu::refactor`]).
#[derive(Debug, Clone, Default)]
pub(crate) struct StaticLu {
    n: usize,
    /// Pivot position of each original row (`P`).
    row_position: Vec<usize>,
    /// Original column eliminated at each step (`Q`), and its inverse.
    step_column: Vec<usize>,
    column_step: Vec<usize>,
    /// The matrix entries the patterns cover, by step: index into the
    /// values, and row as a pivot position (so that loading a column is
    /// one gather and one scatter).
    a_ptr: Vec<usize>,
    a_entry: Vec<usize>,
    a_pos: Vec<usize>,
    factors: Triangles,
    /// `P A Q - L U`: the replaced pivots and the entries outside the patterns.
    correction: LowRank,
    /// Dense scratch in pivot order; all zero between calls.
    work: Vec<f64>,
    /// One column of `U` while it is sorted by row.
    sort_scratch: Reserved<(usize, f64)>,
    /// Whether a structure is loaded.
    loaded: bool,
}

/// The triangular factors, in step numbering (rows as pivot positions).
#[derive(Debug, Clone, Default)]
struct Triangles {
    n: usize,
    /// Strictly lower part of `L` (unit diagonal), by step.
    l_ptr: Vec<usize>,
    l_row: Vec<usize>,
    l_val: Vec<f64>,
    /// Strictly upper part of `U`, by step, rows in increasing order (a
    /// valid elimination order for a left-looking LU).
    u_ptr: Vec<usize>,
    u_row: Vec<usize>,
    u_val: Vec<f64>,
    u_diag: Vec<f64>,
}

/// The numbers of a factorization, for [`StaticLu::load_structure`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct FactorValues<'a> {
    /// Strictly lower `L`, in the order of its pattern.
    pub(crate) l: &'a [f64],
    /// Strictly upper `U`, in the order of its pattern.
    pub(crate) u: &'a [f64],
    /// The diagonal of `U`.
    pub(crate) pivots: &'a [f64],
}

/// The fixed pivot sequence no longer gives acceptable pivots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct PivotRejected;

impl StaticLu {
    pub(crate) fn with_dim(n: usize) -> Self {
        Self {
            n,
            factors: Triangles {
                n,
                ..Default::default()
            },
            correction: LowRank::with_dim(n, MAX_CORRECTION_RANK),
            work: vec![0.0; n],
            sort_scratch: Reserved::with_capacity(n),
            ..Default::default()
        }
    }

    pub(crate) fn is_loaded(&self) -> bool {
        self.loaded
    }

    /// Takes the pivot order and the patterns of `L` and `U` from a
    /// pivoting factorization. `l` and `u` are CSC `(col_ptr, row_idx)` with
    /// rows given as pivot positions (entries on the diagonal are ignored).
    /// `a` is `(col_ptr, entry, row_idx)`: the entries of the matrix that
    /// the patterns were computed from, as indices into the values later
    /// passed to [`StaticLu::refactor`], by original column; every other
    /// entry must then be zero or given to [`StaticLu::add_missing_entry`].
    ///
    /// With `numbers` (`L`'s values in `l`'s order, `U`'s strictly upper
    /// values in `u`'s order, and the pivots), the factors are loaded as
    /// well and can solve at once; otherwise call [`StaticLu::refactor`].
    pub(crate) fn load_structure(
        &mut self,
        row_position: &[usize],
        step_column: &[usize],
        a: (&[usize], &[usize], &[usize]),
        l: (&[usize], &[usize]),
        u: (&[usize], &[usize]),
        numbers: Option<FactorValues<'_>>,
    ) {
        let n = self.n;
        self.row_position.clear();
        self.row_position.extend_from_slice(row_position);
        self.step_column.clear();
        self.step_column.extend_from_slice(step_column);
        self.column_step.clear();
        self.column_step.resize(n, 0);
        for (step, &c) in step_column.iter().enumerate() {
            self.column_step[c] = step;
        }
        self.correction.clear();
        self.correction.reserve();
        self.a_ptr.clear();
        self.a_entry.clear();
        self.a_pos.clear();
        self.a_ptr.push(0);
        for &c in step_column {
            let range = a.0[c]..a.0[c + 1];
            self.a_entry.extend_from_slice(&a.1[range.clone()]);
            self.a_pos
                .extend(a.2[range].iter().map(|&r| self.row_position[r]));
            self.a_ptr.push(self.a_entry.len());
        }
        let f = &mut self.factors;
        f.l_ptr.clear();
        f.l_row.clear();
        f.l_val.clear();
        f.u_ptr.clear();
        f.u_row.clear();
        f.u_val.clear();
        f.l_ptr.push(0);
        f.u_ptr.push(0);
        for j in 0..n {
            for q in l.0[j]..l.0[j + 1] {
                if l.1[q] > j {
                    f.l_row.push(l.1[q]);
                    f.l_val.push(numbers.map_or(0.0, |v| v.l[q]));
                }
            }
            f.l_ptr.push(f.l_row.len());
            let start = f.u_row.len();
            for q in u.0[j]..u.0[j + 1] {
                if u.1[q] < j {
                    f.u_row.push(u.1[q]);
                    f.u_val.push(numbers.map_or(0.0, |v| v.u[q]));
                }
            }
            // Rows in increasing order (the refactorization's elimination
            // order), values along.
            let (rows, vals) = (&mut f.u_row[start..], &mut f.u_val[start..]);
            if !rows.is_sorted() {
                let pairs = &mut self.sort_scratch;
                pairs.clear();
                pairs.extend(rows.iter().copied().zip(vals.iter().copied()));
                pairs.sort_unstable_by_key(|p| p.0);
                for ((r, v), &(pr, pv)) in rows.iter_mut().zip(vals.iter_mut()).zip(pairs.iter()) {
                    (*r, *v) = (pr, pv);
                }
            }
            f.u_ptr.push(f.u_row.len());
        }
        // The refactorization's and the solves' unchecked loops rely on this.
        assert!(
            f.l_row
                .iter()
                .chain(&f.u_row)
                .chain(&self.a_pos)
                .all(|&i| i < n),
            "factor rows must be pivot positions"
        );
        f.u_diag.clear();
        match numbers {
            Some(v) => f.u_diag.extend_from_slice(&v.pivots[..n]),
            None => f.u_diag.resize(n, 0.0),
        }
        self.loaded = true;
    }

    /// Recomputes the factors from the matrix's `values` (indexed as the
    /// entries given to [`StaticLu::load_structure`]).
    ///
    /// A pivot that is zero or smaller than `tolerance` times the largest
    /// entry below it is replaced by that entry (with the pivot's sign), so
    /// that the factors stay bounded, and the difference goes into the
    /// low-rank correction, up to [`MAX_CORRECTION_RANK`] columns. The
    /// refactorization is rejected if a pivot or an entry below it is
    /// not finite, if a column is zero on and below the diagonal (`A` is
    /// singular), or if too many pivots need replacing. Entries outside the
    /// patterns go to [`StaticLu::add_missing_entry`] afterwards, and the
    /// factors can solve after [`StaticLu::prepare_correction`].
    pub(crate) fn refactor(&mut self, values: &[f64], tolerance: f64) -> Result<(), PivotRejected> {
        debug_assert!(self.loaded);
        let n = self.n;
        let f = &mut self.factors;
        assert!(
            self.work.len() == n
                && self.row_position.len() == n
                && self.step_column.len() == n
                && f.u_diag.len() == n
                && f.l_ptr.len() == n + 1
                && f.u_ptr.len() == n + 1
                && f.l_val.len() == f.l_row.len()
                && f.u_val.len() == f.u_row.len()
                && self.a_ptr.len() == n + 1
                && self.a_entry.iter().all(|&k| k < values.len())
        );
        debug_assert!(f.l_row.iter().chain(&f.u_row).all(|&i| i < n));
        debug_assert!(self.row_position.iter().all(|&i| i < n));
        self.correction.clear();
        let work = self.work.as_mut_slice();
        for j in 0..n {
            let range = self.a_ptr[j]..self.a_ptr[j + 1];
            for (&k, &i) in self.a_entry[range.clone()].iter().zip(&self.a_pos[range]) {
                // SAFETY: `k < values.len()` (asserted above) and `i` is a
                // pivot position `< n` (checked when loaded).
                unsafe { *work.get_unchecked_mut(i) = *values.get_unchecked(k) };
            }
            let (u_start, u_end) = (f.u_ptr[j], f.u_ptr[j + 1]);
            let (l_ptr, l_row, l_val) = (&f.l_ptr, &f.l_row, &f.l_val);
            for (&k, u) in f.u_row[u_start..u_end]
                .iter()
                .zip(&mut f.u_val[u_start..u_end])
            {
                // SAFETY: every row index of `U` and `L` is a pivot position
                // `< n` (checked when loaded, asserted above in debug
                // builds), `work.len() == n` and `l_ptr.len() == n + 1`.
                let ukj = unsafe { *work.get_unchecked(k) };
                unsafe { *work.get_unchecked_mut(k) = 0.0 };
                *u = ukj;
                if ukj != 0.0 {
                    let (l_start, l_end) =
                        unsafe { (*l_ptr.get_unchecked(k), *l_ptr.get_unchecked(k + 1)) };
                    let rows = &l_row[l_start..l_end];
                    let vals = &l_val[l_start..l_end];
                    for (&i, &l) in rows.iter().zip(vals) {
                        // SAFETY: as above.
                        unsafe { *work.get_unchecked_mut(i) -= l * ukj };
                    }
                }
            }
            let mut pivot = work[j];
            work[j] = 0.0;
            let range = f.l_ptr[j]..f.l_ptr[j + 1];
            let lower = &f.l_row[range.clone()];
            // One pass scales the column, clears the scratch and finds the
            // largest entry (the values are discarded if the pivot is
            // rejected). `f64::max` would drop a NaN below the pivot: keep
            // it, and reject.
            let inverse = if pivot == 0.0 { 1.0 } else { 1.0 / pivot };
            let mut largest = 0.0;
            for (l, &i) in f.l_val[range.clone()].iter_mut().zip(lower) {
                // SAFETY: as in the update above.
                let x = unsafe { work.get_unchecked_mut(i) };
                largest = max_keep_nan(largest, x.abs());
                *l = *x * inverse;
                *x = 0.0;
            }
            if !pivot.is_finite() || !largest.is_finite() {
                return Err(PivotRejected);
            }
            if pivot == 0.0 || pivot.abs() < tolerance * largest {
                if largest == 0.0 {
                    return Err(PivotRejected);
                }
                // The factors are those of `P A Q + (replaced - pivot) e_j e_j'`.
                let replaced = largest.copysign(pivot);
                self.correction
                    .add(j, j, pivot - replaced)
                    .map_err(|RankExceeded| PivotRejected)?;
                let rescale = if pivot == 0.0 { 1.0 } else { pivot } / replaced;
                for l in &mut f.l_val[range] {
                    *l *= rescale;
                }
                pivot = replaced;
            }
            f.u_diag[j] = pivot;
        }
        Ok(())
    }

    /// Records that entry `(row, col)` (original numbering) of the matrix
    /// is `value` although it is outside the patterns; call after
    /// [`StaticLu::refactor`], before [`StaticLu::prepare_correction`].
    pub(crate) fn add_missing_entry(
        &mut self,
        row: usize,
        col: usize,
        value: f64,
    ) -> Result<(), RankExceeded> {
        self.correction
            .add(self.row_position[row], self.column_step[col], value)
    }

    /// Prepares the low-rank correction (one triangular solve per column);
    /// then the factors solve with the matrix itself.
    pub(crate) fn prepare_correction(&mut self) -> Result<(), SingularCapacitance> {
        if self.correction.rank() == 0 {
            return Ok(());
        }
        let factors = &self.factors;
        self.correction.prepare(|y| factors.solve(y))
    }

    /// Columns of the current low-rank correction.
    pub(crate) fn correction_rank(&self) -> usize {
        self.correction.rank()
    }

    /// Overwrites `rhs` with the solution of `A x = rhs`; `scratch` has length `n`.
    pub(crate) fn solve(&mut self, rhs: &mut [f64], scratch: &mut [f64]) {
        let y = scratch;
        for (i, &b) in rhs.iter().enumerate() {
            y[self.row_position[i]] = b;
        }
        self.factors.solve(y);
        self.correction.correct(y);
        for (j, &c) in self.step_column.iter().enumerate() {
            rhs[c] = y[j];
        }
    }

    /// Overwrites `rhs` with the solution of `A' x = rhs`: with `P A Q = L U`,
    /// `A' = Q U' L' P`, so `U' v = Q' rhs`, `L' y = v`, `x = P' y`.
    pub(crate) fn solve_transposed(&mut self, rhs: &mut [f64], scratch: &mut [f64]) {
        let y = scratch;
        for (j, &c) in self.step_column.iter().enumerate() {
            y[j] = rhs[c];
        }
        self.factors.solve_transposed(y);
        let factors = &self.factors;
        self.correction
            .correct_transposed(y, |v| factors.solve_transposed(v));
        for (i, &p) in self.row_position.iter().enumerate() {
            rhs[i] = y[p];
        }
    }

    /// Multiply-adds of one refactorization (for diagnostics).
    pub(crate) fn multiply_adds(&self) -> usize {
        let f = &self.factors;
        (0..self.n)
            .map(|j| {
                f.u_row[f.u_ptr[j]..f.u_ptr[j + 1]]
                    .iter()
                    .map(|&k| f.l_ptr[k + 1] - f.l_ptr[k])
                    .sum::<usize>()
                    + (f.l_ptr[j + 1] - f.l_ptr[j])
            })
            .sum()
    }

    /// Nonzeros of `L` and `U` (including the diagonal of `U`).
    pub(crate) fn factor_nnz(&self) -> usize {
        self.factors.l_row.len() + self.factors.u_row.len() + self.n
    }
}

impl Triangles {
    /// `y <- U^{-1} L^{-1} y`, in step numbering.
    fn solve(&self, y: &mut [f64]) {
        self.check(y);
        for j in 0..self.n {
            let yj = y[j];
            if yj != 0.0 {
                let range = self.l_ptr[j]..self.l_ptr[j + 1];
                for (&i, &l) in self.l_row[range.clone()].iter().zip(&self.l_val[range]) {
                    // SAFETY: rows are pivot positions `< n` (`check`).
                    unsafe { *y.get_unchecked_mut(i) -= l * yj };
                }
            }
        }
        for j in (0..self.n).rev() {
            let yj = y[j] / self.u_diag[j];
            y[j] = yj;
            if yj != 0.0 {
                let range = self.u_ptr[j]..self.u_ptr[j + 1];
                for (&k, &u) in self.u_row[range.clone()].iter().zip(&self.u_val[range]) {
                    // SAFETY: as above.
                    unsafe { *y.get_unchecked_mut(k) -= u * yj };
                }
            }
        }
    }

    /// `y <- L^{-T} U^{-T} y`, in step numbering.
    fn solve_transposed(&self, y: &mut [f64]) {
        self.check(y);
        // U' is lower triangular: column j of U is row j of U'.
        for j in 0..self.n {
            let range = self.u_ptr[j]..self.u_ptr[j + 1];
            let mut s = y[j];
            for (&k, &u) in self.u_row[range.clone()].iter().zip(&self.u_val[range]) {
                // SAFETY: rows are pivot positions `< n` (`check`).
                s -= u * unsafe { *y.get_unchecked(k) };
            }
            y[j] = s / self.u_diag[j];
        }
        // L' is unit upper triangular: column j of L is row j of L'.
        for j in (0..self.n).rev() {
            let range = self.l_ptr[j]..self.l_ptr[j + 1];
            let mut s = y[j];
            for (&i, &l) in self.l_row[range.clone()].iter().zip(&self.l_val[range]) {
                // SAFETY: as above.
                s -= l * unsafe { *y.get_unchecked(i) };
            }
            y[j] = s;
        }
    }

    /// The unchecked accesses of the solves rely on this: every row index
    /// of `L` and `U` is `< n` (asserted by
    /// [`StaticLu::load_structure`], the only writer of the patterns) and
    /// `y` has length `n`.
    fn check(&self, y: &[f64]) {
        assert!(
            y.len() == self.n
                && self.u_diag.len() == self.n
                && self.l_ptr.len() == self.n + 1
                && self.u_ptr.len() == self.n + 1
        );
        debug_assert!(self.l_row.iter().chain(&self.u_row).all(|&i| i < self.n));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 3 x 3 example with P = identity, Q = identity and dense factors.
    #[test]
    fn refactor_and_solve_reproduce_a_dense_lu() {
        // A = [[4, 1, 0], [2, 5, 1], [0, 3, 6]] in CSC.
        let col_ptr = [0, 2, 5, 7];
        let row_idx = [0, 1, 0, 1, 2, 1, 2];
        let values = [4.0, 2.0, 1.0, 5.0, 3.0, 1.0, 6.0];
        let mut lu = StaticLu::with_dim(3);
        // Structure of L (with unit diagonal) and U (diagonal last).
        let l = ([0usize, 2, 4, 5], [0usize, 1, 1, 2, 2]);
        let u = ([0usize, 1, 3, 5], [0usize, 0, 1, 1, 2]);
        let entries = [0, 1, 2, 3, 4, 5, 6];
        lu.load_structure(
            &[0, 1, 2],
            &[0, 1, 2],
            (&col_ptr, &entries, &row_idx),
            (&l.0, &l.1),
            (&u.0, &u.1),
            None,
        );
        lu.refactor(&values, 0.0).unwrap();
        let mut x = [1.0, 2.0, 3.0];
        let mut scratch = [0.0; 3];
        lu.solve(&mut x, &mut scratch);
        // Check A x = b.
        let a = [[4.0, 1.0, 0.0], [2.0, 5.0, 1.0], [0.0, 3.0, 6.0]];
        for (i, row) in a.iter().enumerate() {
            let ax: f64 = row.iter().zip(&x).map(|(a, x)| a * x).sum();
            assert!((ax - [1.0, 2.0, 3.0][i]).abs() < 1e-14);
        }
        // A tiny pivot relative to the column is replaced, and the
        // correction makes the solve exact for the matrix itself.
        let small = [1e-9, 2.0, 1.0, 5.0, 3.0, 1.0, 6.0];
        lu.refactor(&small, 1e-3).unwrap();
        assert_eq!(lu.correction_rank(), 1);
        assert!(lu.work.iter().all(|&w| w == 0.0), "scratch is left clean");
        lu.prepare_correction().unwrap();
        let small_a = [[1e-9, 1.0, 0.0], [2.0, 5.0, 1.0], [0.0, 3.0, 6.0]];
        for transposed in [false, true] {
            let b = [1.0, -2.0, 0.5];
            let mut x = b;
            if transposed {
                lu.solve_transposed(&mut x, &mut scratch);
            } else {
                lu.solve(&mut x, &mut scratch);
            }
            for i in 0..3 {
                let ax: f64 = (0..3)
                    .map(|j| if transposed { small_a[j][i] } else { small_a[i][j] } * x[j])
                    .sum();
                assert!((ax - b[i]).abs() < 1e-12, "{transposed}: row {i}: {ax}");
            }
        }
        // A zero column on and below the diagonal (a singular matrix) and a
        // NaN are rejected.
        let singular = [0.0, 0.0, 1.0, 5.0, 3.0, 1.0, 6.0];
        assert_eq!(lu.refactor(&singular, 1e-3), Err(PivotRejected));
        let nan = [4.0, f64::NAN, 1.0, 5.0, 3.0, 1.0, 6.0];
        assert_eq!(lu.refactor(&nan, 1e-3), Err(PivotRejected));
    }
}
