//! Neighbour search: the uniform [`grid`] with its cell sort, and neighbour lists built in one parallel pass: each block of query particles writes its
//! own compressed rows (target index and ∇W(x_i − x_j) at x(t) for every pair), so no
//! counting pass has to find the pairs twice. The PCISPH pressure loop runs several times per
//! step on positions x(t) and reuses the stored gradients. Block buffers are kept between
//! steps and only grow when a configuration has more pairs than any before it. Lists for the
//! enlarged interaction radius store indices and 1/r at x(t) instead
//! ([`NeighbourList::build_indices`]), which the interaction force reads in each PCISPH
//! iteration; the R- and h-lists come out of one scan ([`NeighbourList::build_with_narrower`]).
//!
//! A list whose queries are its targets also records its slabs: runs of `reach` layers of
//! grid cells along z, which are contiguous in the sorted order. Since rows are sorted and a
//! neighbour lies at most `reach` layers away, every pair (i, j > i) of a query in one slab
//! ends in that slab or the next. [`NeighbourList::for_each_slab`] hands out the slabs in
//! two colours, each with the accumulators of its window of two slabs, so that a symmetric
//! pair sum can evaluate each pair once and add it to both particles in parallel, in an order
//! that does not depend on the number of threads.

pub mod grid;

use crate::kernels::Kernel;
use glam::{IVec3, Vec3};
use grid::{CellSort, UniformGrid};
use rayon::prelude::*;
use std::ops::Range;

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
    /// One query's candidates during a scan: those before it in the sorted order when a scan
    /// of each pair once splits them off (empty otherwise), and the rest.
    before: Candidates,
    after: Candidates,
}

/// Candidate targets of one query within a radius, with their squared distances, collected
/// without a branch per candidate: each is written, and the count advances past those
/// within. Whether a candidate lies within R is close to a coin toss (about 40 % of a
/// half-size-cell scan), so a branch would be mispredicted often.
#[derive(Clone, Debug, Default)]
struct Candidates {
    /// Storage; the first `len` entries are in use.
    index: Vec<u32>,
    distance2: Vec<f32>,
    len: usize,
}

impl Candidates {
    /// Adds the targets of `range` (none if it is reversed) closer to `xi` than √`radius2`.
    #[inline(always)]
    fn add_within(&mut self, xi: Vec3, targets: &[Vec3], range: Range<usize>, radius2: f32) {
        let range = range.start..range.end.max(range.start);
        let end = self.len + range.len();
        if self.index.len() < end {
            self.index.resize(end, 0);
            self.distance2.resize(end, 0.0);
        }
        let (index, distance2) = (&mut self.index[..end], &mut self.distance2[..end]);
        let mut k = self.len;
        for (j, target) in range.clone().zip(&targets[range]) {
            let d2 = (xi - *target).length_squared();
            index[k] = j as u32;
            distance2[k] = d2;
            k += (d2 < radius2) as usize;
        }
        self.len = k;
    }

    /// Keeps the candidates closer than √`radius2`, in order.
    #[inline(always)]
    fn keep_within(&mut self, radius2: f32) {
        let mut k = 0;
        for m in 0..self.len {
            let (j, d2) = (self.index[m], self.distance2[m]);
            self.index[k] = j;
            self.distance2[k] = d2;
            k += (d2 < radius2) as usize;
        }
        self.len = k;
    }

    fn pairs(&self) -> (&[u32], &[f32]) {
        (&self.index[..self.len], &self.distance2[..self.len])
    }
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
    /// First query of each slab and, last, the number of queries (empty unless queries are
    /// the targets).
    slab_starts: Vec<u32>,
    /// Rows hold only the pairs j > i ([`NeighbourList::build_with_narrower`]).
    each_pair_once: bool,
}

/// The candidate targets of a query: the cells of a grid around it (itself excluded when
/// queries are the targets).
struct GridCells<'a> {
    cells: &'a CellSort,
    grid: &'a UniformGrid,
    same_set: bool,
}

impl GridCells<'_> {
    /// Writes the first sorted index of every slab of `reach` z-layers, then the count.
    fn slab_starts(&self, starts: &mut Vec<u32>) {
        starts.clear();
        if !self.same_set {
            return;
        }
        let reach = self.grid.reach().max(1) as usize;
        let layers = self.grid.dims().z as usize;
        let layer_start = |z: usize| self.cells.cell_start[self.grid.linear(IVec3::new(0, 0, z as i32))];
        starts.extend((0..layers).step_by(reach).map(layer_start));
        starts.push(*self.cells.cell_start.last().expect("a sorted grid has a cell"));
    }

    /// Adds to `out` the targets within √`radius2` of query i at `xi` (i itself excluded when
    /// queries are the targets), in sorted order.
    #[inline]
    fn add_within(&self, i: usize, xi: Vec3, targets: &[Vec3], radius2: f32, out: &mut Candidates) {
        self.cells.for_each_candidate_row(self.grid, xi, |row| {
            if self.same_set {
                // Rows ascend, so i can only split its own row.
                out.add_within(xi, targets, row.start..row.end.min(i), radius2);
                out.add_within(xi, targets, row.start.max(i + 1)..row.end, radius2);
            } else {
                out.add_within(xi, targets, row, radius2);
            }
        });
    }
}

