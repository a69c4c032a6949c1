//! Key paths into a scene document (`phase[1].name`): the one vocabulary that loading,
//! `--set` overrides and validation share to say where a value sits, so that every error can
//! name its key and find its line.

/// One step of a key path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Segment {
    /// A table key.
    Key(String),
    /// An array index.
    Index(usize),
}

/// Formats a path as `phase[1].name`; the scene's array sections use their file names
/// (`phase`, `fluid`, `solid`).
pub fn display_path(path: &[Segment]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Segment::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Segment::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}
