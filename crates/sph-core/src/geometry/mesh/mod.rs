//! Triangle meshes read from Wavefront OBJ, for solids of any shape and for fluid volumes.
//!
//! Boxes, spheres and planes cover test scenes; a jar, a spout or a statue needs a mesh. This
//! module reads one ([`TriMesh::from_obj_file`]), checks that it bounds a volume
//! ([`TriMesh::check_closed`]), answers the geometric questions the samplers ask
//! ([`MeshQuery`]: inside or not, distance to the surface, closest point and normal) and puts
//! particles on the simulator's global lattice x = (i + ½)·Δx: a band of boundary particles
//! along the surface ([`sample_mesh_band`]) and fluid inside it ([`fill_mesh`]).
//!
//! **Closed meshes only.** Inside and outside mean nothing for a surface with holes, so solids
//! and fluid volumes must be watertight: every edge shared by exactly two triangles that run
//! along it in opposite directions. OBJ files that repeat a vertex per face (some STL
//! converters do) are open by this rule; weld the vertices in the modeller first.
//!
//! **Robust inside test.** Lattice points routinely lie exactly in the planes and on the
//! diagonals of axis-aligned faces (a unit cube and Δx = 0.1 put whole rows of points on
//! them), where a naive ray cast counts a crossing twice or not at all and leaks fluid
//! through a wall. [`MeshQuery::contains`] casts a ray along +x and decides which triangle
//! the ray hits with exact orientation tests (a floating-point filter, then an exact sum) and
//! a symbolic perturbation of the ray's (y, z) by (ε, ε²): the perturbed ray meets no edge or
//! vertex, so on a closed mesh it crosses the surface an even number of times whatever the
//! input. [`fill_mesh`] uses the very same crossings per lattice row, so it agrees with
//! `contains` point for point, and [`sample_mesh_band`] decides the side with `contains`, so
//! fluid and band never leave a gap between them.
//!
//! **Reading OBJ.** `v x y z [w]` (a w, or the r g b colours some exporters append, is read
//! and ignored) and `f` with `i`, `i/t`, `i//n` or `i/t/n` vertex references, negative
//! indices counting back from the latest vertex; polygons are fan-triangulated and triangles
//! that repeat a vertex are dropped. Every other statement is ignored: `vt vn vp o g s usemtl
//! mtllib l` carry nothing a solid needs, and statements this reader does not know (curves,
//! surfaces, vendor extensions) are skipped rather than rejected, so a file that also holds
//! them still loads its polygons. Comments (`#` to the end of the line) and blank lines are
//! skipped, and a backslash at the end of a line joins the next one. Malformed numbers, index
//! 0, indices out of range (positive indices count the vertices defined so far), faces with
//! fewer than three vertices and non-finite coordinates are errors naming the 1-based line;
//! a file without faces is an error too.

use glam::{DVec3, Vec3};
use rayon::prelude::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// A triangle mesh: positions and triangles indexing into them (counter-clockwise seen from
/// outside for an outward-facing mesh).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions.
    pub vertices: Vec<Vec3>,
    /// Vertex indices (0-based) of each triangle.
    pub triangles: Vec<[u32; 3]>,
}

/// A mesh that cannot be read or does not bound a volume.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// The file cannot be read.
    #[error(
        "cannot read mesh file {}: {message}; give the path of a readable OBJ file (relative paths start from the working directory)",
        .path.display()
    )]
    Io {
        /// The path as given.
        path: PathBuf,
        /// The operating system's error.
        message: String,
    },
    /// A malformed statement.
    #[error("{origin}, line {line}: {message}")]
    Parse {
        /// File path or the name given to [`TriMesh::from_obj_str`].
        origin: String,
        /// 1-based line of the statement.
        line: usize,
        /// What is wrong and what would be valid.
        message: String,
    },
    /// No face with three distinct vertices.
    #[error(
        "{origin}: the mesh has no faces; it needs `f` statements with three or more distinct vertices (`v` lines alone are a point cloud, and `l` lines are ignored)"
    )]
    NoFaces {
        /// File path or name.
        origin: String,
    },
    /// Edges not shared by exactly two triangles, or shared by two that disagree on orientation.
    #[error(
        "{origin}: the mesh is not closed: {open_edges} edge(s) are not shared by exactly two oppositely oriented triangles, e.g. the edge from {} to {}; a solid or fluid volume needs a watertight mesh with consistently oriented faces (weld duplicate vertices, fill holes and unify the face orientation in the modeller)",
        .example[0], .example[1]
    )]
    Open {
        /// File path or name.
        origin: String,
        /// How many edges are open or inconsistently oriented.
        open_edges: usize,
        /// The end points of one of them.
        example: [Vec3; 2],
    },
}

impl TriMesh {
    /// Parses OBJ text; `origin` names it in errors (a path, or e.g. `<inline>`).
    pub fn from_obj_str(text: &str, origin: &str) -> Result<TriMesh, MeshError> {
        let mut mesh = TriMesh::default();
        let mut statement = String::new();
        let mut first_line = 1;
        for (index, raw) in text.lines().enumerate() {
            let code = match raw.find('#') {
                Some(at) => &raw[..at],
                None => raw,
            }
            .trim_end();
            if statement.is_empty() {
                first_line = index + 1;
            }
            if let Some(head) = code.strip_suffix('\\') {
                statement.push_str(head);
                statement.push(' ');
                continue;
            }
            statement.push_str(code);
            parse_statement(&statement, &mut mesh).map_err(|message| MeshError::Parse {
                origin: origin.to_string(),
                line: first_line,
                message,
            })?;
            statement.clear();
        }
        if !statement.is_empty() {
            parse_statement(&statement, &mut mesh).map_err(|message| MeshError::Parse {
                origin: origin.to_string(),
                line: first_line,
                message,
            })?;
        }
        if mesh.triangles.is_empty() {
            return Err(MeshError::NoFaces { origin: origin.to_string() });
        }
        Ok(mesh)
    }

    /// Reads an OBJ file. Bytes that are not UTF-8 (names in a legacy encoding) are replaced,
    /// not rejected: only the ASCII statements matter.
    pub fn from_obj_file(path: &Path) -> Result<TriMesh, MeshError> {
        let bytes =
            std::fs::read(path).map_err(|e| MeshError::Io { path: path.to_path_buf(), message: e.to_string() })?;
        Self::from_obj_str(&String::from_utf8_lossy(&bytes), &path.display().to_string())
    }

    /// Uniform scale about the origin, then translation. A negative scale mirrors the mesh;
    /// its triangles are then rewound so that an outward-facing mesh stays outward-facing.
    pub fn transformed(&self, scale: f32, translation: Vec3) -> TriMesh {
        let vertices = self.vertices.iter().map(|&v| v * scale + translation).collect();
        let mut triangles = self.triangles.clone();
        if scale < 0.0 {
            for t in &mut triangles {
                t.swap(1, 2);
            }
        }
        TriMesh { vertices, triangles }
    }

