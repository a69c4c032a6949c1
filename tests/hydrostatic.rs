//! Hydrostatic tank (docs/validation.md, "Hydrostatic tank"): after settling the water is at
//! rest, its density error is within the solver threshold and its pressure grows with depth as
//! ρ0·g·d.

use sph_core::Simulation;
use sph_core::scene::Override;

fn set(s: &str) -> Override {
    s.parse().unwrap()
}

/// Least-squares slope, intercept and R² of y against x.
fn linear_fit(x: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx, sxy * sxy / (sxx * syy))
}

/// Runs the tank with one kernel pair and checks it. "At rest" means the largest particle speed
/// of every step in the last second stays below 1e-2·sqrt(g·depth). Also checks that the walls'
/// pressure force carries the water's weight within 1 % (docs/validation.md).
fn check_tank(kernel: &str) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/hydrostatic_tank.toml");
    let settle_s = 6.0;
    let overrides = [set(&format!("simulation.duration={settle_s}")), set(&format!("simulation.kernel={kernel}"))];
    let mut sim = Simulation::from_file(path, &overrides).unwrap();
    let frames = sim.frame_count();
    let (mut max_iterations_late, mut iterations_late, mut steps_late) = (0u32, 0u64, 0u64);
    let mut worst_mean_error_late = 0.0f32;
    let mut kinetic = Vec::new();
    let mut max_speed_late = 0.0f32;
    // Pressure per particle id, averaged over the last second: one step's PCISPH pressure is
    // noisy particle by particle, the time average is the hydrostatic field.
    let averaged_frames = 50;
    let mut mean_pressure = vec![0.0f64; sim.fluid().len()];
    let mut wall_force_y = 0.0f64;
    for frame in 0..frames {
        let stats = sim.advance_frame().unwrap();
        let f = sim.fluid();
        if frame >= frames - averaged_frames {
            wall_force_y += sim.last_step().wall_force[1] / averaged_frames as f64;
            for (id, p) in f.id.iter().zip(&f.pressure) {
                mean_pressure[*id as usize] += *p as f64 / averaged_frames as f64;
            }
        }
        let rms = (f.velocity.iter().map(|v| v.length_squared() as f64).sum::<f64>() / f.len() as f64).sqrt();
        kinetic.push((stats.time, rms, sim.last_step().max_speed));
        if frame >= frames - 50 {
            max_speed_late = max_speed_late.max(sim.last_step().max_speed);
            max_iterations_late = max_iterations_late.max(sim.last_step().iterations);
            iterations_late += (stats.avg_iterations * stats.steps as f64).round() as u64;
            steps_late += stats.steps as u64;
            worst_mean_error_late = worst_mean_error_late.max(stats.mean_density_error);
        }
    }
    for (t, rms, max) in kinetic.iter().step_by(25) {
        println!("t = {t:.2} s: rms speed {rms:.5} m/s, max speed {max:.5} m/s");
    }

    let scene = sim.scene().clone();
    let g = 9.81f64;
    let rho0 = scene.phases[0].rest_density as f64;
    let dx = scene.simulation.particle_spacing as f64;
    let h = sim.support_radius() as f64;
    let f = sim.fluid();
    let surface = f.position.iter().map(|p| p.y as f64).fold(f64::MIN, f64::max) + 0.5 * dx;
    let (width, depth_total) = (0.5f64, surface);
    let (mut depths, mut pressures) = (Vec::new(), Vec::new());
    for (p, id) in f.position.iter().zip(&f.id) {
        let pressure = mean_pressure[*id as usize];
        let (x, y, z) = (p.x as f64, p.y as f64, p.z as f64);
        let d = surface - y;
        let inner = |c: f64| c > 2.0 * h && c < width - 2.0 * h;
        if inner(x) && inner(z) && d > 2.0 * h && d < depth_total - 2.0 * h {
            depths.push(d);
            pressures.push(pressure);
        }
    }
    let (slope, intercept, r2) = linear_fit(&depths, &pressures);
    let ratio = slope / (rho0 * g);
    let residual = (pressures.iter().zip(&depths).map(|(p, d)| (p - slope * d - intercept).powi(2)).sum::<f64>()
        / pressures.len() as f64)
        .sqrt();
    let rest_bound = 1e-2 * (g * depth_total).sqrt();
    let max_speed = max_speed_late as f64;
    let avg_iterations = iterations_late as f64 / steps_late as f64;
    let weight = f.len() as f64 * sim.phases().get(0).mass as f64 * g;
    let support = wall_force_y / weight;
    println!(
        "hydrostatic tank ({kernel} kernels) after {settle_s} s, {} fluid particles, {} in the fit:\n  dp/dd = {slope:.1} Pa/m = {ratio:.4}·ρ0·g (R² = {r2:.4}, intercept {intercept:.1} Pa, residual {:.3}·ρ0·g·Δx)\n  mean density error (worst of the last second) {:.4} % (threshold {:.2} %)\n  iterations/step over the last second: mean {avg_iterations:.2}, max {max_iterations_late}\n  largest speed over the last second {max_speed:.5} m/s (bound 1e-2·sqrt(g·depth) = {rest_bound:.5} m/s)\n  upward pressure force of the walls (mean over the last second) = {support:.4} × the water's weight",
        f.len(),
        depths.len(),
        residual / (rho0 * g * dx),
        worst_mean_error_late * 100.0,
        scene.simulation.solver.max_density_error * 100.0,
    );
    assert!(depths.len() > 200);
    assert!((ratio - 1.0).abs() < 0.03, "pressure slope {ratio:.4}·ρ0·g");
    assert!(worst_mean_error_late <= scene.simulation.solver.max_density_error);
    assert!(max_iterations_late <= 10, "iterations per step not bounded: {max_iterations_late}");
    assert!(max_speed < rest_bound, "tank not at rest: max speed {max_speed} m/s");
    assert!((support - 1.0).abs() < 0.01, "the walls carry {support:.4} of the water's weight");
}

