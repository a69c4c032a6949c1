//! Forces besides pressure. A [`NonPressureForce`] is evaluated once per step at x(t), before
//! the pressure loop (Algorithm 1, line 5); gravity initialises the acceleration and each adds
//! to it. A [`PredictedForce`] is evaluated inside the pressure loop from the predicted
//! positions (Algorithm 1, line 21): the [`pairwise`] interaction forces.

pub mod curvature;
pub mod pairwise;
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
    /// Fluid neighbours within the interaction radius R (indices only; empty without
    /// interaction forces).
    pub fluid_interaction_neighbours: &'a NeighbourList,
    /// Boundary neighbours within R.
    pub boundary_interaction_neighbours: &'a NeighbourList,
    /// The smooth walls and each fluid particle's contacts with them.
    pub walls: &'a crate::wall::SmoothWalls,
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
    /// Takes `&mut self` so that a force can keep per-step scratch buffers.
    fn add_acceleration(&mut self, ctx: &FluidContext<'_>, accel: &mut [Vec3]);
}

/// A force evaluated at the predicted positions of each PCISPH iteration.
pub trait PredictedForce: Send + Sync {
    /// Short name for stats and logs.
    fn name(&self) -> &'static str;
    /// The largest distance at which it acts (m): the neighbour lists it reads reach this far.
    fn radius(&self) -> f32;
    /// Overwrites `accel[i]` with this force divided by the mass, for every fluid particle at
    /// the predicted positions `x` (in the order of `ctx.fluid`). Takes `&mut self` so that a
    /// force can keep scratch buffers.
    fn acceleration(&mut self, ctx: &FluidContext<'_>, x: &[Vec3], accel: &mut [Vec3]);
}