    /// The box around the vertices that triangles use (zero for a mesh without triangles).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for t in &self.triangles {
            for &i in t {
                if let Some(&v) = self.vertices.get(i as usize) {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
        if lo.x > hi.x { (Vec3::ZERO, Vec3::ZERO) } else { (lo, hi) }
    }

    /// Undirected edges (smaller index first, sorted) not shared by exactly two triangles,
    /// plus edges whose two triangles use them in the same direction (inconsistent
    /// orientation). Empty = closed, consistently oriented.
    pub fn open_edges(&self) -> Vec<[u32; 2]> {
        // Per edge: how many triangles use it, and the balance of its two directions.
        let mut edges: HashMap<(u32, u32), (u32, i32)> = HashMap::with_capacity(self.triangles.len() * 2);
        for t in &self.triangles {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                let entry = edges.entry((a.min(b), a.max(b))).or_insert((0, 0));
                entry.0 += 1;
                entry.1 += if a < b { 1 } else { -1 };
            }
        }
        let mut open: Vec<[u32; 2]> =
            edges.into_iter().filter(|&(_, (n, balance))| n != 2 || balance != 0).map(|((a, b), _)| [a, b]).collect();
        open.sort_unstable();
        open
    }

    /// Ok when closed; [`MeshError::Open`] naming the count and one example edge's endpoints
    /// otherwise.
    pub fn check_closed(&self, origin: &str) -> Result<(), MeshError> {
        let open = self.open_edges();
        match open.first() {
            None => Ok(()),
            Some(&[a, b]) => {
                let at = |i: u32| self.vertices.get(i as usize).copied().unwrap_or(Vec3::NAN);
                Err(MeshError::Open { origin: origin.to_string(), open_edges: open.len(), example: [at(a), at(b)] })
            }
        }
    }

    /// Enclosed volume (divergence theorem), positive for outward-facing triangles. Summed in
    /// f64: the signed tetrahedra of a mesh far from the origin cancel to many digits.
    pub fn volume(&self) -> f64 {
        let mut sum = 0.0;
        for t in &self.triangles {
            if let Some([a, b, c]) = self.corners(t) {
                sum += a.as_dvec3().dot(b.as_dvec3().cross(c.as_dvec3()));
            }
        }
        sum / 6.0
    }

    fn corners(&self, t: &[u32; 3]) -> Option<[Vec3; 3]> {
        let v = |i: u32| self.vertices.get(i as usize).copied();
        Some([v(t[0])?, v(t[1])?, v(t[2])?])
    }
}

/// One statement into `mesh`; the error is the message for [`MeshError::Parse`].
fn parse_statement(statement: &str, mesh: &mut TriMesh) -> Result<(), String> {
    let mut tokens = statement.split_whitespace();
    match tokens.next() {
        Some("v") => {
            let values: Vec<&str> = tokens.collect();
            if values.len() < 3 {
                return Err(format!(
                    "`v` needs three coordinates `v x y z` (an optional w may follow), got {}",
                    values.len()
                ));
            }
            let mut xyz = [0.0f32; 3];
            for (k, text) in values.iter().enumerate() {
                let value: f32 = text.parse().map_err(|_| {
                    format!("`v` value `{text}` is not a number; write decimal numbers such as 0.25 or -1.5e-3")
                })?;
                if k < 3 {
                    if !value.is_finite() {
                        return Err(format!(
                            "`v` coordinate `{text}` is not finite in single precision; coordinates must be finite, of magnitude below 3.4e38"
                        ));
                    }
                    xyz[k] = value;
                }
            }
            mesh.vertices.push(Vec3::from(xyz));
        }
        Some("f") => {
            let defined = mesh.vertices.len();
            let mut face = Vec::new();
            for reference in tokens {
                let index_text = reference.split('/').next().unwrap_or("");
                let index: i64 = index_text.parse().map_err(|_| {
                    format!(
                        "`f` vertex `{reference}` does not start with an integer vertex index; write `i`, `i/t`, `i//n` or `i/t/n`"
                    )
                })?;
                let resolved = if index > 0 { index - 1 } else { defined as i64 + index };
                if index == 0 {
                    return Err("`f` vertex index 0 is not valid: OBJ indices start at 1 (or count back from -1, the latest vertex)".to_string());
                }
                if resolved < 0 || resolved >= defined as i64 {
                    return Err(format!(
                        "`f` vertex index {index} is out of range: {defined} vertices are defined before this line, so valid indices are 1 to {defined} or -1 to -{defined}"
                    ));
                }
                face.push(resolved as u32);
            }
            if face.len() < 3 {
                return Err(format!("`f` needs at least three vertices, got {}", face.len()));
            }
            for k in 1..face.len() - 1 {
                let t = [face[0], face[k], face[k + 1]];
                if t[0] != t[1] && t[1] != t[2] && t[2] != t[0] {
                    mesh.triangles.push(t);
                }
            }
        }
        _ => {}
    }
    Ok(())
}

/// Which part of a triangle a closest point lies on: a corner, an edge (0 = ab, 1 = bc,
/// 2 = ca) or the interior.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Feature {
    Vertex(usize),
    Edge(usize),
    Face,
}

/// A triangle prepared for distance queries.
struct DistTri {
    v: [Vec3; 3],
    ids: [u32; 3],
    lo: Vec3,
    hi: Vec3,
    normal: Vec3,
    edge_normals: [Vec3; 3],
}

/// A triangle prepared for the +x ray: its (y, z) projection, orientation and plane.
struct RayTri {
    uv: [[f32; 2]; 3],
    uv_lo: [f32; 2],
    uv_hi: [f32; 2],
    orientation: i32,
    a: DVec3,
    n: DVec3,
    x_lo: f64,
    x_hi: f64,
}

impl RayTri {
    /// Whether the perturbed ray through (u, v) + (ε, ε²) passes through the triangle.
    fn covers(&self, q: [f32; 2]) -> bool {
        let o = self.orientation;
        side(self.uv[0], self.uv[1], q) == o
            && side(self.uv[1], self.uv[2], q) == o
            && side(self.uv[2], self.uv[0], q) == o
    }

    /// Where the ray through (u, v) meets the triangle's plane; kept inside the triangle's x
    /// range, so a nearly edge-on triangle cannot throw the crossing far away.
    fn crossing_x(&self, q: [f32; 2]) -> f64 {
        let (u, v) = (q[0] as f64, q[1] as f64);
        let x = self.a.x - (self.n.y * (u - self.a.y) + self.n.z * (v - self.a.z)) / self.n.x;
        if x.is_finite() { x.clamp(self.x_lo, self.x_hi) } else { 0.5 * (self.x_lo + self.x_hi) }
    }
}

