//! One frame's fluid particles → one closed triangle mesh per phase, by splashsurf_lib.
//!
//! splashsurf evaluates the SPH density ρ(x) = Σ m W(x − x_j) of a phase's particles on a
//! marching-cubes grid (particles of a phase alone: two phases touching give two surfaces that
//! meet, each where its own fluid ends) and triangulates the iso-surface ρ = τ·ρ0. Its particle
//! volume is the sphere 4/3πr³, so the radius is chosen to give the particle's real volume
//! Δx³ (r = (3/4π)^⅓ Δx ≈ 0.62 Δx); then a resting block of fluid has ρ = ρ0 inside, and the
//! surface sits where the density has fallen to τ of it. The defaults are splashsurf's own
//! recommendations: kernel support 4r, grid cell 0.5r, τ = 0.6 (docs/meshing.md has the
//! volume they give on a resting drop against the particles' N·Δx³).

use crate::mesh::TriangleMesh;
use sph_core::io::{KIND_FLUID, Snapshot};
use splashsurf_lib::nalgebra::Vector3;
use splashsurf_lib::{Parameters, SpatialDecomposition};

/// How a frame is meshed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshSettings {
    /// The particle spacing Δx of the run (m).
    pub spacing: f32,
    /// The kernel's compact support, in particle radii.
    pub support: f32,
    /// The marching-cubes cell edge, in particle radii.
    pub cube_size: f32,
    /// The iso-surface as a fraction of the rest density.
    pub iso_threshold: f32,
}

impl MeshSettings {
    /// splashsurf's recommended settings at spacing `spacing`.
    pub fn new(spacing: f32) -> Self {
        Self { spacing, support: 4.0, cube_size: 0.5, iso_threshold: 0.6 }
    }

    /// The particle radius whose sphere has the particle's volume Δx³.
    pub fn particle_radius(&self) -> f32 {
        self.spacing * (3.0 / (4.0 * std::f32::consts::PI)).cbrt()
    }

    /// What is wrong with these settings, if anything.
    pub fn check(&self) -> Result<(), MeshError> {
        let checks = [
            ("spacing", self.spacing, "a positive spacing in metres"),
            ("support", self.support, "a kernel support of 2 to 10 particle radii"),
            ("cube size", self.cube_size, "a grid cell of 0.1 to 4 particle radii"),
            ("iso threshold", self.iso_threshold, "a threshold between 0 and 1 of the rest density"),
        ];
        let valid = [
            self.spacing > 0.0 && self.spacing.is_finite(),
            (2.0..=10.0).contains(&self.support),
            (0.1..=4.0).contains(&self.cube_size),
            self.iso_threshold > 0.0 && self.iso_threshold < 1.0,
        ];
        match checks.iter().zip(valid).find(|(_, ok)| !ok) {
            Some(((name, value, expected), _)) => {
                Err(MeshError::Settings(format!("the {name} {value} is out of range: give {expected}")))
            }
            None => Ok(()),
        }
    }
}

/// Why a frame could not be meshed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum MeshError {
    /// Settings out of range.
    #[error("mesh settings: {0}")]
    Settings(String),
    /// splashsurf failed for one phase.
    #[error("the surface of phase {phase} ({particles} particles) could not be reconstructed: {message}")]
    Reconstruction {
        /// The phase index.
        phase: u32,
        /// Its particle count.
        particles: usize,
        /// splashsurf's reason.
        message: String,
    },
}

/// The surface of one phase in a frame.
#[derive(Clone, Debug, PartialEq)]
pub struct PhaseSurface {
    /// The phase index (into the scene's phases).
    pub phase: u32,
    /// Fluid particles of the phase.
    pub particles: usize,
    /// Its closed surface (empty for no particles).
    pub mesh: TriangleMesh,
}

/// The surface of every fluid phase present in `snap`, in phase order.
pub fn reconstruct(snap: &Snapshot, settings: &MeshSettings) -> Result<Vec<PhaseSurface>, MeshError> {
    settings.check()?;
    let mut phases: Vec<u32> = (0..snap.len()).filter(|&k| snap.kind[k] == KIND_FLUID).map(|k| snap.phase[k]).collect();
    phases.sort_unstable();
    phases.dedup();
    phases
        .into_iter()
        .map(|phase| {
            let points: Vec<Vector3<f32>> = (0..snap.len())
                .filter(|&k| snap.kind[k] == KIND_FLUID && snap.phase[k] == phase)
                .map(|k| Vector3::from(snap.position[k]))
                .collect();
            let mesh = reconstruct_points(&points, settings).map_err(|message| MeshError::Reconstruction {
                phase,
                particles: points.len(),
                message,
            })?;
            Ok(PhaseSurface { phase, particles: points.len(), mesh })
        })
        .collect()
}

/// The closed surface around `points` (one phase's particles).
pub fn reconstruct_points(points: &[Vector3<f32>], settings: &MeshSettings) -> Result<TriangleMesh, String> {
    if points.is_empty() {
        return Ok(TriangleMesh::default());
    }
    let r = settings.particle_radius();
    let mut parameters = Parameters::new(r, settings.support * r, settings.cube_size * r);
    parameters.iso_surface_threshold = settings.iso_threshold;
    parameters.spatial_decomposition = SpatialDecomposition::default();
    let surface = splashsurf_lib::reconstruct_surface::<i64, f32>(points, &parameters).map_err(|e| {
        // splashsurf's errors carry their cause as a source chain.
        let mut message = e.to_string();
        let mut source = std::error::Error::source(&e);
        while let Some(s) = source {
            message.push_str(&format!(": {s}"));
            source = s.source();
        }
        message
    })?;
    let mesh = &surface.mesh;
    let normals = mesh.par_vertex_normals();
    Ok(TriangleMesh {
        vertices: mesh.vertices.iter().map(|v| [v.x, v.y, v.z]).collect(),
        normals: normals.iter().map(|n| [n.x, n.y, n.z]).collect(),
        triangles: mesh.triangles.iter().map(|t| t.map(|i| i as u32)).collect(),
    })
}
