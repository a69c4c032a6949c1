//! Neighbour lists, built in one parallel pass: each block of query particles writes its
//! own compressed rows (target index and ∇W(x_i − x_j) at x(t) for every pair), so no
//! counting pass has to find the pairs twice. The PCISPH pressure loop runs several times per
//! step on positions x(t) and reuses the stored gradients. Block buffers are kept between
//! steps and only grow when a configuration has more pairs than any before it. Lists for the
//! enlarged interaction radius store indices and 1/r at x(t) instead
//! ([`NeighbourList::build_indices`]), which the interaction force reads in each PCISPH
//! iteration; the R- and h-lists come out of one scan ([`NeighbourList::build_with_narrower`]).

use crate::grid::{CellSort, UniformGrid};
use crate::kernels::Kernel;
use glam::Vec3;
use rayon::prelude::*;

/// 1/r for a pair at distance `r`, and 0 for a pair at one point (no direction).
#[inline(always)]
pub fn inverse_distance(r: f32) -> f32 {
    if r > 0.0 { 1.0 / r } else { 0.0 }
}

/// Query particles per block (one parallel task each).
const BLOCK: usize = 256;

/// The rows of one block of query particles.
#[derive(Clone, Debug, Default)]
struct Block {
    /// start[k]..start[k + 1] are the pairs of the block's k-th query particle.
    start: Vec<u32>,
    index: Vec<u32>,
    /// ∇W(x_i − x_j) per pair, for lists made by [`NeighbourList::build`].
    gradient: Vec<Vec3>,
    /// 1/|x_i − x_j| per pair (0 at zero distance), for index lists.
    inverse_distance: Vec<f32>,
}

impl Block {
    /// Empties the rows, keeping the buffers.
    fn reset(&mut self) {
        self.start.clear();
        self.index.clear();
        self.gradient.clear();
        self.inverse_distance.clear();
        self.start.push(0);
    }
}

/// Neighbours of each query particle among a target set, within a radius.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    blocks: Vec<Block>,
    len: usize,
}

/// The candidate targets of a query: the cells of a grid around it (itself excluded when
/// queries are the targets).
struct GridCells<'a> {
    cells: &'a CellSort,
    grid: &'a UniformGrid,
    same_set: bool,
}

impl GridCells<'_> {
    /// Calls `f(j)` for every candidate target j of query i at `xi` (a superset of the
    /// targets within the radius; the caller tests the distance).
    #[inline]
    fn for_each(&self, i: usize, xi: Vec3, mut f: impl FnMut(usize)) {
        self.cells.for_each_candidate(self.grid, xi, |j| {
            if !(self.same_set && j == i) {
                f(j)
            }
        });
    }
}

