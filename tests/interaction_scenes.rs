//! The shipped interaction scenes load and start cleanly: after the first steps every fluid
//! particle is still part of a body (a fluid layer placed on a wall, or a coefficient of the
//! wrong sign, blows particles off and shows here). The wetting scene's most adhesive drop
//! also runs at the scene's Δt with and without its wall friction, and on a smooth wall.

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

/// The wetting scene's most adhesive drop (its first strip and drop, 60°) at the scene's own
/// Δt of 0.05 ms. With the strips' wall friction it settles; on a frictionless plate the first
/// layer of water slides outward along the plate, faster and faster, until the drop sprays
/// (at t ≈ 0.06 s; this break is why the scene used to need Δt = 0.025 ms).
#[test]
fn the_most_adhesive_wetting_drop_needs_its_wall_friction() {
    use sph_core::scene::load::{Override, SceneSource};
    let path = format!("{}/scenes/wetting.toml", env!("CARGO_MANIFEST_DIR"));
    // The fastest fluid particle over 0.03–0.06 s, after the first spreading (None: the run
    // stopped with an error, which is a spray too).
    let fastest_late = |overrides: &[&str]| -> Option<f32> {
        let overrides: Vec<Override> = overrides.iter().map(|o| o.parse().unwrap()).collect();
        let (mut scene, _) = SceneSource::from_file(&path).unwrap().load(&overrides).unwrap();
        // phase[1] is the strip under the first drop, the most adhesive one.
        assert!(scene.phases[1].name == "strip_60" && scene.solids[0].phase == "strip_60");
        scene.fluids.truncate(1);
        scene.solids.truncate(1);
        let mut sim = Simulation::new(scene).unwrap();
        let mut fastest = 0.0f32;
        while sim.time() < 0.06 {
            let max_speed = sim.step().ok()?.max_speed;
            if sim.time() > 0.03 {
                fastest = fastest.max(max_speed);
            }
        }
        Some(fastest)
    };
    let with_friction = fastest_late(&[]);
    let without = fastest_late(&["phase[1].viscosity=0"]);
    let show = |v: Option<f32>| v.map_or("a stopped run".into(), |v| format!("{v:.3} m/s"));
    println!(
        "60° drop at Δt = 0.05 ms, fastest particle over 0.03–0.06 s: {} with wall friction, {} without",
        show(with_friction),
        show(without)
    );
    assert!(with_friction.is_some_and(|v| v < 0.3), "with friction: {with_friction:?}");
    assert!(without.is_none_or(|v| v > 0.6), "without friction: {without:?}");
}

/// The same drop on a smooth wall (`simulation.boundary = "smooth"`) at the scene's Δt: without
/// wall friction it settles instead of spraying, since a smooth wall has no lattice for the
/// first layer to slide in and no lateral wall force from Algorithm 1's predicted distance.
/// (At 0.1 ms it still sheds particles; 0.2 ms is above the capillary step of the scene's γ:
/// docs/validation.md, "Smooth walls".)
#[test]
fn the_most_adhesive_wetting_drop_holds_on_a_smooth_wall_without_friction() {
    use sph_core::scene::load::{Override, SceneSource};
    let path = format!("{}/scenes/wetting.toml", env!("CARGO_MANIFEST_DIR"));
    let overrides: Vec<Override> =
        ["simulation.boundary=smooth", "phase[1].viscosity=0"].iter().map(|o| o.parse().unwrap()).collect();
    let (mut scene, _) = SceneSource::from_file(&path).unwrap().load(&overrides).unwrap();
    assert!(scene.phases[1].name == "strip_60" && scene.solids[0].phase == "strip_60");
    scene.fluids.truncate(1);
    scene.solids.truncate(1);
    let mut sim = Simulation::new(scene).unwrap();
    let dx = sim.scene().simulation.particle_spacing as f64;
    let (mut fastest, mut steps) = (0.0f32, 0);
    while sim.time() < 0.1 {
        let max_speed = sim.step().unwrap_or_else(|e| panic!("smooth wall: {e}")).max_speed;
        steps += 1;
        if sim.time() > 0.03 {
            fastest = fastest.max(max_speed);
        }
    }
    let outside = analysis::outside_main_body(&sim.fluid().position, 2.0 * dx);
    println!(
        "60° drop on a smooth frictionless wall at Δt = {:.2} ms ({steps} steps to 0.1 s): fastest particle over 0.03–0.1 s {fastest:.3} m/s, {outside} particles outside the drop",
        1e3 * sim.last_step().dt
    );
    assert!(fastest < 0.3, "the drop did not settle: {fastest} m/s");
    assert_eq!(outside, 0, "particles left the drop");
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
        let sim = Simulation::new(scene).unwrap();
        // phase[3] is strip_100.
        let table = sim.coefficients();
        let ratio = (table.get(0, 3) / table.get(0, 0)) as f64;
        let expected = curve.ratio(100f64.to_radians().cos());
        println!("{boundary} walls: 100° asks c_σβ/c_ββ = {ratio:.4} (the curve: {expected:.4})");
        assert!((ratio - expected).abs() < 1e-4, "{boundary}: {ratio} against {expected}");
    }
}