/// A uniform grid of buckets (compressed rows) over a box, `D` = 2 or 3 axes.
struct Buckets<const D: usize> {
    origin: [f64; D],
    inv_h: [f64; D],
    dims: [usize; D],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl<const D: usize> Buckets<D> {
    /// Buckets for `boxes` over the box [lo, hi] in cubic cells, about `target` of them,
    /// coarsened while the boxes would fill more than `max_items` entries (a few huge
    /// triangles must not blow the memory up).
    fn build(boxes: &[([f32; D], [f32; D])], lo: [f32; D], hi: [f32; D], target: usize, max_items: usize) -> Self {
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
    fn cell(&self, axis: usize, x: f64) -> usize {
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

    fn index(&self, c: [usize; D]) -> usize {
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

    fn bucket(&self, index: usize) -> &[u32] {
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

/// Accelerated queries over one mesh (build once, query from many threads: it is `Sync`).
///
/// Distances use a uniform grid of triangle bounding boxes searched in rings around the query
/// point, so a query within `max` of the surface visits only the cells within `max`. The
/// inside test uses a 2D grid of the triangles' (y, z) projections and the exact +x ray
/// described in the [module documentation](self). Normals face outward: when the mesh is
/// wound inward (negative volume) they are flipped.
pub struct MeshQuery {
    lo: Vec3,
    hi: Vec3,
    tris: Vec<DistTri>,
    vertex_normals: Vec<Vec3>,
    grid: Buckets<3>,
    ray_tris: Vec<RayTri>,
    rays: Buckets<2>,
}

/// The nearest surface point found by [`MeshQuery::nearest`].
struct Nearest {
    d2: f32,
    tri: usize,
    point: Vec3,
    feature: Feature,
}

impl MeshQuery {
    /// Prepares `mesh` for queries. Triangles with an index out of range, a non-finite corner
    /// or no area are left out (a zero-area triangle of a closed mesh lies on its neighbours).
    pub fn new(mesh: &TriMesh) -> MeshQuery {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        let mut tris = Vec::new();
        let mut ray_tris = Vec::new();
        let mut face_normals = Vec::new();
        let mut volume = 0.0;
        for t in &mesh.triangles {
            let Some(v) = mesh.corners(t) else { continue };
            if !v.iter().all(|p| p.is_finite()) {
                continue;
            }
            let [a, b, c] = v.map(|p| p.as_dvec3());
            let n = (b - a).cross(c - a);
            if n == DVec3::ZERO {
                continue;
            }
            volume += a.dot(b.cross(c));
            let (tlo, thi) = (v[0].min(v[1]).min(v[2]), v[0].max(v[1]).max(v[2]));
            lo = lo.min(tlo);
            hi = hi.max(thi);
            let uv = v.map(|p| [p.y, p.z]);
            let orientation = orient2d(uv[0], uv[1], uv[2]);
            if orientation != 0 {
                ray_tris.push(RayTri {
                    uv,
                    uv_lo: [tlo.y, tlo.z],
                    uv_hi: [thi.y, thi.z],
                    orientation,
                    a,
                    n,
                    x_lo: tlo.x as f64,
                    x_hi: thi.x as f64,
                });
            }
            let unit = n.normalize();
            face_normals.push(unit);
            tris.push(DistTri { v, ids: *t, lo: tlo, hi: thi, normal: unit.as_vec3(), edge_normals: [Vec3::ZERO; 3] });
        }
        if tris.is_empty() {
            lo = Vec3::ZERO;
            hi = Vec3::ZERO;
        }
        let outward = if volume < 0.0 { -1.0 } else { 1.0 };

        // Pseudo-normals (Bærentzen & Aanæs 2005): at an edge the mean of the two faces', at a
        // vertex the faces' weighted by their angle there, so a closest point on an edge or a
        // corner gets the normal of the surface around it, not of whichever face came first.
        let mut edge_sums: HashMap<(u32, u32), DVec3> = HashMap::with_capacity(tris.len() * 2);
        let mut vertex_sums = vec![DVec3::ZERO; mesh.vertices.len()];
        for (t, n) in tris.iter().zip(&face_normals) {
            for e in 0..3 {
                let (a, b) = (t.ids[e], t.ids[(e + 1) % 3]);
                *edge_sums.entry((a.min(b), a.max(b))).or_insert(DVec3::ZERO) += *n;
                let p = t.v[e].as_dvec3();
                let (u, w) = (t.v[(e + 1) % 3].as_dvec3() - p, t.v[(e + 2) % 3].as_dvec3() - p);
                let angle = u.cross(w).length().atan2(u.dot(w));
                vertex_sums[t.ids[e] as usize] += angle * *n;
            }
        }
        let unit_or = |s: DVec3, fallback: DVec3| (outward * s.try_normalize().unwrap_or(fallback)).as_vec3();
        for (t, n) in tris.iter_mut().zip(&face_normals) {
            for e in 0..3 {
                let (a, b) = (t.ids[e], t.ids[(e + 1) % 3]);
                t.edge_normals[e] = unit_or(edge_sums[&(a.min(b), a.max(b))], *n);
            }
            t.normal = (outward * *n).as_vec3();
        }
        let vertex_normals = vertex_sums.into_iter().map(|s| unit_or(s, DVec3::ZERO)).collect();

        let boxes: Vec<([f32; 3], [f32; 3])> = tris.iter().map(|t| (t.lo.to_array(), t.hi.to_array())).collect();
        let grid =
            Buckets::build(&boxes, lo.to_array(), hi.to_array(), 8 * boxes.len(), (64 * boxes.len()).max(1 << 22));
        let boxes: Vec<([f32; 2], [f32; 2])> = ray_tris.iter().map(|t| (t.uv_lo, t.uv_hi)).collect();
        let rays = Buckets::build(&boxes, [lo.y, lo.z], [hi.y, hi.z], 4 * boxes.len(), (64 * boxes.len()).max(1 << 22));
        MeshQuery { lo, hi, tris, vertex_normals, grid, ray_tris, rays }
    }

    /// The box around the triangles used for queries.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        (self.lo, self.hi)
    }

    /// True when p is inside the closed mesh (any orientation; nested shells count by their
    /// winding, so a hollow ball's cavity is outside). Points exactly on the surface may go
    /// either way, but always the same way for the same point.
    pub fn contains(&self, p: Vec3) -> bool {
        if !self.in_box(p) {
            return false;
        }
        let x = p.x as f64;
        let mut winding = 0;
        self.for_each_crossing([p.y, p.z], |at, o| {
            if x < at {
                winding += o;
            }
        });
        winding != 0
    }

    fn in_box(&self, p: Vec3) -> bool {
        p.cmpge(self.lo).all() && p.cmple(self.hi).all()
    }

    /// The triangles whose box comes within `reach` of the line through (·, y, z), once each.
    fn row_candidates(&self, y: f32, z: f32, reach: f32) -> Vec<u32> {
        let g = &self.grid;
        let r = reach as f64 * (1.0 + 1e-4);
        let (j0, j1) = (g.cell(1, y as f64 - r), g.cell(1, y as f64 + r));
        let (k0, k1) = (g.cell(2, z as f64 - r), g.cell(2, z as f64 + r));
        let mut ids = Vec::new();
        for k in k0..=k1 {
            for j in j0..=j1 {
                for i in 0..g.dims[0] {
                    ids.extend_from_slice(g.bucket(g.index([i, j, k])));
                }
            }
        }
        ids.sort_unstable();
        ids.dedup();
        let reach2 = (r * r) as f32;
        ids.retain(|&t| {
            let t = &self.tris[t as usize];
            let (dy, dz) = ((t.lo.y - y).max(y - t.hi.y).max(0.0), (t.lo.z - z).max(z - t.hi.z).max(0.0));
            dy * dy + dz * dz <= reach2
        });
        ids
    }

    /// Calls `f(x, ±1)` for every triangle the +x ray through (y, z) = `q` passes through,
    /// with the x of the crossing and the sign of the triangle's normal's x.
    fn for_each_crossing(&self, q: [f32; 2], mut f: impl FnMut(f64, i32)) {
        if self.ray_tris.is_empty() {
            return;
        }
        let index = self.rays.index([self.rays.cell(0, q[0] as f64), self.rays.cell(1, q[1] as f64)]);
        for &id in self.rays.bucket(index) {
            let t = &self.ray_tris[id as usize];
            // The perturbed point lies in the triangle only if q is in its closed box.
            if q[0] < t.uv_lo[0] || q[0] > t.uv_hi[0] || q[1] < t.uv_lo[1] || q[1] > t.uv_hi[1] {
                continue;
            }
            if t.covers(q) {
                f(t.crossing_x(q), t.orientation);
            }
        }
    }

    /// The nearest surface point within `max` (inclusive), searched ring by ring around p's
    /// cell and stopped once the next ring lies farther than the best so far.
    fn nearest(&self, p: Vec3, max: f32) -> Option<Nearest> {
        if self.tris.is_empty() || !p.is_finite() || max.is_nan() || max < 0.0 {
            return None;
        }
        let mut limit2 = max * max;
        if box_distance2(p, self.lo, self.hi) > limit2 {
            return None;
        }
        let g = &self.grid;
        let h = 1.0 / g.inv_h[0];
        let centre: [i64; 3] = std::array::from_fn(|a| {
            ((p[a] as f64 - g.origin[a]) * g.inv_h[a]).floor().clamp(-(1i64 << 40) as f64, (1i64 << 40) as f64) as i64
        });
        let mut best: Option<Nearest> = None;
        let mut r: i64 = 0;
        loop {
            let radius = limit2.sqrt() as f64 * (1.0 + 1e-6);
            let range: [(i64, i64); 3] = std::array::from_fn(|a| {
                (g.cell(a, p[a] as f64 - radius) as i64, g.cell(a, p[a] as f64 + radius) as i64)
            });
            // Rings nearer than `start` miss the range, rings beyond `reach` lie outside it.
            let start = (0..3).map(|a| (range[a].0 - centre[a]).max(centre[a] - range[a].1).max(0)).max().unwrap_or(0);
            let reach = (0..3).map(|a| (centre[a] - range[a].0).max(range[a].1 - centre[a])).max().unwrap_or(0);
            r = r.max(start);
            if r > reach {
                break;
            }
            if r >= 1 {
                // Cells in ring r lie at least (r − 1) cells away (less a rounding margin).
                let gap = ((r - 1) as f64 * h * (1.0 - 1e-6)) as f32;
                if gap * gap > limit2 {
                    break;
                }
            }
            let mut visit = |i: i64, j: i64, k: i64| {
                for &id in g.bucket(g.index([i as usize, j as usize, k as usize])) {
                    let t = &self.tris[id as usize];
                    if box_distance2(p, t.lo, t.hi) > limit2 {
                        continue;
                    }
                    let (point, feature) = closest_on_triangle(p, &t.v);
                    let d2 = (p - point).length_squared();
                    if d2 < limit2 || (best.is_none() && d2 <= limit2) {
                        limit2 = d2;
                        best = Some(Nearest { d2, tri: id as usize, point, feature });
                    }
                }
            };
            let [ci, cj, ck] = centre;
            for k in (ck - r).max(range[2].0)..=(ck + r).min(range[2].1) {
                for j in (cj - r).max(range[1].0)..=(cj + r).min(range[1].1) {
                    if (k - ck).abs() == r || (j - cj).abs() == r {
                        for i in (ci - r).max(range[0].0)..=(ci + r).min(range[0].1) {
                            visit(i, j, k);
                        }
                    } else {
                        for i in [ci - r, ci + r] {
                            if i >= range[0].0 && i <= range[0].1 {
                                visit(i, j, k);
                            }
                        }
                    }
                }
            }
            r += 1;
        }
        best
    }

    /// Unsigned distance to the nearest point on the surface, or None when it is farther than
    /// `max` (so band queries are cheap: only triangles in grid cells within `max` are
    /// visited). `f32::INFINITY` finds the nearest point anywhere.
    pub fn distance_within(&self, p: Vec3, max: f32) -> Option<f32> {
        self.nearest(p, max).map(|n| n.d2.sqrt())
    }

    /// Signed distance (negative inside, by [`contains`](Self::contains)) when |d| <= max,
    /// else None.
    pub fn signed_distance_within(&self, p: Vec3, max: f32) -> Option<f32> {
        let d = self.distance_within(p, max)?;
        Some(if self.contains(p) { -d } else { d })
    }

    /// Closest point on the surface and the outward unit normal there (of the closest
    /// triangle, or angle-weighted at edges and vertices), when within `max`.
    pub fn closest_within(&self, p: Vec3, max: f32) -> Option<(Vec3, Vec3)> {
        let n = self.nearest(p, max)?;
        let t = &self.tris[n.tri];
        let normal = match n.feature {
            Feature::Face => t.normal,
            Feature::Edge(e) => t.edge_normals[e],
            Feature::Vertex(v) => self.vertex_normals[t.ids[v] as usize],
        };
        Some((n.point, if normal == Vec3::ZERO { t.normal } else { normal }))
    }
}

/// Squared distance from p to the box [lo, hi] (0 inside).
fn box_distance2(p: Vec3, lo: Vec3, hi: Vec3) -> f32 {
    (lo - p).max(p - hi).max(Vec3::ZERO).length_squared()
}

/// Closest point on triangle `v` to p (Ericson, *Real-Time Collision Detection*, §5.1.5),
/// with the feature it lies on.
fn closest_on_triangle(p: Vec3, v: &[Vec3; 3]) -> (Vec3, Feature) {
    let [a, b, c] = *v;
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Feature::Vertex(0));
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Feature::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return (a + ab * (d1 / (d1 - d3)), Feature::Edge(0));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Feature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return (a + ac * (d2 / (d2 - d6)), Feature::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), Feature::Edge(1));
    }
    let denom = 1.0 / (va + vb + vc);
    (a + ab * (vb * denom) + ac * (vc * denom), Feature::Face)
}

/// Sign of the 2D orientation of (a, b, c): +1 counter-clockwise, −1 clockwise, 0 collinear,
/// exactly. A product of two f32 is exact in f64, so the determinant is an exact sum of six
/// f64 products; the plain f64 evaluation decides unless it is within its error bound.
fn orient2d(a: [f32; 2], b: [f32; 2], c: [f32; 2]) -> i32 {
    let [ax, ay] = a.map(f64::from);
    let [bx, by] = b.map(f64::from);
    let [cx, cy] = c.map(f64::from);
    let (left, right) = ((bx - ax) * (cy - ay), (by - ay) * (cx - ax));
    let det = left - right;
    // Shewchuk's bound for this evaluation is ≈ 3.3e-16 (|left| + |right|); this is generous.
    let bound = 1e-14 * (left.abs() + right.abs());
    if det > bound {
        return 1;
    }
    if det < -bound {
        return -1;
    }
    exact_sum_sign([bx * cy, -(bx * ay), -(ax * cy), -(by * cx), by * ax, ay * cx])
}

/// Sign of an exact sum, by Shewchuk's grow-expansion: the running sum is kept as
/// non-overlapping components of increasing magnitude, whose largest non-zero one has the
/// sign of the total.
fn exact_sum_sign(terms: [f64; 6]) -> i32 {
    let mut expansion = [0.0f64; 6];
    for (len, &term) in terms.iter().enumerate() {
        let mut q = term;
        for e in expansion.iter_mut().take(len) {
            let sum = q + *e;
            let bv = sum - q;
            let av = sum - bv;
            *e = (q - av) + (*e - bv);
            q = sum;
        }
        expansion[len] = q;
    }
    match expansion.iter().rev().find(|&&e| e != 0.0) {
        Some(&e) if e > 0.0 => 1,
        Some(_) => -1,
        None => 0,
    }
}

/// Which side of the directed line a → b the point q + (ε, ε²) lies on, for infinitesimal ε:
/// never 0 unless a = b, so the perturbed ray misses every edge and vertex. Swapping a and b
/// flips the sign, so two triangles sharing an edge agree about it.
fn side(a: [f32; 2], b: [f32; 2], q: [f32; 2]) -> i32 {
    let s = orient2d(a, b, q);
    if s != 0 {
        return s;
    }
    // orient(a, b, q + (ε, ε²)) = (b − a)ᵤ·ε² − (b − a)ᵥ·ε.
    if b[1] != a[1] {
        if a[1] > b[1] { 1 } else { -1 }
    } else if b[0] != a[0] {
        if b[0] > a[0] { 1 } else { -1 }
    } else {
        0
    }
}

/// The coordinate of lattice index `i` along one axis: (i + ½)·Δx in f32, the expression both
/// samplers use, so a point from one equals the same point from the other bit for bit.
pub fn lattice_coordinate(i: i64, dx: f32) -> f32 {
    (i as f32 + 0.5) * dx
}

/// Lattice coordinates along each axis within [lo, hi] (inclusive); None when the box is
/// empty or Δx is not positive and finite.
fn lattice_axes(lo: Vec3, hi: Vec3, dx: f32) -> Option<[Vec<f32>; 3]> {
    if !(dx > 0.0 && dx.is_finite() && lo.is_finite() && hi.is_finite()) || lo.cmpgt(hi).any() {
        return None;
    }
    Some(std::array::from_fn(|a| {
        // One index of slack on each side; the exact f32 comparison below decides.
        let first = (lo[a] as f64 / dx as f64 - 0.5).ceil() as i64 - 1;
        let last = (hi[a] as f64 / dx as f64 - 0.5).floor() as i64 + 1;
        (first..=last).map(|i| lattice_coordinate(i, dx)).filter(|&x| x >= lo[a] && x <= hi[a]).collect()
    }))
}

/// Runs `row(y, z, row_out)` for every lattice row (z outer, y inner) in parallel and
/// appends the rows to `out` in that order, so the result does not depend on the threads.
fn for_rows(axes: &[Vec<f32>; 3], out: &mut Vec<Vec3>, row: impl Fn(f32, f32, &mut Vec<Vec3>) + Sync) {
    let (ny, nz) = (axes[1].len(), axes[2].len());
    let rows: Vec<Vec<Vec3>> = (0..ny * nz)
        .into_par_iter()
        .map(|r| {
            let mut points = Vec::new();
            row(axes[1][r % ny], axes[2][r / ny], &mut points);
            points
        })
        .collect();
    out.reserve(rows.iter().map(Vec::len).sum());
    for points in rows {
        out.extend(points);
    }
}

/// Boundary particles for a mesh solid: lattice points whose signed distance d lies in
/// (0, layers·dx] when `fluid_inside` (a container: the particle band is outside the
/// surface) or in [−layers·dx, 0) otherwise (an obstacle: the band is inside). Appends to
/// out, in lattice order (z, then y, then x; deterministic).
///
/// `bounds` is the box of the solid, normally the mesh's own [`TriMesh::bounds`]: the band
/// is sampled over it grown by layers·dx on every side (a container's band lies outside the
/// mesh's box), and never beyond the query's box grown so (a larger box costs nothing). A
/// smaller box clips the solid, e.g. to leave out a part outside the domain. The side is [`MeshQuery::contains`]'s, which [`fill_mesh`] uses too: a
/// point exactly on the surface (d = 0) joins the band when `contains` puts it on the band's
/// side, so with layers ≥ 1 every lattice neighbour of a fluid point is fluid or band.
pub fn sample_mesh_band(
    query: &MeshQuery,
    bounds: (Vec3, Vec3),
    dx: f32,
    layers: u32,
    fluid_inside: bool,
    out: &mut Vec<Vec3>,
) {
    let reach = layers as f32 * dx;
    if layers == 0 || query.tris.is_empty() {
        return;
    }
    let grow = Vec3::splat(reach);
    let lo = (bounds.0 - grow).max(query.lo - grow);
    let hi = (bounds.1 + grow).min(query.hi + grow);
    let Some(axes) = lattice_axes(lo, hi, dx) else { return };
    let reach2 = reach * reach;
    // The x window in which a triangle can be within reach, a little wide: the exact test
    // below decides, with the same f32 tests as `nearest`, so the band is exactly the points
    // with `distance_within(p, reach)` and the wrong side by `contains`.
    let slack = reach as f64 * (1.0 + 1e-4);
    for_rows(&axes, out, |y, z, points| {
        let mut near = query.row_candidates(y, z, reach);
        if near.is_empty() {
            return;
        }
        near.sort_unstable_by(|&a, &b| query.tris[a as usize].lo.x.total_cmp(&query.tris[b as usize].lo.x));
        let mut winding = RowWinding::new(query, y, z);
        let (mut next, mut active) = (0, Vec::new());
        for &x in &axes[0] {
            while next < near.len() && query.tris[near[next] as usize].lo.x as f64 - slack <= x as f64 {
                active.push(near[next]);
                next += 1;
            }
            active.retain(|&t| query.tris[t as usize].hi.x as f64 + slack >= x as f64);
            let p = Vec3::new(x, y, z);
            let within = active.iter().any(|&t| {
                let t = &query.tris[t as usize];
                box_distance2(p, t.lo, t.hi) <= reach2
                    && (p - closest_on_triangle(p, &t.v).0).length_squared() <= reach2
            });
            // Advanced for every x, so the sweep stays in step.
            let inside = winding.at(x) != 0 && query.in_box(p);
            if within && inside != fluid_inside {
                points.push(p);
            }
        }
    });
}

/// Fluid particles for a closed mesh volume: lattice points inside the mesh (exactly those
/// for which [`MeshQuery::contains`] holds) within `bounds` (inclusive). Appends in lattice
/// order (z, then y, then x).
///
/// Each lattice row shares one ray: its crossings are found once and the row's points are
/// classified by a sweep, which is what makes a million points cost milliseconds.
pub fn fill_mesh(query: &MeshQuery, bounds: (Vec3, Vec3), dx: f32, out: &mut Vec<Vec3>) {
    let Some(axes) = lattice_axes(bounds.0.max(query.lo), bounds.1.min(query.hi), dx) else { return };
    for_rows(&axes, out, |y, z, points| {
        let mut winding = RowWinding::new(query, y, z);
        if winding.crossings.is_empty() {
            return;
        }
        for &x in &axes[0] {
            if winding.at(x) != 0 {
                points.push(Vec3::new(x, y, z));
            }
        }
    });
}

/// The winding number along one lattice row, for x visited in increasing order: the
/// crossings of the row's ray, sorted, swept once.
struct RowWinding {
    crossings: Vec<(f64, i32)>,
    next: usize,
    winding: i32,
}

impl RowWinding {
    fn new(query: &MeshQuery, y: f32, z: f32) -> RowWinding {
        let mut crossings = Vec::new();
        query.for_each_crossing([y, z], |at, o| crossings.push((at, o)));
        crossings.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let winding = crossings.iter().map(|c| c.1).sum();
        RowWinding { crossings, next: 0, winding }
    }

    /// The winding at x: the crossings ahead (x < at), as [`MeshQuery::contains`] counts.
    fn at(&mut self, x: f32) -> i32 {
        while self.next < self.crossings.len() && self.crossings[self.next].0 <= x as f64 {
            self.winding -= self.crossings[self.next].1;
            self.next += 1;
        }
        self.winding
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;
    use std::time::Instant;

    fn mesh_file(name: &str) -> TriMesh {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/meshes").join(name);
        match TriMesh::from_obj_file(&path) {
            Ok(mesh) => mesh,
            Err(e) => panic!("{e}"),
        }
    }

    fn parse_error(text: &str) -> (usize, String) {
        match TriMesh::from_obj_str(text, "test.obj") {
            Err(e @ MeshError::Parse { line, .. }) => {
                println!("{e}");
                (line, e.to_string())
            }
            other => panic!("expected a parse error, got {other:?}"),
        }
    }

    /// The [0, 1]³ cube from 12 outward triangles (each face split along a diagonal).
    fn unit_cube() -> TriMesh {
        let vertices =
            (0..8).map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32)).collect();
        let quads = [[0, 2, 6, 4], [1, 3, 7, 5], [0, 1, 5, 4], [2, 3, 7, 6], [0, 1, 3, 2], [4, 5, 7, 6]];
        let mut mesh = TriMesh { vertices, triangles: Vec::new() };
        for q in quads {
            for mut t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
                let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
                if (b - a).cross(c - a).dot((a + b + c) / 3.0 - Vec3::splat(0.5)) < 0.0 {
                    t.swap(1, 2);
                }
                mesh.triangles.push(t);
            }
        }
        mesh
    }

