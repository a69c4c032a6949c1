//! Hydrostatic tank (docs/validation.md, "Hydrostatic tank"): after settling the water is at
//! rest, its density error is within the solver threshold and its pressure grows with depth as
//! ρ0·g·d.

use sph_core::Simulation;
use sph_core::scene::Override;
use sph_validate::Options;
use sph_validate::hydrostatic::hydrostatic_tank_with;

fn set(s: &str) -> Override {
    s.parse().unwrap()
}

/// Runs the tank with one kernel pair (sph_validate::hydrostatic) and checks it. "At rest"
/// means the largest particle speed of every step in the last second stays below
/// 1e-2·sqrt(g·depth). Also checks that the walls' pressure force carries the water's weight
/// within 1 % (docs/validation.md).
fn check_tank(kernel: &str) {
    check_tank_with(kernel, &[]);
}

fn check_tank_with(kernel: &str, overrides: &[&str]) {
    let t = hydrostatic_tank_with(Options::default(), kernel, 6.0, None, overrides);
    println!("hydrostatic tank ({kernel} kernels, {overrides:?}) after 6 s: {t}");
    assert!(t.fitted > 200);
    assert!((t.slope_ratio - 1.0).abs() < 0.03, "pressure slope {:.4}·ρ0·g", t.slope_ratio);
    assert!(t.worst_mean_error <= t.max_density_error_threshold);
    assert!(t.max_iterations <= 10, "iterations per step not bounded: {}", t.max_iterations);
    assert!(t.max_speed < t.rest_bound, "tank not at rest: max speed {} m/s", t.max_speed);
    assert!((t.support - 1.0).abs() < 0.01, "the walls carry {:.4} of the water's weight", t.support);
}

#[test]
fn hydrostatic_tank_with_cubic_spline_kernels() {
    check_tank("cubic");
}

#[test]
fn hydrostatic_tank_with_poly6_spiky_kernels() {
    check_tank("poly6_spiky");
}

#[test]
fn hydrostatic_tank_with_smooth_walls() {
    check_tank_with("cubic", &["simulation.boundary=smooth"]);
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
