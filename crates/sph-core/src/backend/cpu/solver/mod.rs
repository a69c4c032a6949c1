//! Pressure solvers. [`pcisph`] implements the predictive-corrective loop of Algorithm 1.

pub mod pcisph;

use crate::backend::cpu::forces::{FluidContext, PredictedForce};
use glam::Vec3;

/// Outcome of one pressure solve.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveStats {
    /// Iterations done.
    pub iterations: u32,
    /// Largest compression (ρ* − ρ0)/ρ0 over fluid particles in the last iteration.
    pub max_density_error: f32,
    /// Mean of the same over fluid particles.
    pub mean_density_error: f32,
    /// Total pressure force the boundary particles exert on the fluid (N); the solids feel
    /// its opposite.
    pub wall_force: [f64; 3],
}

/// A pressure solver: given the non-pressure acceleration, finds the pressure acceleration
/// for a step of `dt` and writes density and pressure into the fluid particles. A
/// `predicted` force (the pairwise interaction) is re-evaluated at the predicted positions of
/// every iteration, as in Algorithm 1.
pub trait PressureSolver: Send {
    /// Solves for this step. `ctx.fluid` is read for x(t), v(t); `density` and `pressure`
    /// are written through `out`.
    fn solve(
        &mut self,
        ctx: &FluidContext<'_>,
        nonpressure: &[Vec3],
        predicted: Option<&mut dyn PredictedForce>,
        dt: f32,
        out: PressureOutput<'_>,
    ) -> SolveStats;
    /// Acceleration from pressure found by the last solve, per fluid particle.
    fn pressure_acceleration(&self) -> &[Vec3];
    /// Acceleration from the predicted force of the last solve (zeros without one).
    fn predicted_acceleration(&self) -> &[Vec3];
}

/// Per-particle outputs a pressure solve writes.
pub struct PressureOutput<'a> {
    /// Density ρ (kg/m³).
    pub density: &'a mut [f32],
    /// Pressure p (Pa).
    pub pressure: &'a mut [f32],
}
