//! The interaction-force validations of docs/validation.md (issue 3): each driver runs its
//! scenes, prints a Markdown table for docs/validation.md and returns its figures. Shared by
//! examples/validate.rs (the full tables) and tests/surface_tension.rs (the `quick` versions CI
//! checks). Every surface-tension run is zero gravity; every table reports ejected particles
//! (outside the main body at link 2Δx) and the kinetic-energy history.
#![allow(dead_code)]

use sph_core::Simulation;
use sph_core::analysis;
use sph_core::glam::{DMat3, DVec3, Vec3};
use sph_core::scene::{SceneSource, load::SourceFormat};

/// One run of a single fluid "water" (ρ0 = 1000 kg/m³) with the given blocks.
#[derive(Clone)]
struct Setup<'a> {
    dx: f32,
    dt: f32,
    /// Frames per second: the melting kicks and the measurements happen once per frame.
    fps: f32,
    /// `[simulation] seed`: the jittered lattice's placement.
    seed: u64,
    /// `fixed`, or `adaptive` with `dt` the largest step (for runs with gravity).
    time_step: &'a str,
    duration: f32,
    gravity: f32,
    viscosity: f32,
    k: f32,
    model: &'a str,
    /// `c = …` or `surface_tension = …` for water–water.
    cohesion: String,
    /// Extra TOML: fluids, solids, more interactions.
    body: String,
}

/// The kernel pair of every validation run unless the example's command line says otherwise:
/// with Poly6/Spiky a relaxed drop keeps about 1e-2 of its peak kinetic energy (defect (b) of
/// docs/validation.md), with the cubic spline it decays below 1e-3.
const KERNEL: &str = "cubic";

/// Extra `[simulation]` lines for every run, from the command line of the example
/// (`--kernel poly6_spiky` → `kernel = "poly6_spiky"`, `--xsph 0.2` → `xsph = 0.2`,
/// `--dpd-weights A,B` → `dpd = { a = A, b = B }`, `--solver "max_density_error = 0.001"` →
/// `solver = { max_density_error = 0.001 }`).
fn simulation_extra() -> String {
    let args: Vec<String> = std::env::args().collect();
    let mut extra = String::new();
    if !args.iter().any(|a| a == "--kernel") {
        extra += &format!("kernel = \"{KERNEL}\"\n");
    }
    for pair in args.windows(2) {
        match pair[0].as_str() {
            "--kernel" => extra += &format!("kernel = \"{}\"\n", pair[1]),
            "--xsph" => extra += &format!("xsph = {}\n", pair[1]),
            "--solver" => extra += &format!("solver = {{ {} }}\n", pair[1]),
            "--dpd-weights" => {
                let (a, b) = pair[1].split_once(',').expect("--dpd-weights A,B");
                extra += &format!("dpd = {{ a = {a}, b = {b} }}\n");
            }
            _ => {}
        }
    }
    extra
}

impl Setup<'static> {
    /// A zero-gravity run at Δx = `dx` with Δt = 2 ms, ν = 1e-3 m²/s and the cosine model at
    /// k = 1.4; callers change what their validation varies.
    fn zero_gravity(dx: f32, duration: f32, cohesion: String, body: String) -> Self {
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
        }
    }
}

impl Setup<'_> {
    fn simulation(&self) -> Simulation {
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
{extra}[[phase]]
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
        );
        let (scene, _) = SceneSource::from_text("validate.toml", SourceFormat::Toml, &text)
            .load(&[])
            .unwrap_or_else(|e| panic!("validation scene: {e}"));
        Simulation::new(scene).unwrap_or_else(|e| panic!("validation scene: {e}"))
    }
}

/// A comma-separated list after `flag` on the example's command line (`--radii 8,12`).
fn list_argument(flag: &str) -> Option<Vec<f32>> {
    text_argument(flag)?.split(',').map(|v| v.trim().parse().ok()).collect()
}

/// The text after `flag` on the example's command line (`--models cosine,dpd`).
pub fn text_argument(flag: &str) -> Option<String> {
    let args: Vec<String> = std::env::args().collect();
    let at = args.iter().position(|a| a == flag)?;
    args.get(at + 1).cloned()
}

/// `--jitter J` on the example's command line: the Young–Laplace drops' lattice jitter.
fn jitter_argument() -> Option<f32> {
    list_argument("--jitter").and_then(|v| v.first().copied())
}

fn kinetic_energy(sim: &Simulation) -> f64 {
    let f = sim.fluid();
    (0..f.len())
        .map(|k| 0.5 * sim.phases().get(f.phase[k] as usize).mass as f64 * f.velocity[k].length_squared() as f64)
        .sum()
}

/// Kinetic energy of the fluid and the part of it in the best affine velocity field
/// v ≈ v̄ + G(x − x̄) (least squares) about the mean velocity v̄: the l = 2 mode is affine,
/// particle-scale motion is not. Third: the kinetic energy of v̄; fourth: of the rigid rotation
/// with the fluid's angular momentum about its centroid, ½ L·I⁻¹L.
fn affine_kinetic_energy(sim: &Simulation) -> (f64, f64, f64, f64) {
    let f = sim.fluid();
    let n = f.len().max(1) as f64;
    let mass = |k: usize| sim.phases().get(f.phase[k] as usize).mass as f64;
    let c = f.position.iter().map(|p| p.as_dvec3()).sum::<DVec3>() / n;
    let vm = f.velocity.iter().map(|v| v.as_dvec3()).sum::<DVec3>() / n;
    let (mut pp, mut vp) = (DMat3::ZERO, DMat3::ZERO);
    for k in 0..f.len() {
        let (x, v) = (f.position[k].as_dvec3() - c, f.velocity[k].as_dvec3() - vm);
        pp += outer(x, x);
        vp += outer(v, x);
    }
    let g = vp * pp.inverse();
    let affine = (0..f.len()).map(|k| 0.5 * mass(k) * (g * (f.position[k].as_dvec3() - c)).length_squared()).sum();
    let total_mass: f64 = (0..f.len()).map(mass).sum();
    let (l, inertia) = spin(&f.position, &f.velocity, c, vm, mass);
    let rotation = 0.5 * l.dot(inertia.inverse() * l);
    (kinetic_energy(sim), affine, 0.5 * total_mass * vm.length_squared(), rotation)
}

