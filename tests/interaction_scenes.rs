//! The shipped interaction scenes load and start cleanly: after the first steps every fluid
//! particle is still part of a body (a fluid layer placed on a wall, or a coefficient of the
//! wrong sign, blows particles off and shows here).

use sph_core::{Simulation, analysis};

#[test]
fn interaction_scenes_start_cleanly() {
    let scenes =
        [("cube_to_sphere", 20), ("wetting", 30), ("two_fluids", 30), ("popping_bubbles", 20), ("surface_layers", 20)];
    for (scene, steps) in scenes {
        let path = format!("{}/scenes/{scene}.toml", env!("CARGO_MANIFEST_DIR"));
        let mut sim = Simulation::from_file(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
        let dx = sim.scene().simulation.particle_spacing as f64;
        let bodies_at_start = analysis::component_sizes(&sim.fluid().position, 2.0 * dx).len();
        let mut fastest = 0.0f32;
        for _ in 0..steps {
            fastest = fastest.max(sim.step().unwrap_or_else(|e| panic!("{scene}: {e}")).max_speed);
        }
        let bodies = analysis::component_sizes(&sim.fluid().position, 2.0 * dx);
        println!(
            "{scene}: {} fluid particles in {bodies_at_start} bodies at the start, {} after {steps} steps (smallest {}), fastest {fastest:.3} m/s",
            sim.fluid().len(),
            bodies.len(),
            bodies.last().unwrap_or(&0)
        );
        // Bodies may merge (the two drops of two_fluids meet), never split off particles.
        assert!(bodies.len() <= bodies_at_start, "{scene}: particles were blown off");
    }
}
