//! Writing a surface: binary little-endian PLY (vertices with normals, triangle faces) or
//! Wavefront OBJ (`v`, `vn`, `f a//a b//b c//c`), both read by Blender, Houdini, MeshLab,
//! ParaView, trimesh and meshio. Files go through `sph_core::io::write_atomically`.

use crate::mesh::TriangleMesh;
use std::io::Write;
use std::path::Path;

/// A mesh file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// Binary little-endian PLY.
    Ply,
    /// Wavefront OBJ (text).
    Obj,
}

impl MeshFormat {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Self::Ply => "ply",
            Self::Obj => "obj",
        }
    }

    /// The format of a name (`ply`, `obj`), or None.
    pub fn parse(name: &str) -> Option<Self> {
        [Self::Ply, Self::Obj].into_iter().find(|f| f.extension() == name)
    }
}

/// The bytes of `mesh` in `format`.
pub fn encode(mesh: &TriangleMesh, format: MeshFormat) -> Vec<u8> {
    match format {
        MeshFormat::Ply => encode_ply(mesh),
        MeshFormat::Obj => encode_obj(mesh),
    }
}

/// Writes `mesh` to `path` atomically.
pub fn write(path: &Path, mesh: &TriangleMesh, format: MeshFormat) -> std::io::Result<()> {
    let bytes = encode(mesh, format);
    sph_core::io::write_atomically(path, |p| std::fs::write(p, &bytes))
}

fn encode_ply(mesh: &TriangleMesh) -> Vec<u8> {
    let header = format!(
        "ply\nformat binary_little_endian 1.0\ncomment sphrs surface (splashsurf_lib)\nelement vertex {}\n\
         property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n\
         property float nz\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        mesh.vertices.len(),
        mesh.triangles.len()
    );
    let mut out = Vec::with_capacity(header.len() + mesh.vertices.len() * 24 + mesh.triangles.len() * 13);
    out.extend_from_slice(header.as_bytes());
    for (v, n) in mesh.vertices.iter().zip(&mesh.normals) {
        for c in v.iter().chain(n) {
            out.extend_from_slice(&c.to_le_bytes());
        }
    }
    for t in &mesh.triangles {
        out.push(3);
        for &i in t {
            out.extend_from_slice(&(i as i32).to_le_bytes());
        }
    }
    out
}

fn encode_obj(mesh: &TriangleMesh) -> Vec<u8> {
    let mut out = Vec::with_capacity(mesh.vertices.len() * 64 + mesh.triangles.len() * 32);
    let _ = writeln!(
        out,
        "# sphrs surface (splashsurf_lib): {} vertices, {} triangles",
        mesh.vertices.len(),
        mesh.triangles.len()
    );
    for v in &mesh.vertices {
        let _ = writeln!(out, "v {} {} {}", v[0], v[1], v[2]);
    }
    for n in &mesh.normals {
        let _ = writeln!(out, "vn {} {} {}", n[0], n[1], n[2]);
    }
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| i + 1);
        let _ = writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ply_and_obj_hold_every_vertex_and_triangle() {
        let mesh = TriangleMesh {
            vertices: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            normals: vec![[0.0, 0.0, 1.0]; 3],
            triangles: vec![[0, 1, 2]],
        };
        let ply = encode(&mesh, MeshFormat::Ply);
        let end = ply.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
        assert_eq!(ply.len() - end, 3 * 24 + 13);
        let obj = String::from_utf8(encode(&mesh, MeshFormat::Obj)).unwrap();
        assert_eq!(obj.lines().filter(|l| l.starts_with("v ")).count(), 3);
        assert!(obj.contains("f 1//1 2//2 3//3"));
        assert_eq!(MeshFormat::parse("obj"), Some(MeshFormat::Obj));
        assert_eq!(MeshFormat::parse("stl"), None);
    }
}
