//! Viscosity: the standard SPH Laplacian of the velocity with kinematic ν (Morris et al. 1997,
//! the form SPlisHSPlasH calls "Standard"), plus wall friction from boundary particles.
//!
//!   a_i = 2(d+2) Σ_j ν̄_ij (w_ij/m_i) (1/n0) (v_ij·x_ij)/(|x_ij|² + 0.01h²) ∇W_ij
//!       + 2(d+2) Σ_b ν_σ V_b (v_i·x_ib)/(|x_ib|² + 0.01h²) ∇W_ib
//!
//! with d = 3, ν̄_ij the mean of the two phases' ν and w_ij = 2 m_i m_j/(m_i + m_j), which is
//! m for equal masses and keeps m_i a_i antisymmetric per pair (momentum is conserved).
//! The neighbour volume is the rest volume 1/n0 (equal for all phases in the number-density
//! form). Boundary particles are static, so v_b = 0 and the wall term is friction with
//! the solid phase's ν.

use super::{FluidContext, NonPressureForce};
use glam::Vec3;
use rayon::prelude::*;

/// The standard SPH viscosity.
#[derive(Clone, Copy, Debug, Default)]
pub struct Viscosity;

impl NonPressureForce for Viscosity {
    fn name(&self) -> &'static str {
        "viscosity"
    }

    fn add_acceleration(&mut self, ctx: &FluidContext<'_>, accel: &mut [Vec3]) {
        let fluid = ctx.fluid;
        let eps = 0.01 * ctx.h * ctx.h;
        let inv_n0 = 1.0 / ctx.rest_number_density;
        let phases = ctx.phases;
        accel.par_iter_mut().enumerate().for_each(|(i, a)| {
            let pi = phases.get(fluid.phase[i] as usize);
            let (xi, vi) = (fluid.position[i], fluid.velocity[i]);
            let mut sum = Vec3::ZERO;
            let (neighbours, gradients) = ctx.fluid_neighbours.pairs(i);
            for (&j, &gradient) in neighbours.iter().zip(gradients) {
                let j = j as usize;
                let pj = phases.get(fluid.phase[j] as usize);
                let nu = 0.5 * (pi.viscosity + pj.viscosity);
                if nu == 0.0 {
                    continue;
                }
                let xij = xi - fluid.position[j];
                let vij = vi - fluid.velocity[j];
                let w = 2.0 * pj.mass / (pi.mass + pj.mass);
                sum += gradient * (nu * w * inv_n0 * vij.dot(xij) / (xij.length_squared() + eps));
            }
            let (walls, gradients) = ctx.boundary_neighbours.pairs(i);
            for (&b, &gradient) in walls.iter().zip(gradients) {
                let b = b as usize;
                let nu = phases.get(ctx.boundary.phase[b] as usize).viscosity;
                if nu == 0.0 {
                    continue;
                }
                let xib = xi - ctx.boundary.position[b];
                // Relative to the wall, which moves for a kinematic solid.
                let vib = vi - ctx.boundary.velocity[b];
                sum += gradient * (nu * ctx.boundary.volume[b] * vib.dot(xib) / (xib.length_squared() + eps));
            }
            sum += ctx.walls.friction(i, vi, |phase| phases.get(phase as usize).viscosity);
            *a += 10.0 * sum;
        });
    }
}
