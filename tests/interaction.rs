//! Pairwise interaction forces (docs/design.md#the-force-convention, docs/validation.md):
//! momentum conservation with every pair force on, the sign convention (a cube contracts), and
//! the coefficient table a scene resolves to.

use sph_core::Simulation;
use sph_core::calibration::surface_tension;
use sph_core::glam::{DVec3, Vec3};
use sph_core::scene::{InteractionModel, SceneSource, load::SourceFormat};

/// Mass of fluid particle k.
fn mass(sim: &Simulation, k: usize) -> f64 {
    sim.phases().get(sim.fluid().phase[k] as usize).mass as f64
}

fn load(text: &str) -> Simulation {
    let (scene, _) = SceneSource::from_text("test.toml", SourceFormat::Toml, text).load(&[]).unwrap();
    Simulation::new(scene).unwrap()
}

/// Two immiscible fluids of different density side by side, zero gravity, no solids.
const TWO_PHASES: &str = r#"format = "sphrs-scene/1"
[simulation]
particle_spacing = 0.01
gravity = [0.0, 0.0, 0.0]
fps = 50
substeps = 10
[[phase]]
name = "a"
kind = "fluid"
rest_density = 1000.0
viscosity = 0.0005
[[phase]]
name = "b"
kind = "fluid"
rest_density = 700.0
viscosity = 0.001
[[interaction]]
phases = ["a", "a"]
c = -1400.0
[[interaction]]
phases = ["b", "b"]
c = -1000.0
[[interaction]]
phases = ["a", "b"]
c = 300.0
[[fluid]]
phase = "a"
shape = { type = "box", min = [0.0, 0.0, 0.0], max = [0.08, 0.08, 0.08] }
[[fluid]]
phase = "b"
shape = { type = "box", min = [0.08, 0.0, 0.0], max = [0.16, 0.08, 0.08] }
"#;

#[test]
fn momentum_is_conserved_with_every_pair_force_on() {
    momentum_is_conserved(TWO_PHASES, "cosine", 10_000);
}

/// The same for `akinci2013`, whose curvature term pairs particles of masses 1000 and 700
/// (×Δx³) across the interface: with Akinci's m_i per particle the pair's two forces differ
/// and the momentum drifted by 1.4e-2 of Σm|v| in 2000 steps; with the pair's harmonic-mean
/// mass it stays at 1.2e-7.
#[test]
fn the_akinci2013_curvature_term_conserves_momentum_between_two_phases() {
    let text = TWO_PHASES.replace("[simulation]\n", "[simulation]\ninteraction_model = \"akinci2013\"\n");
    momentum_is_conserved(&text, "akinci2013", 2_000);
}

/// Random velocities, `steps` steps: the pair and pressure forces sum to zero each step
/// (|ΣF|/Σ|F| < 1e-5) and the momentum drifts by less than 1e-4 of Σm|v| (every force).
fn momentum_is_conserved(text: &str, model: &str, steps: usize) {
    let mut sim = load(text);
    assert_eq!(sim.scene().simulation.interaction_model.name(), model);
    let n = sim.fluid().len();
    let mut state = 12345u64;
    let mut unit = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 40) as f32 / (1u64 << 24) as f32) - 0.5
    };
    let velocities: Vec<Vec3> = (0..n).map(|_| 0.1 * Vec3::new(unit(), unit(), unit())).collect();
    sim.set_velocities(&velocities).unwrap();
    let momentum = |sim: &Simulation| -> DVec3 {
        (0..sim.fluid().len()).map(|k| sim.fluid().velocity[k].as_dvec3() * mass(sim, k)).sum()
    };
    let p0 = momentum(&sim);
    let scale: f64 = (0..n).map(|k| sim.fluid().velocity[k].as_dvec3().length() * mass(&sim, k)).sum();
    let (mut worst_interaction, mut worst_pressure, mut worst_drift) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..steps {
        sim.step().unwrap();
        let imbalance = |accel: &[Vec3]| {
            let (mut sum, mut total) = (DVec3::ZERO, 0.0f64);
            for (k, a) in accel.iter().enumerate() {
                let f = a.as_dvec3() * mass(&sim, k);
                sum += f;
                total += f.length();
            }
            sum.length() / total.max(f64::MIN_POSITIVE)
        };
        worst_interaction = worst_interaction.max(imbalance(sim.interaction_acceleration()));
        worst_pressure = worst_pressure.max(imbalance(sim.pressure_acceleration()));
        worst_drift = worst_drift.max((momentum(&sim) - p0).length() / scale);
    }
    println!(
        "momentum ({model}), {n} particles of two phases, {steps} steps: worst |ΣF|/Σ|F| interaction {worst_interaction:.2e}, \
         pressure {worst_pressure:.2e}; worst momentum drift {worst_drift:.2e} of Σm|v|"
    );
    assert!(worst_interaction < 1e-5 && worst_pressure < 1e-5);
    assert!(worst_drift < 1e-4);
}

