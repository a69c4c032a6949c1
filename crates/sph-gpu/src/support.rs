//! What the GPU backend does not have yet, checked before a scene runs: a scene that needs one
//! of these gets a [`BackendError`] naming it (and the CPU backend, which has it), never a run
//! that silently does something else.

use crate::context::GpuContext;
use crate::uniforms::{MAX_COLLIDERS, MAX_PHASES};
use sph_core::backend::BackendError;
use sph_core::model::{Model, ParticleState};

/// Ok when the GPU backend runs `model` with `particles` on `ctx` as the CPU would.
pub fn check(model: &Model, particles: &ParticleState, ctx: &GpuContext) -> Result<(), BackendError> {
    let moving = particles.motions.iter().filter(|m| m.is_some()).count();
    let missing = [
        (model.host_driven.emitters > 0, "emitters ([[emitter]])".to_owned()),
        (model.host_driven.bubbles > 0, "bubbles ([[bubble]])".to_owned()),
        (model.host_driven.pops > 0, "bubble pops ([[pop]])".to_owned()),
        (moving > 0, format!("keyframed solids ({moving} solids with a motion)")),
        (model.surface.detect_each_step, "surface detection in every step (simulation.surface.every_step)".to_owned()),
        (model.domain.is_some(), "a domain that removes fluid leaving it (simulation.domain)".to_owned()),
        (
            !particles.walls.is_empty() && !particles.boundary.is_empty(),
            "smooth walls beside solids of boundary particles".to_owned(),
        ),
        (
            model.phases.len() > MAX_PHASES,
            format!("more than {MAX_PHASES} phases (the scene has {})", model.phases.len()),
        ),
        (
            particles.colliders.len() > MAX_COLLIDERS,
            format!("more than {MAX_COLLIDERS} wall-guard solids (the scene has {})", particles.colliders.len()),
        ),
    ];
    if let Some((_, feature)) = missing.iter().find(|(needed, _)| *needed) {
        return Err(unavailable(feature));
    }
    if let Some(feature) = crate::walls::unsupported(&particles.walls) {
        return Err(unavailable(&feature));
    }
    let largest = ctx.limits.max_storage_buffer_binding_size;
    let g = &model.grid;
    let cells =
        sph_core::neighbours::grid::UniformGrid::new(g.lo, g.hi, g.reach, g.cells_per_radius).cell_count() as u64;
    let fluid_bytes = particles.fluid.len() as u64 * 16;
    let boundary_bytes = particles.boundary.len() as u64 * 16;
    for (what, bytes) in
        [("grid cells", (cells + 1) * 4), ("fluid particles", fluid_bytes), ("boundary particles", boundary_bytes)]
    {
        if bytes > largest {
            return Err(BackendError::Unavailable {
                backend: "gpu",
                message: format!(
                    "the scene's {what} need a {bytes}-byte buffer, above the device's binding limit of {largest} bytes \
                     (make the scene's box smaller or particle_spacing larger, or use --backend cpu)"
                ),
            });
        }
    }
    Ok(())
}

/// The error for a scene that uses `feature`, which this backend does not have.
pub fn unavailable(feature: &str) -> BackendError {
    BackendError::Unavailable {
        backend: "gpu",
        message: format!(
            "the scene uses {feature}, which the GPU backend does not have yet; run it with --backend cpu"
        ),
    }
}