/// a ⊗ b: the matrix whose column k is a·b_k.
fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Angular momentum and inertia tensor about centre `c`, velocities relative to `v_mean`,
/// particle k weighing `mass(k)`.
fn spin(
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
fn random_kicks(state: &mut u64, n: usize, size: f32) -> Vec<Vec3> {
    let mut u = || sph_core::rng::unit(state) * 2.0 - 1.0;
    (0..n).map(|_| size * Vec3::new(u(), u(), u())).collect()
}

/// Adds to every fluid particle a random kick of up to `size` m/s per component, made free of
/// momentum and of angular momentum about the centroid ([`without_rigid_motion`]).
fn kick_randomly(sim: &mut Simulation, state: &mut u64, size: f32) {
    let velocities: Vec<Vec3> = sim.snapshot(false).velocity.iter().map(|v| Vec3::from(*v)).collect();
    let kicks = without_rigid_motion(&snapshot_positions(sim), &random_kicks(state, velocities.len(), size));
    let v: Vec<Vec3> = velocities.iter().zip(&kicks).map(|(v, k)| *v + *k).collect();
    sim.set_velocities(&v).expect("one per particle");
}

/// Velocities less their mean and the rigid rotation Ω × (x − x̄), Ω = I⁻¹L, of equal-mass
/// particles: a random kick is then free of momentum and of angular momentum.
fn without_rigid_motion(positions: &[Vec3], velocities: &[Vec3]) -> Vec<Vec3> {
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
struct History {
    time: Vec<f64>,
    kinetic: Vec<f64>,
}

impl History {
    fn record(&mut self, sim: &Simulation) {
        self.time.push(sim.time());
        self.kinetic.push(kinetic_energy(sim));
    }

    /// "peak → end" as E_end / E_peak, and E at quarter times relative to the peak.
    fn summary(&self) -> String {
        let peak = self.kinetic.iter().copied().fold(0.0, f64::max).max(f64::MIN_POSITIVE);
        let n = self.kinetic.len();
        let at = |f: f64| self.kinetic[((n - 1) as f64 * f) as usize] / peak;
        format!("{:.1e} / {:.1e} / {:.1e} / {:.1e}", at(0.25), at(0.5), at(0.75), at(1.0))
    }
}

/// Runs every frame of `sim`, recording the history and calling `each` after each frame.
fn run(sim: &mut Simulation, each: impl FnMut(&Simulation)) -> Result<History, String> {
    run_mut(sim, &mut |_| {}, each)
}

/// [`run`], with `before(sim)` after each frame's measurement to change the state (the
/// melting kicks).
fn run_mut(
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

fn scalar_argument(flag: &str) -> Option<f32> {
    list_argument(flag).and_then(|v| v.first().copied())
}

fn positions(sim: &Simulation) -> Vec<Vec3> {
    sim.fluid().position.clone()
}

/// Fluid positions in stable-id order (what `set_positions` takes).
fn snapshot_positions(sim: &Simulation) -> Vec<Vec3> {
    sim.snapshot(false).position.iter().map(|p| Vec3::from(*p)).collect()
}

/// `--structure`: the interior's g(r) when the l = 2 kick is given, to compare how ordered the
/// packings of different runs are (docs/validation.md).
fn print_structure(sim: &Simulation, radius: f64, dx: f64) {
    let (reach, bins) = (2.5 * dx, 50);
    let fluid = &sim.fluid().position;
    let g = analysis::radial_distribution(fluid, analysis::centroid(fluid), radius - reach - dx, reach, bins);
    let r = |k: usize| (k as f64 + 0.5) * reach / bins as f64 / dx;
    let Some(peak) = (0..g.len()).max_by(|&a, &b| g[a].total_cmp(&g[b])) else {
        println!("structure: no interior particles\n");
        return;
    };
    let minimum = (peak..g.len()).min_by(|&a, &b| g[a].total_cmp(&g[b])).unwrap_or(peak);
    let samples: Vec<String> = g.iter().step_by(2).map(|v| format!("{v:.2}")).collect();
    println!(
        "structure at the kick: g(r) peaks at {:.2} (r = {:.2}Δx), lowest after it {:.2} (r = {:.2}Δx); every 0.1Δx: {}\n",
        g[peak],
        r(peak),
        g[minimum],
        r(minimum),
        samples.join(" ")
    );
}

fn lattice_sphere(radius: f32, jitter: f32) -> String {
    format!(
        "[[fluid]]\nphase = \"water\"\njitter = {jitter}\nshape = {{ type = \"sphere\", centre = [0.0, 0.0, 0.0], radius = {radius} }}\n"
    )
}

// ---------------------------------------------------------------------------------------------

/// One row of the cube → sphere table.
pub struct CubeRow {
    pub model: &'static str,
    pub k: f32,
    pub ratio: f64,
    pub bound: f64,
    pub clustered: f64,
    pub outside: usize,
}

/// Cube → sphere (Fig. 2): 20³ particles, the same c and Δt for every k and model.
pub fn cube_to_sphere(quick: bool) -> Vec<CubeRow> {
    let mut rows = Vec::new();
    let dx = 0.01f32;
    let n = if quick { 12 } else { 20 };
    let half = 0.5 * n as f32 * dx;
    let r_eq = dx as f64 * (3.0 * (n * n * n) as f64 / (4.0 * std::f64::consts::PI)).cbrt();
    let bound = 1.0 + 2.0 * dx as f64 / r_eq;
    let duration = if quick { 3.0 } else { 6.0 };
    println!("\n### Cube → sphere ({n}³ particles, Δx = {dx} m, c = −1400, Δt = 2 ms, ν = 1e-3 m²/s, {duration} s)\n");
    println!(
        "R_eq = {:.2}Δx; pass: r_max/r_min ≤ 1 + 2Δx/R_eq = {bound:.4} and < 1 % clustered (d_nn < 0.6Δx).\n",
        r_eq / dx as f64
    );
    println!(
        "| model | k | r_max/r_min | clustered | outside main body | dropped on a plate (g = 1 m/s², 1.5 s): isolated (> 2Δx from any) | E_kin/E_peak at ¼ ½ ¾ 1 | verdict |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    // Every k for the default model, the original (1.0) and refined (1.4) radius for the others.
    let runs: Vec<(&'static str, f32)> = if quick {
        vec![("cosine", 1.0), ("cosine", 1.4)]
    } else {
        let mut runs: Vec<(&'static str, f32)> = [1.0, 1.2, 1.4, 1.6, 2.0].iter().map(|&k| ("cosine", k)).collect();
        runs.extend([("dpd", 1.0), ("dpd", 1.4), ("akinci", 1.0), ("akinci", 1.4)]);
        runs.extend([("akinci2013", 1.0), ("akinci2013", 1.4)]);
        runs
    };
    let models = text_argument("--models");
    let runs: Vec<(&'static str, f32)> =
        runs.into_iter().filter(|(m, _)| models.as_ref().is_none_or(|list| list.split(',').any(|x| x == *m))).collect();
    for (model, k) in runs {
        let cube = format!(
            "[[fluid]]\nphase = \"water\"\nshape = {{ type = \"box\", min = [{m}, {m}, {m}], max = [{half}, {half}, {half}] }}\n",
            m = -half
        );
        let setup = Setup { k, model, ..Setup::zero_gravity(dx, duration, "c = -1400.0".into(), cube) };
        let mut sim = setup.simulation();
        let row = match run(&mut sim, |_| {}) {
            Err(e) => format!("| {model} | {k} | – | – | – | – | – | stopped: {e} |"),
            Ok(history) => {
                let p = positions(&sim);
                let extent = analysis::extent(&p, 300);
                let clustered = analysis::clustered_fraction(&p, 0.6 * dx as f64);
                let outside = analysis::outside_main_body(&p, 2.0 * dx as f64);
                let isolated = drop_on_plane(&setup, &snapshot_positions(&sim), n);
                let pass = extent.ratio <= bound && clustered < 0.01;
                rows.push(CubeRow { model, k, ratio: extent.ratio, bound, clustered, outside });
                format!(
                    "| {model} | {k} | {:.4} | {:.2} % | {outside} | {isolated} | {} | {} |",
                    extent.ratio,
                    clustered * 100.0,
                    history.summary(),
                    if pass { "pass" } else { "fail" }
                )
            }
        };
        println!("{row}");
    }
    rows
}

/// Drops a relaxed N³-particle shape onto a plate under gravity and counts, after 1.5 s, the
/// particles farther than 2Δx from any other: the "cobwebs" of Fig. 2's bottom row.
fn drop_on_plane(setup: &Setup, shape: &[Vec3], n: usize) -> String {
    let dx = setup.dx;
    let lowest = shape.iter().map(|p| p.y).fold(f32::MAX, f32::min);
    // An N³ lattice block far from the plate gives the run its particles; they are then moved
    // onto the relaxed shape.
    let body = format!(
        "[[fluid]]\nphase = \"water\"\nshape = {{ type = \"box\", min = [1.0, 0.0, 0.0], max = [{a}, {b}, {b}] }}\n\
         [[phase]]\nname = \"plate\"\nkind = \"solid\"\n\
         [[solid]]\nphase = \"plate\"\nshape = {{ type = \"plane\", point = [0.0, {y}, 0.0], normal = [0.0, 1.0, 0.0], size = [0.5, 0.5] }}\nlayers = 3\n",
        a = 1.0 + n as f32 * dx,
        b = n as f32 * dx,
        y = lowest - dx
    );
    // g = 1 m/s²: a Bond number ρgR²/γ of about 5 at k = 1.4, so the drop sags but stays
    // compact unless the model leaves filaments (at 9.81 m/s² it spreads into a sheet one
    // particle thick whatever the model).
    let drop = Setup { duration: 1.5, gravity: -1.0, time_step: "adaptive", body, ..setup.clone() };
    let mut sim = drop.simulation();
    if sim.fluid().len() != shape.len() {
        return format!("– ({} particles, not {})", sim.fluid().len(), shape.len());
    }
    sim.set_positions(shape).expect("same count");
    sim.set_velocities(&vec![Vec3::ZERO; shape.len()]).expect("same count");
    match run(&mut sim, |_| {}) {
        Err(e) => format!("stopped: {e}"),
        Ok(_) => analysis::isolated_count(&positions(&sim), 2.0 * dx as f64).to_string(),
    }
}

// ---------------------------------------------------------------------------------------------

/// The mechanical (virial) pressure of a set of particles: the trace of the pair-force stress,
/// each pair's r_ij·f_ij shared between its two particles, plus the kinetic part,
///
///   P_i = n0·m·v_i²/3 + (n0/6)·Σ_j [(p_i + p_j)/(C·n0²)·(−r_ij·∇W_ij) − c·m²·S(r_ij)·r_ij].
///
/// The pressure force (PCISPH's −Σ_j (p_i + p_j)/(C n0²) ∇W_ij) and the cohesion force
/// (c·m²·S(r) along the pair) are both central and antisymmetric, so this is the stress whose
/// divergence they are: in a drop at rest its interior mean is the Laplace pressure 2γ/R with
/// no offset, whatever the packing. On the prototype lattice the pressure part is p itself;
/// the cohesion part is the −7γ/(kh) that the PCISPH pressure carries as an offset.
struct VirialProbe {
    n0: f64,
    mass: f64,
    /// c of water–water (N/kg²).
    c: f64,
    inv_c: f64,
    h: f32,
    kh: f32,
    kernel: sph_core::scene::KernelChoice,
    /// The fluid pair shape of the scene's model.
    shape: sph_core::interaction::InteractionShape,
}

impl VirialProbe {
    fn new(sim: &Simulation) -> Self {
        let info = sim.info();
        let h = sim.support_radius();
        let kh = sim.scene().simulation.interaction_ratio * h;
        Self {
            n0: info.rest_number_density as f64,
            mass: sim.phases().get(0).mass as f64,
            c: sim.coefficients().get(0, 0) as f64,
            inv_c: 1.0 / info.gradient_normalisation as f64,
            h,
            kh,
            kernel: info.kernel,
            shape: sim.model().interaction.expect("a drop with surface tension").shape,
        }
    }

    fn gradient(&self, rij: Vec3, r: f32) -> Vec3 {
        use sph_core::kernels::{CubicSpline, Kernel, Spiky};
        match self.kernel {
            sph_core::scene::KernelChoice::Cubic => CubicSpline::new(self.h).gradient(rij, r),
            sph_core::scene::KernelChoice::Poly6Spiky => Spiky::new(self.h).gradient(rij, r),
        }
    }

    /// Mean P_i over the particles `inside`. For `akinci2013` the curvature term acts only
    /// between particles within h of the surface, so no interior plane is crossed by it: it
    /// enters the interior stress through the pressure it balances.
    fn mean(&self, sim: &Simulation, inside: &[usize]) -> f64 {
        use sph_core::interaction::PairShape;
        use std::collections::HashMap;
        let f = sim.fluid();
        let cell = |p: Vec3| (p / self.kh).floor().as_ivec3();
        let mut grid: HashMap<sph_core::glam::IVec3, Vec<usize>> = HashMap::new();
        for (k, &p) in f.position.iter().enumerate() {
            grid.entry(cell(p)).or_default().push(k);
        }
        let (kh2, h2) = (self.kh * self.kh, self.h * self.h);
        let mut total = 0.0f64;
        for &i in inside {
            let xi = f.position[i];
            let (mut pair, pi) = (0.0f64, f.pressure[i] as f64);
            let home = cell(xi);
            for dz in -1..=1 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let Some(list) = grid.get(&(home + sph_core::glam::IVec3::new(dx, dy, dz))) else { continue };
                        for &j in list {
                            let rij = xi - f.position[j];
                            let r2 = rij.length_squared();
                            if j == i || r2 >= kh2 {
                                continue;
                            }
                            let r = r2.sqrt();
                            if r2 < h2 {
                                let g = self.gradient(rij, r);
                                pair -=
                                    (pi + f.pressure[j] as f64) * self.inv_c / (self.n0 * self.n0) * rij.dot(g) as f64;
                            }
                            pair -= self.c * self.mass * self.mass * self.shape.value(r) as f64 * r as f64;
                        }
                    }
                }
            }
            let kinetic = self.n0 * self.mass * f.velocity[i].length_squared() as f64 / 3.0;
            total += kinetic + self.n0 / 6.0 * pair;
        }
        total / inside.len() as f64
    }
}

/// The interior definitions the Young–Laplace table reports, as (label, depth below R in
/// units of kh, or a negative value −f for "within f·R of the centre"). The first is the one
/// fitted for γ: deeper than kh, every particle's whole cohesion neighbourhood is fluid, and
/// the 6Δx drop still has about a hundred such particles. The others show how much the choice
/// matters.
const INTERIORS: [(&str, f64); 3] = [("deeper than kh", 1.0), ("deeper than 2kh", 2.0), ("within R/2", -0.5)];

/// The figures of one relaxed droplet.
struct Droplet {
    particles: usize,
    /// (3V/4π)^⅓ with V = N/n0.
    radius: f64,
    /// Time-averaged mean pressure (Pa) of the particles inside each of [`INTERIORS`].
    interior_pressure: [f64; INTERIORS.len()],
    /// Particles in each average (at the last sample).
    interior: [usize; INTERIORS.len()],
    /// Time-averaged mechanical pressure ([`VirialProbe`]) of the first interior (Pa).
    mechanical: f64,
    outside: usize,
    history: History,
}

/// A number in [0, 1) drawn from `seed` (a golden-ratio sequence: evenly spread over
/// consecutive seeds).
fn carving_offset(seed: u64) -> f32 {
    (seed as f64 * 0.618_033_988_75).fract() as f32
}

/// Relaxes a lattice sphere of `cells`·Δx radius (jitter placement and melting kicks drawn
/// from `seed`) and averages its interior pressure over the second half of the run.
fn relaxed_droplet(setup: &Setup, cells: f32, seed: u64) -> Result<Droplet, String> {
    let dx = setup.dx;
    // Jittered (0.15Δx unless `--jitter`): a carved lattice keeps its cubic packing, whose
    // number density and so PCISPH pressure differ from a liquid's by as much as the Laplace
    // jump. (At 0.2Δx the 58k-particle drop has a pair close enough to be blown apart in the
    // first step.)
    // Each seed carves its own set of lattice shells: the radius asked for moves by up to
    // ±Δx/2 (the fit uses the radius of the particle count). A carved surface keeps traces of
    // the sites it cut (a per-radius bias of up to 12 % with one carving, docs/validation.md),
    // which only other carvings average out.
    let shells = carving_offset(seed) - 0.5;
    let body = lattice_sphere((cells + shells) * dx, jitter_argument().unwrap_or(0.15));
    let setup = Setup { body, seed, ..setup.clone() };
    let mut sim = setup.simulation();
    let frames = sim.frame_count();
    // `--melt F`: random, momentum-free velocity kicks of `--kick` Δx per frame over the
    // first fraction F of the run, so the drop forgets its initial packing. A frame is a fixed
    // number of capillary times (the caller scales fps), so the kicks are the same
    // dimensionless perturbation at every resolution.
    let melt_fraction = scalar_argument("--melt").unwrap_or(0.25) as f64;
    let kick = scalar_argument("--kick").unwrap_or(0.3) * dx * setup.fps;
    // The melt's length is a fraction of the full 100-frame run, so the reduced (75-frame) run
    // melts the drops alike and only settles and averages for less.
    let melt_frames = (melt_fraction * 100.0).round() as u64;
    let mut state = 0x5eed_u64 ^ cells.to_bits() as u64 ^ seed.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    let n0 = sim.info().rest_number_density as f64;
    let particles = sim.fluid().len();
    let radius = (3.0 * particles as f64 / (4.0 * std::f64::consts::PI * n0)).cbrt();
    let kh = setup.k as f64 * sim.support_radius() as f64;
    // Largest distance from the centroid of each interior.
    let reach = INTERIORS.map(|(_, d)| if d >= 0.0 { radius - d * kh } else { -d * radius });
    let mut sum = [0.0f64; INTERIORS.len()];
    let mut counted = [0usize; INTERIORS.len()];
    let mut interior = [0usize; INTERIORS.len()];
    let mut samples = 0usize;
    let probe = VirialProbe::new(&sim);
    let mut mechanical = 0.0f64;
    let mut melted = |sim: &mut Simulation| {
        if sim.frame() < melt_frames {
            // A random kick each frame, momentum-free, melts the initial packing.
            let mut v: Vec<Vec3> = sim.snapshot(false).velocity.iter().map(|v| Vec3::from(*v)).collect();
            let kicks = random_kicks(&mut state, v.len(), kick);
            let mean = kicks.iter().copied().sum::<Vec3>() / kicks.len() as f32;
            for (v, k) in v.iter_mut().zip(&kicks) {
                *v += *k - mean;
            }
            sim.set_velocities(&v).expect("one per particle");
        }
    };
    melted(&mut sim);
    let history = run_mut(&mut sim, &mut melted, |sim| {
        if sim.frame() * 2 > frames {
            let f = sim.fluid();
            let c = analysis::centroid(&f.position);
            let distance: Vec<f64> = f.position.iter().map(|p| (p.as_dvec3() - c).length()).collect();
            for (k, &reach) in reach.iter().enumerate() {
                let inside: Vec<usize> = (0..f.len()).filter(|&i| distance[i] < reach).collect();
                if !inside.is_empty() {
                    sum[k] += inside.iter().map(|&i| f.pressure[i] as f64).sum::<f64>() / inside.len() as f64;
                    counted[k] += 1;
                    if k == 0 {
                        mechanical += probe.mean(sim, &inside);
                    }
                }
                interior[k] = inside.len();
            }
            samples += 1;
        }
    })?;
    if samples == 0 || interior[0] == 0 {
        return Err(format!("no particle is deeper than kh = {kh:.4} m in a drop of radius {radius:.4} m"));
    }
    let outside = analysis::outside_main_body(&positions(&sim), 2.0 * dx as f64);
    // NaN for an interior no particle reached (a small drop at large k has none deeper than 2kh).
    let interior_pressure: [f64; INTERIORS.len()] =
        std::array::from_fn(|k| if counted[k] == 0 { f64::NAN } else { sum[k] / counted[k] as f64 });
    let mechanical = mechanical / samples as f64;
    Ok(Droplet { particles, radius, interior_pressure, interior, mechanical, outside, history })
}

/// The Young–Laplace fit at one resolution.
pub struct LaplaceFit {
    pub dx: f32,
    /// Measured γ over the γ asked for (unweighted fit of the seed means against 1/R), R² and
    /// intercept (Pa), from the mechanical (virial) pressure deeper than kh: the measurement.
    pub ratio: f64,
    pub r2: f64,
    pub intercept: f64,
    /// The same slope and R² from the PCISPH pressure deeper than kh (offset by the cohesion).
    pub pcisph_ratio: f64,
    pub pcisph_r2: f64,
    /// Drops that ran (radii × seeds) and radii fitted.
    pub drops: usize,
    pub radii: usize,
    /// Per radius (R/Δx): the seed-mean mechanical P_in·R/2 over the γ asked for (the
    /// through-the-origin reading of one radius).
    pub per_radius: Vec<(f32, f64)>,
}

/// Mean and standard error of the mean.
fn mean_and_error(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (mean, f64::NAN);
    }
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, (var / n).sqrt())
}

/// Young–Laplace: interior pressure of relaxed droplets against 1/R; the slope is 2γ.
///
/// The protocol is dimensionless, in capillary times t_c = √(ρΔx³/γ) and spacings: Δt =
/// 0.063 t_c, a frame 20 steps (1.26 t_c), 100 frames (75 with `quick`); melting kicks of
/// 0.3Δx per frame over the first quarter, the pressure averaged over the second half;
/// ν = 1.26 Δx²/t_c. So every resolution runs the same experiment in units of Δx and t_c.
/// `--seeds N` drops per radius (jitter placement and kicks), fitted on the seed means. The
/// measured γ is the slope of the mechanical pressure ([`VirialProbe`]) deeper than kh; the
/// table also fits the PCISPH pressure (offset by the −7γ/(kh)-like cohesion part) over three
/// interiors. Radii from 8Δx: a 6Δx drop has no particle farther than 1.2kh from the surface
/// and reads about 15 % above the line.
pub fn young_laplace(quick: bool) -> Vec<LaplaceFit> {
    young_laplace_of(quick, None)
}

/// A Young–Laplace run that a test fixes instead of the command line: model, k, radii in Δx
/// (one resolution, Δx = 0.01 m, unless `--spacings` says otherwise).
#[derive(Clone, Debug)]
pub struct LaplaceCase {
    pub model: &'static str,
    pub k: f32,
    pub radii: Vec<f32>,
}

/// [`young_laplace`] with `case`'s settings in place of their options.
pub fn young_laplace_of(quick: bool, case: Option<LaplaceCase>) -> Vec<LaplaceFit> {
    let gamma = 1.0f64;
    let resolutions: Vec<f32> =
        list_argument("--spacings").unwrap_or(if quick { vec![0.01] } else { vec![0.01, 0.005] });
    let radii: Vec<f32> = case
        .as_ref()
        .map(|c| c.radii.clone())
        .or_else(|| list_argument("--radii"))
        .unwrap_or(if quick { vec![8.0, 10.0] } else { vec![8.0, 10.0, 12.0, 14.0, 16.0] });
    // `--seeds N` drops per radius, or one count per radius (`--seeds 6,4,3,3,2`).
    let seed_list = list_argument("--seeds").unwrap_or(vec![2.0]);
    let seeds_for = |k: usize| seed_list.get(k).or(seed_list.last()).map_or(1, |&s| s.max(1.0) as u64);
    let seeds = seed_list.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ");
    let melt = scalar_argument("--melt").unwrap_or(0.25);
    let kick = scalar_argument("--kick").unwrap_or(0.3);
    let model = case
        .as_ref()
        .map(|c| c.model.to_string())
        .or_else(|| text_argument("--model"))
        .unwrap_or_else(|| "cosine".into());
    let interaction_ratio = case.as_ref().map(|c| c.k).or_else(|| scalar_argument("--k")).unwrap_or(1.4);
    println!(
        "\n### Young–Laplace ({model}, k = {interaction_ratio}, `surface_tension = {gamma}` N/m, discrete ratio {})\n",
        serde_json::from_value(serde_json::Value::String(model.clone()))
            .map_or(f64::NAN, |m| sph_core::calibration::surface_tension::discrete_ratio(m, interaction_ratio))
    );
    println!(
        "Capillary time t_c = √(ρΔx³/γ); Δt = 0.063 t_c, frame = 1.26 t_c, ν = 1.26 Δx²/t_c; kicks of {kick}Δx per frame over the first {melt} of the run; {seeds} seed(s) per radius. \
         p_in = mean pressure of the particles deeper than kh below R = (3N/(4πn0))^⅓ (also: deeper than 2kh, within R/2), averaged over the second half.\n"
    );
    let mut fits = Vec::new();
    for &dx in &resolutions {
        let scale = (dx / 0.01).powf(1.5);
        let duration = if quick { 3.0 } else { 4.0 } * scale;
        let setup = Setup {
            dt: 0.002 * scale,
            fps: 25.0 / scale,
            viscosity: scalar_argument("--nu").unwrap_or(4e-3 * (dx / 0.01).sqrt()),
            k: interaction_ratio,
            model: &model,
            ..Setup::zero_gravity(dx, duration, format!("surface_tension = {gamma}"), String::new())
        };
        let t_c = (1000.0 * (dx as f64).powi(3) / gamma).sqrt();
        println!(
            "Δx = {dx} m, t_c = {t_c:.3e} s, Δt = {:.3e} s, {} frames of {:.4} s:\n",
            setup.dt,
            (setup.duration * setup.fps).round(),
            1.0 / setup.fps
        );
        println!(
            "| R/Δx | seed | particles | R (m) | interior particles (kh / 2kh / R/2) | p_in (Pa), deeper than kh | deeper than 2kh | within R/2 | p_in·Δx/γ | mechanical P_in (Pa), deeper than kh | outside main body | E_kin/E_peak at ¼ ½ ¾ 1 |"
        );
        println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
        // Per radius: the mean 1/R of its seeds (each carves its own radius) and the p_in of
        // each seed for each interior.
        let mut per_radius: Vec<(f32, f64, Vec<Vec<f64>>)> = Vec::new();
        let mut drops = 0;
        for (k, &cells) in radii.iter().enumerate() {
            let (mut inv_r, mut values) = (0.0, Vec::new());
            for seed in 1..=seeds_for(k) {
                let started = std::time::Instant::now();
                match relaxed_droplet(&setup, cells, seed) {
                    Ok(d) => {
                        println!(
                            "| {cells} | {seed} | {} | {:.4} | {} / {} / {} | {:.2} | {:.2} | {:.2} | {:.4} | {:.2} | {} | {} ({:.0} s) |",
                            d.particles,
                            d.radius,
                            d.interior[0],
                            d.interior[1],
                            d.interior[2],
                            d.interior_pressure[0],
                            d.interior_pressure[1],
                            d.interior_pressure[2],
                            d.interior_pressure[0] * dx as f64 / gamma,
                            d.mechanical,
                            d.outside,
                            d.history.summary(),
                            started.elapsed().as_secs_f64()
                        );
                        inv_r += 1.0 / d.radius;
                        let mut v = d.interior_pressure.to_vec();
                        v.push(d.mechanical);
                        values.push(v);
                        drops += 1;
                    }
                    Err(e) => println!("| {cells} | {seed} | – | – | – | – | – | – | – | – | – | stopped: {e} |"),
                }
            }
            if !values.is_empty() {
                per_radius.push((cells, inv_r / values.len() as f64, values));
            }
        }
        let inv_r: Vec<f64> = per_radius.iter().map(|r| r.1).collect();
        let kh = setup.k as f64 * 2.0 * dx as f64;
        println!(
            "\n| interior | p_in per R/Δx, mean ± s.e. over seeds (Pa) | slope (Pa·m) | γ ÷ γ asked | R² | intercept | weighted by 1/s.e.²: γ ÷ γ asked, R² |"
        );
        println!("|---|---|---|---|---|---|---|");
        let labels = INTERIORS.map(|(label, _)| format!("PCISPH p, {label}"));
        let mut fit_of = Vec::new();
        for (k, label) in labels.iter().chain([&"mechanical P, deeper than kh".to_string()]).enumerate() {
            let stats: Vec<(f64, f64)> =
                per_radius.iter().map(|r| mean_and_error(&r.2.iter().map(|v| v[k]).collect::<Vec<_>>())).collect();
            let means: Vec<f64> = stats.iter().map(|s| s.0).collect();
            if means.iter().any(|m| !m.is_finite()) {
                println!("| {label} | – (a drop has no particle this deep) | – | – | – | – | – |");
                fit_of.push(analysis::LinearFit { slope: f64::NAN, intercept: f64::NAN, r2: f64::NAN });
                continue;
            }
            let fit = analysis::linear_fit(&inv_r, &means);
            let listed: Vec<String> = per_radius
                .iter()
                .zip(&stats)
                .map(
                    |(r, (m, e))| {
                        if e.is_finite() { format!("{}: {m:.2} ± {e:.2}", r.0) } else { format!("{}: {m:.2}", r.0) }
                    },
                )
                .collect();
            let weighted = if stats.iter().all(|s| s.1.is_finite() && s.1 > 0.0) {
                let w: Vec<f64> = stats.iter().map(|s| 1.0 / (s.1 * s.1)).collect();
                let fit = analysis::weighted_linear_fit(&inv_r, &means, &w);
                format!("{:.3}, {:.4}", fit.slope / 2.0 / gamma, fit.r2)
            } else {
                "–".into()
            };
            println!(
                "| {label} | {} | {:.4} | {:.3} | {:.4} | {:.1} Pa = {:.2} γ/(kh) | {weighted} |",
                listed.join(", "),
                fit.slope,
                fit.slope / 2.0 / gamma,
                fit.r2,
                fit.intercept,
                fit.intercept / (gamma / kh)
            );
            fit_of.push(fit);
        }
        let (pcisph, mechanical) = (&fit_of[0], &fit_of[INTERIORS.len()]);
        fits.push(LaplaceFit {
            dx,
            ratio: mechanical.slope / 2.0 / gamma,
            r2: mechanical.r2,
            intercept: mechanical.intercept,
            pcisph_ratio: pcisph.slope / 2.0 / gamma,
            pcisph_r2: pcisph.r2,
            drops,
            radii: per_radius.len(),
            per_radius: per_radius
                .iter()
                .map(|r| {
                    (r.0, r.2.iter().map(|v| v[INTERIORS.len()]).sum::<f64>() / r.2.len() as f64 / r.1 / 2.0 / gamma)
                })
                .collect(),
        });
        println!();
    }
    fits
}

/// l = 2 oscillation of a droplet started with the velocity field ∇[(2z² − x² − y²)/2].
///
/// The example's command line varies the run (defaults in brackets, `quick` first):
/// `--cells` drop radius in Δx [6, 10], `--duration` s after the start of the oscillation
/// [4, 5], `--amplitude` a/ω of the velocity field a·(−x, −y, 2z) [0.03: D_z peaks near 0.15],
/// `--nu` m²/s [3e-4], `--dt` s [2e-3], `--k` interaction ratio [1.4], `--model` [cosine],
/// `--jitter` of the lattice in Δx [0], `--seed` of the kicks [0] and `--seeds` runs averaged
/// [1], `--melt-time` s of random momentum- and spin-free kicks of `--kick` Δx per frame [0.3]
/// before the oscillation starts [1], then `--settle` s without kicks [1]; `--stir` Δx per
/// frame of such kicks during the oscillation [0]; `--fit-until` s fits only the start of
/// the record [all]; `--trace` prints D_z and the kinetic energies every 0.2 s and `--csv
/// FILE` writes them per frame. Returns ω measured / ω(γ asked) (of the mean over seeds).
pub fn oscillation(quick: bool) -> Option<f64> {
    oscillation_of(quick, None)
}

/// A run that a test fixes instead of the command line: model, drop radius in Δx, duration
/// after the start of the oscillation (s), seeds averaged.
#[derive(Clone, Copy, Debug)]
pub struct OscillationCase {
    pub model: &'static str,
    pub cells: f32,
    pub duration: f32,
    pub seeds: u64,
}

/// [`oscillation`] with `case`'s settings in place of their options.
pub fn oscillation_of(quick: bool, case: Option<OscillationCase>) -> Option<f64> {
    let gamma = 1.0f64;
    let dx = 0.01f32;
    let cells = case.map(|c| c.cells).or_else(|| scalar_argument("--cells")).unwrap_or(if quick { 6.0 } else { 10.0 });
    let duration =
        case.map(|c| c.duration).or_else(|| scalar_argument("--duration")).unwrap_or(if quick { 4.0 } else { 5.0 });
    let amplitude = scalar_argument("--amplitude").unwrap_or(0.03) as f64;
    // A jittered lattice releases energy ∝ 1/Δt² in its first step (about 0.1 J at 2 ms and
    // 7.6 J at 0.5 ms for 0.2Δx, against a surface energy of 0.125 J at 10Δx) and at low ν
    // leaves a steady flow that stretches the drop (docs/validation.md); the melt kicks
    // disorder a plain lattice instead.
    let jitter = jitter_argument().unwrap_or(0.0);
    // An unmelted lattice answers a small kick like an elastic solid (docs/validation.md).
    let melt_time = scalar_argument("--melt-time").unwrap_or(1.0);
    let settle = scalar_argument("--settle").unwrap_or(1.0);
    // Kick sizes in Δx per frame.
    let kick_per_frame = scalar_argument("--kick").unwrap_or(0.3);
    let stir_per_frame = scalar_argument("--stir").unwrap_or(0.0);
    let model =
        case.map(|c| c.model.to_string()).or_else(|| text_argument("--model")).unwrap_or_else(|| "cosine".into());
    let base = Setup::zero_gravity(
        dx,
        melt_time + settle + duration,
        format!("surface_tension = {gamma}"),
        lattice_sphere(cells * dx, jitter),
    );
    let setup = Setup {
        viscosity: scalar_argument("--nu").unwrap_or(3e-4),
        dt: scalar_argument("--dt").unwrap_or(base.dt),
        k: scalar_argument("--k").unwrap_or(base.k),
        model: &model,
        ..base
    };
    let first = setup.simulation();
    let fps = first.scene().simulation.fps as f64;
    let melt_frames = (melt_time as f64 * fps).round() as u64;
    let start_frame = ((melt_time + settle) as f64 * fps).round() as u64;
    let frame_time = 1.0 / fps as f32;
    let (kick, stir) = (kick_per_frame * dx / frame_time, stir_per_frame * dx / frame_time);
    let n = first.fluid().len();
    let n0 = first.info().rest_number_density as f64;
    drop(first);
    let radius = (3.0 * n as f64 / (4.0 * std::f64::consts::PI * n0)).cbrt();
    let omega_theory = (8.0 * gamma / (1000.0 * radius.powi(3))).sqrt();
    // The polar stretch would peak near 2a/ω: a = 0.1ω gives about 20 % (2.4Δx at R = 12Δx).
    // At a few per cent particles move less than a spacing and the drop answers like an
    // elastic lattice, not a liquid; an unmelted start also releases far more energy than the
    // kick (docs/validation.md).
    let a = (amplitude * omega_theory) as f32;
    // `--seeds N`: N runs whose kicks differ (seeds `--seed` … `--seed` + N − 1); under
    // `--stir` each run's D_z carries the stirring's noise, which the mean over runs cuts by √N
    // while the l = 2 signal, started alike, stays.
    let first_seed = scalar_argument("--seed").unwrap_or(0.0) as u64;
    // One melt is one random packing, and the frequency depends on it: single seeds of the
    // quick 6Δx drop read 0.92–1.14 (docs/validation.md), so `quick` fits the mean of four.
    let seeds = case.map_or_else(
        || (scalar_argument("--seeds").unwrap_or(if quick { 4.0 } else { 1.0 }) as u64).max(1),
        |c| c.seeds.max(1),
    );
    println!(
        "\n### Oscillating droplet ({model}, k = {}, `surface_tension = {gamma}` N/m, R = {radius:.4} m = {:.1}Δx, {n} particles, ν = {}, Δt = {}, jitter {jitter}Δx, a = {amplitude}ω, melt {melt_time} s + settle {settle} s, stir {stir_per_frame}Δx/frame, seeds {first_seed}…{})\n",
        setup.k,
        radius / dx as f64,
        setup.viscosity,
        setup.dt,
        first_seed + seeds - 1
    );
    println!(
        "| seed | ω measured (rad/s) | ω = √(8γ/ρR³) (rad/s) | ratio | γ that ω implies ÷ γ asked | decay β (1/s) | 5ν/R² (1/s) | fit explains | peak abs(D_z) | outside main body | E_kin/E_peak at ¼ ½ ¾ 1 |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    // `--fit-until T`: fit only the first T seconds of the oscillation.
    let fit_until = scalar_argument("--fit-until").map_or(f64::INFINITY, |v| v as f64);
    let damping = 5.0 * setup.viscosity as f64 / (radius * radius);
    let row = |label: &str, fit: &analysis::Oscillation, peak: f64, tail: &str| {
        println!(
            "| {label} | {:.4} | {omega_theory:.4} | {:.3} | {:.3} | {:.3} | {damping:.3} | {:.1} % | {peak:.3} | {tail} |",
            fit.omega,
            fit.omega / omega_theory,
            (fit.omega / omega_theory).powi(2),
            fit.decay,
            fit.explained * 100.0,
        );
    };
    let (mut times, mut traces) = (Vec::new(), Vec::new());
    let mut single = None;
    for seed in first_seed..first_seed + seeds {
        let mut sim = setup.simulation();
        let mut state = 0x5eed_u64 ^ cells.to_bits() as u64 ^ seed.wrapping_mul(0x9e37_79b9_7f4a_7c15);
        let (mut t, mut d, mut energy) = (Vec::new(), Vec::new(), Vec::new());
        let mut step = |sim: &mut Simulation| {
            let frame = sim.frame();
            let size = if frame < melt_frames {
                kick
            } else if frame > start_frame {
                stir
            } else {
                0.0
            };
            if size > 0.0 {
                kick_randomly(sim, &mut state, size);
            } else if frame == start_frame {
                if std::env::args().any(|a| a == "--structure") {
                    print_structure(sim, radius, dx as f64);
                }
                // The l = 2 field about the centroid, on top of what is left of the melt (less
                // any drift or spin, which would turn the drop's axis away from z).
                let p = snapshot_positions(sim);
                let c = p.iter().copied().sum::<Vec3>() / p.len() as f32;
                let velocities: Vec<Vec3> = sim.snapshot(false).velocity.iter().map(|v| Vec3::from(*v)).collect();
                let rest = without_rigid_motion(&p, &velocities);
                let v: Vec<Vec3> = rest
                    .iter()
                    .zip(&p)
                    .map(|(v, p)| *v + a * Vec3::new(c.x - p.x, c.y - p.y, 2.0 * (p.z - c.z)))
                    .collect();
                sim.set_velocities(&v).expect("one per particle");
            }
            if frame >= start_frame {
                t.push(sim.time());
                d.push(analysis::axis_deformation(&sim.fluid().position, 2));
                energy.push(affine_kinetic_energy(sim));
            }
        };
        step(&mut sim);
        let result = run_mut(&mut sim, &mut step, |_| {});
        if std::env::args().any(|a| a == "--trace") {
            let samples: Vec<String> = d.iter().step_by(5).map(|v| format!("{v:.3}")).collect();
            println!("seed {seed}, D_z every 0.2 s: {}\n", samples.join(" "));
            let samples: Vec<String> =
                energy.iter().step_by(5).map(|(e, a, m, r)| format!("{e:.2e}/{a:.1e}/{m:.1e}/{r:.1e}")).collect();
            println!("E_kin / affine / mean velocity / rigid rotation (J) every 0.2 s: {}\n", samples.join(" "));
        }
        if let Some(path) = text_argument("--csv") {
            // One file per seed when there are several: FILE.SEED.
            let path = if seeds > 1 { format!("{path}.{seed}") } else { path };
            let csv: String = t
                .iter()
                .zip(&d)
                .zip(&energy)
                .map(|((t, d), (e, a, m, r))| format!("{t:.4},{d:.6},{e:.6e},{a:.6e},{m:.6e},{r:.6e}\n"))
                .collect();
            std::fs::write(&path, format!("t,d_z,e_kin,e_affine,e_mean,e_rotation\n{csv}"))
                .unwrap_or_else(|e| panic!("cannot write {path}: {e}"));
        }
        let window = t.iter().take_while(|&&s| s - t.first().copied().unwrap_or(0.0) <= fit_until + 1e-9).count();
        let peak = peak_abs(&d);
        match (result, analysis::fit_damped_oscillation(&t[..window], &d[..window])) {
            (Err(e), _) => {
                println!("| {seed} | stopped: {e} |");
                return None;
            }
            (Ok(_), None) => {
                let samples: Vec<String> = d.iter().step_by(10).map(|v| format!("{v:.3}")).collect();
                println!("| {seed} | no oscillation could be fitted; D_z every 0.4 s: {} |", samples.join(" "));
            }
            (Ok(history), Some(fit)) => {
                let outside = analysis::outside_main_body(&positions(&sim), 2.0 * dx as f64);
                row(&seed.to_string(), &fit, peak, &format!("{outside} | {}", history.summary()));
                single = Some(fit.omega / omega_theory);
            }
        }
        if times.is_empty() {
            times = t[..window].to_vec();
        }
        traces.push(d[..window].to_vec());
    }
    if seeds == 1 {
        return single;
    }
    let len = traces.iter().map(Vec::len).min().unwrap_or(0);
    let mean: Vec<f64> = (0..len).map(|k| traces.iter().map(|d| d[k]).sum::<f64>() / seeds as f64).collect();
    match analysis::fit_damped_oscillation(&times[..len], &mean) {
        Some(fit) => {
            row(&format!("mean of {seeds}"), &fit, peak_abs(&mean), "– | –");
            Some(fit.omega / omega_theory)
        }
        None => {
            println!("| mean of {seeds} | no oscillation could be fitted |");
            None
        }
    }
}

/// The largest |y|.
fn peak_abs(y: &[f64]) -> f64 {
    y.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// One ratio of the contact-angle sweep or one asked angle, degrees.
#[derive(Clone, Copy, Debug)]
pub struct ContactRow {
    /// c_σβ/c_ββ as the scene resolved it.
    pub ratio: f32,
    /// What the measured (default), vacuum and paper relations predict at that ratio.
    pub predicted: [f64; 3],
    /// Mean of the advancing and receding runs, each the mean of cap and sphere fit.
    pub measured: f64,
    /// |receding − advancing|.
    pub hysteresis: f64,
}

/// One run of the sweep: ratio, receding (else advancing), cap and sphere-fit angles.
pub use sph_core::calibration::contact_angle::SweepRun as ContactRun;

/// θ (degrees) that `relation` predicts at c̄_σβ/c̄_ββ = `ratio`; NaN where it has none.
pub fn predicted_angle(relation: sph_core::calibration::wetting::WettingRelation, ratio: f64) -> f64 {
    sph_core::calibration::wetting::contact_angle(relation, ratio, 1.0).map_or(f64::NAN, |a| a.degrees)
}

/// How a contact-angle run vibrates its drop to free the contact line: random, momentum-free
/// velocity kicks of `kick`·Δx per frame (each component uniform in ±kick·Δx·fps m/s) from
/// the start, falling linearly to 0 over `anneal` s, in a run of `duration` s over a plate
/// with wall friction `wall_nu`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Agitation {
    pub kick: f32,
    pub anneal: f32,
    pub duration: f32,
    pub wall_nu: f32,
}

impl Agitation {
    /// The sweep's protocol: 1Δx per frame over 2 s of a 4 s run (1.5 of 3 with `quick`),
    /// frictionless plate.
    pub fn standard(quick: bool) -> Self {
        let duration = if quick { 3.0 } else { 4.0 };
        Self { kick: 1.0, anneal: 0.5 * duration, duration, wall_nu: 0.0 }
    }

    /// For strong adhesion, where the standard kicks leave the lines pinned (hysteresis 16° at
    /// c_σβ/c_ββ = 0.85, 38° at 0.9): twice the kicks over 5 s of a 7 s run. The plate gets
    /// friction 1e-3 m²/s because a frictionless plate under these kicks lets the flat start
    /// run away through Algorithm 1's wall term (docs/validation.md).
    pub fn strong() -> Self {
        Self { kick: 2.0, anneal: 5.0, duration: 7.0, wall_nu: 1e-3 }
    }

    /// The protocol for c_σβ/c_ββ = `ratio`: strong from [`STRONG_ADHESION_RATIO`] on.
    pub fn for_ratio(ratio: f32, quick: bool) -> Self {
        if ratio >= STRONG_ADHESION_RATIO { Self::strong() } else { Self::standard(quick) }
    }
}

/// The ratio from which the sweep vibrates with [`Agitation::strong`]: the first of the
/// standard sweep's ratios whose hysteresis passed 10°.
pub const STRONG_ADHESION_RATIO: f32 = 0.85;

/// Contact angle of a drop on a plate, started flatter (advancing) and taller (receding) than
/// expected, as spherical caps of one volume (a hemisphere of radius 15Δx) on a 3-layer plate
/// (3Δx ≥ kh), for given c_σβ/c_ββ (the sweep behind the measured calibration) or for asked
/// angles (`contact_angle_deg`, converted by the scene's default relation: ask θ, get θ?).
///
/// Command-line options of the example: `--ratios 0.25,0.5` the coefficients, or `--angles
/// 60,90` the angles to ask for; `--offset D` the starts' distance from their middle [25°],
/// which is the asked angle, or for a ratio `--centre C` above the vacuum prediction [15°; 45°
/// itself from ratio 1 on]; `--cells R` the hemisphere's radius in Δx [15]; `--protocol
/// standard|strong|auto` the
/// [`Agitation`] [auto: [`Agitation::for_ratio`]], whose parts `--agitate K` (kicks of K·Δx
/// per frame; 0: none, and the lines pin), `--agitate-time S`, `--duration S` and `--wall-nu
/// N` override; `--seed N` the kicks' generator [1]. `quick`: the angle 90° only.
pub fn contact_angles(quick: bool) -> (Vec<ContactRow>, Vec<ContactRun>) {
    contact_angles_of(quick, None)
}

/// [`contact_angles`] for the one angle `asked` (degrees) in place of `--angles`/`--ratios`.
pub fn contact_angles_of(quick: bool, asked: Option<f64>) -> (Vec<ContactRow>, Vec<ContactRun>) {
    let mut runs = Vec::new();
    use sph_core::calibration::wetting::WettingRelation;
    let dx = 0.01f32;
    let c_fluid = -1400.0f32;
    let cells = scalar_argument("--cells").unwrap_or(15.0);
    let radius = cells * dx;
    let volume = 2.0 / 3.0 * std::f32::consts::PI * radius.powi(3);
    // (c_σβ/c_ββ, None) or (0, Some(asked θ)): the scene resolves the ratio of an asked angle.
    let cases: Vec<(f32, Option<f64>)> = match (list_argument("--angles"), list_argument("--ratios")) {
        _ if asked.is_some() => vec![(0.0, asked)],
        (Some(angles), _) => angles.into_iter().map(|t| (0.0, Some(t as f64))).collect(),
        (None, Some(ratios)) => ratios.into_iter().map(|r| (r, None)).collect(),
        (None, None) if quick => vec![(0.0, Some(90.0))],
        (None, None) => [
            0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.875, 0.9,
            0.925, 0.95, 1.0, 1.1, 1.2,
        ]
        .map(|r| (r, None))
        .to_vec(),
    };
    let protocol = text_argument("--protocol").unwrap_or_else(|| "auto".into());
    let protocol_for = |ratio: f32| {
        let base = match protocol.as_str() {
            "standard" => Agitation::standard(quick),
            "strong" => Agitation::strong(),
            "auto" => Agitation::for_ratio(ratio, quick),
            other => panic!("--protocol {other}: expected standard, strong or auto"),
        };
        let duration = scalar_argument("--duration").unwrap_or(base.duration);
        Agitation {
            kick: scalar_argument("--agitate").unwrap_or(base.kick),
            anneal: scalar_argument("--agitate-time").unwrap_or(base.anneal.min(duration)),
            duration,
            wall_nu: scalar_argument("--wall-nu").unwrap_or(base.wall_nu),
        }
    };
    let offset = scalar_argument("--offset").unwrap_or(25.0) as f64;
    // The starts straddle the vacuum prediction plus this much, near where the drops end
    // (the sweep's mean offset from the vacuum relation, +15.6°), so that neither start has
    // much farther to travel than the other.
    let centre = scalar_argument("--centre").unwrap_or(15.0) as f64;
    let seed = scalar_argument("--seed").unwrap_or(1.0) as u64;
    println!(
        "\n### Contact angle (cosine, k = 1.4, c_ββ = {c_fluid}, drop volume of a {cells}Δx hemisphere, 3-layer plate, starts ±{offset}° about the asked θ, or for a ratio about vacuum θ {centre:+}°, protocol {protocol})\n",
    );
    println!(
        "Angle through the fluid, mean over the last second; cap = 2·atan(height/base radius), sphere = fit to the outer layer above kh \
         (none, NaN, where more than 1 % of the particles end outside the main body); \
         trace = mean of cap and sphere angle at ¼ ½ ¾ 1 of the run; drift = its slope over the last second.\n"
    );
    println!(
        "| c_σβ/c_ββ | vacuum θ | paper θ | kicks (Δx/frame), over, run, plate ν | start | start θ | cap θ | sphere θ | trace at ¼ ½ ¾ 1 | drift | outside main body | E_kin/E_peak at ¼ ½ ¾ 1 |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut rows = Vec::new();
    for &(given_ratio, asked) in &cases {
        let adhesion = match asked {
            Some(theta) => format!("contact_angle_deg = {theta}"),
            None => format!("c = {}", given_ratio * c_fluid),
        };
        // From c_σβ/c_ββ = 1 on the vacuum relation is at full wetting while the drops end at
        // 25–42° (docs/validation.md): there the starts straddle 45°.
        let middle = asked.unwrap_or_else(|| {
            if given_ratio < 1.0 { predicted_angle(WettingRelation::Vacuum, given_ratio as f64) + centre } else { 45.0 }
        });
        // The drop started as a cap of `start` degrees.
        let setup = |start: f64, agitation: Agitation| {
            // A sphere of radius R_s with its centre R_s·cos θ below the plate is a cap of
            // angle θ; R_s keeps the volume.
            let cos = (start as f32).to_radians().cos();
            let cap = std::f32::consts::PI / 3.0 * (2.0 + cos) * (1.0 - cos).powi(2);
            let sphere_radius = (volume / cap).cbrt();
            let body = format!(
                "[[phase]]\nname = \"plate\"\nkind = \"solid\"\nviscosity = {wall_nu}\n\
                 [[interaction]]\nphases = [\"water\", \"plate\"]\n{adhesion}\n\
                 [[solid]]\nphase = \"plate\"\nshape = {{ type = \"plane\", point = [0.0, 0.0, 0.0], normal = [0.0, 1.0, 0.0], size = [{plate}, {plate}] }}\nlayers = 3\n\
                 [[fluid]]\nphase = \"water\"\nshape = {{ type = \"sphere\", centre = [0.0, {y}, 0.0], radius = {sphere_radius} }}\n",
                wall_nu = agitation.wall_nu,
                // Wider than the whole sphere: fluid is only removed behind the plate's
                // rectangle, so a flat cap's sphere must not reach past its edge.
                plate = (2.0 * (sphere_radius + 5.0 * dx)).max(0.7),
                // Lattice layers at (j + ½)Δx above the plate, one spacing from its first
                // particle layer, as in the bulk: a layer on the surface itself would start
                // 0.5Δx from the wall particles and be blown off by the first pressure solve.
                y = ((-sphere_radius * cos / dx - 0.5).round() + 0.5) * dx,
            );
            Setup { viscosity: 2e-3, ..Setup::zero_gravity(dx, agitation.duration, format!("c = {c_fluid}"), body) }
        };
        // The ratio an asked angle resolves to picks the protocol.
        let ratio = match asked {
            Some(_) => {
                let table = setup(middle, Agitation::standard(quick)).simulation().coefficients().clone();
                table.get(0, 1) / table.get(0, 0)
            }
            None => given_ratio,
        };
        let agitation = protocol_for(ratio);
        let Agitation { kick: agitate, anneal: agitate_time, duration, wall_nu } = agitation;
        let protocol_cell = format!("{agitate}, {agitate_time} s, {duration} s, {wall_nu}");
        let mut means = Vec::new();
        for (label, start) in [("advancing", (middle - offset).max(20.0)), ("receding", (middle + offset).min(160.0))] {
            let mut sim = setup(start, agitation).simulation();
            let predicted = |r: WettingRelation| predicted_angle(r, ratio as f64);
            let (vacuum, paper) = (predicted(WettingRelation::Vacuum), predicted(WettingRelation::Paper));
            let frames = sim.frame_count();
            let fps = sim.scene().simulation.fps as u64;
            let kh = 1.4 * sim.support_radius() as f64;
            let (mut cap_sum, mut sphere_sum, mut samples) = (0.0, 0.0, 0u32);
            let (mut t, mut trace) = (Vec::new(), Vec::new());
            // `--agitate`: kicks free of momentum and of angular momentum about the drop's
            // centroid, as the Young–Laplace melt, their size falling linearly to 0.
            let case_bits = asked.map_or(given_ratio, |theta| theta as f32).to_bits() as u64;
            let mut state = 0x0c0a_u64 ^ seed ^ case_bits << 8 ^ (label.len() as u64) << 40;
            let kick = agitate * dx * fps as f32;
            let mut agitated = |sim: &mut Simulation| {
                let size = kick * (1.0 - sim.time() as f32 / agitate_time).max(0.0);
                if size > 0.0 {
                    kick_randomly(sim, &mut state, size);
                }
            };
            agitated(&mut sim);
            let result = run_mut(&mut sim, &mut agitated, |sim| {
                let m = analysis::contact_angle(&sim.fluid().position, 0.0, dx as f64, kh);
                t.push(sim.time());
                trace.push(0.5 * (m.cap_deg + m.sphere_deg));
                if sim.frame() + fps > frames {
                    cap_sum += m.cap_deg;
                    sphere_sum += m.sphere_deg;
                    samples += 1;
                }
            });
            let row = match result {
                Err(e) => format!(
                    "| {ratio} | {vacuum:.1}° | {paper:.1}° | {protocol_cell} | {label} | {start:.0}° | – | – | – | – | – | stopped: {e} |"
                ),
                Ok(history) => {
                    let outside = analysis::outside_main_body(&positions(&sim), 2.0 * dx as f64);
                    // A drop that spread into a film and broke up (more than 1 % of its
                    // particles outside the main body) has no angle: the fits of its
                    // fragments mean nothing.
                    let broke_up = 100 * outside > sim.fluid().len();
                    let (cap, sphere) = if broke_up {
                        (f64::NAN, f64::NAN)
                    } else {
                        (cap_sum / samples as f64, sphere_sum / samples as f64)
                    };
                    runs.push(ContactRun {
                        ratio: ratio as f64,
                        receding: label == "receding",
                        cap_deg: cap,
                        sphere_deg: sphere,
                    });
                    means.push((cap + sphere) / 2.0);
                    let n = trace.len();
                    let at = |f: f64| trace[((n - 1) as f64 * f) as usize];
                    let last = n.saturating_sub(fps as usize);
                    let (ts, angles): (Vec<f64>, Vec<f64>) =
                        t[last..].iter().zip(&trace[last..]).filter(|(_, a)| a.is_finite()).unzip();
                    let drift = analysis::linear_fit(&ts, &angles).slope;
                    format!(
                        "| {ratio} | {vacuum:.1}° | {paper:.1}° | {protocol_cell} | {label} | {start:.0}° | {cap:.1}° | {sphere:.1}° | {:.0}° / {:.0}° / {:.0}° / {:.0}° | {drift:+.1}°/s | {outside} | {} |",
                        at(0.25),
                        at(0.5),
                        at(0.75),
                        at(1.0),
                        history.summary()
                    )
                }
            };
            println!("{row}");
        }
        if means.len() == 2 {
            let predicted = WettingRelation::ALL.map(|r| predicted_angle(r, ratio as f64));
            rows.push(ContactRow {
                ratio,
                predicted,
                measured: (means[0] + means[1]) / 2.0,
                hysteresis: (means[1] - means[0]).abs(),
            });
        }
    }
    println!(
        "\n| c_σβ/c_ββ | measured θ (mean of advancing and receding, cap and sphere) | hysteresis | measured relation θ | error | vacuum θ | error | paper θ | error |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for row in &rows {
        let cells: Vec<String> = row.predicted.iter().map(|p| format!("{p:.1}° | {:+.1}°", row.measured - p)).collect();
        println!("| {:.4} | {:.1}° | {:.1}° | {} |", row.ratio, row.measured, row.hysteresis, cells.join(" | "));
    }
    (rows, runs)
}
