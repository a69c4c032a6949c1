//! A run's liquid surfaces on disk: `DIR/meshes/frame_NNNNN_<phase>.{ply,obj}`, one closed
//! triangle mesh per fluid phase and frame (`sph_mesh`), written by `sphrs mesh DIR` from the
//! frames of an earlier run and by `sphrs run --mesh` as it goes.

use sph_core::Scene;
use sph_core::io::Snapshot;
use sph_mesh::{MeshFormat, MeshSettings, PhaseSurface};
use std::path::{Path, PathBuf};

/// The folder of a run directory that holds its surfaces.
pub const MESH_DIR: &str = "meshes";

/// What `--mesh` asks for: the format and the reconstruction settings relative to the run's
/// spacing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshOutput {
    /// The file format.
    pub format: MeshFormat,
    /// Kernel support in particle radii.
    pub support: f32,
    /// Marching-cubes cell edge in particle radii.
    pub cube_size: f32,
    /// Iso-surface as a fraction of the rest density.
    pub iso_threshold: f32,
}

impl Default for MeshOutput {
    fn default() -> Self {
        let s = MeshSettings::new(1.0);
        Self { format: MeshFormat::Ply, support: s.support, cube_size: s.cube_size, iso_threshold: s.iso_threshold }
    }
}

impl MeshOutput {
    /// The settings at spacing `dx`.
    pub fn settings(&self, dx: f32) -> MeshSettings {
        MeshSettings {
            spacing: dx,
            support: self.support,
            cube_size: self.cube_size,
            iso_threshold: self.iso_threshold,
        }
    }

    /// The writer into `run_dir` for the run of `scene`.
    pub fn writer(&self, run_dir: &Path, scene: &Scene) -> Result<SurfaceWriter, String> {
        SurfaceWriter::new(run_dir, scene, self.settings(scene.simulation.particle_spacing), self.format)
    }
}

/// One phase's surface as written.
#[derive(Clone, Debug, PartialEq)]
pub struct WrittenSurface {
    /// The phase's name.
    pub phase: String,
    /// Its fluid particles.
    pub particles: usize,
    /// Triangles in the mesh.
    pub triangles: usize,
    /// Enclosed volume (m³).
    pub volume: f64,
    /// The file.
    pub path: PathBuf,
}

/// Writes each frame's surfaces into a run directory.
pub struct SurfaceWriter {
    dir: PathBuf,
    format: MeshFormat,
    settings: MeshSettings,
    phase_names: Vec<String>,
}

impl SurfaceWriter {
    /// A writer into `run_dir/meshes/` for the run of `scene` (its spacing and phase names).
    pub fn new(run_dir: &Path, scene: &Scene, settings: MeshSettings, format: MeshFormat) -> Result<Self, String> {
        settings.check().map_err(|e| e.to_string())?;
        let dir = run_dir.join(MESH_DIR);
        std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let phase_names = scene.phases.iter().map(|p| file_component(&p.name)).collect();
        Ok(Self { dir, format, settings, phase_names })
    }

    /// The mesh settings.
    pub fn settings(&self) -> &MeshSettings {
        &self.settings
    }

    /// Reconstructs and writes the surfaces of frame `index`; returns them with what was written.
    pub fn write_frame(&self, index: u64, snap: &Snapshot) -> Result<(Vec<PhaseSurface>, Vec<WrittenSurface>), String> {
        let surfaces = sph_mesh::reconstruct(snap, &self.settings).map_err(|e| format!("frame {index}: {e}"))?;
        let mut written = Vec::with_capacity(surfaces.len());
        for s in &surfaces {
            let phase = self.phase_names.get(s.phase as usize).cloned().unwrap_or_else(|| format!("phase{}", s.phase));
            let path = self.dir.join(format!("frame_{index:05}_{phase}.{}", self.format.extension()));
            sph_mesh::export::write(&path, &s.mesh, self.format)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            written.push(WrittenSurface {
                phase,
                particles: s.particles,
                triangles: s.mesh.triangles.len(),
                volume: s.mesh.volume(),
                path,
            });
        }
        Ok((surfaces, written))
    }
}

/// A phase name as a file-name component: letters, digits, `-` and `_` kept, the rest `_`.
fn file_component(name: &str) -> String {
    name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect()
}
