//! The stability check's verdict, the same on every backend: a backend finds the step's largest
//! speed (a non-finite position or velocity counting as infinite) and, when it is above the
//! bound, hands its particles here for the error that names the first offender and the likely
//! causes ([`likely_causes`], which the host loop's divergence watch also gives).

use super::Clock;
use crate::error::SimulationError;
use crate::model::ClockParams;
use crate::phase::PhaseTable;
use glam::Vec3;

/// The error for the lowest-id particle with a non-finite position or speed (|v|, non-finite
/// for a non-finite velocity) or a speed above `bound`, in a step of `dt` at `clock`; None when
/// every particle is within the bound.
pub fn unstable_error(
    position: &[Vec3],
    speed: &[f32],
    id: &[u32],
    bound: f32,
    dt: f32,
    clock: Clock,
    (phases, h, params): (&PhaseTable, f32, &ClockParams),
) -> Option<SimulationError> {
    let bad_value = |i: usize| !position[i].is_finite() || !speed[i].is_finite();
    let offender = (0..position.len()).filter(|&i| bad_value(i) || speed[i] > bound).min_by_key(|&i| id[i])?;
    let (field, what) = if !position[offender].is_finite() {
        ("position", "a non-finite value".to_owned())
    } else if !speed[offender].is_finite() {
        ("velocity", "a non-finite value".to_owned())
    } else {
        ("velocity", format!("speed {:.3} m/s above the bound {bound:.3} m/s", speed[offender]))
    };
    Some(SimulationError::Unstable {
        step: clock.step,
        time: clock.time,
        particle_id: id[offender],
        field,
        what,
        cause: likely_causes(phases, h, params, dt),
    })
}

/// The bounds a step of `dt` breaks, most likely first: the explicit viscosity limit
/// Δt ≤ 0.125·h²/ν, the capillary step, the CFL bound; else the general advice.
pub fn likely_causes(phases: &PhaseTable, h: f32, clock: &ClockParams, dt: f32) -> String {
    let h = h as f64;
    let dt = dt as f64;
    let mut causes = Vec::new();
    if let Some(p) = phases.iter().max_by(|a, b| a.viscosity.total_cmp(&b.viscosity))
        && p.viscosity > 0.0
    {
        let limit = 0.125 * h * h / p.viscosity as f64;
        if dt > limit {
            causes.push(format!(
                "phase \"{}\"'s viscosity ν = {:e} m²/s needs Δt ≤ 0.125·h²/ν = {limit:.3e} s (Δt = {dt:.3e} s): lower it or \
                 raise simulation.substeps",
                p.name, p.viscosity
            ));
        }
    }
    if let Some(capillary) = clock.capillary_dt
        && dt > capillary
    {
        causes.push(format!(
            "the surface tension's capillary step √(ρ0Δx³/(2πγ)) is {capillary:.3e} s (Δt = {dt:.3e} s): lower the \
             [[interaction]] coefficients or raise simulation.substeps"
        ));
    }
    let cfl = clock.bounds.cfl_dt as f64;
    if dt > cfl {
        causes.push(format!("Δt = {dt:.3e} s exceeds the CFL bound {cfl:.3e} s: raise simulation.substeps"));
    }
    if causes.is_empty() {
        causes.push(format!(
            "Δt = {dt:.3e} s is within the viscosity, capillary and CFL bounds: raise simulation.substeps (or use \
             time_step = \"adaptive\"), check the [[interaction]] coefficients and for fluid placed inside a solid; \
             simulation.max_speed sets the speed bound"
        ));
    }
    causes.join("; ")
}
