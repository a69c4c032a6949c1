//! What a backend's step reports: its figures and the time each stage took.

use serde::Serialize;

/// Wall-clock time of each stage of a step, in ms.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StageTimes {
    /// Cell sort, reordering and neighbour lists.
    pub neighbours_ms: f64,
    /// Surface detection and film fractions (0 when not run in this step).
    pub surface_ms: f64,
    /// Gravity, viscosity, wall friction.
    pub non_pressure_ms: f64,
    /// The PCISPH loop.
    pub pressure_ms: f64,
    /// Integration, XSPH and the stability check.
    pub integrate_ms: f64,
    /// The whole step on a device backend, which does not time its stages (0 on the CPU).
    pub device_ms: f64,
}

/// Figures of one step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StepStats {
    /// Index of the step (0-based).
    pub step: u64,
    /// Δt used (s).
    pub dt: f32,
    /// PCISPH iterations.
    pub iterations: u32,
    /// Largest compression (ρ* − ρ0)/ρ0 over fluid particles after the last iteration.
    pub max_density_error: f32,
    /// Mean compression over fluid particles.
    pub mean_density_error: f32,
    /// Largest fluid speed after the step (m/s).
    pub max_speed: f32,
    /// Fluid particles the wall guard put back on a solid's surface in this step.
    pub wall_corrections: u32,
    /// Fluid particles removed in this step because they left `simulation.domain`.
    pub left_domain: u32,
    /// Total pressure force of the boundary on the fluid in this step (N).
    pub wall_force: [f64; 3],
    /// Stage timings.
    pub times: StageTimes,
}
