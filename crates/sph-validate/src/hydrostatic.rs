//! The hydrostatic tank (docs/validation.md, "Hydrostatic tank"): scenes/hydrostatic_tank.toml
//! settled, then its time-averaged pressure fitted against depth (slope against ρ0·g), the
//! walls' upward force against the water's weight, the density error, iterations and the
//! largest speed of the last second.

use crate::Options;
use crate::analysis::linear_fit;
use crate::setup::start;

/// What a settled tank measures.
#[derive(Clone, Debug)]
pub struct TankFigures {
    pub fluid: usize,
    /// Particles in the pressure fit (2h away from walls, floor and surface).
    pub fitted: usize,
    /// dp/dd over ρ0·g.
    pub slope_ratio: f64,
    pub r2: f64,
    /// Worst per-frame mean density error over the last second.
    pub worst_mean_error: f32,
    pub max_density_error_threshold: f32,
    pub max_iterations: u32,
    pub mean_iterations: f64,
    /// Largest speed of any step over the last second (m/s), and the rest bound 1e-2·√(g·depth).
    pub max_speed: f64,
    pub rest_bound: f64,
    /// The walls' mean upward pressure force over the water's weight.
    pub support: f64,
}

/// Settles the tank for `settle_s` seconds with `kernel` (and `spacing`, if given) on the
/// options' backend and measures it over the last second.
pub fn hydrostatic_tank(options: Options, kernel: &str, settle_s: f32, spacing: Option<f32>) -> TankFigures {
    hydrostatic_tank_with(options, kernel, settle_s, spacing, &[])
}

/// [`hydrostatic_tank`] with further `--set` overrides (`simulation.boundary=smooth`).
pub fn hydrostatic_tank_with(
    options: Options,
    kernel: &str,
    settle_s: f32,
    spacing: Option<f32>,
    extra: &[&str],
) -> TankFigures {
    let mut overrides = vec![format!("simulation.duration={settle_s}"), format!("simulation.kernel={kernel}")];
    if let Some(dx) = spacing {
        overrides.push(format!("simulation.particle_spacing={dx}"));
    }
    let mut overrides: Vec<&str> = overrides.iter().map(String::as_str).collect();
    overrides.extend_from_slice(extra);
    let scene = crate::load_scene(&crate::shipped_scene("hydrostatic_tank"), &overrides);
    let mut sim = start(scene, options.backend);
    let frames = sim.frame_count();
    let last_second = sim.scene().simulation.fps as u64;
    let (mut max_iterations, mut iterations, mut steps) = (0u32, 0u64, 0u64);
    let (mut worst_mean_error, mut max_speed, mut wall_force_y) = (0.0f32, 0.0f32, 0.0f64);
    // Pressure per particle id averaged over the last second: one step's PCISPH pressure is
    // noisy particle by particle, the time average is the hydrostatic field.
    let mut mean_pressure = vec![0.0f64; sim.fluid().len()];
    for frame in 0..frames {
        let stats = sim.advance_frame().unwrap_or_else(|e| panic!("{e}"));
        if frame < frames - last_second {
            continue;
        }
        wall_force_y += sim.last_step().wall_force[1] / last_second as f64;
        let f = sim.fluid();
        for (rank, p) in f.pressure.iter().enumerate() {
            mean_pressure[rank] += *p as f64 / last_second as f64;
        }
        max_speed = max_speed.max(sim.last_step().max_speed);
        max_iterations = max_iterations.max(sim.last_step().iterations);
        iterations += (stats.avg_iterations * stats.steps as f64).round() as u64;
        steps += stats.steps as u64;
        worst_mean_error = worst_mean_error.max(stats.mean_density_error);
    }
    let g = 9.81f64;
    let rho0 = sim.scene().phases[0].rest_density as f64;
    let dx = sim.scene().simulation.particle_spacing as f64;
    let h = sim.support_radius() as f64;
    let f = sim.fluid();
    let surface = f.position.iter().map(|p| p.y as f64).fold(f64::MIN, f64::max) + 0.5 * dx;
    let width = 0.5f64;
    let inner = |c: f64| c > 2.0 * h && c < width - 2.0 * h;
    let (mut depths, mut pressures) = (Vec::new(), Vec::new());
    for (p, pressure) in f.position.iter().zip(&mean_pressure) {
        let d = surface - p.y as f64;
        if inner(p.x as f64) && inner(p.z as f64) && d > 2.0 * h && d < surface - 2.0 * h {
            depths.push(d);
            pressures.push(*pressure);
        }
    }
    let fit = linear_fit(&depths, &pressures);
    let weight = f.len() as f64 * sim.phases().get(0).mass as f64 * g;
    TankFigures {
        fluid: f.len(),
        fitted: depths.len(),
        slope_ratio: fit.slope / (rho0 * g),
        r2: fit.r2,
        worst_mean_error,
        max_density_error_threshold: sim.scene().simulation.solver.max_density_error,
        max_iterations,
        mean_iterations: iterations as f64 / steps.max(1) as f64,
        max_speed: max_speed as f64,
        rest_bound: 1e-2 * (g * surface).sqrt(),
        support: wall_force_y / weight,
    }
}

impl std::fmt::Display for TankFigures {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} fluid particles, {} in the fit: dp/dd = {:.4}·ρ0·g (R² = {:.4}); mean density error (worst of the \
             last second) {:.4} % (threshold {:.2} %); iterations/step {:.2} (max {}); largest speed {:.5} m/s \
             (rest bound {:.5}); walls carry {:.4} of the weight",
            self.fluid,
            self.fitted,
            self.slope_ratio,
            self.r2,
            self.worst_mean_error * 100.0,
            self.max_density_error_threshold * 100.0,
            self.mean_iterations,
            self.max_iterations,
            self.max_speed,
            self.rest_bound,
            self.support
        )
    }
}
