//! Neighbour lists in compressed-row form, built from a [`CellSort`] in two parallel passes
//! (count, then fill), with the kernel gradient of each pair stored beside its index: the
//! PCISPH pressure loop runs several times per step on positions x(t) and reuses them.

use crate::grid::{CellSort, UniformGrid};
use crate::kernels::Kernel;
use glam::Vec3;
use rayon::prelude::*;
use std::ops::Range;

/// Neighbours of each query particle among a target set, within a radius.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    start: Vec<u32>,
    /// Target indices, grouped by query particle, ascending within a group.
    pub index: Vec<u32>,
    /// ∇_i W(x_i − x_j) for each stored pair.
    pub gradient: Vec<Vec3>,
}

/// Query particles per parallel task when filling.
const FILL_GRAIN: usize = 512;

impl NeighbourList {
    /// Lists, for every `queries[i]`, the `targets[j]` with |x_i − x_j| < `radius` (j ≠ i when
    /// `same_set`), using the cell sort of `targets`.
    #[allow(clippy::too_many_arguments)]
    pub fn build<G: Kernel>(
        &mut self,
        queries: &[Vec3],
        targets: &[Vec3],
        cells: &CellSort,
        grid: &UniformGrid,
        radius: f32,
        kernel: &G,
        same_set: bool,
    ) {
        let r2 = radius * radius;
        let n = queries.len();
        self.start.clear();
        self.start.resize(n + 1, 0);
        self.start[1..].par_iter_mut().enumerate().for_each(|(i, count)| {
            let xi = queries[i];
            let mut c = 0u32;
            cells.for_each_candidate(grid, xi, |j| {
                if (xi - targets[j]).length_squared() < r2 && !(same_set && j == i) {
                    c += 1;
                }
            });
            *count = c;
        });
        for i in 0..n {
            self.start[i + 1] += self.start[i];
        }
        let total = self.start[n] as usize;
        // Grows only when a configuration has more pairs than any before it.
        self.index.resize(total, 0);
        self.gradient.resize(total, Vec3::ZERO);
        let ctx = Fill { queries, targets, cells, grid, r2, kernel, same_set, start: &self.start };
        ctx.fill(0..n, &mut self.index, &mut self.gradient);
    }

    /// Index range into [`NeighbourList::index`] / [`NeighbourList::gradient`] of query i.
    #[inline]
    pub fn range(&self, i: usize) -> Range<usize> {
        self.start[i] as usize..self.start[i + 1] as usize
    }

    /// Total number of stored pairs.
    pub fn pair_count(&self) -> usize {
        self.index.len()
    }

    /// Bytes held by the lists.
    pub fn memory_bytes(&self) -> usize {
        self.start.capacity() * 4 + self.index.capacity() * 4 + self.gradient.capacity() * 12
    }
}

struct Fill<'a, G> {
    queries: &'a [Vec3],
    targets: &'a [Vec3],
    cells: &'a CellSort,
    grid: &'a UniformGrid,
    r2: f32,
    kernel: &'a G,
    same_set: bool,
    start: &'a [u32],
}

impl<G: Kernel> Fill<'_, G> {
    /// Fills the rows of `queries[range]` into `index`/`gradient`, which hold exactly those
    /// rows; splits in halves so each task owns a disjoint slice.
    fn fill(&self, range: Range<usize>, index: &mut [u32], gradient: &mut [Vec3]) {
        if range.len() > FILL_GRAIN {
            let mid = range.start + range.len() / 2;
            let split = (self.start[mid] - self.start[range.start]) as usize;
            let (il, ir) = index.split_at_mut(split);
            let (gl, gr) = gradient.split_at_mut(split);
            rayon::join(|| self.fill(range.start..mid, il, gl), || self.fill(mid..range.end, ir, gr));
            return;
        }
        let base = self.start[range.start] as usize;
        for i in range {
            let xi = self.queries[i];
            let mut k = self.start[i] as usize - base;
            self.cells.for_each_candidate(self.grid, xi, |j| {
                let d = xi - self.targets[j];
                let d2 = d.length_squared();
                if d2 < self.r2 && !(self.same_set && j == i) {
                    index[k] = j as u32;
                    gradient[k] = self.kernel.gradient(d, d2.sqrt());
                    k += 1;
                }
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::brute_force_neighbours;
    use crate::kernels::Spiky;
    use proptest::prelude::*;

    /// Sorts `positions` on a unit-cube grid and lists their neighbours within `radius`.
    fn sorted_with_lists(positions: &[Vec3], radius: f32) -> (Vec<Vec3>, NeighbourList) {
        let grid = UniformGrid::new(Vec3::ZERO, Vec3::ONE, radius);
        let mut cells = CellSort::default();
        cells.sort(&grid, positions);
        let sorted: Vec<Vec3> = cells.order.iter().map(|&o| positions[o as usize]).collect();
        let mut list = NeighbourList::default();
        list.build(&sorted, &sorted, &cells, &grid, radius, &Spiky::new(radius), true);
        (sorted, list)
    }

    /// The listed neighbours of i, ascending.
    fn listed(list: &NeighbourList, i: usize) -> Vec<usize> {
        let mut got: Vec<usize> = list.index[list.range(i)].iter().map(|&j| j as usize).collect();
        got.sort_unstable();
        got
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        /// Grid neighbour sets equal brute force on random clouds, including points outside
        /// the grid (clamped into border cells).
        #[test]
        fn neighbour_sets_equal_brute_force(
            points in proptest::collection::vec((-0.2f32..1.2, -0.2f32..1.2, -0.2f32..1.2), 1..600),
            radius in 0.02f32..0.3,
        ) {
            let positions: Vec<Vec3> = points.iter().map(|&(x, y, z)| Vec3::new(x, y, z)).collect();
            let (sorted, list) = sorted_with_lists(&positions, radius);
            for i in 0..sorted.len() {
                prop_assert_eq!(listed(&list, i), brute_force_neighbours(&sorted, i, radius), "particle {}", i);
            }
        }
    }

    #[test]
    fn neighbour_search_on_a_large_random_cloud() {
        // 20k points: exercises the parallel split of the fill pass.
        let mut state = 7u64;
        let positions: Vec<Vec3> = (0..20_000)
            .map(|_| {
                Vec3::new(crate::rng::unit(&mut state), crate::rng::unit(&mut state), crate::rng::unit(&mut state))
            })
            .collect();
        let radius = 0.05;
        let (sorted, list) = sorted_with_lists(&positions, radius);
        let mismatches = (0..sorted.len())
            .step_by(97)
            .filter(|&i| listed(&list, i) != brute_force_neighbours(&sorted, i, radius))
            .count();
        println!(
            "{} pairs, {mismatches} mismatching particles of {} checked",
            list.pair_count(),
            sorted.len() / 97 + 1
        );
        assert_eq!(mismatches, 0);
    }
}
