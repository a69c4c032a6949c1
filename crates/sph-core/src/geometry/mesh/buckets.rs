//! Uniform grids of buckets that list the triangles whose bounding box meets each cell.
//!
//! Both queries need the few triangles near a point: the distance search visits the cells of a
//! 3D grid ring by ring around the query point, and the ray cast looks up the one cell of a 2D
//! grid over the triangles' (y, z) projections. Scanning every triangle would make a million
//! lattice points cost a million passes over the mesh. The cells are cubic, so a ring's distance
//! bounds the distance of everything in it; the cell of a coordinate is monotonic, so a box that
//! holds a point is always listed in the point's cell; the lists are stored as compressed rows
//! (one offset array, one item array) and the grid is coarsened when a few huge triangles would
//! list themselves in too many cells.

/// A uniform grid of buckets (compressed rows) over a box, `D` = 2 or 3 axes.
pub(super) struct Buckets<const D: usize> {
    pub(super) origin: [f64; D],
    pub(super) inv_h: [f64; D],
    pub(super) dims: [usize; D],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl<const D: usize> Buckets<D> {
    /// Buckets for `boxes` over the box [lo, hi] in cubic cells, about `target` of them,
    /// coarsened while the boxes would fill more than `max_items` entries (a few huge
    /// triangles must not blow the memory up).
    pub(super) fn build(
        boxes: &[([f32; D], [f32; D])],
        lo: [f32; D],
        hi: [f32; D],
        target: usize,
        max_items: usize,
    ) -> Self {
        let extent: [f64; D] = std::array::from_fn(|a| (hi[a] as f64 - lo[a] as f64).max(0.0));
        let largest = extent.iter().copied().fold(0.0, f64::max);
        let mut h = cell_size(&extent, target.max(1));
        if !(h > 0.0 && h.is_finite()) {
            h = largest.max(1e-30);
        }
        // No axis finer than 1024 cells.
        h = h.max(largest / 1024.0);
        loop {
            let dims: [usize; D] = std::array::from_fn(|a| ((extent[a] / h).ceil() as usize).clamp(1, 1024));
            let mut grid = Buckets {
                origin: lo.map(|x| x as f64),
                inv_h: [1.0 / h; D],
                dims,
                start: Vec::new(),
                items: Vec::new(),
            };
            let total: usize =
                boxes.iter().map(|b| grid.cell_range(b).iter().map(|r| r.1 - r.0 + 1).product::<usize>()).sum();
            if total > max_items && dims.iter().any(|&d| d > 1) {
                h *= 2.0;
                continue;
            }
            let cells: usize = dims.iter().product();
            let mut count = vec![0u32; cells + 1];
            for b in boxes {
                grid.for_each_cell(b, |c| count[c + 1] += 1);
            }
            for c in 0..cells {
                count[c + 1] += count[c];
            }
            let mut fill = count.clone();
            let mut items = vec![0u32; total];
            for (id, b) in boxes.iter().enumerate() {
                grid.for_each_cell(b, |c| {
                    items[fill[c] as usize] = id as u32;
                    fill[c] += 1;
                });
            }
            grid.start = count;
            grid.items = items;
            return grid;
        }
    }

    /// The cell of coordinate `x` along `axis`, clamped to the grid. Monotonic in `x`, which
    /// is what makes the buckets exact: a box holding a point is listed in the point's cell.
    pub(super) fn cell(&self, axis: usize, x: f64) -> usize {
        // Truncation is floor for t ≥ 0 (and much cheaper than a libm call).
        let t = (x - self.origin[axis]) * self.inv_h[axis];
        if t >= (self.dims[axis] - 1) as f64 {
            self.dims[axis] - 1
        } else if t >= 0.0 {
            t as usize
        } else {
            0
        }
    }

    fn cell_range(&self, b: &([f32; D], [f32; D])) -> [(usize, usize); D] {
        std::array::from_fn(|a| (self.cell(a, b.0[a] as f64), self.cell(a, b.1[a] as f64)))
    }

    pub(super) fn index(&self, c: [usize; D]) -> usize {
        let mut index = 0;
        for a in (0..D).rev() {
            index = index * self.dims[a] + c[a];
        }
        index
    }

    fn for_each_cell(&self, b: &([f32; D], [f32; D]), mut f: impl FnMut(usize)) {
        let range = self.cell_range(b);
        let mut c: [usize; D] = range.map(|r| r.0);
        loop {
            f(self.index(c));
            let mut a = 0;
            loop {
                if a == D {
                    return;
                }
                if c[a] < range[a].1 {
                    c[a] += 1;
                    break;
                }
                c[a] = range[a].0;
                a += 1;
            }
        }
    }

    pub(super) fn bucket(&self, index: usize) -> &[u32] {
        &self.items[self.start[index] as usize..self.start[index + 1] as usize]
    }
}

/// A cubic cell size giving about `target` cells over `extent`; axes thinner than a cell
/// count as one cell, so a flat mesh is not cut into slivers.
fn cell_size<const D: usize>(extent: &[f64; D], target: usize) -> f64 {
    let mut wide: Vec<f64> = extent.iter().copied().filter(|&e| e > 0.0).collect();
    loop {
        if wide.is_empty() {
            return 0.0;
        }
        let h = (wide.iter().product::<f64>() / target as f64).powf(1.0 / wide.len() as f64);
        // Terminates: with target ≥ 1, h is at most the largest extent, which always stays.
        if wide.iter().all(|&e| e >= h) {
            return h;
        }
        wide.retain(|&e| e >= h);
    }
}
