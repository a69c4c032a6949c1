//! Non-pressure forces (Algorithm 1, line 5): evaluated once per step at x(t), before the
//! pressure loop. Gravity initialises the acceleration; each [`NonPressureForce`] adds to it.

pub mod viscosity;
pub mod xsph;

use crate::neighbours::NeighbourList;
use crate::particles::{BoundaryParticles, FluidParticles};
use crate::phase::PhaseTable;
use glam::Vec3;

/// What a force may read: the particle state and this step's neighbour lists.
pub struct FluidContext<'a> {
    /// Fluid particles (sorted by cell).
    pub fluid: &'a FluidParticles,
    /// Boundary particles.
    pub boundary: &'a BoundaryParticles,
    /// Fluid neighbours of each fluid particle, within h.
    pub fluid_neighbours: &'a NeighbourList,
    /// Boundary neighbours of each fluid particle, within h.
    pub boundary_neighbours: &'a NeighbourList,
    /// The phase table.
    pub phases: &'a PhaseTable,
    /// Support radius h.
    pub h: f32,
    /// Rest number density n0 = Σ_j W_ij of the prototype lattice (1/m³).
    pub rest_number_density: f32,
    /// Gravity (m/s²), for the hydrostatic extrapolation of pressure onto walls.
    pub gravity: Vec3,
}

/// A force that does not depend on pressure, added to the acceleration of fluid particles.
pub trait NonPressureForce: Send + Sync {
    /// Short name for stats and logs.
    fn name(&self) -> &'static str;
    /// Adds this force divided by the particle's mass to `accel[i]` for every fluid particle.
    fn add_acceleration(&self, ctx: &FluidContext<'_>, accel: &mut [Vec3]);
}
