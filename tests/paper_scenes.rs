//! The paper's scenes end to end (issue 6): every shipped scene starts at a reduced size, the
//! egg cracks and its white runs out into a puddle round its yolk, the tap drips at a steady rate, and a
//! closed OBJ container holds a poured fluid.

use sph_core::Simulation;
use sph_core::geometry::sdf::Sdf;
use sph_core::glam::Vec3;
use sph_core::scene::Override;
use std::collections::HashSet;

fn scene_path(name: &str) -> String {
    format!("{}/scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

fn load(name: &str, sets: &[&str]) -> Simulation {
    let overrides: Vec<Override> = sets.iter().map(|s| s.parse().expect("a valid override")).collect();
    Simulation::from_file(scene_path(name), &overrides).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// A scene given as TOML text, loaded and validated.
fn scene_from_text(origin: &str, text: &str) -> sph_core::scene::Scene {
    let source = sph_core::scene::SceneSource::from_text(origin, sph_core::scene::load::SourceFormat::Toml, text);
    source.load(&[]).unwrap_or_else(|e| panic!("{e}")).0
}

/// Fluid positions and ids in id order.
fn fluid_by_id(sim: &Simulation) -> Vec<(u32, Vec3, u16)> {
    let f = sim.fluid();
    let mut v: Vec<_> = (0..f.len()).map(|i| (f.id[i], f.position[i], f.phase[i])).collect();
    v.sort_by_key(|p| p.0);
    v
}

#[test]
fn every_shipped_scene_starts_at_a_reduced_size() {
    // The coarsest spacing at which each scene still makes sense, and a few steps.
    let coarse: &[(&str, &[&str])] = &[
        ("egg", &["simulation.particle_spacing=0.004"]),
        ("water_crown", &["simulation.particle_spacing=0.02"]),
        ("cherry_sauce", &["simulation.particle_spacing=0.012"]),
        ("dripping_tap", &[]),
        ("blowing_bubbles", &[]),
        ("wetting", &[]),
        ("popping_bubbles", &[]),
        ("cube_to_sphere", &[]),
        ("two_fluids", &[]),
        ("dam_break", &["simulation.particle_spacing=0.05"]),
        ("hydrostatic_tank", &[]),
        ("surface_layers", &[]),
    ];
    let dir = format!("{}/scenes", env!("CARGO_MANIFEST_DIR"));
    let shipped: HashSet<String> = std::fs::read_dir(&dir)
        .expect("scenes/")
        .filter_map(|e| e.ok()?.path().file_stem()?.to_str().map(str::to_owned))
        .filter(|n| n != "meshes")
        .collect();
    let listed: HashSet<String> = coarse.iter().map(|(n, _)| n.to_string()).collect();
    assert_eq!(shipped, listed, "every scene in scenes/ is listed here (and nothing else)");
    for (name, sets) in coarse {
        let mut sim = load(name, sets);
        let mut steps = 0;
        while steps < 5 || sim.fluid().is_empty() && steps < 200 {
            sim.step().unwrap_or_else(|e| panic!("{name}: {e}"));
            steps += 1;
        }
        println!(
            "{name}: {} fluid + {} boundary particles, {steps} steps to t = {:.4} s",
            sim.fluid().len(),
            sim.boundary().len(),
            sim.time()
        );
        assert!(!sim.fluid().is_empty(), "{name}: no fluid after {steps} steps");
    }
}

#[test]
fn the_egg_cracks_and_the_white_runs_out_round_the_yolk() {
    // The example's size: at 3 mm the yolk (4 particles in radius) tears on landing.
    let dx = 0.0025f32;
    let mut sim = load("egg", &["simulation.particle_spacing=0.0025"]);
    let scene = sim.scene().clone();
    let shell = Sdf::of(&scene.solids[0].shape).expect("an ellipsoid shell");
    let crack_opens = scene.solids[0].keyframes[0].time as f64;
    let plate_half = 0.15 - 2.0 * dx;
    let mut below: HashSet<u32> = HashSet::new();
    let mut last_above: std::collections::HashMap<u32, bool> = Default::default();
    let mut outside_before_crack = 0;
    for _ in 0..sim.frame_count() {
        sim.advance_frame().unwrap_or_else(|e| panic!("egg: {e}"));
        for (id, x, _) in fluid_by_id(&sim) {
            // Before the crack opens the shell is closed: nothing is outside it.
            if sim.time() <= crack_opens && shell.distance(x) > 0.5 * dx {
                outside_before_crack += 1;
            }
            // Through the plate: a particle above its surface in one frame and past its first
            // particle layer (0.5Δx down) in the next, over the plate (not round its edge).
            let over_plate = x.x.abs() < plate_half && x.z.abs() < plate_half;
            let above = x.y > -0.5 * dx;
            if over_plate && !above && last_above.get(&id) == Some(&true) {
                below.insert(id);
            }
            last_above.insert(id, above);
        }
    }
    let egg = sph_validate::egg::measure(&sim);
    println!(
        "egg at Δx = {dx}, t = {:.2} s: {outside_before_crack} outside the shell before the crack, {} through the plate; {egg:#?}",
        sim.time(),
        below.len()
    );
    assert_eq!(outside_before_crack, 0, "fluid passed through the closed shell");
    assert!(below.is_empty(), "fluid passed through the plate: ids {:?}", below.iter().take(5).collect::<Vec<_>>());
    // The figure (sph_validate::egg; docs/validation.md, "Cracking an egg").
    assert!(egg.white_on_shells < 0.05, "the shells did not drain");
    assert!(egg.two_thick > 0.5, "the white is a sheet one particle thick");
    assert!(egg.sheet_connected > 0.85, "the white is not one sheet");
    assert!(egg.ring_coverage > 0.9, "the white does not touch the yolk all round");
    assert!(egg.yolk_connected > 0.95, "the yolk broke up");
    assert!(egg.yolk_cap.height > 4.0 * egg.spacing, "the yolk is not a dome");
}

/// Cherry sauce coats its ball as one film and leaves its underside as one stream
/// (sph_validate::sauce; docs/validation.md, "Cherry sauce on a ball"), at the scene's own
/// Δx = 5.9 mm for 2 s of its 5.
#[test]
fn cherry_sauce_coats_its_ball_and_runs_off_its_underside() {
    let figures =
        sph_validate::sauce::cherry_sauce(sph_validate::Options::default(), &["simulation.duration=2.0"], &[1.0, 2.0]);
    println!("{}", sph_validate::sauce::table(&figures));
    for f in &figures {
        assert!(f.wetted > 0.9, "the sauce did not run round the ball: {f:?}");
        assert!(f.coverage > 0.85, "the sauce dots the ball, it does not coat it: {f:?}");
        assert!(f.isolated < 0.02, "the sauce sprays: {f:?}");
        assert!(f.below > 100 && f.isolated_below < 0.02, "no stream from the underside: {f:?}");
    }
    let last = figures.last().expect("two times");
    assert!(last.drips.len() < 100, "the sauce leaves the ball in pieces, not as a stream: {last:?}");
}

/// The water crown rises as a wall all round the crater, one drop diameter above the pool, its
/// rim shedding droplets, and its base radius grows as Yarin & Weiss's √t law says
/// (sph_validate::crown; docs/validation.md, "Water crown"): the scene as written, to the
/// crown's highest, 0.17 s after the contact.
#[test]
fn the_water_crown_rises_a_drop_diameter_and_spreads_as_the_square_root_of_time() {
    let report = sph_validate::crown::water_crown(sph_validate::Options::default(), &[], 0.17);
    println!("{}", report.table());
    let rising: Vec<_> = report.frames.iter().filter(|f| f.since_contact >= 0.05).collect();
    assert!(rising.iter().all(|f| sph_validate::crown::CrownReport::is_wall(f)), "the crown is not a wall all round");
    let highest = rising.iter().map(|f| f.height).fold(0.0, f64::max);
    assert!(
        highest >= report.diameter,
        "the crown rose {highest} m, less than the drop's diameter {}",
        report.diameter
    );
    assert!(rising.iter().all(|f| f.droplets > 50), "the rim does not break into droplets");
    for f in report.frames.iter().filter(|f| f.since_contact >= sph_validate::crown::RADIUS_FROM) {
        let ratio = f.base_radius / report.yarin_weiss(f.since_contact);
        assert!((0.75..1.1).contains(&ratio), "base radius {ratio:.2} × Yarin–Weiss at {:.3} s", f.since_contact);
    }
}

/// A continuous stream of air blown through the nozzle inflates bubbles wider than the nozzle
/// that neck and pinch off, one after another (sph_validate::blowing; docs/validation.md,
/// "Blowing bubbles"): the scene as written, its first 3 s.
#[test]
fn a_continuous_stream_blows_bubbles_that_pinch_off_one_after_another() {
    let report = sph_validate::blowing::blowing_bubbles(
        sph_validate::Options::default(),
        &sph_validate::shipped_scene("blowing_bubbles"),
        &["simulation.duration=3.0"],
    );
    println!("{}", report.table(5));
    assert!(report.bubbles.len() >= 3, "{} pinch-offs in 3 s", report.bubbles.len());
    for b in &report.bubbles {
        assert!(b.radius > report.nozzle_radius, "a bubble of radius {} did not inflate past the nozzle's", b.radius);
    }
    assert!(report.spray <= report.bubbles.len(), "the stream sprays: {} small pieces", report.spray);
    let necked = report
        .stream
        .iter()
        .any(|f| f.neck_radius < 0.25 * report.nozzle_radius && f.head_radius > report.nozzle_radius);
    assert!(necked, "no frame shows an inflated head behind a thin neck");
}

/// The tap drips drops of one size at a steady rate (sph_validate::drip, `cargo run --release
/// --example validate -- drip`), each weighing what Tate's law with the Harkins–Brown
/// correction says the nozzle's 22 mm rim holds at the γ `sphrs info` prints, within 15 %
/// (measured 1.11×; 1.09× at Δx = 3 mm, 1.03× at 5 mm: docs/validation.md, "Dripping tap").
#[test]
fn the_tap_drips_drops_of_one_size_at_a_steady_rate_as_tates_law_says() {
    let report = sph_validate::drip::dripping_tap(sph_validate::Options::default(), &[], 12.0);
    println!("{}", report.table());
    let times: Vec<f64> = report.drops.iter().map(|d| d.time).collect();
    let gaps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let mean = gaps.iter().sum::<f64>() / gaps.len().max(1) as f64;
    let sd = (gaps.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / gaps.len().max(1) as f64).sqrt();
    println!("interval {mean:.3} ± {sd:.3} s; drop masses within {:.1} % of their mean", report.spread() * 100.0);
    assert!(report.drops.len() >= 4, "the tap must drip: {} drops", report.drops.len());
    assert!(sd < 0.2 * mean, "drops must come at a steady rate: interval {mean:.3} ± {sd:.3} s");
    assert!(report.spread() < 0.1, "drops of one size: {:.1} %", report.spread() * 100.0);
    let tate = report.mean_mass() / report.predicted_mass;
    assert!((tate - 1.0).abs() < 0.15, "drops of {tate:.3} × Tate–Harkins–Brown at the rim");
}

#[test]
fn a_closed_obj_container_holds_a_poured_fluid() {
    // On boundary particles and on smooth walls (the mesh's signed distance).
    for boundary in ["particles", "smooth"] {
        pour_into_the_jar(boundary);
    }
}

fn pour_into_the_jar(boundary: &str) {
    let jar = format!("{}/scenes/meshes/jar.obj", env!("CARGO_MANIFEST_DIR"));
    let text = format!(
        r#"
format = "sphrs-scene/1"
name = "jar"
[simulation]
particle_spacing = 0.01
kernel = "cubic"
boundary = "{boundary}"
fps = 50
substeps = 20
time_step = "adaptive"
duration = 2.0
[[phase]]
name = "water"
kind = "fluid"
viscosity = 1e-4
[[phase]]
name = "glass"
kind = "solid"
[[fluid]]
phase = "water"
shape = {{ type = "cylinder", base = [0.0, 0.08, 0.0], axis = [0.0, 0.1, 0.0], radius = 0.07 }}
velocity = [0.0, -1.0, 0.0]
[[solid]]
phase = "glass"
shape = {{ type = "mesh", path = "{jar}" }}
inside = true
layers = 2
"#
    );
    let scene = scene_from_text("<jar>", &text);
    let mesh = sph_core::geometry::sdf::LoadedMesh::of(&scene.solids[0].shape).expect("loads").expect("a mesh");
    let mut sim = Simulation::new(scene).unwrap_or_else(|e| panic!("{e}"));
    let n = sim.fluid().len();
    // The wall's first particle layer lies within one spacing behind the surface (lattice
    // points of the band (0, 2Δx]): a particle less than Δx outside is pressed against it,
    // one past the two layers (2Δx) has leaked.
    let dx = 0.01f32;
    let (mut deepest, mut escaped) = (0.0f32, 0usize);
    for _ in 0..sim.frame_count() {
        sim.advance_frame().unwrap_or_else(|e| panic!("jar ({boundary}): {e}"));
        for x in &sim.fluid().position {
            if !mesh.query.contains(*x) {
                match mesh.query.distance_within(*x, 2.0 * dx) {
                    Some(d) => deepest = deepest.max(d),
                    None => escaped += 1,
                }
            }
        }
    }
    println!(
        "jar ({boundary}): {n} particles poured into a closed OBJ jar over {:.1} s: deepest {:.2}Δx outside its \
         surface, {escaped} particle-frames past its two layers",
        sim.time(),
        deepest / dx
    );
    assert_eq!(sim.fluid().len(), n, "{boundary}");
    assert_eq!(escaped, 0, "{boundary}: fluid leaked out of the closed container");
    assert!(deepest < dx, "{boundary}: fluid went a whole spacing into the wall");
}

#[test]
fn a_closed_obj_fills_a_fluid_volume() {
    let ball = format!("{}/scenes/meshes/ball.obj", env!("CARGO_MANIFEST_DIR"));
    let text = format!(
        "format = \"sphrs-scene/1\"\n[simulation]\nparticle_spacing = 0.005\ngravity = [0.0, 0.0, 0.0]\n\
         [[phase]]\nname = \"water\"\nkind = \"fluid\"\n\
         [[fluid]]\nphase = \"water\"\nshape = {{ type = \"mesh\", path = \"{ball}\", translation = [0.3, 0.0, 0.0] }}\n"
    );
    let scene = scene_from_text("<ball>", &text);
    let sim = Simulation::new(scene).unwrap_or_else(|e| panic!("{e}"));
    let n = sim.fluid().len() as f64;
    let ideal = 4.0 / 3.0 * std::f64::consts::PI * 0.05f64.powi(3) / 0.005f64.powi(3);
    let far = sim.fluid().position.iter().map(|x| (*x - Vec3::new(0.3, 0.0, 0.0)).length()).fold(0.0f32, f32::max);
    println!(
        "OBJ ball as a fluid: {n} particles, volume/Δx³ = {ideal:.0} ({:+.2} %), farthest {far:.4} m from its centre",
        100.0 * (n / ideal - 1.0)
    );
    assert!((n / ideal - 1.0).abs() < 0.03);
    assert!(far < 0.05);
}

/// Popping bubbles obey Plateau's laws before and after the pop (sph_validate::foam; `cargo
/// run --release --example validate -- foam` at the scene's own times): the four bubbles share
/// six flat films meeting in four junctions, the three left after the pop share three, and
/// every junction's films meet at 120° ± 5° inside each bubble, every film flat (fitted sphere
/// radius over 5 bubble radii).
#[test]
fn popping_bubbles_meet_at_plateaus_angles_with_flat_walls() {
    let figures =
        sph_validate::foam::popping_bubbles(sph_validate::Options::default(), &["pop[0].time=1.0"], &[0.9, 2.0]);
    println!("{}", sph_validate::foam::tables(&figures, 0.06, 0.01));
    let counts: Vec<(usize, usize)> = figures.iter().map(|(_, f, j)| (f.len(), j.len())).collect();
    assert_eq!(counts, [(6, 4), (3, 1)], "films and junctions before and after the pop");
    for (t, films, junctions) in &figures {
        for f in films {
            assert!(
                f.curvature_radius > 5.0 * 0.06,
                "t = {t}: film {:?} curved, radius {:.3} m",
                f.between,
                f.curvature_radius
            );
        }
        for j in junctions {
            for a in j.angles_deg {
                assert!((a - 120.0).abs() < 5.0, "t = {t}: junction {:?} at {:?}", j.bubbles, j.angles_deg);
            }
        }
    }
}

/// The wetting strips (sph_validate::wetting; docs/validation.md, "Wetting strips"): each
/// drop's angle measured in the scene itself, the mean of a cap and a sphere fit over the last
/// frames from 8 ms on, within ±5° of what its strip asks for, and no drop sheds particles.
/// The scene as written, its first 12 ms of 20 (the drops settle within 8 ms). Smaller drops
/// are not a smaller check here: at 8Δx the 80° drop, which spreads past its angle and
/// recedes, stops 4.8° short (docs/validation.md, "Wetting strips").
#[test]
fn each_wetting_strip_holds_its_drop_at_the_angle_it_asks() {
    let angles = sph_validate::wetting::strip_angles(
        sph_validate::Options::default(),
        &["simulation.duration=0.012"],
        1.0 / 3.0,
    );
    println!("{}", sph_validate::wetting::table(&angles));
    assert_eq!(angles.len(), 6, "six strips");
    for a in &angles {
        assert!((a.measured() - a.asked).abs() <= 5.0, "{}: {:.1}° for {:.0}°: {a:?}", a.strip, a.measured(), a.asked);
        assert_eq!(a.outside, 0, "{}: the drop shed particles", a.strip);
    }
}
