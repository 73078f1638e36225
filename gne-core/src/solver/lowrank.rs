//! A low-rank correction of a factorized matrix: `M = B + U V'`, solved with
//! the factors of `B` by the Sherman-Morrison-Woodbury formula
//! `M^{-1} = B^{-1} - Z C^{-1} V' B^{-1}`, `Z = B^{-1} U`, `C = I + V' Z`.
//!
//! The refactorization ([`super::refactor`]) uses it to keep its pivot
//! sequence when a few pivots have become too small (it factorizes `B`, the
//! matrix with those pivots replaced) or a few entries outside its patterns
//! have become nonzero (`B` lacks them): `k` extra triangular solves and a
//! `k x k` dense LU instead of a new pivoting factorization. Every column of
//! `V` is a unit vector `e_s` (a column, or step, of `B`), so `V' y` is a
//! gather. By the matrix determinant lemma `det M = det B det C`, so `C` is
//! singular only if `M` is.

use crate::float::all_finite;
use crate::reserved::Reserved;

/// The correction would need more columns than allowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct RankExceeded;

/// `Z` is not finite or the capacitance matrix `C` has no usable LU (zero
/// or non-finite pivot).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct SingularCapacitance;

/// `U V'` with at most `max_rank` columns, and once [`prepare`](Self::prepare)d,
/// `Z = B^{-1} U` and the LU of `C`.
#[derive(Debug, Clone, Default)]
pub(crate) struct LowRank {
    n: usize,
    max_rank: usize,
    /// The column `s` of `B` of each column `e_s` of `V`.
    steps: Reserved<usize>,
    /// `U`, dense, column-major `n x rank`.
    u: Reserved<f64>,
    /// `Z = B^{-1} U`, column-major `n x rank`.
    z: Reserved<f64>,
    /// LU of `C` in place (unit lower `L` below the diagonal), column-major,
    /// with its row interchanges.
    capacitance: Reserved<f64>,
    swaps: Reserved<usize>,
    /// `B^{-T} V`, for transposed solves (computed on demand).
    z_transposed: Reserved<f64>,
    transposed_ready: bool,
    /// Scratch of length `rank`.
    small: Reserved<f64>,
}

impl LowRank {
    /// Corrections of `n x n` matrices with up to `max_rank` columns. The
    /// `n x max_rank` blocks are reserved by [`reserve`](Self::reserve),
    /// when a pivot sequence is first loaded, so that pivot slots that are
    /// never used cost no memory.
    pub(crate) fn with_dim(n: usize, max_rank: usize) -> Self {
        Self {
            n,
            max_rank,
            steps: Reserved::with_capacity(max_rank),
            u: Reserved::default(),
            z: Reserved::default(),
            capacitance: Reserved::with_capacity(max_rank * max_rank),
            swaps: Reserved::with_capacity(max_rank),
            z_transposed: Reserved::default(),
            transposed_ready: false,
            small: Reserved::with_capacity(max_rank),
        }
    }

    /// Reserves the `n x max_rank` blocks (`3 * 8 * max_rank` bytes per
    /// row), once: afterwards no correction allocates.
    pub(crate) fn reserve(&mut self) {
        let full = self.n * self.max_rank;
        for block in [&mut self.u, &mut self.z, &mut self.z_transposed] {
            let len = block.len();
            block.reserve(full.saturating_sub(len));
        }
    }

    /// No correction: `M = B`.
    pub(crate) fn clear(&mut self) {
        self.steps.clear();
        self.u.clear();
        self.z.clear();
        self.capacitance.clear();
        self.swaps.clear();
        self.transposed_ready = false;
    }

    /// Number of columns of `U` and `V`.
    pub(crate) fn rank(&self) -> usize {
        self.steps.len()
    }

    /// Adds `value` to `M - B` at row `row` and column `step` (both in
    /// `B`'s numbering). Call [`prepare`](Self::prepare) after the last one.
    pub(crate) fn add(&mut self, row: usize, step: usize, value: f64) -> Result<(), RankExceeded> {
        let column = match self.steps.iter().position(|&s| s == step) {
            Some(c) => c,
            None => {
                if self.steps.len() == self.max_rank {
                    return Err(RankExceeded);
                }
                self.steps.push(step);
                let len = self.u.len() + self.n;
                self.u.resize(len, 0.0);
                self.steps.len() - 1
            }
        };
        self.u[column * self.n + row] += value;
        self.transposed_ready = false;
        Ok(())
    }

