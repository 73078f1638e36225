//! Which joins of the curvature profile lie within reach of a point, found
//! from a table of cells instead of two binary searches.
//!
//! The smoothed curvature evaluates only the joins `b` with
//! `x - reach <= b <= x + reach`. Two `partition_point`s over the sorted
//! joins found that window at every evaluation: two chains of dependent
//! loads, about 70% of the profile's time inside a racing solve (`perf`,
//! docs/performance.md). The table divides the line into cells of width
//! `reach / 8` and keeps, for every cell boundary, how many joins lie
//! left of it (shifted by `reach` either way); a point's window is then
//! searched only among the few joins between the bounds of its cell and
//! its neighbours. The result is exactly the two `partition_point`s'.

/// Cells per `reach`: a cell's bounds then differ by about one join.
const CELLS_PER_REACH: f64 = 8.0;

/// Most cells of one table; a longer track gets wider cells.
const MAX_CELLS: usize = 1 << 16;

/// The sorted joins and the bounds of their window by cell.
#[derive(Debug, Clone)]
pub(crate) struct JoinWindows {
    joins: Vec<f64>,
    reach: f64,
    /// Left end of cell 0, two cells left of the first join's reach.
    start: f64,
    inv_cell: f64,
    /// `below[k]`: joins `b < start + k h - reach`, for `k = 0..=cells`.
    below: Vec<usize>,
    /// `through[k]`: joins `b <= start + k h + reach`.
    through: Vec<usize>,
}

impl JoinWindows {
    /// The table for `joins` (sorted, finite) and `reach > 0`.
    pub(crate) fn new(joins: Vec<f64>, reach: f64) -> Self {
        let (Some(&first), Some(&last)) = (joins.first(), joins.last()) else {
            return Self {
                joins,
                reach,
                start: 0.0,
                inv_cell: 0.0,
                below: vec![0],
                through: vec![0],
            };
        };
        let span = last - first + 2.0 * reach;
        let cell = (reach / CELLS_PER_REACH).max(span / (MAX_CELLS - 8) as f64);
        let start = first - reach - 2.0 * cell;
        let cells = ((span + 4.0 * cell) / cell).ceil() as usize + 1;
        let edge = |k: usize| start + k as f64 * cell;
        let below = (0..=cells)
            .map(|k| joins.partition_point(|&b| b < edge(k) - reach))
            .collect();
        let through = (0..=cells)
            .map(|k| joins.partition_point(|&b| b <= edge(k) + reach))
            .collect();
        Self {
            joins,
            reach,
            start,
            inv_cell: 1.0 / cell,
            below,
            through,
        }
    }

    /// The joins, sorted.
    #[inline]
    pub(crate) fn joins(&self) -> &[f64] {
        &self.joins
    }

    /// `(lo, hi)`: the joins with `b < x - reach` are `..lo`, those with
    /// `b <= x + reach` are `..hi` (`x` finite).
    #[inline]
    pub(crate) fn window(&self, x: f64) -> (usize, usize) {
        let joins = self.joins.as_slice();
        let last = self.below.len() - 1;
        // `as` saturates: points left of the table fall in cell 0. Rounding
        // may put `x` one cell off; the bounds span a cell either side.
        let cell = (((x - self.start) * self.inv_cell) as usize).min(last);
        let (from, to) = (cell.saturating_sub(1), cell + 2);
        let bounds = |table: &[usize]| (table[from], table.get(to).copied().unwrap_or(joins.len()));
        let (left, right) = (x - self.reach, x + self.reach);
        let (a, b) = bounds(&self.below);
        let lo = a + joins[a..b].partition_point(|&j| j < left);
        let (a, b) = bounds(&self.through);
        let hi = a + joins[a..b].partition_point(|&j| j <= right);
        (lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::JoinWindows;

    /// The two binary searches the table replaces.
    fn searched(joins: &[f64], reach: f64, x: f64) -> (usize, usize) {
        let lo = joins.partition_point(|&b| b < x - reach);
        let hi = lo + joins[lo..].partition_point(|&b| b <= x + reach);
        (lo, hi)
    }

    #[test]
    fn the_table_finds_the_binary_searches_window_everywhere() {
        let reach = 2.0;
        let tables: [Vec<f64>; 4] = [
            vec![],
            vec![3.0],
            // Joins closer than a cell, and a long gap.
            vec![-1.0, -0.99, 0.0, 0.15, 2.251, 5.87, 40.0, 40.1],
            (0..300).map(|k| -7.0 + 0.37 * k as f64).collect(),
        ];
        for joins in &tables {
            let table = JoinWindows::new(joins.clone(), reach);
            let mut points: Vec<f64> = (0..4000).map(|k| -60.0 + 0.031 * k as f64).collect();
            // Exactly at a reach boundary, and one ulp either side.
            for &b in joins {
                for edge in [b - reach, b + reach, b] {
                    points.extend([edge, edge.next_up(), edge.next_down()]);
                }
            }
            points.extend([-1e300, 1e300, f64::MIN, f64::MAX, 0.0, -0.0]);
            for x in points {
                assert_eq!(
                    table.window(x),
                    searched(joins, reach, x),
                    "joins {joins:?}, x = {x}"
                );
            }
        }
    }

    #[test]
    fn a_long_track_gets_wider_cells_not_a_huge_table() {
        let joins: Vec<f64> = (0..100_000).map(|k| k as f64 * 50.0).collect();
        let table = JoinWindows::new(joins.clone(), 2.0);
        assert!(table.below.len() <= super::MAX_CELLS + 8);
        for k in 0..20_000 {
            let x = -10.0 + k as f64 * 250.3;
            assert_eq!(table.window(x), searched(&joins, 2.0, x));
        }
    }
}
