//! The dam break's surge front (docs/validation.md, "Dam break"): scenes/dam_break.toml at a
//! given spacing, the front's position (the largest x of the fluid) at every frame, the figure
//! two backends or two resolutions are compared by.

use crate::Options;
use crate::setup::start;

/// (time in s, front position in m) at every frame of the first `duration` seconds of the dam
/// break at `spacing` with `extra` overrides, on the options' backend; also the fluid particle
/// count.
pub fn dam_break_front(options: Options, spacing: f32, duration: f32, extra: &[&str]) -> (usize, Vec<(f64, f64)>) {
    let overrides = [format!("simulation.particle_spacing={spacing}"), format!("simulation.duration={duration}")];
    let overrides: Vec<&str> = overrides.iter().map(String::as_str).chain(extra.iter().copied()).collect();
    let scene = crate::load_scene(&crate::shipped_scene("dam_break"), &overrides);
    let mut sim = start(scene, options.backend);
    let front = |sim: &sph_core::Simulation| sim.fluid().position.iter().map(|p| p.x as f64).fold(f64::MIN, f64::max);
    let mut history = vec![(0.0, front(&sim))];
    for _ in 0..sim.frame_count() {
        let stats = sim.advance_frame().unwrap_or_else(|e| panic!("{e}"));
        history.push((stats.time, front(&sim)));
    }
    (sim.fluid().len(), history)
}