    /// Computes `Z = B^{-1} U` with `solve` (which overwrites its argument
    /// `y` with `B^{-1} y`) and factorizes `C = I + V' Z`.
    pub(crate) fn prepare(
        &mut self,
        mut solve: impl FnMut(&mut [f64]),
    ) -> Result<(), SingularCapacitance> {
        let (n, k) = (self.n, self.rank());
        self.z.clear();
        self.z.extend_from_slice(&self.u);
        for column in self.z.chunks_exact_mut(n) {
            solve(column);
        }
        if !all_finite(&self.z) {
            return Err(SingularCapacitance);
        }
        self.capacitance.clear();
        for a in 0..k {
            for (b, &s) in self.steps.iter().enumerate() {
                let identity = if a == b { 1.0 } else { 0.0 };
                self.capacitance.push(identity + self.z[a * n + s]);
            }
        }
        self.swaps.clear();
        dense_lu(&mut self.capacitance, k, &mut self.swaps)
    }

    /// Turns `y = B^{-1} b` into `M^{-1} b`: `y - Z C^{-1} V' y`.
    pub(crate) fn correct(&mut self, y: &mut [f64]) {
        let (n, k) = (self.n, self.rank());
        if k == 0 {
            return;
        }
        self.small.clear();
        self.small.extend(self.steps.iter().map(|&s| y[s]));
        dense_solve(&self.capacitance, k, &self.swaps, &mut self.small, false);
        for (column, &t) in self.z.chunks_exact(n).zip(&self.small) {
            if t != 0.0 {
                for (yi, &zi) in y.iter_mut().zip(column) {
                    *yi -= zi * t;
                }
            }
        }
    }

    /// Turns `w = B^{-T} b` into `M^{-T} b = w - Y C^{-T} U' w`, `Y = B^{-T} V`,
    /// with `solve_transposed` overwriting its argument with `B^{-T} y`.
    pub(crate) fn correct_transposed(
        &mut self,
        w: &mut [f64],
        mut solve_transposed: impl FnMut(&mut [f64]),
    ) {
        let (n, k) = (self.n, self.rank());
        if k == 0 {
            return;
        }
        if !self.transposed_ready {
            self.z_transposed.clear();
            self.z_transposed.resize(n * k, 0.0);
            for (column, &s) in self.z_transposed.chunks_exact_mut(n).zip(&self.steps) {
                column[s] = 1.0;
                solve_transposed(column);
            }
            self.transposed_ready = true;
        }
        self.small.clear();
        self.small.extend(
            self.u
                .chunks_exact(n)
                .map(|column| column.iter().zip(w.iter()).map(|(u, w)| u * w).sum::<f64>()),
        );
        dense_solve(&self.capacitance, k, &self.swaps, &mut self.small, true);
        for (column, &t) in self.z_transposed.chunks_exact(n).zip(&self.small) {
            if t != 0.0 {
                for (wi, &yi) in w.iter_mut().zip(column) {
                    *wi -= yi * t;
                }
            }
        }
    }
}

/// LU with partial pivoting of the column-major `k x k` matrix `a`, in
/// place; `swaps[j]` is the row exchanged with row `j` at step `j`.
fn dense_lu(a: &mut [f64], k: usize, swaps: &mut Vec<usize>) -> Result<(), SingularCapacitance> {
    for j in 0..k {
        let (mut p, mut largest) = (j, -1.0);
        for i in j..k {
            let v = a[j * k + i].abs();
            // NaN is never the largest: it fails the pivot test below.
            if v > largest {
                (p, largest) = (i, v);
            }
        }
        // `largest` stays -1 if the column is all NaN.
        if largest <= 0.0 || !largest.is_finite() {
            return Err(SingularCapacitance);
        }
        swaps.push(p);
        if p != j {
            for c in 0..k {
                a.swap(c * k + j, c * k + p);
            }
        }
        let pivot = a[j * k + j];
        for i in j + 1..k {
            a[j * k + i] /= pivot;
        }
        for c in j + 1..k {
            let ajc = a[c * k + j];
            if ajc != 0.0 {
                for i in j + 1..k {
                    a[c * k + i] -= a[j * k + i] * ajc;
                }
            }
        }
    }
    if a.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(SingularCapacitance)
    }
}

