//! Keyframed solids on both boundaries: boundary particles moved with the solid, and smooth
//! walls read in the solid's rest pose with the wall's velocity in friction and in the
//! predicted distance (sph_core::wall::motion).

use sph_core::Simulation;
use sph_core::glam::Vec3;

fn simulation(text: &str) -> Simulation {
    let source = sph_core::scene::SceneSource::from_text("<moving>", sph_core::scene::load::SourceFormat::Toml, text);
    let scene = source.load(&[]).unwrap_or_else(|e| panic!("{e}")).0;
    Simulation::new(scene).unwrap_or_else(|e| panic!("{e}"))
}

/// A closed can of radius 5 cm, half full of water, turning about its axis at `omega` rad/s
/// from t = 0 (keyframes every 36°).
fn spinning_can(boundary: &str, omega: f32, duration: f32) -> String {
    let step = 36f32.to_radians() / omega;
    let keys: Vec<String> = (0..=(duration / step).ceil() as usize + 1)
        .map(|k| format!("{{ time = {}, angle_deg = {} }}", k as f32 * step, 36.0 * k as f32))
        .collect();
    format!(
        r#"
format = "sphrs-scene/1"
[simulation]
particle_spacing = 0.005
kernel = "cubic"
boundary = "{boundary}"
fps = 50
substeps = 20
duration = {duration}
[[phase]]
name = "water"
kind = "fluid"
viscosity = 1e-3
[[phase]]
name = "can"
kind = "solid"
viscosity = 1e-3
[[fluid]]
phase = "water"
shape = {{ type = "cylinder", base = [0.0, 0.0, 0.0], axis = [0.0, 0.05, 0.0], radius = 0.05 }}
[[solid]]
phase = "can"
shape = {{ type = "cylinder", base = [0.0, 0.0, 0.0], axis = [0.0, 0.1, 0.0], radius = 0.05 }}
inside = true
pivot = [0.0, 0.0, 0.0]
keyframes = [{}]
"#,
        keys.join(", ")
    )
}

/// The fluid's angular velocity about y (least squares: Σ (r × v)_y / Σ r²), and its free
/// surface's rise from the axis to the wall (the highest particle within 1.5 cm of the axis
/// against the highest within 1 cm of the wall).
fn spin_and_rise(sim: &Simulation) -> (f32, f32) {
    let f = sim.fluid();
    let (mut moment, mut inertia) = (0.0f64, 0.0f64);
    let (mut centre_top, mut rim_top) = (f32::MIN, f32::MIN);
    for (x, v) in f.position.iter().zip(&f.velocity) {
        let r = Vec3::new(x.x, 0.0, x.z);
        moment += r.cross(*v).y as f64;
        inertia += r.length_squared() as f64;
        if r.length() < 0.015 {
            centre_top = centre_top.max(x.y);
        } else if r.length() > 0.04 {
            rim_top = rim_top.max(x.y);
        }
    }
    ((moment / inertia) as f32, rim_top - centre_top)
}

#[test]
fn a_spinning_can_spins_its_water_up_to_its_own_rotation_on_either_boundary() {
    // Water spun up by the wall's friction turns with the can as a solid body; its surface
    // is then the paraboloid that rises ω²R²/(2g) from the axis to the wall (R = 5 cm).
    let omega = 4.0 * std::f32::consts::PI;
    let rise = omega * omega * 0.05 * 0.05 / (2.0 * 9.81);
    for boundary in ["particles", "smooth"] {
        let mut sim = simulation(&spinning_can(boundary, omega, 2.0));
        let (mut spin, mut height, mut frames) = (0.0, 0.0, 0);
        while sim.time() < 2.0 - 1e-6 {
            sim.advance_frame().unwrap_or_else(|e| panic!("{boundary}: {e}"));
            // The last half second, once spun up (the spin-up time R²/(j₁²ν) is 0.17 s).
            if sim.time() > 1.5 {
                let (s, h) = spin_and_rise(&sim);
                spin += s;
                height += h;
                frames += 1;
            }
        }
        let (spin, height) = (spin / frames as f32, height / frames as f32);
        println!(
            "{boundary}: {} particles; the water turns at {:.3} of the can's {omega:.2} rad/s; its surface rises {:.1} mm \
             from axis to wall (paraboloid: {:.1} mm)",
            sim.fluid().len(),
            spin / omega,
            height * 1e3,
            rise * 1e3
        );
        assert!((spin / omega - 1.0).abs() < 0.02, "{boundary}: the water turns at {:.3} of the can", spin / omega);
        assert!((height / rise - 1.0).abs() < 0.15, "{boundary}: rise {height} m against {rise} m");
    }
}