/// A spinning drop with neither viscosity nor XSPH: every force left is central at x(t), so
/// the angular momentum about the centre of mass is conserved (Algorithm 1 evaluates the pair
/// force at the predicted positions; its direction must still be the pair's at x(t)).
#[test]
fn a_spinning_drop_keeps_its_angular_momentum() {
    let text = r#"format = "sphrs-scene/1"
[simulation]
particle_spacing = 0.01
gravity = [0.0, 0.0, 0.0]
fps = 50
substeps = 10
xsph = 0.0
[[phase]]
name = "water"
kind = "fluid"
rest_density = 1000.0
viscosity = 0.0
[[interaction]]
phases = ["water", "water"]
surface_tension = 0.5
[[fluid]]
phase = "water"
shape = { type = "sphere", centre = [0.0, 0.0, 0.0], radius = 0.06 }
"#;
    let mut sim = load(text);
    let n = sim.fluid().len();
    let spin = Vec3::new(0.3, 1.0, 0.2) * 2.0;
    let velocities: Vec<Vec3> = sim.fluid().position.iter().map(|&x| spin.cross(x)).collect();
    sim.set_velocities(&velocities).unwrap();
    let angular_momentum = |sim: &Simulation| -> DVec3 {
        let f = sim.fluid();
        let total: f64 = (0..n).map(|k| mass(sim, k)).sum();
        let centre: DVec3 = (0..n).map(|k| f.position[k].as_dvec3() * mass(sim, k)).sum::<DVec3>() / total;
        (0..n).map(|k| (f.position[k].as_dvec3() - centre).cross(f.velocity[k].as_dvec3()) * mass(sim, k)).sum()
    };
    let l0 = angular_momentum(&sim);
    let steps = 500;
    let mut worst = 0.0f64;
    for _ in 0..steps {
        sim.step().unwrap();
        worst = worst.max((angular_momentum(&sim) - l0).length() / l0.length());
    }
    println!("spinning drop, {n} particles, ν = 0, {steps} steps (1 s): worst |ΔL|/|L| {worst:.2e}");
    assert!(worst < 1e-4, "|ΔL|/|L| = {worst:.2e}");
}

#[test]
fn negative_coefficients_pull_a_cube_together() {
    let text = TWO_PHASES.replace("c = 300.0", "c = -1200.0");
    let mut sim = load(&text);
    let extent = |sim: &Simulation| {
        let c: DVec3 = sim.fluid().position.iter().map(|p| p.as_dvec3()).sum::<DVec3>() / sim.fluid().len() as f64;
        sim.fluid().position.iter().map(|p| (p.as_dvec3() - c).length()).fold(0.0, f64::max)
    };
    let before = extent(&sim);
    for _ in 0..100 {
        sim.step().unwrap();
    }
    let after = extent(&sim);
    println!("largest distance from the centre: {before:.4} m at rest, {after:.4} m after 0.2 s of cohesion");
    assert!(after < before);
}

