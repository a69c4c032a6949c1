//! Particle state as structure of arrays (docs/design.md#particle-state).
//!
//! Fluid and boundary particles form one id space: fluid particles take ids 0..capacity and
//! boundary particles the ids after them. The neighbour grid reorders each block for memory
//! locality, so array position ≠ id; exports and user-facing arrays are put back in id order.

use glam::Vec3;

/// Moving (fluid) particles. Capacity is fixed at scene load.
#[derive(Clone, Debug, Default)]
pub struct FluidParticles {
    /// Position x (m).
    pub position: Vec<Vec3>,
    /// Velocity v (m/s).
    pub velocity: Vec<Vec3>,
    /// Stable id.
    pub id: Vec<u32>,
    /// Index into the phase table.
    pub phase: Vec<u16>,
    /// Density ρ (kg/m³) predicted in the last PCISPH iteration of the last step.
    pub density: Vec<f32>,
    /// Pressure p (Pa) at the end of the last step.
    pub pressure: Vec<f32>,
    /// The body the particle was created in: the index of its `[[fluid]]` entry, then of its
    /// `[[bubble]]` entry after all fluids. Surface detection can be restricted to one body.
    pub body: Vec<u32>,
    /// Whether the last surface detection flagged the particle (§4.3; docs/surface.md).
    pub surface: Vec<bool>,
    /// Film fraction a: the volume fraction of `film_phase` in a two-phase surface particle
    /// of a bubble (§4.2; docs/surface.md#bubbles); 0 for every other particle.
    pub film: Vec<f32>,
    /// The film phase of a bubble particle; its own phase for every other particle.
    pub film_phase: Vec<u16>,
}

impl FluidParticles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Appends one single-phase particle of `body` at rest density and zero pressure.
    pub fn push(&mut self, x: Vec3, v: Vec3, id: u32, phase: u16, rest_density: f32, body: u32) {
        self.position.push(x);
        self.velocity.push(v);
        self.id.push(id);
        self.phase.push(phase);
        self.density.push(rest_density);
        self.pressure.push(0.0);
        self.body.push(body);
        self.surface.push(false);
        self.film.push(0.0);
        self.film_phase.push(phase);
    }

    /// Keeps the particles i with `keep[i]`, in their order (their ids are retired).
    pub fn retain(&mut self, keep: &[bool]) {
        assert_eq!(keep.len(), self.len(), "one flag per particle");
        retain_by(&mut self.position, keep);
        retain_by(&mut self.velocity, keep);
        retain_by(&mut self.id, keep);
        retain_by(&mut self.phase, keep);
        retain_by(&mut self.density, keep);
        retain_by(&mut self.pressure, keep);
        retain_by(&mut self.body, keep);
        retain_by(&mut self.surface, keep);
        retain_by(&mut self.film, keep);
        retain_by(&mut self.film_phase, keep);
    }

    /// Puts every array in the order `order` (new index k holds old index order[k]), using
    /// the preallocated `scratch` buffers.
    pub fn permute(&mut self, order: &[u32], scratch: &mut PermuteScratch) {
        permute_into(&mut self.position, order, &mut scratch.vec3);
        permute_into(&mut self.velocity, order, &mut scratch.vec3);
        permute_into(&mut self.id, order, &mut scratch.u32);
        permute_into(&mut self.phase, order, &mut scratch.u16);
        permute_into(&mut self.density, order, &mut scratch.f32);
        permute_into(&mut self.pressure, order, &mut scratch.f32);
        permute_into(&mut self.body, order, &mut scratch.u32);
        permute_into(&mut self.surface, order, &mut scratch.bool);
        permute_into(&mut self.film, order, &mut scratch.f32);
        permute_into(&mut self.film_phase, order, &mut scratch.u16);
    }
}

/// Static boundary particles (Akinci et al. 2012).
#[derive(Clone, Debug, Default)]
pub struct BoundaryParticles {
    /// Position (m).
    pub position: Vec<Vec3>,
    /// Volume ψ_b/ρ0 = 1/Σ_k W_bk over boundary neighbours (m³).
    pub volume: Vec<f32>,
    /// Stable id.
    pub id: Vec<u32>,
    /// Index into the phase table (a solid phase).
    pub phase: Vec<u16>,
    /// Velocity (m/s): zero for static solids, the keyframed motion's for kinematic ones.
    pub velocity: Vec<Vec3>,
    /// Index of the `[[solid]]` entry the particle was sampled from.
    pub solid: Vec<u16>,
    /// Position in the solid's rest pose (m); empty when no solid moves.
    pub rest_position: Vec<Vec3>,
}

impl BoundaryParticles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Puts every array in the order `order`.
    pub fn permute(&mut self, order: &[u32], scratch: &mut PermuteScratch) {
        permute_into(&mut self.position, order, &mut scratch.vec3);
        permute_into(&mut self.volume, order, &mut scratch.f32);
        permute_into(&mut self.id, order, &mut scratch.u32);
        permute_into(&mut self.phase, order, &mut scratch.u16);
        permute_into(&mut self.velocity, order, &mut scratch.vec3);
        permute_into(&mut self.solid, order, &mut scratch.u16);
        if !self.rest_position.is_empty() {
            permute_into(&mut self.rest_position, order, &mut scratch.vec3);
        }
    }
}

/// Reusable buffers for reordering, so a step allocates nothing.
#[derive(Clone, Debug, Default)]
pub struct PermuteScratch {
    vec3: Vec<Vec3>,
    f32: Vec<f32>,
    u32: Vec<u32>,
    u16: Vec<u16>,
    bool: Vec<bool>,
}

impl PermuteScratch {
    /// Room for `capacity` particles in every buffer: the buffers rotate through the particle
    /// arrays, so with this and arrays reserved alike, a growing particle count never
    /// reallocates.
    pub fn reserve(&mut self, capacity: usize) {
        self.vec3.reserve(capacity.saturating_sub(self.vec3.len()));
        self.f32.reserve(capacity.saturating_sub(self.f32.len()));
        self.u32.reserve(capacity.saturating_sub(self.u32.len()));
        self.u16.reserve(capacity.saturating_sub(self.u16.len()));
        self.bool.reserve(capacity.saturating_sub(self.bool.len()));
    }
}

fn retain_by<T>(data: &mut Vec<T>, keep: &[bool]) {
    let mut k = 0;
    data.retain(|_| {
        k += 1;
        keep[k - 1]
    });
}

fn permute_into<T: Copy + Send + Sync>(data: &mut Vec<T>, order: &[u32], scratch: &mut Vec<T>) {
    use rayon::prelude::*;
    debug_assert_eq!(data.len(), order.len());
    scratch.clear();
    scratch.reserve(order.len());
    scratch.par_extend(order.par_iter().map(|&o| data[o as usize]));
    std::mem::swap(data, scratch);
}
