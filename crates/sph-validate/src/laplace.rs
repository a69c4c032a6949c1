//! Young–Laplace (docs/validation.md): the interior pressure of relaxed, melted droplets
//! against 1/R, whose slope is 2γ, so the surface tension a scene asks for can be checked
//! against the one it gets.

use crate::Options;
use crate::analysis;
use crate::args::{jitter_argument, list_argument, scalar_argument, text_argument};
use crate::setup::{History, Setup, lattice_sphere, positions, random_kicks, run_mut};
use sph_core::Simulation;
use sph_core::glam::Vec3;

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
            shape: sim.model().interaction.as_ref().expect("a drop with surface tension").shape,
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
pub fn young_laplace(options: Options) -> Vec<LaplaceFit> {
    young_laplace_of(options, None)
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
pub fn young_laplace_of(options: Options, case: Option<LaplaceCase>) -> Vec<LaplaceFit> {
    let quick = options.quick;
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
            // `--dt-factor F`: F times the calibration's step (docs/validation.md, "The time
            // step": at 2 the drops blow up).
            dt: 0.002 * scale * scalar_argument("--dt-factor").unwrap_or(1.0),
            fps: 25.0 / scale,
            viscosity: scalar_argument("--nu").unwrap_or(4e-3 * (dx / 0.01).sqrt()),
            k: interaction_ratio,
            model: &model,
            ..Setup::zero_gravity(options.backend, dx, duration, format!("surface_tension = {gamma}"), String::new())
        };
        let t_c = (1000.0 * (dx as f64).powi(3) / gamma).sqrt();
        println!(
            "Δx = {dx} m, t_c = {t_c:.3e} s, Δt = {:.3e} s, {} frames of {:.4} s:\n",
            setup.dt,
            (setup.duration * setup.fps).round(),
            1.0 / setup.fps
        );
        let (per_radius, drops) = run_drops(&setup, &radii, &seeds_for, gamma);
        let kh = setup.k as f64 * 2.0 * dx as f64;
        let fit_of = fit_interiors(&per_radius, gamma, kh);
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

/// One radius's drops: R/Δx, the mean 1/R of its seeds (each carves its own radius), and per
/// seed the p_in of each of [`INTERIORS`] followed by the mechanical P_in.
type RadiusRuns = (f32, f64, Vec<Vec<f64>>);

/// Relaxes `seeds_for(k)` drops of each radius `radii[k]` (in Δx) under `setup`, printing a
/// row per drop; returns the radii of which a drop ran, and how many drops ran.
fn run_drops(setup: &Setup, radii: &[f32], seeds_for: &impl Fn(usize) -> u64, gamma: f64) -> (Vec<RadiusRuns>, usize) {
    let dx = setup.dx;
    println!(
        "| R/Δx | seed | particles | R (m) | interior particles (kh / 2kh / R/2) | p_in (Pa), deeper than kh | deeper than 2kh | within R/2 | p_in·Δx/γ | mechanical P_in (Pa), deeper than kh | outside main body | E_kin/E_peak at ¼ ½ ¾ 1 |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut per_radius: Vec<RadiusRuns> = Vec::new();
    let mut drops = 0;
    for (k, &cells) in radii.iter().enumerate() {
        let (mut inv_r, mut values) = (0.0, Vec::new());
        for seed in 1..=seeds_for(k) {
            let started = std::time::Instant::now();
            match relaxed_droplet(setup, cells, seed) {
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
    (per_radius, drops)
}

/// Fits p_in against 1/R (slope 2γ) for each of [`INTERIORS`] and then the mechanical P_in,
/// printing a row per fit; a fit is NaN where a drop has no particle that deep.
fn fit_interiors(per_radius: &[RadiusRuns], gamma: f64, kh: f64) -> Vec<analysis::LinearFit> {
    let inv_r: Vec<f64> = per_radius.iter().map(|r| r.1).collect();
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
    fit_of
}
