//! The l = 2 oscillation of a droplet (docs/validation.md): a melted drop kicked into its
//! lowest shape mode must ring at the capillary frequency √(8γ/ρR³) of the γ it asks for.

use crate::Options;
use crate::analysis;
use crate::args::{jitter_argument, scalar_argument, text_argument};
use crate::setup::{
    History, Setup, kick_randomly, kinetic_energy, lattice_sphere, outer, positions, run_mut, snapshot_positions, spin,
    without_rigid_motion,
};
use sph_core::Simulation;
use sph_core::glam::{DMat3, DVec3, Vec3};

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
pub fn oscillation(options: Options) -> Option<f64> {
    oscillation_of(options, None)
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
pub fn oscillation_of(options: Options, case: Option<OscillationCase>) -> Option<f64> {
    let quick = options.quick;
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
        options.backend,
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
    let kicks = Kicks { cells, radius, dx, melt_frames, start_frame, kick, stir, a };
    for seed in first_seed..first_seed + seeds {
        let (sim, result, record) = ring(&setup, &kicks, seed);
        write_record(&record, seed, seeds);
        let Record { t, d, .. } = record;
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

/// What an l = 2 run does to its drop frame by frame: melting kicks of `kick` m/s until
/// `melt_frames`, the l = 2 field a·(−x, −y, 2z) at `start_frame`, stirring kicks of `stir`
/// m/s after it.
#[derive(Clone, Copy)]
struct Kicks {
    /// Drop radius in Δx (it seeds the kicks).
    cells: f32,
    /// The drop's radius (m) from its particle count, for `--structure`.
    radius: f64,
    dx: f32,
    melt_frames: u64,
    start_frame: u64,
    kick: f32,
    stir: f32,
    a: f32,
}

/// Per frame from the start of the oscillation: time, D_z, and the kinetic energies of
/// [`affine_kinetic_energy`].
struct Record {
    t: Vec<f64>,
    d: Vec<f64>,
    energy: Vec<(f64, f64, f64, f64)>,
}

/// One seed's run of `setup` under `kicks`: the simulation at its end, how the run ended, and
/// what it recorded.
fn ring(setup: &Setup, kicks: &Kicks, seed: u64) -> (Simulation, Result<History, String>, Record) {
    let Kicks { cells, radius, dx, melt_frames, start_frame, kick, stir, a } = *kicks;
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
            let v: Vec<Vec3> =
                rest.iter().zip(&p).map(|(v, p)| *v + a * Vec3::new(c.x - p.x, c.y - p.y, 2.0 * (p.z - c.z))).collect();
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
    (sim, result, Record { t, d, energy })
}

/// `--trace` and `--csv FILE` (FILE.SEED when there are several seeds): one seed's record.
fn write_record(record: &Record, seed: u64, seeds: u64) {
    let Record { t, d, energy } = record;
    if std::env::args().any(|a| a == "--trace") {
        let samples: Vec<String> = d.iter().step_by(5).map(|v| format!("{v:.3}")).collect();
        println!("seed {seed}, D_z every 0.2 s: {}\n", samples.join(" "));
        let samples: Vec<String> =
            energy.iter().step_by(5).map(|(e, a, m, r)| format!("{e:.2e}/{a:.1e}/{m:.1e}/{r:.1e}")).collect();
        println!("E_kin / affine / mean velocity / rigid rotation (J) every 0.2 s: {}\n", samples.join(" "));
    }
    if let Some(path) = text_argument("--csv") {
        let path = if seeds > 1 { format!("{path}.{seed}") } else { path };
        let csv: String = t
            .iter()
            .zip(d)
            .zip(energy)
            .map(|((t, d), (e, a, m, r))| format!("{t:.4},{d:.6},{e:.6e},{a:.6e},{m:.6e},{r:.6e}\n"))
            .collect();
        std::fs::write(&path, format!("t,d_z,e_kin,e_affine,e_mean,e_rotation\n{csv}"))
            .unwrap_or_else(|e| panic!("cannot write {path}: {e}"));
    }
}
