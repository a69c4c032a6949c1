//! Solver behaviour beyond the tank and the dam break: the number-density form at a
//! two-density interface, the error a blow-up stops with, and the adaptive time step.

use sph_core::scene::{Override, SceneSource, load::SourceFormat};
use sph_core::{Simulation, SimulationError};

fn set(s: &str) -> Override {
    s.parse().unwrap()
}

const TWO_FLUIDS: &str = r#"format = "sphrs-scene/1"
[simulation]
particle_spacing = 0.05
gravity = [0.0, 0.0, 0.0]
[[phase]]
name = "heavy"
kind = "fluid"
rest_density = 1000.0
[[phase]]
name = "light"
kind = "fluid"
rest_density = 500.0
[[fluid]]
phase = "heavy"
shape = { type = "box", min = [0.0, 0.0, 0.0], max = [0.5, 0.5, 0.5] }
[[fluid]]
phase = "light"
shape = { type = "box", min = [0.5, 0.0, 0.0], max = [1.0, 0.5, 0.5] }
"#;

#[test]
fn number_density_form_reads_each_rest_density_at_a_two_density_interface() {
    let (scene, _) = SceneSource::from_text("two.toml", SourceFormat::Toml, TWO_FLUIDS).load(&[]).unwrap();
    let mut sim = Simulation::new(scene).unwrap();
    sim.step().unwrap();
    let h = sim.support_radius();
    let f = sim.fluid();
    let mut worst = 0.0f32;
    let mut count = 0;
    for i in 0..f.len() {
        let x = f.position[i];
        let interior = |c: f32| c > h && c < 0.5 - h;
        // Particles within h of the interface x = 0.5, away from the free surfaces.
        if (x.x - 0.5).abs() < h && interior(x.y) && interior(x.z) {
            let rho0 = sim.phases().get(f.phase[i] as usize).rest_density;
            worst = worst.max((f.density[i] / rho0 - 1.0).abs());
            count += 1;
        }
    }
    println!("{count} particles within h of a 1000/500 kg/m³ interface: worst |ρ/ρ0 − 1| = {worst:.2e}");
    assert!(count > 100);
    // The mass-density form would read about (1000 + 500)/2 across the interface (±25 %).
    assert!(worst < 1e-3);
}

#[test]
fn a_blow_up_stops_with_an_error_naming_step_particle_field_and_cause() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/dam_break.toml");
    let mut sim =
        Simulation::from_file(path, &[set("simulation.particle_spacing=0.12"), set("simulation.max_speed=0.5")])
            .unwrap();
    let err = loop {
        match sim.step() {
            Ok(_) => assert!(sim.steps() < 1000, "the column should exceed 0.5 m/s within a second"),
            Err(e) => break e,
        }
    };
    let message = err.to_string();
    println!("{message}");
    let SimulationError::Unstable { step, particle_id, field, .. } = &err else { panic!("{err:?}") };
    assert_eq!(*field, "velocity");
    assert!(*particle_id < sim.fluid().len() as u32);
    assert!(message.contains(&format!("step {step}")) && message.contains("above the bound 0.500 m/s"));
    assert!(message.contains("likely cause") && message.contains("substeps"));
}

#[test]
fn adaptive_steps_land_on_frame_times_within_the_cfl_bound() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/dam_break.toml");
    let overrides = [
        set("simulation.particle_spacing=0.12"),
        set("simulation.time_step=adaptive"),
        set("simulation.substeps=4"),
        set("simulation.duration=0.6"),
    ];
    let mut sim = Simulation::from_file(path, &overrides).unwrap();
    let (fps, cfl, dx) = (50.0f64, 0.4f32, 0.12f32);
    let mut previous_speed = sim.info().speed_estimate;
    let mut total_steps = 0;
    for frame in 1..=sim.frame_count() {
        let stats = sim.advance_frame().unwrap();
        assert!((stats.time - frame as f64 / fps).abs() < 1e-12, "frame {frame} at t = {}", stats.time);
        assert!(stats.steps >= 4);
        // The CFL bound (≥ 12 ms here) is far above frame/substeps = 5 ms: exactly 4 steps.
        assert_eq!(stats.steps, 4, "frame {frame}");
        total_steps += stats.steps;
        let last = sim.last_step();
        assert!(last.dt <= (1.0 / (fps * 4.0)) as f32 * 1.000_01);
        assert!(last.dt <= cfl * dx / previous_speed.max(1e-6) * 1.000_01 || frame == 1);
        previous_speed = last.max_speed;
    }
    println!("adaptive: {} frames in {total_steps} steps, last Δt {:.3e} s", sim.frame_count(), sim.last_step().dt);
}

#[test]
fn adaptive_steps_go_on_past_frame_times_when_stepped_one_at_a_time() {
    // A bench or Python's `step` never calls advance_frame: the steps still land on each frame
    // time and go on past it at the step the bounds allow (they once stalled at 1e-9 s there).
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/dam_break.toml");
    let overrides =
        [set("simulation.particle_spacing=0.12"), set("simulation.time_step=adaptive"), set("simulation.substeps=4")];
    let mut sim = Simulation::from_file(path, &overrides).unwrap();
    let (frame_dt, mut landed) = (1.0 / 50.0, 0);
    for _ in 0..40 {
        let dt = sim.step().unwrap().dt as f64;
        assert!(dt > 0.2 * frame_dt / 4.0, "Δt = {dt:.3e} s at t = {}", sim.time());
        let frames = sim.time() / frame_dt;
        if (frames - frames.round()).abs() < 1e-6 {
            landed += 1;
        }
    }
    println!("40 single steps: t = {:.4} s, {landed} of them on a frame time", sim.time());
    assert!((sim.time() - 40.0 * frame_dt / 4.0).abs() < 1e-9, "t = {}", sim.time());
    assert_eq!(landed, 10);
}
