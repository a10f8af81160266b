//! A precomputed index into a table axis, so that finding the cell of a value costs a
//! shift and, at most, a step or two instead of a binary search.
//!
//! The key of a value is its IEEE-754 bit pattern: for non-negative doubles it
//! increases with the value, and it is close to a scaled logarithm (exponent, then
//! mantissa), so buckets of equal key width are nearly uniform in log x. That suits
//! ANEOS axes, which are close to log-uniform, without a `log` call per lookup, and it
//! works for any strictly increasing axis: a bucket only gives a *start*, the cell
//! found for a bucket's lowest value, from which the lookup walks up to the cell the
//! binary search would find. The result is therefore the same cell, to the bit, for
//! every axis; a poorly matched axis costs more steps, never a different answer.
//!
//! A zero first node (allowed, see `data`) would stretch the keys over every exponent
//! between 0 and the next node, so the index starts at the first positive node; values
//! below it, and NaN, take the binary search.

/// Buckets per node covered (a power of two is not needed; the bucket count is).
const BUCKETS_PER_NODE: usize = 8;

#[derive(Debug, Clone)]
pub(super) struct AxisIndex {
    /// First node the index covers (the first positive one).
    first: usize,
    /// Key of that node.
    base: u64,
    /// Key bits dropped to form a bucket number.
    shift: u32,
    /// Per bucket: the cell of the bucket's lowest value.
    start: Vec<u32>,
}

impl AxisIndex {
    /// Index of a strictly increasing axis (validated by `data`).
    pub(super) fn new(grid: &[f64]) -> Self {
        let n = grid.len();
        let first = grid.iter().position(|&g| g > 0.0).unwrap_or(n);
        if first + 1 >= n || grid[0] < 0.0 {
            return Self { first: n, base: 0, shift: 0, start: Vec::new() };
        }
        let base = grid[first].to_bits();
        let range = grid[n - 1].to_bits() - base;
        let wanted = (BUCKETS_PER_NODE * (n - first)) as u64;
        let mut shift = 0;
        while (range >> shift) >= wanted {
            shift += 1;
        }
        let buckets = (range >> shift) as usize + 1;
        let start = (0..buckets).map(|b| cell_by_search(grid, f64::from_bits(base + ((b as u64) << shift))) as u32).collect();
        Self { first, base, shift, start }
    }

    /// The cell k (0 ≤ k ≤ n − 2) with grid[k] ≤ x < grid[k + 1] (the last cell when x
    /// is the last node), for x within [grid[0], grid[n − 1]]: the cell of
    /// [`cell_by_search`].
    #[inline(always)]
    pub(super) fn cell(&self, grid: &[f64], x: f64) -> usize {
        if self.start.is_empty() || !(x >= grid[self.first]) {
            return cell_by_search(grid, x);
        }
        let last = grid.len() - 2;
        let mut k = self.start[((x.to_bits() - self.base) >> self.shift) as usize] as usize;
        while k < last && grid[k + 1] <= x {
            k += 1;
        }
        k
    }
}

/// The binary search the index replaces (and falls back to).
#[inline]
pub(super) fn cell_by_search(grid: &[f64], x: f64) -> usize {
    grid.partition_point(|&g| g <= x).saturating_sub(1).min(grid.len() - 2)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values at, just around and between the nodes, and random ones.
    fn probes(grid: &[f64]) -> Vec<f64> {
        let mut v = vec![];
        for w in grid.windows(2) {
            for x in [w[0], w[1], 0.5 * (w[0] + w[1]), w[0] + 0.999 * (w[1] - w[0])] {
                v.extend([x, f64::from_bits(x.to_bits().saturating_sub(1)), f64::from_bits(x.to_bits() + 1)]);
            }
        }
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..20_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let u = (s >> 11) as f64 / (1u64 << 53) as f64;
            v.push(grid[0] + u * (grid[grid.len() - 1] - grid[0]));
            v.push(grid[grid.len() - 1] * u.powi(8));
        }
        v.retain(|x| *x >= grid[0] && *x <= grid[grid.len() - 1]);
        v
    }

    fn same_cells_as_the_search(grid: &[f64]) {
        let index = AxisIndex::new(grid);
        for x in probes(grid) {
            assert_eq!(index.cell(grid, x), cell_by_search(grid, x), "x = {x:e} on {grid:?}");
        }
    }

    #[test]
    fn index_finds_the_cells_of_the_binary_search() {
        let log: Vec<f64> = (0..120).map(|k| 1e-3 * 10f64.powf(k as f64 * 8.0 / 119.0)).collect();
        same_cells_as_the_search(&log);
        let lin: Vec<f64> = (0..60).map(|k| 1.0 + 250.0 * k as f64).collect();
        same_cells_as_the_search(&lin);
        let mut with_zero = vec![0.0];
        with_zero.extend(&log);
        same_cells_as_the_search(&with_zero);
        // Irregular: clustered nodes, a huge jump, two nodes only.
        same_cells_as_the_search(&[1.0, 1.0 + 1e-12, 1.0 + 2e-12, 3.0, 1e30]);
        same_cells_as_the_search(&[0.0, 5.0]);
        same_cells_as_the_search(&[2.0, 5.0]);
        let neg = [-3.0, -1.0, 0.0, 2.0];
        same_cells_as_the_search(&neg);
    }

    #[test]
    fn index_of_a_log_axis_is_small_and_walks_little() {
        let log: Vec<f64> = (0..120).map(|k| 1e-3 * 10f64.powf(k as f64 * 8.0 / 119.0)).collect();
        let index = AxisIndex::new(&log);
        assert!(index.start.len() <= 2 * BUCKETS_PER_NODE * log.len(), "{}", index.start.len());
        // No bucket starts more than one cell below the cell of its highest value.
        let most = index.start.windows(2).map(|w| w[1] - w[0]).max().unwrap();
        assert!(most <= 1, "{most}");
    }
}
