//! Frame export: binary PLY, VTK XML PolyData with a `.pvd` series, and the per-frame
//! stats log. Writers take a [`Snapshot`], the particle state in stable-id order.

pub mod output;
pub mod ply;
pub mod vtk;

use std::io::Read;
use std::path::{Path, PathBuf};

/// The largest scene file read (bytes): a scene is text of a few kilobytes.
pub const MAX_SCENE_BYTES: u64 = 64 << 20;
/// The largest mesh or frame file read (bytes).
pub const MAX_INPUT_BYTES: u64 = 1 << 30;

/// The bytes of `path`, which must be a regular file of at most `limit` bytes: a FIFO, a device
/// (`/dev/zero`) or a directory is refused at once instead of being read until memory runs out
/// or forever. The message says what the file is and what is allowed.
pub fn read_bounded(path: &Path, limit: u64) -> Result<Vec<u8>, String> {
    let meta = std::fs::metadata(path).map_err(|e| format!("cannot read the file: {e}"))?;
    if !meta.is_file() {
        let kind = if meta.is_dir() { "a directory" } else { "not a regular file (a device, FIFO or socket)" };
        return Err(format!("is {kind}; give a regular file"));
    }
    if meta.len() > limit {
        return Err(format!("is {} bytes, above the limit of {limit} bytes for this kind of file", meta.len()));
    }
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read the file: {e}"))?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // A file that grows while it is read stops at the limit too.
    file.take(limit + 1).read_to_end(&mut bytes).map_err(|e| format!("cannot read the file: {e}"))?;
    if bytes.len() as u64 > limit {
        return Err(format!("grew past the limit of {limit} bytes while being read"));
    }
    Ok(bytes)
}

/// Writes `path` by `write`ing a hidden temporary file beside it (`.NAME.partial`) and renaming
/// that into place, so that a kill or a full disk mid-write never leaves a truncated file under
/// the final name: the old file, if any, stays until the new one is whole. (Not fsynced: a power
/// loss may still lose the newest file.)
pub fn write_atomically(path: &Path, write: impl FnOnce(&Path) -> std::io::Result<()>) -> std::io::Result<()> {
    let temporary = partial_path(path);
    let written = write(&temporary).and_then(|()| std::fs::rename(&temporary, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    written
}

/// The temporary name [`write_atomically`] writes `path` under.
pub fn partial_path(path: &Path) -> PathBuf {
    let name = path.file_name().map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.partial"))
}

/// Particle kinds as exported (`kind` property).
pub const KIND_FLUID: u8 = 0;
/// Boundary particle.
pub const KIND_BOUNDARY: u8 = 1;

/// The exported state of one frame, every array in stable-id order (fluid ids first, then
/// boundary ids when boundary particles are included).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot {
    /// Simulated time (s).
    pub time: f64,
    /// Positions (m).
    pub position: Vec<[f32; 3]>,
    /// Velocities (m/s); zero for boundary particles.
    pub velocity: Vec<[f32; 3]>,
    /// Density (kg/m³); the solid's rest density for boundary particles.
    pub density: Vec<f32>,
    /// Pressure (Pa); 0 for boundary particles.
    pub pressure: Vec<f32>,
    /// Stable particle id.
    pub id: Vec<u32>,
    /// Index into the scene's phase list.
    pub phase: Vec<u32>,
    /// [`KIND_FLUID`] or [`KIND_BOUNDARY`].
    pub kind: Vec<u8>,
    /// 1 when the surface detector flagged the particle as a surface particle, else 0;
    /// always 0 for boundary particles.
    pub surface: Vec<u8>,
    /// Film fraction a ∈ [0, 1] of a bubble's two-phase surface particle; 0 for boundary
    /// particles and for fluid particles that are not part of a bubble film.
    pub film: Vec<f32>,
}

impl Snapshot {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// The particle count, or an `InvalidInput` error naming the first array whose length
    /// differs from the positions' (writers check before creating a file).
    pub fn checked_len(&self) -> std::io::Result<usize> {
        let n = self.position.len();
        let lens = [
            ("velocity", self.velocity.len()),
            ("density", self.density.len()),
            ("pressure", self.pressure.len()),
            ("id", self.id.len()),
            ("phase", self.phase.len()),
            ("kind", self.kind.len()),
            ("surface", self.surface.len()),
            ("film", self.film.len()),
        ];
        for (name, len) in lens {
            if len != n {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::InvalidInput,
                    format!("snapshot has {n} positions but {len} {name} values"),
                ));
            }
        }
        Ok(n)
    }
}

/// Five particles with awkward values (extremes, negative zero, both kinds, both surface
/// flags, a film fraction of 1 and one that is not exact in binary) for writer tests.
#[cfg(test)]
pub(crate) fn test_snapshot(time: f64) -> Snapshot {
    Snapshot {
        time,
        position: vec![
            [0.0, 0.5, 1.0],
            [-1.25, 2.0, 3.5],
            [1e-7, -0.0, 42.0],
            [f32::MIN_POSITIVE, f32::MAX, -3.25],
            [0.1, 0.2, 0.3],
        ],
        velocity: vec![[1.0, 0.0, -1.0], [0.25, -0.5, 0.75], [0.0, 0.0, 0.0], [9.5, -9.5, 1e3], [-0.1, -0.2, -0.3]],
        density: vec![1000.0, 998.5, 1002.25, 2500.0, 999.0],
        pressure: vec![0.0, 12.5, -3.0, 0.0, 1e5],
        id: vec![0, 1, 2, 7, u32::MAX],
        phase: vec![0, 0, 1, 2, 1],
        kind: vec![KIND_FLUID, KIND_FLUID, KIND_FLUID, KIND_BOUNDARY, KIND_BOUNDARY],
        surface: vec![1, 0, 1, 0, 0],
        film: vec![1.0, 0.0, 0.333_333_34, -0.0, 0.0],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checked_len_covers_surface_and_film() {
        let snap = test_snapshot(0.0);
        assert_eq!(snap.checked_len().unwrap(), 5);
        let mut short_surface = snap.clone();
        short_surface.surface.pop();
        let err = short_surface.checked_len().expect_err("short surface");
        assert_eq!(err.kind(), std::io::ErrorKind::InvalidInput);
        assert_eq!(err.to_string(), "snapshot has 5 positions but 4 surface values");
        let mut long_film = snap;
        long_film.film.push(0.5);
        let err = long_film.checked_len().expect_err("long film");
        assert_eq!(err.to_string(), "snapshot has 5 positions but 6 film values");
        println!("Snapshot::checked_len: surface and film lengths checked");
    }
}
