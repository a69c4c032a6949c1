//! What every interaction-force driver shares: the options it runs under, the scene of one
//! run (a single fluid "water" plus the driver's blocks), the melting kicks, and the frame
//! loop with its kinetic-energy history. Every table reports that history and the particles
//! ejected from the main body (at link 2Δx), so each driver gets them from here.

use crate::args::simulation_extra;
use sph_core::glam::{DMat3, DVec3, Vec3};
use sph_core::scene::{SceneSource, load::SourceFormat};
use sph_core::{BackendChoice, Simulation};

/// How a driver runs: the reduced sizes CI checks or the full tables', and the backend that
/// steps every simulation it builds. The drivers read and write particles only through
/// [`Simulation`] (id-ordered host copies), never a backend's own storage, so that their
/// figures mean the same on every backend.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Options {
    /// The shorter, smaller runs of tests/surface_tension.rs (`--quick` of the example).
    pub quick: bool,
    /// The backend of every run (`--backend` of the example).
    pub backend: BackendChoice,
}

impl Options {
    /// The reduced runs on the default backend.
    pub fn quick() -> Self {
        Self { quick: true, ..Self::default() }
    }

    /// The same runs on `backend`.
    pub fn on(self, backend: BackendChoice) -> Self {
        Self { backend, ..self }
    }
}

/// The path of the shipped scene scenes/NAME.toml.
pub fn shipped_scene(name: &str) -> String {
    format!("{}/../../scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

/// The scene file at `path` with `overrides` in `--set` form (`simulation.duration=2`). A scene
/// a driver runs that does not load is a mistake in the driver or its caller, so this panics
/// with the loader's message.
pub fn load_scene(path: &str, overrides: &[&str]) -> sph_core::Scene {
    let overrides: Vec<sph_core::scene::Override> =
        overrides.iter().map(|s| s.parse().unwrap_or_else(|e| panic!("--set {s}: {e}"))).collect();
    SceneSource::from_file(path)
        .and_then(|s| s.load(&overrides))
        .map(|(scene, _)| scene)
        .unwrap_or_else(|e| panic!("{e}"))
}

/// One run of a single fluid "water" (ρ0 = 1000 kg/m³) with the given blocks.
#[derive(Clone)]
pub(crate) struct Setup<'a> {
    pub(crate) dx: f32,
    pub(crate) dt: f32,
    /// Frames per second: the melting kicks and the measurements happen once per frame.
    pub(crate) fps: f32,
    /// `[simulation] seed`: the jittered lattice's placement.
    pub(crate) seed: u64,
    /// `fixed`, or `adaptive` with `dt` the largest step (for runs with gravity).
    pub(crate) time_step: &'a str,
    pub(crate) duration: f32,
    pub(crate) gravity: f32,
    pub(crate) viscosity: f32,
    pub(crate) k: f32,
    pub(crate) model: &'a str,
    /// `c = …` or `surface_tension = …` for water–water.
    pub(crate) cohesion: String,
    /// Extra TOML: fluids, solids, more interactions.
    pub(crate) body: String,
    /// Extra `[simulation]` lines.
    pub(crate) simulation: String,
    /// What steps the run ([`Options::backend`]).
    pub(crate) backend: BackendChoice,
}

impl Setup<'static> {
    /// A zero-gravity run on `backend` at Δx = `dx` with Δt = 2 ms, ν = 1e-3 m²/s and the
    /// cosine model at k = 1.4; callers change what their validation varies.
    pub(crate) fn zero_gravity(backend: BackendChoice, dx: f32, duration: f32, cohesion: String, body: String) -> Self {
        Self {
            dx,
            dt: 0.002,
            fps: 25.0,
            seed: 1,
            time_step: "fixed",
            duration,
            gravity: 0.0,
            viscosity: 1e-3,
            k: 1.4,
            model: "cosine",
            cohesion,
            body,
            simulation: String::new(),
            backend,
        }
    }
}

impl Setup<'_> {
    /// The run as a scene file, loaded and validated as a user's would be, on its backend.
    pub(crate) fn simulation(&self) -> Simulation {
        let fps = self.fps;
        let substeps = (1.0 / (fps * self.dt)).round().max(1.0) as u32;
        let text = format!(
            r#"format = "sphrs-scene/1"
name = "validate"
[simulation]
particle_spacing = {dx}
gravity = [0.0, {g}, 0.0]
fps = {fps}
substeps = {substeps}
time_step = "{time_step}"
duration = {duration}
seed = {seed}
interaction_ratio = {k}
interaction_model = "{model}"
{extra}{lines}[[phase]]
name = "water"
kind = "fluid"
viscosity = {nu}
[[interaction]]
phases = ["water", "water"]
{cohesion}
{body}"#,
            dx = self.dx,
            g = self.gravity,
            time_step = self.time_step,
            duration = self.duration,
            seed = self.seed,
            k = self.k,
            model = self.model,
            nu = self.viscosity,
            cohesion = self.cohesion,
            body = self.body,
            extra = simulation_extra(),
            lines = self.simulation,
        );
        let (scene, _) = SceneSource::from_text("validate.toml", SourceFormat::Toml, &text)
            .load(&[])
            .unwrap_or_else(|e| panic!("validation scene: {e}"));
        start(scene, self.backend)
    }
}

/// `scene` on `backend` (any choice, the GPU's through sph-gpu); a validation scene that does
/// not start is a bug in the driver, so it panics with the reason.
pub fn start(scene: sph_core::Scene, backend: BackendChoice) -> Simulation {
    match sph_gpu::start(scene, backend) {
        Ok((sim, _)) => sim,
        Err(e) => panic!("validation scene or backend: {e}"),
    }
}

