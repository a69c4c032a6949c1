//! Reading Wavefront OBJ into a [`TriMesh`], and [`MeshError`], what can be wrong with a mesh.
//!
//! The reader is lenient about what a solid does not need and strict about what it does
//! (the accepted statements are listed under "Reading OBJ" in the [module documentation](super)):
//! exporters append colours, texture and normal references, groups and vendor statements that
//! carry nothing for a boundary or a fluid volume, so those are skipped and such a file still
//! loads its polygons; but a malformed number or an index out of range would silently change the
//! shape, so those stop the load with the 1-based line and what would be valid. The errors live
//! here because most of them are parse errors; [`MeshError::Open`] is raised by
//! [`TriMesh::check_closed`].

use super::TriMesh;
use glam::Vec3;
use std::path::{Path, PathBuf};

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
        let bytes = crate::io::read_bounded(path, crate::io::MAX_INPUT_BYTES)
            .map_err(|message| MeshError::Io { path: path.to_path_buf(), message })?;
        Self::from_obj_str(&String::from_utf8_lossy(&bytes), &path.display().to_string())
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

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_error(text: &str) -> (usize, String) {
        match TriMesh::from_obj_str(text, "test.obj") {
            Err(e @ MeshError::Parse { line, .. }) => {
                println!("{e}");
                (line, e.to_string())
            }
            other => panic!("expected a parse error, got {other:?}"),
        }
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
}
