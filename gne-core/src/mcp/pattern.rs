//! The sparsity pattern of an MCP's Jacobian, fixed when the problem is built.

use super::McpError;

/// The sparsity pattern of a square `n x n` Jacobian in compressed sparse
/// column (CSC) form: for column `j`, the rows `row_indices[col_ptrs[j]..col_ptrs[j + 1]]`,
/// sorted and without duplicates.
///
/// Jacobian values are always stored in this order; [`JacobianPattern::position`]
/// tells where entry `(row, col)` lives, so that an evaluator can precompute
/// its scatter targets once.
///
/// ```
/// use gne_core::mcp::JacobianPattern;
/// let p = JacobianPattern::from_entries(2, &[(1, 0), (0, 0), (1, 1)]).unwrap();
/// assert_eq!(p.nnz(), 3);
/// assert_eq!(p.position(0, 0), Some(0));
/// assert_eq!(p.position(1, 0), Some(1));
/// assert_eq!(p.position(0, 1), None);
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JacobianPattern {
    n: usize,
    col_ptrs: Vec<usize>,
    row_indices: Vec<usize>,
}

impl JacobianPattern {
    /// Builds the pattern from `(row, col)` entries in any order.
    ///
    /// # Errors
    /// [`McpError::PatternIndexOutOfRange`] for an index `>= n`,
    /// [`McpError::DuplicatePatternEntry`] for an entry given twice.
    pub fn from_entries(n: usize, entries: &[(usize, usize)]) -> Result<Self, McpError> {
        for &(row, col) in entries {
            if row >= n || col >= n {
                return Err(McpError::PatternIndexOutOfRange { row, col, n });
            }
        }
        let mut sorted: Vec<(usize, usize)> = entries.iter().map(|&(r, c)| (c, r)).collect();
        sorted.sort_unstable();
        if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
            let (col, row) = w[0];
            return Err(McpError::DuplicatePatternEntry { row, col });
        }
        Ok(Self::from_sorted_unique(n, &sorted))
    }

    /// Builds the pattern from entries that may repeat (repeats are merged).
    /// Useful for assembling a pattern from overlapping element blocks.
    ///
    /// # Errors
    /// [`McpError::PatternIndexOutOfRange`] for an index `>= n`.
    pub fn from_entries_merged(n: usize, entries: &[(usize, usize)]) -> Result<Self, McpError> {
        for &(row, col) in entries {
            if row >= n || col >= n {
                return Err(McpError::PatternIndexOutOfRange { row, col, n });
            }
        }
        let mut sorted: Vec<(usize, usize)> = entries.iter().map(|&(r, c)| (c, r)).collect();
        sorted.sort_unstable();
        sorted.dedup();
        Ok(Self::from_sorted_unique(n, &sorted))
    }

    /// `entries` holds `(col, row)` pairs, sorted and unique, all in range.
    fn from_sorted_unique(n: usize, entries: &[(usize, usize)]) -> Self {
        let mut col_ptrs = vec![0usize; n + 1];
        for &(col, _) in entries {
            col_ptrs[col + 1] += 1;
        }
        for j in 0..n {
            col_ptrs[j + 1] += col_ptrs[j];
        }
        let row_indices = entries.iter().map(|&(_, row)| row).collect();
        Self {
            n,
            col_ptrs,
            row_indices,
        }
    }

    /// The dense pattern of an `n x n` matrix (for small hand-written problems).
    pub fn dense(n: usize) -> Self {
        let entries: Vec<(usize, usize)> =
            (0..n).flat_map(|c| (0..n).map(move |r| (c, r))).collect();
        Self::from_sorted_unique(n, &entries)
    }

    /// Dimension `n`.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Number of structural nonzeros.
    pub fn nnz(&self) -> usize {
        self.row_indices.len()
    }

    /// Column pointers (length `n + 1`).
    pub fn col_ptrs(&self) -> &[usize] {
        &self.col_ptrs
    }

    /// Row indices, column by column (length `nnz`).
    pub fn row_indices(&self) -> &[usize] {
        &self.row_indices
    }

    /// Where entry `(row, col)` is stored in the values array, if it is in the pattern.
    pub fn position(&self, row: usize, col: usize) -> Option<usize> {
        if col >= self.n {
            return None;
        }
        let (start, end) = (self.col_ptrs[col], self.col_ptrs[col + 1]);
        self.row_indices[start..end]
            .binary_search(&row)
            .ok()
            .map(|k| start + k)
    }

    /// Iterates over `(row, col)` in storage order.
    pub fn entries(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.n).flat_map(move |c| {
            self.row_indices[self.col_ptrs[c]..self.col_ptrs[c + 1]]
                .iter()
                .map(move |&r| (r, c))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_out_of_range_and_duplicates() {
        assert_eq!(
            JacobianPattern::from_entries(2, &[(0, 2)]),
            Err(McpError::PatternIndexOutOfRange {
                row: 0,
                col: 2,
                n: 2
            })
        );
        assert_eq!(
            JacobianPattern::from_entries(3, &[(1, 2), (0, 0), (1, 2)]),
            Err(McpError::DuplicatePatternEntry { row: 1, col: 2 })
        );
        let merged = JacobianPattern::from_entries_merged(3, &[(1, 2), (0, 0), (1, 2)]).unwrap();
        assert_eq!(merged.nnz(), 2);
    }

    #[test]
    fn positions_follow_csc_order() {
        let p = JacobianPattern::from_entries(3, &[(2, 1), (0, 2), (0, 1), (1, 0)]).unwrap();
        let order: Vec<_> = p.entries().collect();
        assert_eq!(order, vec![(1, 0), (0, 1), (2, 1), (0, 2)]);
        for (k, &(r, c)) in order.iter().enumerate() {
            assert_eq!(p.position(r, c), Some(k));
        }
        assert_eq!(p.position(1, 1), None);
        assert_eq!(JacobianPattern::dense(3).nnz(), 9);
    }
}
