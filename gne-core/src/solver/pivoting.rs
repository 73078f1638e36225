//! A left-looking sparse LU with threshold partial pivoting (Gilbert and
//! Peierls' column-by-column LU, with a depth-first search for each
//! column's pattern), in a fixed column order.
//!
//! Each column keeps the pivot row it had in the previous factorization
//! (at first: the row with its own index) while that row is within a factor
//! `tolerance` of the largest candidate; otherwise the largest candidate
//! wins. A new pivot sequence thus differs from the old one only where the
//! old one became unstable, which keeps the fill and the refactorizations'
//! acceptance steady from one Newton iteration to the next.
//!
//! This runs only when the fixed pivot sequence of [`super::refactor`]
//! fails; it provides that sequence and the patterns of `L` and `U`, with
//! no allocation once its vectors have grown to the factors' size.

use crate::float::max_keep_nan;
use crate::reserved::Reserved;

/// Marker for a row that has not been chosen as a pivot yet.
const UNPIVOTED: usize = usize::MAX;

/// No acceptable pivot: the column is zero (or NaN) below the pivots chosen so far.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct NoPivot;

/// The factors of one pivoting factorization `P A Q = L U` (values are
/// recomputed afterwards by the refactorization, only the structure and
/// the pivot order are used), and the workspace to compute them.
#[derive(Debug, Clone, Default)]
pub(crate) struct PivotingLu {
    n: usize,
    /// Step at which each original row became a pivot (`P`), or [`UNPIVOTED`].
    pub(crate) row_step: Vec<usize>,
    /// Strictly lower part of `L` by step; after [`PivotingLu::factor`]
    /// the rows are steps (during it, original rows).
    pub(crate) l_ptr: Reserved<usize>,
    pub(crate) l_row: Reserved<usize>,
    pub(crate) l_val: Reserved<f64>,
    /// Strictly upper part of `U` by step, rows as steps (unsorted), and
    /// its values.
    pub(crate) u_ptr: Reserved<usize>,
    pub(crate) u_row: Reserved<usize>,
    pub(crate) u_val: Reserved<f64>,
    /// The pivot of each step (the diagonal of `U`).
    pub(crate) u_diag: Vec<f64>,
    /// Dense column in original row numbering; zero between columns.
    x: Vec<f64>,
    /// `mark[r] == stamp` if row `r` was reached in the current column.
    mark: Vec<usize>,
    stamp: usize,
    /// Row each column would like as its pivot: its own at first, then the
    /// one it had in the last successful factorization (so that a new
    /// pivot sequence changes only where the old one became unstable).
    preferred: Vec<usize>,
    next_preferred: Vec<usize>,
    /// Reached rows in depth-first postorder.
    reached: Reserved<usize>,
    /// Depth-first search stack (rows) and, per level, the position in
    /// `l_row` of the next child to visit.
    stack: Reserved<usize>,
    child: Reserved<usize>,
}

impl PivotingLu {
    /// Workspace for `n x n` matrices, with room for `nnz_hint` factor
    /// nonzeros (the vectors grow if needed, and keep their capacity).
    pub(crate) fn with_dim(n: usize, nnz_hint: usize) -> Self {
        Self {
            n,
            row_step: vec![UNPIVOTED; n],
            l_ptr: Reserved::with_capacity(n + 1),
            l_row: Reserved::with_capacity(nnz_hint),
            l_val: Reserved::with_capacity(nnz_hint),
            u_ptr: Reserved::with_capacity(n + 1),
            u_row: Reserved::with_capacity(nnz_hint),
            u_val: Reserved::with_capacity(nnz_hint),
            u_diag: vec![0.0; n],
            x: vec![0.0; n],
            preferred: (0..n).collect(),
            next_preferred: (0..n).collect(),
            mark: vec![0; n],
            stamp: 0,
            reached: Reserved::with_capacity(n),
            stack: Reserved::with_capacity(n),
            child: Reserved::with_capacity(n),
        }
    }