pub(crate) fn kinetic_energy(sim: &Simulation) -> f64 {
    let f = sim.fluid();
    (0..f.len())
        .map(|k| 0.5 * sim.phases().get(f.phase[k] as usize).mass as f64 * f.velocity[k].length_squared() as f64)
        .sum()
}

/// a ⊗ b: the matrix whose column k is a·b_k.
pub(crate) fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Angular momentum and inertia tensor about centre `c`, velocities relative to `v_mean`,
/// particle k weighing `mass(k)`.
pub(crate) fn spin(
    positions: &[Vec3],
    velocities: &[Vec3],
    c: DVec3,
    v_mean: DVec3,
    mass: impl Fn(usize) -> f64,
) -> (DVec3, DMat3) {
    let (mut l, mut inertia) = (DVec3::ZERO, DMat3::ZERO);
    for (k, (p, v)) in positions.iter().zip(velocities).enumerate() {
        let x = p.as_dvec3() - c;
        l += mass(k) * x.cross(v.as_dvec3() - v_mean);
        inertia += mass(k) * (DMat3::from_diagonal(DVec3::splat(x.length_squared())) - outer(x, x));
    }
    (l, inertia)
}

/// `n` random velocity kicks, each component uniform in ±`size` (m/s).
pub(crate) fn random_kicks(state: &mut u64, n: usize, size: f32) -> Vec<Vec3> {
    let mut u = || sph_core::rng::unit(state) * 2.0 - 1.0;
    (0..n).map(|_| size * Vec3::new(u(), u(), u())).collect()
}

/// Adds to every fluid particle a random kick of up to `size` m/s per component, made free of
/// momentum and of angular momentum about the centroid ([`without_rigid_motion`]).
pub(crate) fn kick_randomly(sim: &mut Simulation, state: &mut u64, size: f32) {
    let velocities: Vec<Vec3> = sim.snapshot(false).velocity.iter().map(|v| Vec3::from(*v)).collect();
    let kicks = without_rigid_motion(&snapshot_positions(sim), &random_kicks(state, velocities.len(), size));
    let v: Vec<Vec3> = velocities.iter().zip(&kicks).map(|(v, k)| *v + *k).collect();
    sim.set_velocities(&v).expect("one per particle");
}

/// Velocities less their mean and the rigid rotation Ω × (x − x̄), Ω = I⁻¹L, of equal-mass
/// particles: a random kick is then free of momentum and of angular momentum.
pub(crate) fn without_rigid_motion(positions: &[Vec3], velocities: &[Vec3]) -> Vec<Vec3> {
    let n = positions.len().max(1) as f64;
    let c = positions.iter().map(|p| p.as_dvec3()).sum::<DVec3>() / n;
    let vm = velocities.iter().map(|v| v.as_dvec3()).sum::<DVec3>() / n;
    let (l, inertia) = spin(positions, velocities, c, vm, |_| 1.0);
    let omega = inertia.inverse() * l;
    positions
        .iter()
        .zip(velocities)
        .map(|(p, v)| (v.as_dvec3() - vm - omega.cross(p.as_dvec3() - c)).as_vec3())
        .collect()
}

/// Kinetic energy sampled once per frame, with the figures every table reports.
#[derive(Default)]
pub(crate) struct History {
    time: Vec<f64>,
    kinetic: Vec<f64>,
}

impl History {
    fn record(&mut self, sim: &Simulation) {
        self.time.push(sim.time());
        self.kinetic.push(kinetic_energy(sim));
    }

    /// "peak → end" as E_end / E_peak, and E at quarter times relative to the peak.
    pub(crate) fn summary(&self) -> String {
        let peak = self.kinetic.iter().copied().fold(0.0, f64::max).max(f64::MIN_POSITIVE);
        let n = self.kinetic.len();
        let at = |f: f64| self.kinetic[((n - 1) as f64 * f) as usize] / peak;
        format!("{:.1e} / {:.1e} / {:.1e} / {:.1e}", at(0.25), at(0.5), at(0.75), at(1.0))
    }
}

/// Runs every frame of `sim`, recording the history and calling `each` after each frame.
pub(crate) fn run(sim: &mut Simulation, each: impl FnMut(&Simulation)) -> Result<History, String> {
    run_mut(sim, &mut |_| {}, each)
}

/// [`run`], with `before(sim)` after each frame's measurement to change the state (the
/// melting kicks).
pub(crate) fn run_mut(
    sim: &mut Simulation,
    before: &mut impl FnMut(&mut Simulation),
    mut each: impl FnMut(&Simulation),
) -> Result<History, String> {
    let mut history = History::default();
    history.record(sim);
    for _ in 0..sim.frame_count() {
        sim.advance_frame().map_err(|e| e.to_string())?;
        history.record(sim);
        each(sim);
        before(sim);
    }
    Ok(history)
}

pub(crate) fn positions(sim: &Simulation) -> Vec<Vec3> {
    sim.fluid().position.clone()
}

/// Fluid positions in stable-id order (what `set_positions` takes).
pub(crate) fn snapshot_positions(sim: &Simulation) -> Vec<Vec3> {
    sim.snapshot(false).position.iter().map(|p| Vec3::from(*p)).collect()
}

pub(crate) fn lattice_sphere(radius: f32, jitter: f32) -> String {
    format!(
        "[[fluid]]\nphase = \"water\"\njitter = {jitter}\nshape = {{ type = \"sphere\", centre = [0.0, 0.0, 0.0], radius = {radius} }}\n"
    )
}