    /// The lattice points (i + ½)·dx for i in `range` on every axis, z outer.
    fn lattice(range: std::ops::Range<i64>, dx: f32) -> Vec<Vec3> {
        let mut points = Vec::new();
        for k in range.clone() {
            for j in range.clone() {
                for i in range.clone() {
                    points.push(Vec3::new(
                        lattice_coordinate(i, dx),
                        lattice_coordinate(j, dx),
                        lattice_coordinate(k, dx),
                    ));
                }
            }
        }
        points
    }

    /// One midpoint subdivision of a sphere mesh centred at the origin, back onto the sphere.
    fn subdivide_sphere(mesh: &TriMesh, radius: f32) -> TriMesh {
        let mut out = TriMesh { vertices: mesh.vertices.clone(), triangles: Vec::new() };
        let mut midpoints = HashMap::new();
        let mut mid = |out: &mut TriMesh, a: u32, b: u32| {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let m = (out.vertices[a as usize] + out.vertices[b as usize]).normalize() * radius;
                out.vertices.push(m);
                out.vertices.len() as u32 - 1
            })
        };
        for &[a, b, c] in &mesh.triangles {
            let (ab, bc, ca) = (mid(&mut out, a, b), mid(&mut out, b, c), mid(&mut out, c, a));
            out.triangles.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        out
    }

    #[test]
    fn parse_errors_name_the_line() {
        let (line, message) = parse_error("# header\nv 0 0 0\nv 1 0 x\n");
        assert_eq!(line, 3);
        assert!(message.contains("test.obj, line 3") && message.contains("`x`"));
        let (line, message) = parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n");
        assert_eq!(line, 5);
        assert!(message.contains("1 to 3"));
        assert_eq!(parse_error("v 0 0 0\nv 1 0 0\nf 1 -3 2\n").0, 3);
        assert_eq!(parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n").0, 4);
        assert_eq!(parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n").0, 4);
        assert_eq!(parse_error("v 0 0 0\nv 1e39 0 0\n").0, 2);
        assert_eq!(parse_error("v 0 0 nan\n").0, 1);
        assert_eq!(parse_error("v 0 0\n").0, 1);
        assert_eq!(parse_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 a/3\n").0, 4);
        // A continued statement reports the line it starts on.
        assert_eq!(parse_error("v 0 0 0\nv 1 0 \\\n y\n").0, 2);

        match TriMesh::from_obj_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n", "points.obj") {
            Err(e @ MeshError::NoFaces { .. }) => println!("{e}"),
            other => panic!("expected NoFaces, got {other:?}"),
        }
        // Only degenerate faces: no faces either.
        assert!(matches!(TriMesh::from_obj_str("v 0 0 0\nv 1 0 0\nf 1 2 2\n", "x"), Err(MeshError::NoFaces { .. })));

        let missing = Path::new("/nonexistent/mesh.obj");
        match TriMesh::from_obj_file(missing) {
            Err(e @ MeshError::Io { .. }) => {
                println!("{e}");
                assert!(e.to_string().contains("/nonexistent/mesh.obj") && e.to_string().contains("os error"));
            }
            other => panic!("expected an I/O error, got {other:?}"),
        }
    }

    #[test]
    fn obj_forms_indices_and_polygons() {
        let text = "# a quad and a triangle\r\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0 1.0\nv 1 1 0 0.5 0.5 0.5\n\
                    v 0 1 0\nvt 0 0\nvn 0 0 1\ng group\ns off\nusemtl m\nf 1/1/1 2/1/1 3//1 4 # a quad\n\
                    v 0 0 1\nf -1 -4 \\\n -5\ncurv 0 1 2\n";
        let mesh = match TriMesh::from_obj_str(text, "forms.obj") {
            Ok(mesh) => mesh,
            Err(e) => panic!("{e}"),
        };
        println!("{} vertices, triangles {:?}", mesh.vertices.len(), mesh.triangles);
        assert_eq!(mesh.vertices.len(), 5);
        // The quad is fanned from its first vertex; -1, -4, -5 resolve against 5 vertices.
        assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3], [4, 1, 0]]);
        // Relative indices resolve against the vertices defined so far, not the whole file.
        let mesh = TriMesh::from_obj_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 0 0 1\nf -4 -3 -1\n", "rel");
        assert_eq!(mesh.map(|m| m.triangles), Ok(vec![[0, 1, 2], [0, 1, 3]]));
    }

    #[test]
    fn cube_is_closed_and_defects_are_found() {
        let cube = unit_cube();
        assert!(cube.open_edges().is_empty());
        assert_eq!(cube.check_closed("cube"), Ok(()));
        let volume = cube.volume();
        println!("cube volume {volume}");
        assert!((volume - 1.0).abs() < 1e-6);
        assert_eq!(cube.bounds(), (Vec3::ZERO, Vec3::ONE));

        let moved = cube.transformed(2.0, Vec3::new(1.0, -1.0, 0.5));
        assert!((moved.volume() - 8.0).abs() < 1e-5);
        assert_eq!(moved.bounds(), (Vec3::new(1.0, -1.0, 0.5), Vec3::new(3.0, 1.0, 2.5)));
        let mirrored = cube.transformed(-1.0, Vec3::ZERO);
        assert!((mirrored.volume() - 1.0).abs() < 1e-6, "a mirrored mesh stays outward-facing");
        assert!(mirrored.open_edges().is_empty());

        let mut holed = cube.clone();
        holed.triangles.remove(5);
        let open = holed.open_edges();
        println!("one triangle removed: {} open edges {open:?}", open.len());
        assert_eq!(open.len(), 3);
        match holed.check_closed("holed.obj") {
            Err(e @ MeshError::Open { open_edges: 3, .. }) => println!("{e}"),
            other => panic!("expected Open, got {other:?}"),
        }

        let mut flipped = cube.clone();
        flipped.triangles[7].swap(0, 1);
        let open = flipped.open_edges();
        println!("one triangle flipped: {} inconsistent edges {open:?}", open.len());
        assert_eq!(open.len(), 3);
        let t = cube.triangles[7];
        for e in [[t[0], t[1]], [t[1], t[2]], [t[2], t[0]]] {
            assert!(open.contains(&[e[0].min(e[1]), e[0].max(e[1])]));
        }
        assert!(flipped.check_closed("flipped.obj").is_err());
    }

    #[test]
    fn cube_lattice_inside_is_exact() {
        // Points at (i + ½)·0.1 lie exactly on the lines of the faces' diagonals (y = z,
        // y = 1 − z, ...) and rays along x run through them: each must count once.
        let cube = unit_cube();
        let query = MeshQuery::new(&cube);
        let points = lattice(-3..13, 0.1);
        let inside: Vec<Vec3> = points.iter().copied().filter(|&p| query.contains(p)).collect();
        println!("unit cube, dx = 0.1: {} of {} lattice points inside", inside.len(), points.len());
        assert_eq!(inside.len(), 1000);
        assert!(inside.iter().all(|p| p.cmpgt(Vec3::ZERO).all() && p.cmplt(Vec3::ONE).all()));
        let mut filled = Vec::new();
        fill_mesh(&query, (Vec3::splat(-1.0), Vec3::splat(2.0)), 0.1, &mut filled);
        assert_eq!(filled, inside, "fill_mesh agrees with contains, in lattice order");

        // The same cube mirrored, shifted and wound inward: still 1000.
        let mut inverted = cube.transformed(1.0, Vec3::new(-0.5, 0.2, 0.3));
        for t in &mut inverted.triangles {
            t.swap(0, 1);
        }
        let query = MeshQuery::new(&inverted);
        let count = lattice(-10..20, 0.1).into_iter().filter(|&p| query.contains(p)).count();
        assert_eq!(count, 1000);
    }

    #[test]
    fn rays_through_vertices_and_edges_count_once() {
        // An octahedron |x| + |y| + |z| ≤ 1: rays along x at y = z = 0 run through two
        // vertices, and rays at y = 0 or z = 0 along edges. Multiples of 0.25 are exact.
        let vertices = vec![Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        let mut triangles = Vec::new();
        for (x, y, z) in [(0, 2, 4), (0, 4, 3), (0, 3, 5), (0, 5, 2), (1, 4, 2), (1, 3, 4), (1, 5, 3), (1, 2, 5)] {
            triangles.push([x, y, z]);
        }
        let octahedron = TriMesh { vertices, triangles };
        assert!(octahedron.open_edges().is_empty());
        assert!((octahedron.volume() - 4.0 / 3.0).abs() < 1e-6);
        let query = MeshQuery::new(&octahedron);
        let (mut inside, mut on_surface) = (0, 0);
        for k in -5..=5 {
            for j in -5..=5 {
                for i in -5..=5 {
                    let p = Vec3::new(i as f32, j as f32, k as f32) * 0.25;
                    let l1 = p.abs().element_sum();
                    if l1 == 1.0 {
                        on_surface += 1;
                        continue;
                    }
                    assert_eq!(query.contains(p), l1 < 1.0, "{p}");
                    inside += (l1 < 1.0) as usize;
                }
            }
        }
        println!("octahedron: {inside} lattice points inside, {on_surface} on the surface (either side)");
        assert_eq!(inside, 63, "the octahedral number for |i| + |j| + |k| ≤ 3");
    }

    #[test]
    fn jar_and_ball_fill_their_volume() {
        let dx = 0.005;
        for (name, analytic) in [
            ("jar.obj", std::f64::consts::PI * 0.1 * 0.1 * 0.2),
            ("ball.obj", 4.0 / 3.0 * std::f64::consts::PI * 0.05f64.powi(3)),
        ] {
            let mesh = mesh_file(name);
            assert_eq!(mesh.check_closed(name), Ok(()));
            let volume = mesh.volume();
            let query = MeshQuery::new(&mesh);
            let mut points = Vec::new();
            fill_mesh(&query, mesh.bounds(), dx, &mut points);
            let ideal = volume / (dx as f64).powi(3);
            let error = points.len() as f64 / ideal - 1.0;
            println!(
                "{name}: {} triangles, volume {volume:.6e} m³ (smooth shape {analytic:.6e}), dx = {dx}: {} particles, volume/dx³ = {ideal:.0}, {:+.2} %",
                mesh.triangles.len(),
                points.len(),
                100.0 * error
            );
            assert!(error.abs() < 0.02);
            assert!(points.iter().all(|&p| query.contains(p)));
        }
        let jar = mesh_file("jar.obj");
        assert!(jar.triangles.len() < 1000);
        assert_eq!(jar.bounds().0.y, 0.0);
        assert!((jar.bounds().1.y - 0.2).abs() < 1e-7);
    }

    #[test]
    fn ball_signed_distance_matches_the_sphere() {
        let radius = 0.05f32;
        let ball = mesh_file("ball.obj");
        let query = MeshQuery::new(&ball);
        // Faceting error: the vertices lie on the sphere and the faces inside it, so the two
        // surfaces are at most R − (nearest face point to the centre) apart.
        let faceting = radius - query.distance_within(Vec3::ZERO, f32::INFINITY).unwrap_or(0.0);
        let max = 0.03;
        let (mut worst, mut normal_worst, mut count) = (0.0f32, 0.0f32, 0);
        let step = 0.0037;
        for k in -22..=22 {
            for j in -22..=22 {
                for i in -22..=22 {
                    let p = Vec3::new(i as f32, j as f32, k as f32) * step;
                    let analytic = p.length() - radius;
                    match query.signed_distance_within(p, max) {
                        Some(d) => {
                            count += 1;
                            worst = worst.max((d - analytic).abs());
                            assert!(d.abs() <= max);
                            if let Some((q, n)) = query.closest_within(p, max) {
                                assert!(((p - q).length() - d.abs()).abs() < 1e-6);
                                assert!((n.length() - 1.0).abs() < 1e-5);
                                if p.length() > 0.01 {
                                    normal_worst = normal_worst.max(n.angle_between(p.normalize()).to_degrees());
                                }
                            }
                        }
                        None => assert!(analytic.abs() > max - faceting - 1e-6, "{p}: {analytic}"),
                    }
                }
            }
        }
        println!(
            "ball.obj: {count} points within {max} m, |signed distance − (|p| − R)| ≤ {worst:.3e} m, faceting bound {faceting:.3e} m; normals within {normal_worst:.1}° of radial"
        );
        assert!(worst <= faceting + 1e-6);
        assert!(normal_worst < 12.0);
        let far = query.distance_within(Vec3::new(1.0, 0.0, 0.0), f32::INFINITY).unwrap_or(0.0);
        assert!((far - (1.0 - radius)).abs() <= faceting + 1e-6);
        assert_eq!(query.distance_within(Vec3::new(1.0, 0.0, 0.0), 0.5), None);
        assert_eq!(query.distance_within(Vec3::NAN, 1.0), None);
        assert!(!query.contains(Vec3::NAN));
    }

    #[test]
    fn cube_container_band_is_watertight() {
        let dx = 0.1;
        let cube = unit_cube();
        let query = MeshQuery::new(&cube);
        let mut band = Vec::new();
        // The mesh's own bounds, as the scene loader passes them: the band reaches beyond.
        let bounds = cube.bounds();
        sample_mesh_band(&query, bounds, dx, 2, true, &mut band);
        for &p in &band {
            let d = query.signed_distance_within(p, 1.0).unwrap_or(f32::NAN);
            assert!(d > 0.0 && d <= 0.2 + 1e-6, "{p}: {d}");
        }
        // 6 faces × 100 × 2 layers, 12 edges × 10 × 3 (offsets 0.05/0.05, 0.05/0.15, 0.15/0.05)
        // and 8 corners × 4 (0.15/0.15 is 0.21 away: out of the band).
        println!("cube container, dx = 0.1, 2 layers: {} band particles (expected 1592)", band.len());
        assert_eq!(band.len(), 1200 + 360 + 32);
        let mut again = Vec::new();
        sample_mesh_band(&query, bounds, dx, 2, true, &mut again);
        assert_eq!(again, band, "deterministic");
        // A smaller box clips the solid (here at x = 0.5), the band still reaching 2Δx beyond.
        let mut clipped = Vec::new();
        sample_mesh_band(&query, (Vec3::ZERO, Vec3::new(0.5, 1.0, 1.0)), dx, 2, true, &mut clipped);
        assert!(clipped.iter().all(|p| p.x < 0.7) && clipped.iter().all(|p| band.contains(p)));

        let mut fluid = Vec::new();
        fill_mesh(&query, bounds, dx, &mut fluid);
        assert_eq!(fluid.len(), 1000);
        let index = |p: Vec3| (p / dx - 0.5).round().as_ivec3();
        let band_set: HashSet<_> = band.iter().map(|&p| index(p)).collect();
        let fluid_set: HashSet<_> = fluid.iter().map(|&p| index(p)).collect();
        let mut leaks = 0;
        for &c in &fluid_set {
            for step in [glam::IVec3::X, glam::IVec3::Y, glam::IVec3::Z] {
                for n in [c + step, c - step] {
                    leaks += (!fluid_set.contains(&n) && !band_set.contains(&n)) as usize;
                }
            }
        }
        println!("neighbours of fluid points that are neither fluid nor band: {leaks}");
        assert_eq!(leaks, 0);

        // An obstacle: the band is inside, within 0.2 of a face: all but the inner 6³.
        let mut obstacle = Vec::new();
        sample_mesh_band(&query, bounds, dx, 2, false, &mut obstacle);
        println!("cube obstacle, dx = 0.1, 2 layers: {} band particles (expected 784)", obstacle.len());
        assert_eq!(obstacle.len(), 1000 - 216);
        assert!(
            obstacle.iter().all(|&p| query.signed_distance_within(p, 1.0).is_some_and(|d| (-0.2..0.0).contains(&d)))
        );
    }

    #[test]
    fn band_matches_its_definition() {
        // The row sweep in sample_mesh_band must pick exactly the points that
        // distance_within and contains pick one by one.
        for (name, dx) in [("jar.obj", 0.007), ("ball.obj", 0.0023)] {
            let mesh = mesh_file(name).transformed(1.3, Vec3::new(0.0123, -0.031, 0.007));
            let query = MeshQuery::new(&mesh);
            let (lo, hi) = mesh.bounds();
            for (layers, fluid_inside) in [(2, true), (3, false), (1, true)] {
                let reach = layers as f32 * dx;
                let mut band = Vec::new();
                let bounds = if fluid_inside { (lo, hi) } else { (lo - 1.0, hi + 1.0) };
                sample_mesh_band(&query, bounds, dx, layers, fluid_inside, &mut band);
                let axes = lattice_axes(lo - reach, hi + reach, dx).unwrap_or_default();
                let mut expected = Vec::new();
                for &z in &axes[2] {
                    for &y in &axes[1] {
                        for &x in &axes[0] {
                            let p = Vec3::new(x, y, z);
                            if query.distance_within(p, reach).is_some() && query.contains(p) != fluid_inside {
                                expected.push(p);
                            }
                        }
                    }
                }
                println!("{name}, dx = {dx}, {layers} layers, fluid inside {fluid_inside}: {} band points", band.len());
                assert_eq!(band, expected);
            }
        }
    }

    #[test]
    fn jar_band_encloses_its_fluid() {
        let dx = 0.005;
        let jar = mesh_file("jar.obj");
        let query = MeshQuery::new(&jar);
        let (lo, hi) = jar.bounds();
        let start = Instant::now();
        let mut band = Vec::new();
        sample_mesh_band(&query, (lo, hi), dx, 2, true, &mut band);
        let band_time = start.elapsed();
        let mut fluid = Vec::new();
        fill_mesh(&query, (lo, hi), dx, &mut fluid);
        let index = |p: Vec3| (p / dx - 0.5).round().as_ivec3();
        let solid: HashSet<_> = band.iter().chain(&fluid).map(|&p| index(p)).collect();
        let fluid_set: HashSet<_> = fluid.iter().map(|&p| index(p)).collect();
        let mut leaks = 0;
        for &c in &fluid_set {
            for step in [glam::IVec3::X, glam::IVec3::Y, glam::IVec3::Z] {
                leaks += !solid.contains(&(c + step)) as usize + !solid.contains(&(c - step)) as usize;
            }
        }
        println!(
            "jar.obj, dx = {dx}, 2 layers: {} band particles in {band_time:.2?}, {} fluid, {leaks} leaks",
            band.len(),
            fluid.len()
        );
        assert_eq!(leaks, 0);
    }

    #[test]
    fn fill_timing() {
        fn assert_sync<T: Sync + Send>() {}
        assert_sync::<MeshQuery>();
        let ball = mesh_file("ball.obj");
        let fine = subdivide_sphere(&ball, 0.05);
        assert!(fine.open_edges().is_empty());
        let dx = 0.001;
        for (name, mesh) in [("ball.obj", &ball), ("ball.obj subdivided", &fine)] {
            let start = Instant::now();
            let query = MeshQuery::new(mesh);
            let built = start.elapsed();
            let start = Instant::now();
            let mut points = Vec::new();
            fill_mesh(&query, mesh.bounds(), dx, &mut points);
            let filled = start.elapsed();
            let ideal = mesh.volume() / (dx as f64).powi(3);
            // The same lattice, one contains() per point.
            let (lo, hi) = mesh.bounds();
            let axes = lattice_axes(lo, hi, dx).unwrap_or_default();
            let lattice_points = axes.iter().map(Vec::len).product::<usize>();
            let start = Instant::now();
            let count: usize = (0..axes[2].len())
                .into_par_iter()
                .map(|k| {
                    let mut n = 0;
                    for &y in &axes[1] {
                        for &x in &axes[0] {
                            n += query.contains(Vec3::new(x, y, axes[2][k])) as usize;
                        }
                    }
                    n
                })
                .sum();
            let pointwise = start.elapsed();
            println!(
                "{name} ({} triangles), dx = {dx}: query built in {built:.2?}; fill_mesh {} particles (volume/dx³ = {ideal:.0}) in {filled:.2?}; {lattice_points} contains() calls in {pointwise:.2?} on {} threads",
                mesh.triangles.len(),
                points.len(),
                rayon::current_num_threads()
            );
            assert_eq!(count, points.len());
            let start = Instant::now();
            let mut band = Vec::new();
            sample_mesh_band(&query, (lo, hi), dx, 2, false, &mut band);
            println!("  sample_mesh_band, 2 layers: {} particles in {:.2?}", band.len(), start.elapsed());
        }
    }
}