/// Solves `A x = b` (or `A' x = b`) in place with the LU of [`dense_lu`].
fn dense_solve(lu: &[f64], k: usize, swaps: &[usize], b: &mut [f64], transposed: bool) {
    if !transposed {
        for (j, &p) in swaps.iter().enumerate() {
            b.swap(j, p);
        }
        for j in 0..k {
            for i in j + 1..k {
                b[i] -= lu[j * k + i] * b[j];
            }
        }
        for j in (0..k).rev() {
            b[j] /= lu[j * k + j];
            for i in 0..j {
                b[i] -= lu[j * k + i] * b[j];
            }
        }
    } else {
        // A = P' L U, so A' = U' L' P: U' v = b, L' w = v, x = P' w.
        for j in 0..k {
            for i in 0..j {
                b[j] -= lu[j * k + i] * b[i];
            }
            b[j] /= lu[j * k + j];
        }
        for j in (0..k).rev() {
            for i in j + 1..k {
                b[j] -= lu[j * k + i] * b[i];
            }
        }
        for (j, &p) in swaps.iter().enumerate().rev() {
            b.swap(j, p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Dense column-major `n x n` solve by Gaussian elimination with partial
    /// pivoting, the reference for `B^{-1}`.
    fn dense_inverse_apply(b: &[f64], n: usize, y: &mut [f64], transposed: bool) {
        let mut a = b.to_vec();
        let mut swaps = Vec::new();
        dense_lu(&mut a, n, &mut swaps).unwrap();
        dense_solve(&a, n, &swaps, y, transposed);
    }

    fn mat_vec(a: &[f64], n: usize, x: &[f64], transposed: bool) -> Vec<f64> {
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| if transposed { a[i * n + j] } else { a[j * n + i] } * x[j])
                    .sum()
            })
            .collect()
    }

    /// `M = B + U V'` with a perturbed diagonal entry and two entries missing
    /// from `B`: the corrected solves satisfy `M x = b` and `M' x = b`.
    #[test]
    fn woodbury_solves_the_corrected_matrix() {
        let n = 5;
        let mut m: Vec<f64> = (0..n * n)
            .map(|k| {
                let (i, j) = (k % n, k / n);
                if i == j {
                    4.0 + i as f64
                } else {
                    ((i * 7 + j * 3) % 5) as f64 * 0.3 - 0.5
                }
            })
            .collect();
        m[2 * n + 2] = 1e-12; // a pivot B replaces
        let mut b = m.clone();
        b[2 * n + 2] = 3.0;
        b[4 * n + 1] = 0.0; // entries B lacks
        b[4 * n + 3] = 0.0;
        let mut correction = LowRank::with_dim(n, 4);
        for (i, j) in [(2, 2), (1, 4), (3, 4)] {
            correction.add(i, j, m[j * n + i] - b[j * n + i]).unwrap();
        }
        assert_eq!(correction.rank(), 2, "columns are shared by step");
        correction
            .prepare(|y| dense_inverse_apply(&b, n, y, false))
            .unwrap();
        let rhs: Vec<f64> = (0..n).map(|i| 1.0 - 0.25 * i as f64).collect();
        for transposed in [false, true] {
            let mut x = rhs.clone();
            dense_inverse_apply(&b, n, &mut x, transposed);
            if transposed {
                correction.correct_transposed(&mut x, |y| dense_inverse_apply(&b, n, y, true));
            } else {
                correction.correct(&mut x);
            }
            let mx = mat_vec(&m, n, &x, transposed);
            for (r, (got, want)) in mx.iter().zip(&rhs).enumerate() {
                assert!(
                    (got - want).abs() < 1e-12,
                    "row {r} ({transposed}): {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn rank_is_bounded_and_a_singular_capacitance_is_refused() {
        let n = 2;
        let mut correction = LowRank::with_dim(n, 1);
        correction.add(0, 0, -1.0).unwrap();
        assert_eq!(correction.add(1, 1, 1.0), Err(RankExceeded));
        // B = I, M = B - e0 e0' is singular: C = 1 - 1 = 0.
        assert_eq!(correction.prepare(|_| {}), Err(SingularCapacitance));
        // NaN in U never passes for a usable correction.
        correction.clear();
        correction.add(1, 0, f64::NAN).unwrap();
        assert_eq!(correction.prepare(|_| {}), Err(SingularCapacitance));
    }
}