impl NeighbourList {
    /// Lists, for every `queries[i]`, the `targets[j]` with |x_i − x_j| < `radius` (j ≠ i when
    /// `same_set`), using the cell sort of `targets`. Within a row, targets are in sorted order.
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
        let candidates = GridCells { cells, grid, same_set };
        self.fill(queries, targets, radius, &candidates, |block, d, d2| {
            block.gradient.push(kernel.gradient(d, d2.sqrt()))
        });
    }

    /// Like [`NeighbourList::build`], storing 1/r instead of gradients: read it with
    /// [`NeighbourList::neighbours`] or [`NeighbourList::pairs_with_inverse_distance`].
    pub fn build_indices(
        &mut self,
        queries: &[Vec3],
        targets: &[Vec3],
        cells: &CellSort,
        grid: &UniformGrid,
        radius: f32,
        same_set: bool,
    ) {
        self.fill(queries, targets, radius, &GridCells { cells, grid, same_set }, |block, _, d2| {
            block.inverse_distance.push(inverse_distance(d2.sqrt()))
        });
    }

    /// Builds two lists in one grid scan: `self` lists the targets within `radius` (indices
    /// and 1/r, as [`NeighbourList::build_indices`]), `narrow` those within `narrow_radius` ≤ `radius` with their kernel gradients,
    /// as [`NeighbourList::build`] would. With the interaction radius R = 1.4h this saves a
    /// second pass over the R-list's 80 pairs per particle to filter the h-list out of it.
    #[allow(clippy::too_many_arguments)]
    pub fn build_with_narrower<G: Kernel>(
        &mut self,
        narrow: &mut NeighbourList,
        queries: &[Vec3],
        targets: &[Vec3],
        cells: &CellSort,
        grid: &UniformGrid,
        (radius, narrow_radius): (f32, f32),
        kernel: &G,
        same_set: bool,
    ) {
        let candidates = GridCells { cells, grid, same_set };
        let (r2, narrow_r2) = (radius * radius, narrow_radius * narrow_radius);
        let n_blocks = self.prepare(queries.len());
        narrow.prepare(queries.len());
        self.blocks[..n_blocks].par_iter_mut().zip(narrow.blocks[..n_blocks].par_iter_mut()).enumerate().for_each(
            |(b, (wide, near))| {
                wide.reset();
                near.reset();
                for (i, &xi) in queries.iter().enumerate().skip(b * BLOCK).take(BLOCK) {
                    candidates.for_each(i, xi, |j| {
                        let d = xi - targets[j];
                        let d2 = d.length_squared();
                        if d2 < r2 {
                            let r = d2.sqrt();
                            wide.index.push(j as u32);
                            wide.inverse_distance.push(inverse_distance(r));
                            if d2 < narrow_r2 {
                                near.index.push(j as u32);
                                near.gradient.push(kernel.gradient(d, r));
                            }
                        }
                    });
                    wide.start.push(wide.index.len() as u32);
                    near.start.push(near.index.len() as u32);
                }
            },
        );
    }

    /// Sizes the list for `len` queries; returns the number of blocks in use.
    fn prepare(&mut self, len: usize) -> usize {
        self.len = len;
        let n_blocks = len.div_ceil(BLOCK);
        if self.blocks.len() < n_blocks {
            self.blocks.resize_with(n_blocks, Block::default);
        }
        n_blocks
    }

    /// Fills every query's row with the candidates within `radius`, letting `store(block, d,
    /// r²)` add what the list keeps per pair beside the index.
    fn fill(
        &mut self,
        queries: &[Vec3],
        targets: &[Vec3],
        radius: f32,
        candidates: &GridCells<'_>,
        store: impl Fn(&mut Block, Vec3, f32) + Sync,
    ) {
        let r2 = radius * radius;
        let n_blocks = self.prepare(queries.len());
        self.blocks[..n_blocks].par_iter_mut().enumerate().for_each(|(b, block)| {
            block.reset();
            let first = b * BLOCK;
            for (i, &xi) in queries.iter().enumerate().skip(first).take(BLOCK) {
                candidates.for_each(i, xi, |j| {
                    let d = xi - targets[j];
                    let d2 = d.length_squared();
                    if d2 < r2 {
                        block.index.push(j as u32);
                        store(block, d, d2);
                    }
                });
                block.start.push(block.index.len() as u32);
            }
        });
    }

    /// The block holding query i's row, and the row's range in it.
    #[inline]
    fn row(&self, i: usize) -> (&Block, std::ops::Range<usize>) {
        let block = &self.blocks[i / BLOCK];
        let k = i % BLOCK;
        (block, block.start[k] as usize..block.start[k + 1] as usize)
    }

    /// Target indices and kernel gradients ∇_i W(x_i − x_j) of query i's pairs (lists made
    /// by [`NeighbourList::build`]).
    #[inline]
    pub fn pairs(&self, i: usize) -> (&[u32], &[Vec3]) {
        let (block, range) = self.row(i);
        (&block.index[range.clone()], &block.gradient[range])
    }

    /// Target indices and 1/|x_i − x_j| of query i's pairs (lists made by
    /// [`NeighbourList::build_indices`] or as the wide list of
    /// [`NeighbourList::build_with_narrower`]).
    #[inline]
    pub fn pairs_with_inverse_distance(&self, i: usize) -> (&[u32], &[f32]) {
        let (block, range) = self.row(i);
        (&block.index[range.clone()], &block.inverse_distance[range])
    }

    /// Target indices of query i's pairs.
    #[inline]
    pub fn neighbours(&self, i: usize) -> &[u32] {
        let (block, range) = self.row(i);
        &block.index[range]
    }

    /// True when query i has no pair.
    #[inline]
    pub fn is_empty_for(&self, i: usize) -> bool {
        let block = &self.blocks[i / BLOCK];
        let k = i % BLOCK;
        block.start[k] == block.start[k + 1]
    }

    /// Total number of stored pairs.
    pub fn pair_count(&self) -> usize {
        self.blocks[..self.len.div_ceil(BLOCK)].iter().map(|b| b.index.len()).sum()
    }

    /// Bytes held by the lists.
    pub fn memory_bytes(&self) -> usize {
        self.blocks
            .iter()
            .map(|b| {
                b.start.capacity() * 4
                    + b.index.capacity() * 4
                    + b.gradient.capacity() * 12
                    + b.inverse_distance.capacity() * 4
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::brute_force_neighbours;
    use crate::kernels::Spiky;
    use proptest::prelude::*;

    /// Sorts `positions` on a unit-cube grid and lists their neighbours within `radius`.
    fn sorted_with_lists(positions: &[Vec3], radius: f32, cells_per_radius: u32) -> (Vec<Vec3>, NeighbourList) {
        let grid = UniformGrid::new(Vec3::ZERO, Vec3::ONE, radius, cells_per_radius);
        let mut cells = CellSort::default();
        cells.sort(&grid, positions);
        let sorted: Vec<Vec3> = cells.order.iter().map(|&o| positions[o as usize]).collect();
        let mut list = NeighbourList::default();
        list.build(&sorted, &sorted, &cells, &grid, radius, &Spiky::new(radius), true);
        (sorted, list)
    }

    /// `n` points uniform in the unit cube.
    fn random_cloud(n: usize, seed: u64) -> Vec<Vec3> {
        let mut state = seed;
        let mut unit = || crate::rng::unit(&mut state);
        (0..n).map(|_| Vec3::new(unit(), unit(), unit())).collect()
    }

    /// The listed neighbours of i, ascending.
    fn listed(list: &NeighbourList, i: usize) -> Vec<usize> {
        let mut got: Vec<usize> = list.pairs(i).0.iter().map(|&j| j as usize).collect();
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
            cells_per_radius in 1u32..=3,
        ) {
            let positions: Vec<Vec3> = points.iter().map(|&(x, y, z)| Vec3::new(x, y, z)).collect();
            let (sorted, list) = sorted_with_lists(&positions, radius, cells_per_radius);
            for i in 0..sorted.len() {
                prop_assert_eq!(listed(&list, i), brute_force_neighbours(&sorted, i, radius), "particle {}", i);
            }
        }
    }

    #[test]
    fn neighbour_search_on_a_large_random_cloud() {
        // 20k points: many blocks.
        let positions = random_cloud(20_000, 7);
        let radius = 0.05;
        let (sorted, list) = sorted_with_lists(&positions, radius, 2);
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

    #[test]
    fn lists_built_together_at_two_radii_equal_brute_force() {
        let positions = random_cloud(3000, 11);
        let (h, big_r) = (0.06, 0.084);
        let grid = UniformGrid::new(Vec3::ZERO, Vec3::ONE, big_r, 2);
        let mut cells = CellSort::default();
        cells.sort(&grid, &positions);
        let sorted: Vec<Vec3> = cells.order.iter().map(|&o| positions[o as usize]).collect();
        let (mut wide, mut narrow) = (NeighbourList::default(), NeighbourList::default());
        wide.build_with_narrower(&mut narrow, &sorted, &sorted, &cells, &grid, (big_r, h), &Spiky::new(h), true);
        let mut alone = NeighbourList::default();
        alone.build(&sorted, &sorted, &cells, &grid, h, &Spiky::new(h), true);
        for i in 0..sorted.len() {
            let mut w: Vec<usize> = wide.neighbours(i).iter().map(|&j| j as usize).collect();
            w.sort_unstable();
            assert_eq!(w, brute_force_neighbours(&sorted, i, big_r));
            let (index, inverse) = wide.pairs_with_inverse_distance(i);
            for (&j, &inv) in index.iter().zip(inverse) {
                assert_eq!(inv, 1.0 / (sorted[i] - sorted[j as usize]).length(), "pair {i}–{j}");
            }
            assert_eq!(listed(&narrow, i), brute_force_neighbours(&sorted, i, h));
            // The same pairs in the same order, with the same gradients, as a list of its own.
            assert_eq!(narrow.pairs(i), alone.pairs(i));
        }
    }
}
