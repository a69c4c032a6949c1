//! The stability check's verdict, the same on every backend: a backend finds the step's largest
//! speed (a non-finite position or velocity counting as infinite) and, when it is above the
//! bound, hands its particles here for the error that names the first offender.

use super::Clock;
use crate::error::SimulationError;
use crate::model::ClockParams;
use glam::Vec3;

/// The error for the lowest-id particle with a non-finite position or velocity or a speed above
/// `bound`, in a step of `dt` at `clock`; None when every particle is within the bound.
pub fn unstable_error(
    position: &[Vec3],
    velocity: &[Vec3],
    id: &[u32],
    bound: f32,
    dt: f32,
    clock: Clock,
    params: &ClockParams,
) -> Option<SimulationError> {
    let bad_value = |i: usize| !position[i].is_finite() || !velocity[i].is_finite();
    let offender =
        (0..position.len()).filter(|&i| bad_value(i) || velocity[i].length() > bound).min_by_key(|&i| id[i])?;
    let (field, what) = if !position[offender].is_finite() {
        ("position", "a non-finite value".to_owned())
    } else if !velocity[offender].is_finite() {
        ("velocity", "a non-finite value".to_owned())
    } else {
        ("velocity", format!("speed {:.3} m/s above the bound {bound:.3} m/s", velocity[offender].length()))
    };
    Some(SimulationError::Unstable {
        step: clock.step,
        time: clock.time,
        particle_id: id[offender],
        field,
        what,
        cause: instability_cause(dt, params),
    })
}

/// The likely cause of a blow-up at a step of `dt`.
fn instability_cause(dt: f32, clock: &ClockParams) -> String {
    let capillary = clock.capillary_dt.map_or(String::new(), |t| format!(", capillary step √(ρ0Δx³/(2πγ)) {t:.3e} s"));
    format!(
        "the time step is too large for the forces (Δt = {dt:.3e} s, CFL bound {:.3e} s{capillary}): raise \
         simulation.substeps, use time_step = \"adaptive\", or check for fluid placed inside a solid; \
         simulation.max_speed sets the bound",
        clock.bounds.cfl_dt
    )
}
