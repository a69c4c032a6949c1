//! The host loop drives any `Backend`, not only the CPU one: a second backend that delegates
//! to the CPU backend and counts every call steps a scene with an emitter and a pop through
//! `Simulation`, and must give the CPU run's particles bit for bit, with the host asking for
//! fields only when they are read.

use sph_core::backend::{Accelerations, Backend, BackendChoice, Clock, NewParticle, Removal, VectorField};
use sph_core::bubbles::Bubble;
use sph_core::glam::Vec3;
use sph_core::particles::{BoundaryParticles, FluidParticles};
use sph_core::scene::{SceneSource, load::SourceFormat};
use sph_core::{Scene, Simulation, SimulationError, StepStats};
use std::sync::{Arc, Mutex};

/// How often each method of the trait was called.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Calls {
    step: u64,
    append: u64,
    appended: u64,
    remove: u64,
    move_solids: u64,
    detect: u64,
    read_fluid: u64,
    read_boundary: u64,
    write: u64,
}

/// A backend of its own: the CPU backend behind a counter.
struct Counting {
    inner: Box<dyn Backend>,
    calls: Arc<Mutex<Calls>>,
}

impl Counting {
    fn count(&self, f: impl FnOnce(&mut Calls)) {
        f(&mut self.calls.lock().unwrap());
    }
}

impl Backend for Counting {
    fn name(&self) -> &'static str {
        "counting"
    }
    fn step(&mut self, dt: f32, clock: Clock, bubbles: &mut [Bubble]) -> Result<StepStats, SimulationError> {
        self.count(|c| c.step += 1);
        self.inner.step(dt, clock, bubbles)
    }
    fn append_fluid(&mut self, particles: &[NewParticle]) {
        self.count(|c| {
            c.append += 1;
            c.appended += particles.len() as u64;
        });
        self.inner.append_fluid(particles)
    }
    fn remove_fluid(&mut self, which: Removal) -> usize {
        self.count(|c| c.remove += 1);
        self.inner.remove_fluid(which)
    }
    fn move_solids(&mut self, t0: f64, t1: f64) {
        self.count(|c| c.move_solids += 1);
        self.inner.move_solids(t0, t1)
    }
    fn detect_surface(&mut self, bubbles: &mut [Bubble]) {
        self.count(|c| c.detect += 1);
        self.inner.detect_surface(bubbles)
    }
    fn fluid_len(&self) -> usize {
        self.inner.fluid_len()
    }
    fn boundary_len(&self) -> usize {
        self.inner.boundary_len()
    }
    fn read_fluid(&self, out: &mut FluidParticles) {
        self.count(|c| c.read_fluid += 1);
        self.inner.read_fluid(out)
    }
    fn read_boundary(&self, out: &mut BoundaryParticles) {
        self.count(|c| c.read_boundary += 1);
        self.inner.read_boundary(out)
    }
    fn read_accelerations(&self, out: &mut Accelerations) {
        self.inner.read_accelerations(out)
    }
    fn write_fluid(&mut self, field: VectorField, values: &[Vec3]) {
        self.count(|c| c.write += 1);
        self.inner.write_fluid(field, values)
    }
    fn memory_bytes(&self) -> usize {
        self.inner.memory_bytes()
    }
}

/// A tap over a basin with a bubble that pops at 0.05 s: emits, removes and detects.
fn scene() -> Scene {
    let text = r#"format = "sphrs-scene/1"
name = "seam"
[simulation]
particle_spacing = 0.01
fps = 50
substeps = 20
duration = 0.1
[[phase]]
name = "water"
kind = "fluid"
[[phase]]
name = "air"
kind = "fluid"
rest_density = 1.2
[[phase]]
name = "wall"
kind = "solid"
[[solid]]
phase = "wall"
shape = { type = "box", min = [-0.15, 0.0, -0.15], max = [0.15, 0.4, 0.15] }
inside = true
[[fluid]]
phase = "water"
shape = { type = "box", min = [-0.14, 0.01, -0.14], max = [0.14, 0.06, 0.14] }
[[bubble]]
name = "b"
gas_phase = "air"
film_phase = "water"
centre = [0.0, 0.2, 0.0]
radius = 0.05
film_thickness = 0.002
[[pop]]
bubble = "b"
time = 0.05
[[emitter]]
phase = "water"
centre = [0.05, 0.35, 0.05]
direction = [0.0, -1.0, 0.0]
radius = 0.02
speed = 1.0
[[interaction]]
phases = ["water", "water"]
surface_tension = 0.0728
"#;
    let (scene, _) = SceneSource::from_text("seam.toml", SourceFormat::Toml, text).load(&[]).unwrap();
    scene
}