#[test]
fn coefficient_table_is_symmetric_and_resolves_surface_tension_and_contact_angles() {
    let text = r#"format = "sphrs-scene/1"
[simulation]
particle_spacing = 0.01
gravity = [0.0, 0.0, 0.0]
[[phase]]
name = "water"
kind = "fluid"
[[phase]]
name = "oil"
kind = "fluid"
rest_density = 800.0
[[phase]]
name = "plate"
kind = "solid"
[[interaction]]
phases = ["water", "water"]
surface_tension = 0.0728
[[interaction]]
phases = ["plate", "water"]
contact_angle_deg = 90.0
[[fluid]]
phase = "water"
shape = { type = "box", min = [0.0, 0.0, 0.0], max = [0.05, 0.05, 0.05] }
[[fluid]]
phase = "oil"
shape = { type = "box", min = [0.1, 0.0, 0.0], max = [0.15, 0.05, 0.05] }
[[solid]]
phase = "plate"
shape = { type = "plane", point = [0.0, -0.05, 0.0], normal = [0.0, 1.0, 0.0], size = [0.3, 0.3] }
"#;
    let (scene, warnings) = SceneSource::from_text("t.toml", SourceFormat::Toml, text).load(&[]).unwrap();
    let warning = warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>().join("; ");
    println!("warnings: {warning}");
    assert!(warning.contains("oil–oil") && warning.contains("water–oil") && warning.contains("oil–plate"));
    let sim = Simulation::new(scene).unwrap();
    let table = sim.coefficients();
    for a in 0..3 {
        for b in 0..3 {
            assert_eq!(table.get(a, b), table.get(b, a));
        }
    }
    let (water, plate) = (table.get(0, 0) as f64, table.get(0, 2) as f64);
    // γ = 0.0728 N/m at R = 1.4·2Δx = 0.028 m: c = −99.87 by the continuum estimate
    // (docs/design.md#calibration), divided by the measured discrete ratio of the cosine model.
    println!("c_water,water = {water:.3} (γ = 0.0728 N/m), c_water,plate = {plate:.3} (θ = 90°, vacuum relation)");
    let expected = -99.865 / surface_tension::COSINE_DISCRETE_RATIO;
    assert!((water / expected - 1.0).abs() < 1e-3, "{water} against {expected}");
    // The scene keeps the default Poly6/Spiky kernel, not the measured calibration's cubic
    // spline, so its contact angle falls back to the vacuum relation, with a warning:
    // cos 90° = 0 = 2c̄_σβ/c̄_ββ − 1.
    assert!(
        warning.contains("converted with the vacuum relation instead") && warning.contains("kernel = \"poly6_spiky\"")
    );
    assert!((plate / water - 0.5).abs() < 1e-6);
    assert_eq!(table.get(1, 1), 0.0);
    // With the calibration's kernel the measured curve converts it.
    let cubic = text.replace("gravity = [0.0, 0.0, 0.0]", "gravity = [0.0, 0.0, 0.0]\nkernel = \"cubic\"");
    let (scene, warnings) = SceneSource::from_text("t.toml", SourceFormat::Toml, &cubic).load(&[]).unwrap();
    assert!(warnings.iter().all(|w| !w.to_string().contains("vacuum relation instead")));
    let table = Simulation::new(scene).unwrap().coefficients().clone();
    let ratio = sph_core::calibration::contact_angle::shipped().ratio(0.0);
    println!("measured relation: θ = 90° at c_σβ/c_ββ = {ratio:.4} (vacuum 0.5)");
    assert!((table.get(0, 2) / table.get(0, 0) - ratio as f32).abs() < 1e-6 && ratio > 0.55);
    // An angle outside the range asked angles were measured to come out in is warned about,
    // and so is a strongly wetting angle on a frictionless solid, but not on one with friction.
    let warnings_for = |text: &str| {
        let (_, warnings) = SceneSource::from_text("t.toml", SourceFormat::Toml, text).load(&[]).unwrap();
        warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>().join("; ")
    };
    let low = cubic.replace("contact_angle_deg = 90.0", "contact_angle_deg = 30.0");
    let warning = warnings_for(&low);
    println!("warnings: {warning}");
    assert!(warning.contains("interaction[1] (plate–water): contact_angle_deg = 30 is outside 40°–140°"), "{warning}");
    assert!(
        warning.contains("contact_angle_deg = 30 below 60° was measured on a solid with wall friction"),
        "{warning}"
    );
    let wetting = cubic.replace("contact_angle_deg = 90.0", "contact_angle_deg = 45.0");
    let warning = warnings_for(&wetting);
    assert!(!warning.contains("outside 40°") && warning.contains("below 60°"), "{warning}");
    let with_friction = wetting.replace("kind = \"solid\"", "kind = \"solid\"\nviscosity = 1e-3");
    assert!(!warnings_for(&with_friction).contains("below 60°"));
    // surface_tension is warned about off the set-up its model's discrete ratio was measured
    // with: another kernel, a k outside the measured range, a DPD shape of the scene's own.
    let calibration_warning = "interaction[0] (water–water): surface_tension's calibration for interaction_model";
    assert!(!warning.contains(calibration_warning), "{warning}");
    let poly6 = warnings_for(text);
    assert!(
        poly6.contains(calibration_warning) && poly6.contains("this scene has kernel = \"poly6_spiky\""),
        "{poly6}"
    );
    let with_k = |k: f32| cubic.replace("kernel = \"cubic\"", &format!("kernel = \"cubic\"\ninteraction_ratio = {k}"));
    let (low, high) = surface_tension::measured_range(InteractionModel::Cosine).expect("cosine is measured");
    let middle = 0.5 * (low + high);
    assert!(!warnings_for(&with_k(middle)).contains(calibration_warning));
    // The coefficient is divided by the ratio at the scene's own k (c ∝ R⁻⁵ at fixed γ).
    let (scene, _) = SceneSource::from_text("t.toml", SourceFormat::Toml, with_k(middle)).load(&[]).unwrap();
    let water = Simulation::new(scene).unwrap().coefficients().get(0, 0) as f64;
    let ratio = surface_tension::discrete_ratio(InteractionModel::Cosine, middle);
    let expected = -99.865 * (1.4 / middle as f64).powi(5) / ratio;
    println!("k = {middle}: c_water,water = {water:.3}, discrete ratio {ratio:.4}");
    assert!((water / expected - 1.0).abs() < 1e-3, "{water} against {expected}");
    let wide = warnings_for(&with_k(high + 0.5));
    println!("warnings at k = {}: {wide}", high + 0.5);
    assert!(wide.contains(&format!("this scene has interaction_ratio = {} (measured: ", high + 0.5)), "{wide}");
    let dpd = cubic.replace("kernel = \"cubic\"", "kernel = \"cubic\"\ninteraction_model = \"dpd\"");
    assert!(!warnings_for(&dpd).contains(calibration_warning));
    let own_dpd = warnings_for(&format!("{dpd}\n[simulation.dpd]\nk2 = 0.8\n"));
    assert!(own_dpd.contains("a [simulation.dpd] of its own"), "{own_dpd}");
}