/// Appends ∇W(x_i − x_j) for the targets `index` at squared distances `distance2` from `xi`.
#[inline(always)]
fn extend_gradients<G: Kernel>(
    out: &mut Vec<Vec3>,
    kernel: &G,
    xi: Vec3,
    targets: &[Vec3],
    (index, distance2): (&[u32], &[f32]),
) {
    out.extend(index.iter().zip(distance2).map(|(&j, &d2)| kernel.gradient(xi - targets[j as usize], d2.sqrt())));
}

/// Appends 1/r for the squared distances `distance2`.
#[inline(always)]
fn extend_inverse_distances(out: &mut Vec<f32>, distance2: &[f32]) {
    out.extend(distance2.iter().map(|&d2| inverse_distance(d2.sqrt())));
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
        self.fill(queries, targets, radius, &candidates, |gradient, _, xi, pairs| {
            extend_gradients(gradient, kernel, xi, targets, pairs)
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
        self.fill(queries, targets, radius, &GridCells { cells, grid, same_set }, |_, inverse, _, (_, d2)| {
            extend_inverse_distances(inverse, d2)
        });
    }

    /// Builds two lists in one grid scan: `self` lists the targets within `radius` (indices
    /// and 1/r, as [`NeighbourList::build_indices`]), `narrow` those within `narrow_radius` ≤ `radius` with their kernel gradients,
    /// as [`NeighbourList::build`] would. With the interaction radius R = 1.4h this saves a
    /// second pass over the R-list's 80 pairs per particle to filter the h-list out of it.
    /// With `each_pair_once` (queries being the targets) `self` keeps only the pairs j > i,
    /// the ends of the full rows: a symmetric pair sum needs no more
    /// ([`NeighbourList::for_each_slab`]), and the scan then computes 1/r for half the pairs.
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
        (same_set, each_pair_once): (bool, bool),
    ) {
        assert!(same_set || !each_pair_once, "a list of each pair once needs queries that are the targets");
        let candidates = GridCells { cells, grid, same_set };
        let (r2, narrow_r2) = (radius * radius, narrow_radius * narrow_radius);
        let n_blocks = self.prepare(queries.len());
        self.each_pair_once = each_pair_once;
        candidates.slab_starts(&mut self.slab_starts);
        narrow.prepare(queries.len());
        narrow.each_pair_once = false;
        candidates.slab_starts(&mut narrow.slab_starts);
        self.blocks[..n_blocks].par_iter_mut().zip(narrow.blocks[..n_blocks].par_iter_mut()).enumerate().for_each(
            |(b, (wide, near))| {
                wide.reset();
                near.reset();
                let Block { start, index, inverse_distance: inverse, before, after, .. } = wide;
                for (i, &xi) in queries.iter().enumerate().skip(b * BLOCK).take(BLOCK) {
                    (before.len, after.len) = (0, 0);
                    if each_pair_once {
                        // Rows ascend, so i splits its own row into the pairs j < i and j > i;
                        // the rows before it hold only pairs j < i, wanted within the narrow
                        // radius alone.
                        cells.for_each_candidate_row_narrow_before(grid, xi, narrow_radius, |row| {
                            before.add_within(xi, targets, row.start..row.end.min(i), narrow_r2);
                            after.add_within(xi, targets, row.start.max(i + 1)..row.end, r2);
                        });
                    } else {
                        candidates.add_within(i, xi, targets, r2, after);
                    }
                    index.extend_from_slice(after.pairs().0);
                    extend_inverse_distances(inverse, after.pairs().1);
                    // The narrow row: the pairs before i, then those after, in sorted order.
                    for side in [&mut *before, &mut *after] {
                        side.keep_within(narrow_r2);
                        near.index.extend_from_slice(side.pairs().0);
                        extend_gradients(&mut near.gradient, kernel, xi, targets, side.pairs());
                    }
                    start.push(index.len() as u32);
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

    /// Fills every query's row with the candidates within `radius`, letting `store(gradients,
    /// inverse_distances, x_i, (targets, squared distances))` add what the list keeps per
    /// pair beside the index.
    fn fill(
        &mut self,
        queries: &[Vec3],
        targets: &[Vec3],
        radius: f32,
        candidates: &GridCells<'_>,
        store: impl Fn(&mut Vec<Vec3>, &mut Vec<f32>, Vec3, (&[u32], &[f32])) + Sync,
    ) {
        let r2 = radius * radius;
        let n_blocks = self.prepare(queries.len());
        self.each_pair_once = false;
        candidates.slab_starts(&mut self.slab_starts);
        self.blocks[..n_blocks].par_iter_mut().enumerate().for_each(|(b, block)| {
            block.reset();
            let Block { start, index, gradient, inverse_distance, after, .. } = block;
            for (i, &xi) in queries.iter().enumerate().skip(b * BLOCK).take(BLOCK) {
                after.len = 0;
                candidates.add_within(i, xi, targets, r2, after);
                index.extend_from_slice(after.pairs().0);
                store(gradient, inverse_distance, xi, after.pairs());
                start.push(index.len() as u32);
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

    /// Calls `visit(slab, window, offset)` for every slab of queries, where `window` holds the
    /// accumulators `out[offset..]` of the slab and the next one: for every pair (i, j) of the
    /// list with i in `slab` and j > i, both `i − offset` and `j − offset` index `window`.
    /// Slabs of one colour (even, then odd) share no accumulator and run in parallel; each
    /// slab runs its queries in order, so sums come out the same on any number of threads.
    /// Only for lists whose queries are their targets; `out` has one entry per query.
    pub fn for_each_slab<T: Send>(&self, out: &mut [T], visit: impl Fn(Range<usize>, &mut [T], usize) + Sync) {
        assert_eq!(out.len(), self.len, "one accumulator per query");
        let Some(slabs) = self.slab_starts.len().checked_sub(1) else {
            assert_eq!(self.len, 0, "slabs are recorded for lists whose queries are their targets");
            return;
        };
        for colour in 0..2.min(slabs) {
            let first = self.slab_starts[colour] as usize;
            let windows = (slabs - colour).div_ceil(2);
            self.visit_windows(colour, 0..windows, &mut out[first..], first, &visit);
        }
    }

    /// Splits `windows` (window k: slab `colour + 2k` and the next) in halves down to one,
    /// `out` being the accumulators from the first window's start on.
    fn visit_windows<T: Send>(
        &self,
        colour: usize,
        windows: Range<usize>,
        out: &mut [T],
        offset: usize,
        visit: &(impl Fn(Range<usize>, &mut [T], usize) + Sync),
    ) {
        let start = |k: usize| self.slab_starts[colour + 2 * k] as usize;
        if windows.len() == 1 {
            let slab = colour + 2 * windows.start;
            visit(start(windows.start)..self.slab_starts[slab + 1] as usize, out, offset);
            return;
        }
        let middle = windows.start + windows.len() / 2;
        let (low, high) = out.split_at_mut(start(middle) - offset);
        rayon::join(
            || self.visit_windows(colour, windows.start..middle, low, offset, visit),
            || self.visit_windows(colour, middle..windows.end, high, start(middle), visit),
        );
    }

    /// Whether rows hold only the pairs j > i (otherwise every pair, from both sides).
    pub fn lists_each_pair_once(&self) -> bool {
        self.each_pair_once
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
            .sum::<usize>()
            + self.slab_starts.capacity() * 4
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::Spiky;
    use crate::neighbours::grid::brute_force_neighbours;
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

    /// `n` points in [−0.1, 1.1]³, some outside a unit-cube grid (clamped into its border).
    fn cloud_beyond_the_grid(n: usize, seed: u64) -> Vec<Vec3> {
        random_cloud(n, seed).into_iter().map(|p| p * 1.2 - Vec3::splat(0.1)).collect()
    }

    /// `positions` sorted on a unit-cube grid of half-size cells at `radius`.
    fn sorted_on_half_cells(positions: &[Vec3], radius: f32) -> (UniformGrid, CellSort, Vec<Vec3>) {
        let grid = UniformGrid::new(Vec3::ZERO, Vec3::ONE, radius, 2);
        let mut cells = CellSort::default();
        cells.sort(&grid, positions);
        let sorted = cells.order.iter().map(|&o| positions[o as usize]).collect();
        (grid, cells, sorted)
    }

    /// The R-list (wide) and h-list (narrow, gradients of `kernel`) of `queries` built in one
    /// scan.
    fn lists_at_two_radii(
        queries: &[Vec3],
        (grid, cells, sorted): (&UniformGrid, &CellSort, &[Vec3]),
        (big_r, kernel): (f32, &Spiky),
        modes: (bool, bool),
    ) -> (NeighbourList, NeighbourList) {
        let (mut wide, mut narrow) = (NeighbourList::default(), NeighbourList::default());
        let h = kernel.support();
        wide.build_with_narrower(&mut narrow, queries, sorted, cells, grid, (big_r, h), kernel, modes);
        (wide, narrow)
    }

    #[test]
    fn lists_built_together_at_two_radii_equal_brute_force() {
        let (h, big_r) = (0.06, 0.084);
        let (grid, cells, sorted) = sorted_on_half_cells(&cloud_beyond_the_grid(3000, 11), big_r);
        // One kernel for both builds: its constants must be the same to the bit.
        let kernel = Spiky::new(h);
        let mut alone = NeighbourList::default();
        alone.build(&sorted, &sorted, &cells, &grid, h, &kernel, true);
        for each_pair_once in [false, true] {
            let (wide, narrow) =
                lists_at_two_radii(&sorted, (&grid, &cells, &sorted), (big_r, &kernel), (true, each_pair_once));
            assert_eq!(wide.lists_each_pair_once(), each_pair_once);
            for i in 0..sorted.len() {
                // Rows ascend, so they equal brute force without sorting.
                let w: Vec<usize> = wide.neighbours(i).iter().map(|&j| j as usize).collect();
                let all = brute_force_neighbours(&sorted, i, big_r);
                let expected: Vec<usize> = all.into_iter().filter(|&j| !each_pair_once || j > i).collect();
                assert_eq!(w, expected, "particle {i}, each pair once: {each_pair_once}");
                let (index, inverse) = wide.pairs_with_inverse_distance(i);
                for (&j, &inv) in index.iter().zip(inverse) {
                    assert_eq!(inv, 1.0 / (sorted[i] - sorted[j as usize]).length(), "pair {i}–{j}");
                }
                // The same pairs in the same order, with the same gradients, as a list of its own.
                assert_eq!(listed(&narrow, i), brute_force_neighbours(&sorted, i, h));
                assert_eq!(narrow.pairs(i), alone.pairs(i));
            }
        }
    }

    #[test]
    fn lists_of_other_targets_built_together_equal_brute_force() {
        let queries = cloud_beyond_the_grid(1500, 3);
        let (h, big_r) = (0.06, 0.084);
        let (grid, cells, sorted) = sorted_on_half_cells(&cloud_beyond_the_grid(2000, 5), big_r);
        let (wide, narrow) =
            lists_at_two_radii(&queries, (&grid, &cells, &sorted), (big_r, &Spiky::new(h)), (false, false));
        let within = |x: Vec3, radius: f32| -> Vec<usize> {
            (0..sorted.len()).filter(|&j| (x - sorted[j]).length_squared() < radius * radius).collect()
        };
        for (i, &x) in queries.iter().enumerate() {
            assert_eq!(wide.neighbours(i).iter().map(|&j| j as usize).collect::<Vec<_>>(), within(x, big_r));
            assert_eq!(listed(&narrow, i), within(x, h));
        }
    }

    #[test]
    fn slabs_give_every_later_pair_a_window_and_share_none() {
        let (h, big_r) = (0.05, 0.07);
        let (grid, cells, sorted) = sorted_on_half_cells(&cloud_beyond_the_grid(4000, 17), big_r);
        let (wide, _) = lists_at_two_radii(&sorted, (&grid, &cells, &sorted), (big_r, &Spiky::new(h)), (true, true));
        // Count, per particle, its visits as a query and as the later particle of a pair:
        // each query once, each pair inside the window of its query's slab (an index outside
        // it would panic).
        let mut visits = vec![(0u32, 0u32); sorted.len()];
        let slabs = std::sync::Mutex::new(Vec::new());
        wide.for_each_slab(&mut visits, |slab, window, offset| {
            slabs.lock().unwrap().push(slab.clone());
            for i in slab {
                window[i - offset].0 += 1;
                for &j in wide.neighbours(i) {
                    assert!(j as usize > i && (j as usize - offset) < window.len(), "pair {i}–{j} outside its window");
                    window[j as usize - offset].1 += 1;
                }
            }
        });
        assert!(visits.iter().all(|v| v.0 == 1), "every query in exactly one slab");
        let mut mirrored = vec![0u32; sorted.len()];
        for i in 0..sorted.len() {
            for &j in wide.neighbours(i) {
                mirrored[j as usize] += 1;
            }
        }
        assert!(visits.iter().zip(&mirrored).all(|(v, &m)| v.1 == m));
        let slabs = slabs.into_inner().unwrap();
        println!("{} slabs for {} particles", slabs.len(), sorted.len());
        assert!(slabs.len() >= 6, "a unit cube at R = 0.07 has 8 slabs of two half-size layers");
    }
}