    /// Factorizes the CSC matrix `(col_ptr, row_idx, values)` taking
    /// column `order[j]` at step `j`, and preferring row `order[j]` as its
    /// pivot while it is at least `tolerance` times the largest candidate.
    pub(crate) fn factor(
        &mut self,
        col_ptr: &[usize],
        row_idx: &[usize],
        values: &[f64],
        order: &[usize],
        tolerance: f64,
    ) -> Result<(), NoPivot> {
        let n = self.n;
        self.row_step.fill(UNPIVOTED);
        self.l_ptr.clear();
        self.l_row.clear();
        self.l_val.clear();
        self.u_ptr.clear();
        self.u_row.clear();
        self.u_val.clear();
        self.l_ptr.push(0);
        self.u_ptr.push(0);
        for (j, &c) in order.iter().enumerate() {
            let preferred = self.preferred[c];
            let range = col_ptr[c]..col_ptr[c + 1];
            self.reach(&row_idx[range.clone()]);
            for (&r, &v) in row_idx[range.clone()].iter().zip(&values[range]) {
                self.x[r] = v;
            }
            // Eliminate with the pivoted rows in topological order (reverse postorder).
            let (x, row_step) = (self.x.as_mut_slice(), self.row_step.as_slice());
            let (l_ptr, l_row, l_val) = (&self.l_ptr, &self.l_row, &self.l_val);
            for &r in self.reached.iter().rev() {
                let k = row_step[r];
                if k == UNPIVOTED {
                    continue;
                }
                let ukj = x[r];
                self.u_row.push(k);
                self.u_val.push(ukj);
                if ukj != 0.0 {
                    let range = l_ptr[k]..l_ptr[k + 1];
                    for (&i, &l) in l_row[range.clone()].iter().zip(&l_val[range]) {
                        x[i] -= l * ukj;
                    }
                }
            }
            self.u_ptr.push(self.u_row.len());
            // `f64::max` would drop a NaN candidate: keep it, and fail.
            let mut largest = 0.0;
            let mut best = UNPIVOTED;
            for &r in &self.reached {
                if self.row_step[r] == UNPIVOTED {
                    let a = self.x[r].abs();
                    if best == UNPIVOTED || a > largest || a.is_nan() {
                        best = r;
                    }
                    largest = max_keep_nan(largest, a);
                }
            }
            let acceptable = |r: usize, this: &Self| {
                r != UNPIVOTED
                    && this.row_step[r] == UNPIVOTED
                    && this.mark[r] == this.stamp
                    && this.x[r].abs() >= tolerance * largest
            };
            let pivot_row = if acceptable(preferred, self) {
                preferred
            } else {
                best
            };
            let pivot = if pivot_row == UNPIVOTED {
                0.0
            } else {
                self.x[pivot_row]
            };
            if pivot == 0.0 || !pivot.is_finite() || !largest.is_finite() {
                for &r in &self.reached {
                    self.x[r] = 0.0;
                }
                return Err(NoPivot);
            }
            self.row_step[pivot_row] = j;
            self.u_diag[j] = pivot;
            self.next_preferred[c] = pivot_row;
            for &r in &self.reached {
                if self.row_step[r] == UNPIVOTED {
                    self.l_row.push(r);
                    self.l_val.push(self.x[r] / pivot);
                }
                self.x[r] = 0.0;
            }
            self.l_ptr.push(self.l_row.len());
        }
        debug_assert_eq!(self.u_ptr.len(), n + 1);
        self.preferred.copy_from_slice(&self.next_preferred);
        for r in &mut self.l_row {
            *r = self.row_step[*r];
        }
        Ok(())
    }

    /// The rows reachable from `start` through the columns of `L` of the
    /// rows already pivoted, in depth-first postorder, into `reached`.
    fn reach(&mut self, start: &[usize]) {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            // After a wrap-around, old marks could collide with the new stamp.
            self.mark.fill(0);
            self.stamp = 1;
        }
        // Locals, so that the search keeps its vectors in registers (through
        // `self` every access reloads them).
        let stamp = self.stamp;
        let (mark, stack, child, reached) = (
            self.mark.as_mut_slice(),
            &mut self.stack,
            &mut self.child,
            &mut self.reached,
        );
        let (row_step, l_ptr, l_row) = (&self.row_step, &self.l_ptr, &self.l_row);
        // Where a row's `L` column starts in `l_row` (empty if unpivoted).
        let first_child = |r: usize| match row_step[r] {
            UNPIVOTED => 0,
            k => l_ptr[k],
        };
        reached.clear();
        for &root in start {
            if mark[root] == stamp {
                continue;
            }
            mark[root] = stamp;
            stack.push(root);
            child.push(first_child(root));
            while let Some(&r) = stack.last() {
                let end = match row_step[r] {
                    UNPIVOTED => 0,
                    k => l_ptr[k + 1],
                };
                let cursor = child.last_mut().expect("a level per stacked row");
                let mut next = None;
                while *cursor < end {
                    let i = l_row[*cursor];
                    *cursor += 1;
                    if mark[i] != stamp {
                        mark[i] = stamp;
                        next = Some(i);
                        break;
                    }
                }
                match next {
                    Some(i) => {
                        stack.push(i);
                        child.push(first_child(i));
                    }
                    None => {
                        stack.pop();
                        child.pop();
                        reached.push(r);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A saddle-point matrix `[[2, 1], [1, 0]]`: the zero diagonal of the
    /// second column forces an off-diagonal pivot.
    #[test]
    fn zero_diagonal_takes_the_off_diagonal_pivot() {
        let col_ptr = [0, 2, 3];
        let row_idx = [0, 1, 0];
        let values = [2.0, 1.0, 1.0];
        let mut lu = PivotingLu::with_dim(2, 4);
        // Column 1 first: its diagonal is structurally zero.
        lu.factor(&col_ptr, &row_idx, &values, &[1, 0], 0.1)
            .unwrap();
        assert_eq!(lu.row_step, vec![0, 1]);
        assert!(lu.x.iter().all(|&v| v == 0.0));
        // A zero column is singular.
        let zero = [2.0, 1.0, 0.0];
        assert_eq!(
            lu.factor(&col_ptr, &row_idx, &zero, &[1, 0], 0.1),
            Err(NoPivot)
        );
        // NaN never passes for a pivot.
        let nan = [2.0, f64::NAN, 1.0];
        assert_eq!(
            lu.factor(&col_ptr, &row_idx, &nan, &[0, 1], 0.1),
            Err(NoPivot)
        );
        assert!(lu.x.iter().all(|&v| v == 0.0));
    }
}
