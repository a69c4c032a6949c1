//! The shipped interaction scenes load and start cleanly: after the first steps every fluid
//! particle is still part of a body (a fluid layer placed on a wall, or a coefficient of the
//! wrong sign, blows particles off and shows here). The wetting scene's contact angles use the
//! curve of its boundary (each strip's measured angle: tests/paper_scenes.rs).

use sph_core::Simulation;
use sph_validate::analysis;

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

/// A smooth-wall scene's `contact_angle_deg` is converted with the smooth walls' own measured
/// curve (`measured` means the curve of the scene's boundary), without a fallback warning;
/// the same scene on particle walls uses the particle sweep's.
#[test]
fn contact_angles_on_smooth_walls_use_the_smooth_walls_curve() {
    use sph_core::calibration::contact_angle::{shipped, shipped_smooth};
    use sph_core::scene::load::{Override, SceneSource};
    let path = format!("{}/scenes/wetting.toml", env!("CARGO_MANIFEST_DIR"));
    for (boundary, curve) in [("smooth", shipped_smooth()), ("particles", shipped())] {
        let overrides: Vec<Override> =
            [format!("simulation.boundary={boundary}")].iter().map(|o| o.parse().unwrap()).collect();
        let (scene, warnings) = SceneSource::from_file(&path).unwrap().load(&overrides).unwrap();
        assert!(warnings.iter().all(|w| !w.to_string().contains("vacuum")), "{boundary}: {warnings:?}");
        let strip = scene.phases.iter().position(|p| p.name == "strip_100").expect("a 100° strip");
        let sim = Simulation::new(scene).unwrap();
        let table = sim.coefficients();
        let ratio = (table.get(0, strip) / table.get(0, 0)) as f64;
        let expected = curve.ratio(100f64.to_radians().cos());
        println!("{boundary} walls: 100° asks c_σβ/c_ββ = {ratio:.4} (the curve: {expected:.4})");
        assert!((ratio - expected).abs() < 1e-4, "{boundary}: {ratio} against {expected}");
    }
}