#[test]
fn the_host_loop_drives_a_second_backend_like_the_cpu_one() {
    let calls = Arc::new(Mutex::new(Calls::default()));
    let counter = calls.clone();
    let mut counted = Simulation::with_backend_from(scene(), &mut |model, particles| {
        let inner = BackendChoice::Cpu.build(model, particles)?;
        Ok(Box::new(Counting { inner, calls: counter.clone() }))
    })
    .unwrap();
    let mut plain = Simulation::with_backend(scene(), BackendChoice::Cpu).unwrap();
    assert_eq!(counted.backend().name(), "counting");
    assert_eq!(counted.info().backend, "counting");
    let loaded = *calls.lock().unwrap();
    // Building detects the surface once (the bubble's film) and, for info(), reads the fluid
    // and boundary once each.
    assert_eq!((loaded.detect, loaded.read_fluid, loaded.read_boundary), (1, 1, 1), "{loaded:?}");

    let n0 = counted.fluid().len();
    let frames = counted.frame_count();
    for _ in 0..frames {
        let a = counted.advance_frame().unwrap();
        let b = plain.advance_frame().unwrap();
        assert_eq!((a.steps, a.particles, &a.bodies), (b.steps, b.particles, &b.bodies));
    }
    let c = *calls.lock().unwrap();
    println!("calls after {frames} frames ({} steps): {c:?}", counted.steps());
    assert_eq!(c.step, counted.steps());
    assert_eq!(c.move_solids, counted.steps(), "the host asks every step, the backend decides");
    assert_eq!(c.remove, 1, "one pop");
    assert!(counted.bubbles().iter().any(|b| b.name == "b" && b.popped));
    assert_eq!(c.appended, counted.emitters()[0].emitted);
    assert!(c.append > 0 && c.append <= c.step, "the emitter's layers arrive in at most one call a step");
    // The bubble makes the backend detect within each step; frames read the fluid once each
    // (for their body figures), never per step.
    assert_eq!(c.detect, 1, "detection inside steps is the backend's own");
    assert_eq!(c.read_fluid, 1 + frames, "one read at load (info) and one per frame");

    let (x, y) = (counted.fluid(), plain.fluid());
    assert!(!x.is_empty() && x.len() != n0, "the tap emitted and the pop removed");
    assert_eq!(x.id, y.id);
    assert_eq!(x.position, y.position, "the same particles as the CPU backend, bit for bit");
    assert_eq!(x.velocity, y.velocity);
    assert_eq!(x.film, y.film);

    // A write goes through the backend once and is read back as written.
    let v: Vec<Vec3> = (0..x.len()).map(|i| Vec3::new(0.0, -(i as f32) * 1e-4, 0.0)).collect();
    counted.set_velocities(&v).unwrap();
    assert_eq!(calls.lock().unwrap().write, 1);
    assert_eq!(counted.fluid().velocity, v);
}

#[test]
fn an_unknown_backend_lists_the_available_ones() {
    let e = "vulkan".parse::<BackendChoice>().unwrap_err().to_string();
    assert_eq!(e, "unknown backend \"vulkan\"; available: cpu, gpu, auto");
    for choice in BackendChoice::ALL {
        assert_eq!(choice.name().parse::<BackendChoice>().unwrap(), choice);
    }
}
