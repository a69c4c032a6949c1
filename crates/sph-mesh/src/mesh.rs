//! An indexed triangle mesh with per-vertex normals, and what the tests and the docs measure on
//! one: the enclosed volume and whether it is closed.

use std::collections::HashMap;

/// Triangles over shared vertices; counter-clockwise seen from outside.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions (m).
    pub vertices: Vec<[f32; 3]>,
    /// Unit outward normal per vertex (the SPH density gradient's direction, reversed).
    pub normals: Vec<[f32; 3]>,
    /// Vertex indices of each triangle.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleMesh {
    /// Whether there are no triangles.
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// The enclosed volume (m³) by the divergence theorem: Σ over triangles of a·(b×c)/6, in
    /// f64. Exact for a closed, consistently oriented mesh.
    pub fn volume(&self) -> f64 {
        let v = |i: u32| self.vertices[i as usize].map(f64::from);
        self.triangles
            .iter()
            .map(|&[a, b, c]| {
                let (a, b, c) = (v(a), v(b), v(c));
                let cross = [b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]];
                (a[0] * cross[0] + a[1] * cross[1] + a[2] * cross[2]) / 6.0
            })
            .sum()
    }

    /// The surface area (m²).
    pub fn area(&self) -> f64 {
        let v = |i: u32| self.vertices[i as usize].map(f64::from);
        self.triangles
            .iter()
            .map(|&[a, b, c]| {
                let (a, b, c) = (v(a), v(b), v(c));
                let (u, w) = ([b[0] - a[0], b[1] - a[1], b[2] - a[2]], [c[0] - a[0], c[1] - a[1], c[2] - a[2]]);
                let n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
                0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
            })
            .sum()
    }

    /// Edges not shared by exactly two triangles with opposite directions: 0 for a closed,
    /// consistently oriented (watertight) surface.
    pub fn open_edges(&self) -> usize {
        let mut directed: HashMap<(u32, u32), i32> = HashMap::with_capacity(self.triangles.len() * 3);
        for &[a, b, c] in &self.triangles {
            for (p, q) in [(a, b), (b, c), (c, a)] {
                // +1 for p→q, −1 for q→p, on the key (min, max): a matched pair sums to 0.
                let (key, sign) = if p < q { ((p, q), 1) } else { ((q, p), -1) };
                *directed.entry(key).or_default() += sign;
            }
        }
        directed.values().filter(|&&s| s != 0).count()
    }

    /// Appends `other`'s triangles.
    pub fn append(&mut self, other: &TriangleMesh) {
        let offset = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.normals.extend_from_slice(&other.normals);
        self.triangles.extend(other.triangles.iter().map(|t| t.map(|i| i + offset)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit cube as 12 outward triangles.
    pub(crate) fn cube() -> TriangleMesh {
        let vertices = (0..8).map(|k| [(k & 1) as f32, ((k >> 1) & 1) as f32, ((k >> 2) & 1) as f32]).collect();
        let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
        let triangles = quads.iter().flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]]).collect();
        TriangleMesh { vertices, normals: vec![[0.0; 3]; 8], triangles }
    }

    #[test]
    fn a_cube_is_closed_with_unit_volume_and_six_area() {
        let mut m = cube();
        assert_eq!(m.open_edges(), 0);
        assert!((m.volume() - 1.0).abs() < 1e-12, "{}", m.volume());
        assert!((m.area() - 6.0).abs() < 1e-12);
        // A missing triangle opens three edges; a flipped one leaves them unmatched too.
        m.triangles.pop();
        assert_eq!(m.open_edges(), 3);
        let mut flipped = cube();
        flipped.triangles[0].swap(1, 2);
        assert!(flipped.open_edges() > 0);
    }
}