#[test]
fn hydrostatic_tank_with_cubic_spline_kernels() {
    check_tank("cubic");
}

#[test]
fn hydrostatic_tank_with_poly6_spiky_kernels() {
    check_tank("poly6_spiky");
}

/// Long settling (16 s): prints the largest speed of each second and the rms speed for both
/// kernel pairs, and checks that over the last 5 s every second's largest speed stays below
/// the rest bound and the rms speed below a tenth of it. Run on demand:
/// `cargo test --release --test hydrostatic -- --ignored --nocapture` (about 2 minutes).
#[test]
#[ignore]
fn hydrostatic_tank_long_settling_history() {
    for kernel in ["cubic", "poly6_spiky"] {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/hydrostatic_tank.toml");
        let overrides = [set("simulation.duration=16"), set(&format!("simulation.kernel={kernel}"))];
        let mut sim = Simulation::from_file(path, &overrides).unwrap();
        let frames_per_second = sim.scene().simulation.fps as u64;
        let (mut window_max, mut late_rms, mut late_max) = (0.0f32, 0.0f64, 0.0f32);
        let mut history = Vec::new();
        for frame in 1..=sim.frame_count() {
            sim.advance_frame().unwrap();
            window_max = window_max.max(sim.last_step().max_speed);
            let f = sim.fluid();
            let rms = (f.velocity.iter().map(|v| v.length_squared() as f64).sum::<f64>() / f.len() as f64).sqrt();
            if frame > sim.frame_count() - 5 * frames_per_second {
                late_rms = late_rms.max(rms);
                late_max = late_max.max(sim.last_step().max_speed);
            }
            if frame % frames_per_second == 0 {
                history.push(format!("{:.4}", window_max));
                window_max = 0.0;
            }
        }
        let depth = sim.fluid().position.iter().map(|p| p.y as f64).fold(f64::MIN, f64::max);
        let bound = 1e-2 * (9.81 * depth).sqrt();
        println!(
            "{kernel}: largest speed per second (m/s) [{}]; rest bound {bound:.4}; largest rms over the last 5 s {late_rms:.5}",
            history.join(", ")
        );
        assert!((late_max as f64) < bound, "{kernel}: largest speed {late_max} m/s over the last 5 s");
        assert!(late_rms < 0.1 * bound, "{kernel}: rms speed {late_rms} m/s");
    }
}
