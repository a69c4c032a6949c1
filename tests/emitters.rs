//! Emitters (circular nozzles): the fluid count grows layer by layer at the nozzle's flux
//! within the fixed capacity, stops at `end` or when the capacity is reached, and the stream
//! keeps the rest spacing along its axis.

use sph_core::Simulation;
use sph_core::glam::Vec3;
use sph_core::scene::{SceneSource, load::SourceFormat};

/// A jet straight down into a box, zero viscosity, gravity on; `extra` goes into
/// `[simulation]`, `emitter` into the `[[emitter]]` entry.
fn scene(extra: &str, emitter: &str) -> String {
    format!(
        r#"format = "sphrs-scene/1"
[simulation]
particle_spacing = 0.01
fps = 50
substeps = 25
duration = 0.4
{extra}
[[phase]]
name = "water"
kind = "fluid"
[[phase]]
name = "wall"
kind = "solid"
[[solid]]
phase = "wall"
shape = {{ type = "box", min = [-0.2, 0.0, -0.2], max = [0.2, 0.6, 0.2] }}
inside = true
[[emitter]]
phase = "water"
centre = [0.0, 0.5, 0.0]
direction = [0.0, -1.0, 0.0]
radius = 0.025
speed = 1.0
{emitter}
"#
    )
}

fn load(text: &str) -> Result<Simulation, String> {
    let (scene, _) =
        SceneSource::from_text("jet.toml", SourceFormat::Toml, text).load(&[]).map_err(|e| e.to_string())?;
    Simulation::new(scene).map_err(|e| e.to_string())
}

#[test]
fn the_stream_grows_at_the_nozzle_flux_and_stops_at_its_end() {
    let mut sim = load(&scene("", "start = 0.05\nend = 0.25")).unwrap();
    let layer = sim.emitters()[0].layer_size();
    // r = 2.5Δx: the lattice disc holds 21 points (πr²/Δx² = 19.6).
    assert_eq!(layer, 21);
    assert_eq!(sim.fluid().len(), 0);
    let dt = sim.info().dt as f64;
    let mut counts = Vec::new();
    let mut closest_in_flight = f64::MAX;
    while sim.time() < 0.4 - 1e-9 {
        let t = sim.time();
        sim.step().unwrap();
        counts.push((t, sim.fluid().len()));
        // In flight (the front reaches the floor at about 0.28 s) the stream keeps at least
        // its rest spacing: gravity only stretches it.
        if (0.1..0.2).contains(&t) {
            let nearest = sph_validate::analysis::nearest_neighbour_distances(&sim.fluid().position);
            closest_in_flight = closest_in_flight.min(nearest.iter().copied().fold(f64::MAX, f64::min));
        }
    }
    for &(t, n) in &counts {
        // Layers due by the start of the step at t: one at `start`, then one per Δx/v.
        let expected =
            if t + 1e-9 < 0.05 { 0 } else { (((t.min(0.25 - dt) - 0.05) / 0.01 + 1e-6).floor() as usize + 1) * layer };
        assert_eq!(n, expected, "at t = {t:.4} s");
    }
    let total = counts.last().unwrap().1;
    let flux = total as f64 * 1e-6 / 0.2;
    println!(
        "{total} particles in 0.2 s: {flux:.3e} m³/s against v·πr² = {:.3e} m³/s (the lattice disc's {layer} points)",
        std::f64::consts::PI * 0.025f64.powi(2)
    );
    // The capacity counts the layer due at `end` too (the nozzle closes before it).
    let capacity = sim.info().capacity;
    assert!(capacity >= total && capacity - total <= layer, "capacity {capacity} for a stream of {total}");
    println!("closest pair in flight {closest_in_flight:.5} m (Δx = 0.01 m)");
    assert!(closest_in_flight > 0.0099, "layers placed closer than the spacing");
    assert!(sim.fluid().position.iter().all(|p| p.y > 0.0 && p.y < 0.6), "the stream left the box");
    // Ids are fluid ids, boundary ids come after all of them.
    let snap = sim.snapshot(true);
    let fluid_ids = snap.id[..total].iter().copied().max().unwrap();
    assert!(snap.id[total..].iter().all(|&b| b > fluid_ids));
}

#[test]
fn a_capacity_below_the_stream_stops_the_emitter_and_says_when() {
    let mut sim = load(&scene("max_fluid_particles = 200", "")).unwrap();
    let note = sim.info().capacity_note.expect("the capacity is too small for the stream");
    println!("{note}");
    assert!(note.contains("stop at about t = 0.09"), "{note}");
    while sim.time() < 0.2 {
        sim.step().unwrap();
        assert!(sim.fluid().len() <= 200);
    }
    assert_eq!(sim.fluid().len(), 189, "nine whole layers of 21 fit in 200");
    assert!(sim.emitters()[0].stopped_by_capacity);
    let speed = Vec3::new(0.0, -1.0, 0.0);
    assert!(sim.fluid().velocity.iter().all(|v| v.y < 0.0 && v.dot(speed) > 0.5));
}

#[test]
fn bad_emitters_are_named() {
    let cases = [
        ("direction = [0.0, -1.0, 0.0]", "direction = [0.0, 0.0, 0.0]", "emitter[0].direction", "non-zero"),
        ("radius = 0.025", "radius = 0.001", "emitter[0].radius", "at least half a particle spacing"),
        ("speed = 1.0", "speed = -1.0", "emitter[0].speed", "positive speed"),
        ("speed = 1.0", "speed = 1.0\nstart = 0.3\nend = 0.2", "emitter[0].end", "must be after start"),
        ("phase = \"water\"\ncentre", "phase = \"wall\"\ncentre", "emitter[0].phase", "a Fluid phase is needed"),
    ];
    for (from, to, key, message) in cases {
        let text = scene("", "").replace(from, to);
        let e = load(&text).err().unwrap_or_else(|| panic!("{to} should fail"));
        println!("{e}");
        assert!(e.contains(key) && e.contains(message), "{e}");
    }
    let e = load(&scene("max_fluid_particles = 0", "")).err().unwrap();
    assert!(e.contains("simulation.max_fluid_particles"), "{e}");
}

#[test]
fn ids_stay_unique_and_below_the_boundary_when_a_bubble_pops_during_emission() {
    // A bubble popped at 0.05 s frees array room, not ids: the stream must not hand out ids
    // past the capacity (the boundary's range).
    let bubble = r#"
[[phase]]
name = "soap"
kind = "fluid"
[[phase]]
name = "air"
kind = "fluid"
[[bubble]]
name = "b"
centre = [0.1, 0.2, 0.1]
radius = 0.04
film_phase = "soap"
gas_phase = "air"
film_thickness = 0.005
[[pop]]
bubble = "b"
time = 0.05
"#;
    let text = scene("max_fluid_particles = 600", "").replace("[[solid]]", &format!("{bubble}\n[[solid]]"));
    let mut sim = load(&text).unwrap();
    let capacity = sim.info().capacity;
    while sim.time() < 0.4 - 1e-9 {
        sim.step().unwrap();
    }
    assert!(sim.bubbles()[0].popped);
    let snap = sim.snapshot(true);
    let n = sim.fluid().len();
    let fluid_ids = &snap.id[..n];
    assert!(fluid_ids.windows(2).all(|w| w[0] < w[1]), "fluid ids repeat");
    assert!(fluid_ids.iter().all(|&id| (id as usize) < capacity), "a fluid id reached the boundary's range");
    assert!(snap.id[n..].iter().all(|&b| b as usize >= capacity));
    println!("{n} fluid particles after the pop and the stream, capacity {capacity}");
}
