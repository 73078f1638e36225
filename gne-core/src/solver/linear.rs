//! The Newton matrix `H + mu I = diag(alpha) + diag(beta) J + mu I` in CSC
//! form and its sparse LU: symbolic analysis once per pattern, numeric
//! factorization per iteration in preallocated memory.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::sparse::linalg::lu::{LuSymbolicParams, NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par};

use super::SolverError;
use crate::mcp::JacobianPattern;

/// Why a Newton system gave no usable solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum LinearFailure {
    /// The LU found no pivot (structurally singular after pivoting).
    Singular,
    /// The solution has NaN or infinite entries (faer returns `Ok` with
    /// non-finite values for a numerically singular matrix).
    NonFinite,
}

/// The pattern of `H` (that of `J` plus the diagonal), its values and its LU.
pub(crate) struct NewtonMatrix {
    n: usize,
    structure: SymbolicSparseColMat<usize>,
    values: Vec<f64>,
    /// Position in `values` of each Jacobian entry, in the Jacobian's order.
    jac_to_h: Vec<usize>,
    /// Position in `values` of each diagonal entry.
    diagonal: Vec<usize>,
    /// Row of each Jacobian entry (copied, so that assembly needs no pattern).
    jac_rows: Vec<usize>,
    lu: Option<(SymbolicLu<usize>, NumericLu<usize, f64>)>,
    memory: MemBuffer,
}

impl std::fmt::Debug for NewtonMatrix {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NewtonMatrix")
            .field("n", &self.n)
            .field("nnz", &self.values.len())
            .finish_non_exhaustive()
    }
}

impl NewtonMatrix {
    /// Builds the pattern of `H` and runs the symbolic LU analysis.
    pub(crate) fn new(pattern: &JacobianPattern) -> Result<Self, SolverError> {
        let n = pattern.dim();
        let (jp, jr) = (pattern.col_ptrs(), pattern.row_indices());
        let mut col_ptrs = Vec::with_capacity(n + 1);
        let mut rows = Vec::with_capacity(pattern.nnz() + n);
        let mut jac_to_h = Vec::with_capacity(pattern.nnz());
        let mut diagonal = vec![0usize; n];
        col_ptrs.push(0);
        for j in 0..n {
            let mut diagonal_done = false;
            for k in jp[j]..jp[j + 1] {
                let i = jr[k];
                if !diagonal_done && i >= j {
                    if i > j {
                        diagonal[j] = rows.len();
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
                rows.push(j);
            }
            col_ptrs.push(rows.len());
        }
        let nnz = rows.len();
        let structure = SymbolicSparseColMat::new_checked(n, n, col_ptrs, None, rows);
        let symbolic_error = |e: faer::sparse::FaerError| SolverError::SymbolicAnalysis {
            message: format!("{e:?}"),
        };
        let (lu, memory) = if n == 0 {
            (None, MemBuffer::new(StackReq::EMPTY))
        } else {
            let symbolic = factorize_symbolic_lu(structure.as_ref(), LuSymbolicParams::default())
                .map_err(symbolic_error)?;
            let req = StackReq::any_of(&[
                symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()),
                symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
            ]);
            let memory = MemBuffer::try_new(req).map_err(|_| SolverError::SymbolicAnalysis {
                message: "out of memory for the LU workspace".into(),
            })?;
            (Some((symbolic, NumericLu::new())), memory)
        };
        Ok(Self {
            n,
            structure,
            values: vec![0.0; nnz],
            jac_to_h,
            diagonal,
            jac_rows: jr.to_vec(),
            lu,
            memory,
        })
    }

    /// Structural nonzeros of `H`.
    pub(crate) fn nnz(&self) -> usize {
        self.values.len()
    }

    /// Writes `diag(alpha) + diag(beta) J + mu I` into the values.
    pub(crate) fn assemble(&mut self, alpha: &[f64], beta: &[f64], jac: &[f64], mu: f64) {
        self.values.fill(0.0);
        for (k, (&pos, &row)) in self.jac_to_h.iter().zip(&self.jac_rows).enumerate() {
            self.values[pos] = beta[row] * jac[k];
        }
        for (i, &pos) in self.diagonal.iter().enumerate() {
            self.values[pos] += alpha[i] + mu;
        }
    }

    /// Factorizes the assembled matrix and overwrites `rhs` with the
    /// solution of `(H + mu I) x = rhs`.
    pub(crate) fn factor_and_solve(&mut self, rhs: &mut [f64]) -> Result<(), LinearFailure> {
        let Some((symbolic, numeric)) = self.lu.as_mut() else {
            return Ok(());
        };
        let matrix = SparseColMatRef::new(self.structure.as_ref(), &self.values);
        let stack = MemStack::new(&mut self.memory);
        let lu = symbolic
            .factorize_numeric_lu(numeric, matrix, Par::Seq, stack, Default::default())
            .map_err(|_| LinearFailure::Singular)?;
        let rhs_mat = MatMut::from_column_major_slice_mut(rhs, self.n, 1);
        lu.solve_in_place_with_conj(Conj::No, rhs_mat, Par::Seq, MemStack::new(&mut self.memory));
        if rhs.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(LinearFailure::NonFinite)
        }
    }
}