/// A tank half full of water that rises 5 cm in 0.5 s (0.1 m/s) while it turns 10° about y.
fn rising_tank(boundary: &str) -> String {
    format!(
        r#"
format = "sphrs-scene/1"
[simulation]
particle_spacing = 0.02
kernel = "cubic"
boundary = "{boundary}"
fps = 50
substeps = 20
duration = 1.0
[[phase]]
name = "water"
kind = "fluid"
viscosity = 1e-4
[[phase]]
name = "tank"
kind = "solid"
[[fluid]]
phase = "water"
shape = {{ type = "box", min = [-0.16, 0.0, -0.16], max = [0.16, 0.12, 0.16] }}
[[solid]]
phase = "tank"
shape = {{ type = "box", min = [-0.16, 0.0, -0.16], max = [0.16, 0.3, 0.16] }}
inside = true
pivot = [0.0, 0.0, 0.0]
keyframes = [{{ time = 0.0 }}, {{ time = 0.5, translation = [0.0, 0.05, 0.0], axis = [0.0, 1.0, 0.0], angle_deg = 10.0 }}]
"#
    )
}

#[test]
fn a_tank_carried_up_and_turned_keeps_its_water_on_either_boundary() {
    // Boundary particles move with the motion (velocity (x(t + Δt) − x(t))/Δt, the final pose
    // the last keyframe's); on either boundary nothing leaves the tank, the water goes up with
    // it, and smooth walls work the pressure solve about as hard as particles.
    let dt = 1.0 / 1000.0;
    let omega = Vec3::new(0.0, 10f32.to_radians() / 0.5, 0.0);
    let turn = sph_core::glam::Quat::from_rotation_y(10f32.to_radians());
    let lift = Vec3::new(0.0, 0.05, 0.0);
    let mut iterations = Vec::new();
    for boundary in ["particles", "smooth"] {
        let mut sim = simulation(&rising_tank(boundary));
        let rest: std::collections::HashMap<u32, Vec3> =
            sim.boundary().id.iter().copied().zip(sim.boundary().position.iter().copied()).collect();
        let (mut sum, mut worst_error, mut worst_velocity) = (0.0f64, 0.0f32, 0.0f32);
        for step in 0..1000 {
            let t = sim.time() as f32;
            let stats = sim.step().unwrap_or_else(|e| panic!("{boundary}: {e}"));
            sum += stats.iterations as f64;
            worst_error = worst_error.max(stats.max_density_error);
            // Inside the motion: v = 0.1 m/s up plus ω × r; after it, 0.
            let moving = t + dt <= 0.5 - 1e-6;
            if step == 0 || !(moving || t >= 0.5 + 1e-6) {
                continue;
            }
            let b = sim.boundary();
            for k in 0..b.len() {
                let expected = if moving { Vec3::new(0.0, 0.1, 0.0) + omega.cross(b.position[k]) } else { Vec3::ZERO };
                worst_velocity = worst_velocity.max((b.velocity[k] - expected).length() / 0.1);
            }
        }
        let b = sim.boundary();
        let worst_pose =
            (0..b.len()).map(|k| (b.position[k] - (turn * rest[&b.id[k]] + lift)).length()).fold(0.0f32, f32::max);
        // Every fluid particle, seen from the tank, is inside it.
        let outside = sim
            .fluid()
            .position
            .iter()
            .map(|x| turn.inverse() * (*x - lift))
            .filter(|p| p.x.abs() > 0.16 + 0.01 || p.z.abs() > 0.16 + 0.01 || p.y < -0.01 || p.y > 0.31)
            .count();
        let lowest = sim.fluid().position.iter().map(|x| x.y).fold(f32::MAX, f32::min);
        let mean = sum / 1000.0;
        println!(
            "{boundary}: {} boundary particles, their velocity within {worst_velocity:.2e} × 0.1 m/s of the motion's, \
             final pose within {worst_pose:.2e} m; {outside} of {} fluid particles outside the tank, the lowest at \
             y = {lowest:.4} m (floor at 0.05 m); {mean:.2} pressure iterations a step, largest density error {:.2} %",
            b.len(),
            sim.fluid().len(),
            worst_error * 100.0
        );
        assert!(worst_velocity < 0.02, "{boundary}: boundary velocities are not the motion's");
        assert!(worst_pose < 1e-5, "{boundary}: the tank is not at its last keyframe's pose");
        assert_eq!(outside, 0, "{boundary}: fluid left the moving tank");
        assert!(lowest > 0.05, "{boundary}: the fluid was not carried up with the tank");
        iterations.push(mean);
    }
    assert!(
        iterations[1] < 1.5 * iterations[0],
        "smooth walls need {:.2} iterations against {:.2}",
        iterations[1],
        iterations[0]
    );
}
