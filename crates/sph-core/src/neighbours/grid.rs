//! Uniform neighbour grid: a counting sort of particles by cell and a scan of the cells around
//! a point, done as rows of x-adjacent cells (contiguous in the sorted order). The cell is the
//! search radius divided by `cells_per_radius`: 1 gives the classic 27-cell scan (9 rows of 3);
//! 2 scans half-size cells (at most 25 rows of 5), which pays at the enlarged interaction
//! radius. Rows out of reach of the query are skipped and the rest cut to the sphere: on
//! average 84 half-size cells, a volume of 10.5R³ instead of the 27R³ of the classic scan.
//!
//! Particles outside the grid are clamped into its border cells. Clamping moves coordinates
//! by at most the amount they lie outside, so two particles within the radius of each other
//! still land within `cells_per_radius` cells and no neighbour is lost.

use glam::{IVec3, Vec3};
use rayon::prelude::*;

/// Largest number of cells a grid may have; larger domains get larger cells.
pub const MAX_CELLS: usize = 1 << 24;

/// Geometry of the grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UniformGrid {
    origin: Vec3,
    inv_cell: f32,
    cell_size: f32,
    reach: i32,
    dims: IVec3,
}

impl UniformGrid {
    /// A grid over [lo, hi] whose scans find every particle within `radius`, with cells of
    /// at least `radius / cells_per_radius`.
    pub fn new(lo: Vec3, hi: Vec3, radius: f32, cells_per_radius: u32) -> Self {
        let reach = cells_per_radius.max(1) as i32;
        let cell_size = radius / reach as f32;
        let extent = (hi - lo).max(Vec3::splat(cell_size));
        let mut size = cell_size;
        let dims_for = |s: f32| (extent / s).ceil().as_ivec3().max(IVec3::ONE);
        let mut dims = dims_for(size);
        while (dims.x as usize) * (dims.y as usize) * (dims.z as usize) > MAX_CELLS {
            size *= 1.25;
            dims = dims_for(size);
        }
        Self { origin: lo, inv_cell: 1.0 / size, cell_size: size, reach, dims }
    }

    /// The radius a scan covers (≥ the requested one).
    pub fn radius(&self) -> f32 {
        self.cell_size * self.reach as f32
    }

    /// Cells per search radius: a particle within the radius of another lies at most this
    /// many cells from it along each axis.
    pub fn reach(&self) -> i32 {
        self.reach
    }

    /// The lower corner (m).
    pub fn origin(&self) -> Vec3 {
        self.origin
    }

    /// 1 / the cell size (1/m).
    pub fn inv_cell(&self) -> f32 {
        self.inv_cell
    }

    /// Cells along x, y, z.
    pub fn dims(&self) -> IVec3 {
        self.dims
    }

    /// Total number of cells.
    pub fn cell_count(&self) -> usize {
        (self.dims.x * self.dims.y * self.dims.z) as usize
    }

    /// Integer cell coordinates of a point, clamped into the grid (NaN goes to cell 0).
    #[inline]
    pub fn coords(&self, p: Vec3) -> IVec3 {
        let c = ((p - self.origin) * self.inv_cell).floor();
        // `as` saturates and maps NaN to 0, so any input gives a valid cell.
        IVec3::new(c.x as i32, c.y as i32, c.z as i32).clamp(IVec3::ZERO, self.dims - IVec3::ONE)
    }

    /// Linear cell index (x fastest, so x-neighbours are adjacent).
    #[inline]
    pub fn linear(&self, c: IVec3) -> usize {
        (c.x + self.dims.x * (c.y + self.dims.y * c.z)) as usize
    }
}

/// Result of sorting one set of particles by cell.
#[derive(Clone, Debug, Default)]
pub struct CellSort {
    /// cell_start[c]..cell_start[c + 1] is the range of sorted particles in cell c.
    pub cell_start: Vec<u32>,
    /// order[k] = the unsorted index that goes to position k.
    pub order: Vec<u32>,
    cell_of: Vec<u32>,
}

impl CellSort {
    /// Counting sort of `positions` by cell. Stable, so the result is deterministic. After
    /// this call, permute the particle arrays by [`CellSort::order`]; `cell_start` then
    /// describes the permuted arrays.
    pub fn sort(&mut self, grid: &UniformGrid, positions: &[Vec3]) {
        let n_cells = grid.cell_count();
        self.cell_of.clear();
        self.cell_of.par_extend(positions.par_iter().map(|&p| grid.linear(grid.coords(p)) as u32));
        self.cell_start.clear();
        self.cell_start.resize(n_cells + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..n_cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.order.clear();
        self.order.resize(positions.len(), 0);
        // Scatter with a running cursor per cell: cell_start[c] is advanced and restored after.
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut self.cell_start[c as usize];
            self.order[*slot as usize] = i as u32;
            *slot += 1;
        }
        for c in (1..=n_cells).rev() {
            self.cell_start[c] = self.cell_start[c - 1];
        }
        self.cell_start[0] = 0;
    }

