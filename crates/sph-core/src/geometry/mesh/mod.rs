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
//!
//! **Layout.** The module itself holds [`TriMesh`] and its checks; `obj` reads OBJ text and defines
//! [`MeshError`]; `predicates` holds the exact orientation tests and the closest point on a
//! triangle; `buckets` the uniform grids that find the triangles near a point or a ray;
//! `query` builds [`MeshQuery`] on them; `lattice` puts the particles on the lattice.

mod buckets;
mod lattice;
mod obj;
mod predicates;
mod query;

pub use lattice::{fill_mesh, lattice_coordinate, sample_mesh_band};
pub use obj::MeshError;
pub use query::MeshQuery;

use glam::Vec3;
use std::collections::HashMap;

/// A triangle mesh: positions and triangles indexing into them (counter-clockwise seen from
/// outside for an outward-facing mesh).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions.
    pub vertices: Vec<Vec3>,
    /// Vertex indices (0-based) of each triangle.
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// A mesh of scenes/meshes, shared by the tests of the sibling modules.
    pub(super) fn mesh_file(name: &str) -> TriMesh {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/meshes").join(name);
        match TriMesh::from_obj_file(&path) {
            Ok(mesh) => mesh,
            Err(e) => panic!("{e}"),
        }
    }

    /// The [0, 1]³ cube from 12 outward triangles (each face split along a diagonal).
    pub(super) fn unit_cube() -> TriMesh {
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
}