    /// Calls `f(j)` for every sorted particle j in the cells around `p` (a superset of the
    /// particles within the grid's radius; callers test the distance). Rows of cells whose
    /// box lies farther than the radius from `p` are skipped, and each row is cut to the
    /// cells the sphere reaches: with half-size cells this visits 84 cells on average instead
    /// of the full 5×5×5 block's 125.
    #[inline]
    pub fn for_each_candidate(&self, grid: &UniformGrid, p: Vec3, mut f: impl FnMut(usize)) {
        self.for_each_candidate_row(grid, p, |row| row.for_each(&mut f));
    }

    /// [`CellSort::for_each_candidate`] a row of cells at a time: `f(range)` for each row's
    /// sorted particles, rows in ascending order.
    #[inline]
    pub fn for_each_candidate_row(&self, grid: &UniformGrid, p: Vec3, f: impl FnMut(std::ops::Range<usize>)) {
        self.rows_around(grid, p, grid.radius(), f);
    }

    /// [`CellSort::for_each_candidate_row`], with the rows before the one that holds `p`'s
    /// cell (rows of sorted particles that come before `p`'s own, if `p` is a particle) cut
    /// to `before_radius` ≤ the grid's radius: for a scan that needs the particles before
    /// itself only within a smaller radius.
    #[inline]
    pub fn for_each_candidate_row_narrow_before(
        &self,
        grid: &UniformGrid,
        p: Vec3,
        before_radius: f32,
        f: impl FnMut(std::ops::Range<usize>),
    ) {
        self.rows_around(grid, p, before_radius.min(grid.radius()), f);
    }

    #[inline(always)]
    fn rows_around(&self, grid: &UniformGrid, p: Vec3, before_radius: f32, mut f: impl FnMut(std::ops::Range<usize>)) {
        // Distances are taken from p clamped into the grid's box: every particle sits in the
        // cell of its clamped position and clamping shortens no distance, so nothing within
        // the radius is skipped, also for particles outside the grid.
        let dims = grid.dims();
        let local = ((p - grid.origin) * grid.inv_cell).clamp(Vec3::ZERO, dims.as_vec3());
        // `local` is ≥ 0, so truncation is floor (and cheap: `floor` is a libm call here).
        let c = local.as_ivec3().min(dims - IVec3::ONE);
        let r = grid.reach;
        // The radii in cell units, with a little room for rounding.
        let reach2 = (r as f32 * 1.0001).powi(2);
        let before2 = (before_radius * grid.inv_cell * 1.0001).powi(2);
        // Squared distance, in cell units, from the query to the slab of cells k along an axis.
        let gap = |k: i32, q: f32| {
            let g = (k as f32 - q).max(q - (k + 1) as f32).max(0.0);
            g * g
        };
        for z in (c.z - r).max(0)..=(c.z + r).min(dims.z - 1) {
            let gz = gap(z, local.z);
            for y in (c.y - r).max(0)..=(c.y + r).min(dims.y - 1) {
                let radius2 = if (z, y) < (c.z, c.y) { before2 } else { reach2 };
                let left = radius2 - gz - gap(y, local.y);
                if left < 0.0 {
                    continue;
                }
                let half = left.sqrt();
                // Truncation rounds a negative start toward 0, which the clamp does anyway.
                let x0 = ((local.x - half) as i32).max(0);
                let x1 = ((local.x + half) as i32).min(dims.x - 1);
                if x0 > x1 {
                    continue;
                }
                let start = self.cell_start[grid.linear(IVec3::new(x0, y, z))] as usize;
                let end = self.cell_start[grid.linear(IVec3::new(x1, y, z)) + 1] as usize;
                f(start..end);
            }
        }
    }
}

/// Brute-force reference: indices j ≠ i with |x_i − x_j| < radius, ascending.
pub fn brute_force_neighbours(positions: &[Vec3], i: usize, radius: f32) -> Vec<usize> {
    let r2 = radius * radius;
    (0..positions.len()).filter(|&j| j != i && (positions[i] - positions[j]).length_squared() < r2).collect()
}
