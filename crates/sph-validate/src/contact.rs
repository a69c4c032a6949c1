//! Contact angles (docs/validation.md): a drop on a plate, started flatter and taller than
//! where it should end and vibrated to free its contact line, for given coefficient ratios
//! (the sweep behind the measured wetting calibration) or for asked angles (ask θ, get θ?);
//! and the same drop left alone on a smooth wall ([`settle_unagitated`]), from caps or from a
//! sheet, a hemisphere and a column ([`asked_from_starts`], `validate -- starts`).

use crate::Options;
use crate::analysis;
use crate::args::{flag_argument, list_argument, scalar_argument, text_argument};
use crate::setup::{History, Setup, kick_randomly, positions, run_mut};
use sph_core::calibration::wetting::WettingRelation;
use sph_core::{BackendChoice, Simulation};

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
pub fn predicted_angle(relation: WettingRelation, ratio: f64) -> f64 {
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
/// N` override; `--nu N` the drop's kinematic viscosity [2e-3 m²/s]; `--seed N` the kicks'
/// generator [1]; `--dt S` the fixed step [0.002 s]; `--jitter J` the start lattice's disorder
/// [0]. `quick`: the angle 90° only.
pub fn contact_angles(options: Options) -> (Vec<ContactRow>, Vec<ContactRun>) {
    contact_angles_of(options, None)
}

/// [`contact_angles`] for the one angle `asked` (degrees) in place of `--angles`/`--ratios`.
pub fn contact_angles_of(options: Options, asked: Option<f64>) -> (Vec<ContactRow>, Vec<ContactRun>) {
    let quick = options.quick;
    let mut runs = Vec::new();
    let dx = 0.01f32;
    let c_fluid = -1400.0f32;
    let cells = scalar_argument("--cells").unwrap_or(15.0);
    let radius = cells * dx;
    let volume = 2.0 / 3.0 * std::f32::consts::PI * radius.powi(3);
    let cases = contact_cases(quick, asked);
    let protocol = text_argument("--protocol").unwrap_or_else(|| "auto".into());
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
        let viscosity = scalar_argument("--nu").unwrap_or(2e-3);
        let plate = Plate {
            backend: options.backend,
            dx,
            c_fluid,
            volume,
            adhesion,
            viscosity,
            simulation: String::new(),
            dt: scalar_argument("--dt").unwrap_or(0.002),
            jitter: scalar_argument("--jitter").unwrap_or(0.0),
        };
        // The ratio an asked angle resolves to picks the protocol.
        let ratio = match asked {
            Some(_) => resolved_ratio(&plate.setup(Start::Cap(middle), Agitation::standard(quick))),
            None => given_ratio,
        };
        let agitation = agitation_for(&protocol, ratio, quick);
        let Agitation { kick: agitate, anneal: agitate_time, duration, wall_nu } = agitation;
        let protocol_cell = format!("{agitate}, {agitate_time} s, {duration} s, {wall_nu}");
        let mut means = Vec::new();
        for (label, start) in [("advancing", (middle - offset).max(20.0)), ("receding", (middle + offset).min(160.0))] {
            let predicted = |r: WettingRelation| predicted_angle(r, ratio as f64);
            let (vacuum, paper) = (predicted(WettingRelation::Vacuum), predicted(WettingRelation::Paper));
            let case_bits = asked.map_or(given_ratio, |theta| theta as f32).to_bits() as u64;
            let state = 0x0c0a_u64 ^ seed ^ case_bits << 8 ^ (label.len() as u64) << 40;
            let row = match settle(&plate.setup(Start::Cap(start), agitation), agitation, state) {
                Err(e) => format!(
                    "| {ratio} | {vacuum:.1}° | {paper:.1}° | {protocol_cell} | {label} | {start:.0}° | – | – | – | – | – | stopped: {e} |"
                ),
                Ok(Settled { cap, sphere, t, trace, outside, fps, history, .. }) => {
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
    print_summary(&rows);
    (rows, runs)
}

/// A drop (Δx = 0.01 m, zero gravity) left alone, with no kicks and no plate friction, from
/// several starts.
#[derive(Clone, Debug, PartialEq)]
pub struct Unagitated {
    /// The water–plate coefficient: `c = …` or `contact_angle_deg = …`.
    pub adhesion: String,
    /// c_ββ.
    pub c_fluid: f32,
    /// The volume's hemisphere radius in Δx.
    pub cells: f32,
    pub starts: Vec<Start>,
    /// The drop's kinematic viscosity (m²/s).
    pub viscosity: f32,
    pub duration: f32,
    /// `simulation.boundary`.
    pub boundary: sph_core::wall::BoundaryMethod,
    /// The fixed time step (s); the calibration's is 2 ms.
    pub dt: f32,
    /// The start's lattice disordered by ±jitter·Δx (0: a perfect lattice).
    pub jitter: f32,
}

/// What one start of an [`Unagitated`] case ended as.
#[derive(Clone, Debug, PartialEq)]
pub struct Ended {
    /// The mean over the last second of the cap and sphere-fit angles (NaN: the drop broke
    /// up or left the plate), or why the run stopped.
    pub angle: Result<(f64, f64), String>,
    /// c_σβ/c_ββ as the scene resolved it.
    pub ratio: f32,
    /// The first and second particle layers on the plate at the end (None: the run stopped).
    pub layers: Option<[analysis::LayerMeasure; 2]>,
}

/// Each start of `case` settled.
pub fn settle_unagitated(options: Options, case: &Unagitated) -> Vec<Ended> {
    let dx = 0.01f32;
    let volume = 2.0 / 3.0 * std::f32::consts::PI * (case.cells * dx).powi(3);
    let plate = Plate {
        backend: options.backend,
        dx,
        c_fluid: case.c_fluid,
        volume,
        adhesion: case.adhesion.clone(),
        viscosity: case.viscosity,
        simulation: format!("boundary = \"{}\"\n", case.boundary.name()),
        dt: case.dt,
        jitter: case.jitter,
    };
    let agitation = Agitation { kick: 0.0, anneal: case.duration, duration: case.duration, wall_nu: 0.0 };
    // Every start has the same coefficients.
    let ratio = match case.starts.first() {
        Some(&start) => resolved_ratio(&plate.setup(start, agitation)),
        None => return Vec::new(),
    };
    case.starts
        .iter()
        .map(|&start| {
            let settled = settle(&plate.setup(start, agitation), agitation, 0);
            Ended { layers: settled.as_ref().ok().map(|s| s.layers), angle: settled.map(|s| (s.cap, s.sphere)), ratio }
        })
        .collect()
}

/// c_σβ/c_ββ as the scene of `setup` resolves its water–plate entry.
fn resolved_ratio(setup: &Setup) -> f32 {
    let sim = setup.simulation();
    let table = sim.coefficients();
    table.get(0, 1) / table.get(0, 0)
}

/// `validate -- starts`: asked angles (`--angles`, default 60,70,90,110,130,140) on a smooth
/// wall without agitation, each from a flat sheet, a hemisphere and a tall column
/// (`--starts sheet,hemisphere,column`), with `--cells R` [11], `--nu N` [2e-4], `--duration S`
/// [7], `--c-fluid C` [−1400], `--dt S` [0.002], `--jitter J` [0]: the table of
/// docs/validation.md, "Smooth walls"; `--layers` adds how the particles lie on the plate at
/// the end (the first two layers' counts, heights, areal densities and square and hexagonal
/// order, analysis::wall_layer).
pub fn asked_from_starts(options: Options) {
    if text_argument("--boundary").is_some() {
        panic!("--boundary: `starts` always runs on smooth walls (its table is theirs); leave the option out");
    }
    let angles = list_argument("--angles").unwrap_or_else(|| vec![60.0, 70.0, 90.0, 110.0, 130.0, 140.0]);
    let starts: Vec<Start> = text_argument("--starts")
        .unwrap_or_else(|| "sheet,hemisphere,column".into())
        .split(',')
        .map(|s| match s.trim() {
            "sheet" => Start::Sheet,
            "hemisphere" => Start::Cap(90.0),
            "column" => Start::Column,
            other => panic!("--starts: {other}: expected sheet, hemisphere or column"),
        })
        .collect();
    let cells = scalar_argument("--cells").unwrap_or(11.0);
    let c_fluid = scalar_argument("--c-fluid").unwrap_or(-1400.0);
    let labels: Vec<String> = starts.iter().map(Start::label).collect();
    println!(
        "\n### Asked angles on a smooth wall without agitation ({cells}Δx drop, c_ββ = {c_fluid}, starts {})\n",
        labels.join(", ")
    );
    println!("| asked θ | c_σβ/c_ββ | {} | mean | error | spread |", labels.join(" | "));
    let mut layer_rows = Vec::new();
    println!("|---|---|{}---|---|---|", "---|".repeat(starts.len()));
    for theta in angles {
        let case = Unagitated {
            adhesion: format!("contact_angle_deg = {theta}"),
            c_fluid,
            cells,
            starts: starts.clone(),
            viscosity: scalar_argument("--nu").unwrap_or(2e-4),
            duration: scalar_argument("--duration").unwrap_or(7.0),
            boundary: sph_core::wall::BoundaryMethod::Smooth,
            dt: scalar_argument("--dt").unwrap_or(0.002),
            jitter: scalar_argument("--jitter").unwrap_or(0.0),
        };
        let ended = settle_unagitated(options, &case);
        let angles: Vec<f64> =
            ended.iter().map(|e| e.angle.as_ref().map_or(f64::NAN, |(cap, sphere)| 0.5 * (cap + sphere))).collect();
        let cells: Vec<String> = ended
            .iter()
            .zip(&angles)
            .map(|(e, a)| match &e.angle {
                Err(why) => format!("stopped: {why}"),
                Ok(_) => format!("{a:.1}°"),
            })
            .collect();
        let finite: Vec<f64> = angles.iter().copied().filter(|a| a.is_finite()).collect();
        let mean = finite.iter().sum::<f64>() / finite.len().max(1) as f64;
        let spread = finite.iter().copied().fold(f64::MIN, f64::max) - finite.iter().copied().fold(f64::MAX, f64::min);
        println!(
            "| {theta}° | {:.4} | {} | {mean:.1}° | {:+.1}° | {spread:.1}° |",
            ended[0].ratio,
            cells.join(" | "),
            mean - theta as f64
        );
        if flag_argument("--layers") {
            layer_rows.extend(ended.iter().zip(&labels).filter_map(|(e, label)| {
                let [first, second] = e.layers?;
                Some(format!(
                    "| {theta}° | {label} | {} | {:.2}Δx | {:.3} | {:.2} | {:.2} | {} | {:.3} | {:.2} | {:.2} |",
                    first.count,
                    first.height,
                    first.areal_density,
                    first.square_order,
                    first.hexagonal_order,
                    second.count,
                    second.areal_density,
                    second.square_order,
                    second.hexagonal_order
                ))
            }));
        }
    }
    if !layer_rows.is_empty() {
        // `--layers`: how the particles lie on the plate at the end (analysis::wall_layer).
        println!(
            "\n| asked θ | start | first layer | its height | per Δx² | ψ4 | ψ6 | second layer | per Δx² | ψ4 | ψ6 |"
        );
        println!("|---|---|---|---|---|---|---|---|---|---|---|");
        for row in &layer_rows {
            println!("{row}");
        }
    }
}

/// The cases to run: (c_σβ/c_ββ, None) or (0, Some(asked θ)), for the scene resolves the
/// ratio of an asked angle.
fn contact_cases(quick: bool, asked: Option<f64>) -> Vec<(f32, Option<f64>)> {
    match (list_argument("--angles"), list_argument("--ratios")) {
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
    }
}

/// The [`Agitation`] `--protocol` names (`auto`: [`Agitation::for_ratio`]) for c_σβ/c_ββ =
/// `ratio`, with the parts its own options override.
fn agitation_for(protocol: &str, ratio: f32, quick: bool) -> Agitation {
    let base = match protocol {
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
}

/// One case's drop on its plate: every start has the same volume and adhesion.
struct Plate {
    backend: BackendChoice,
    dx: f32,
    /// c_ββ of the drop.
    c_fluid: f32,
    /// The drop's volume (m³).
    volume: f32,
    /// The water–plate `[[interaction]]` line.
    adhesion: String,
    /// The drop's kinematic viscosity (m²/s).
    viscosity: f32,
    /// Extra `[simulation]` lines (`boundary = "smooth"`).
    simulation: String,
    /// The fixed time step (s).
    dt: f32,
    /// The start's lattice disordered by ±jitter·Δx.
    jitter: f32,
}

/// How a drop starts on the plate, every start of one case holding the same volume.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    /// A spherical cap of this angle (degrees); 90° is a hemisphere.
    Cap(f64),
    /// A flat disc three particle layers thick.
    Sheet,
    /// An upright cylinder about four radii tall.
    Column,
}

impl Start {
    /// How tables name it.
    pub fn label(&self) -> String {
        match self {
            Start::Cap(theta) if *theta == 90.0 => "hemisphere".into(),
            Start::Cap(theta) => format!("{theta:.0}° cap"),
            Start::Sheet => "sheet".into(),
            Start::Column => "column".into(),
        }
    }
}

impl Plate {
    /// The drop started as `start`, vibrated by `agitation`.
    fn setup(&self, start: Start, agitation: Agitation) -> Setup<'static> {
        let Self { backend, dx, c_fluid, volume, ref adhesion, viscosity, jitter, .. } = *self;
        let pi = std::f32::consts::PI;
        // A cylinder standing on the plate, its height an odd number of spacings so that its
        // lattice (anchored at its centre) has layers at (j + ½)Δx above the plate.
        let cylinder = |height: f32| {
            let height = ((height / dx - 1.0) / 2.0).round().max(1.0) * 2.0 * dx + dx;
            let radius = (volume / (pi * height)).sqrt();
            (
                radius,
                format!(
                    "{{ type = \"cylinder\", base = [0.0, 0.0, 0.0], axis = [0.0, {height}, 0.0], radius = {radius} }}"
                ),
            )
        };
        let (extent, shape) = match start {
            Start::Cap(theta) => {
                // A sphere of radius R_s with its centre R_s·cos θ below the plate is a cap of
                // angle θ; R_s keeps the volume.
                let cos = (theta as f32).to_radians().cos();
                let cap = pi / 3.0 * (2.0 + cos) * (1.0 - cos).powi(2);
                let sphere_radius = (volume / cap).cbrt();
                // Lattice layers at (j + ½)Δx above the plate, one spacing from its first
                // particle layer, as in the bulk: a layer on the surface itself would start
                // 0.5Δx from the wall particles and be blown off by the first pressure solve.
                let y = ((-sphere_radius * cos / dx - 0.5).round() + 0.5) * dx;
                (sphere_radius, format!("{{ type = \"sphere\", centre = [0.0, {y}, 0.0], radius = {sphere_radius} }}"))
            }
            Start::Sheet => cylinder(3.0 * dx),
            Start::Column => cylinder(4.0 * (volume / (4.0 * pi)).cbrt()),
        };
        let body = format!(
            "[[phase]]\nname = \"plate\"\nkind = \"solid\"\nviscosity = {wall_nu}\n\
             [[interaction]]\nphases = [\"water\", \"plate\"]\n{adhesion}\n\
             [[solid]]\nphase = \"plate\"\nshape = {{ type = \"plane\", point = [0.0, 0.0, 0.0], normal = [0.0, 1.0, 0.0], size = [{plate}, {plate}] }}\nlayers = 3\n\
             [[fluid]]\nphase = \"water\"\nshape = {shape}\njitter = {jitter}\n",
            wall_nu = agitation.wall_nu,
            // Wider than the whole start: fluid is only removed behind the plate's
            // rectangle, so a flat cap's sphere must not reach past its edge.
            plate = (2.0 * (extent + 5.0 * dx)).max(0.7),
        );
        Setup {
            viscosity,
            dt: self.dt,
            simulation: self.simulation.clone(),
            ..Setup::zero_gravity(backend, dx, agitation.duration, format!("c = {c_fluid}"), body)
        }
    }
}

/// How one start ended.
struct Settled {
    /// Mean cap and sphere-fit angles over the last second; NaN for a drop that broke up.
    cap: f64,
    sphere: f64,
    /// Per frame: the time and the mean of cap and sphere angle.
    t: Vec<f64>,
    trace: Vec<f64>,
    /// Particles outside the main body at the end.
    outside: usize,
    fps: u64,
    history: History,
    /// The first and second particle layers on the plate at the end.
    layers: [analysis::LayerMeasure; 2],
}

/// Runs `setup` under `agitation`, its kicks drawn from `state`, measuring the angle each
/// frame.
fn settle(setup: &Setup, agitation: Agitation, mut state: u64) -> Result<Settled, String> {
    let dx = setup.dx;
    let mut sim = setup.simulation();
    let frames = sim.frame_count();
    let fps = sim.scene().simulation.fps as u64;
    let kh = 1.4 * sim.support_radius() as f64;
    let (mut cap_sum, mut sphere_sum, mut samples) = (0.0, 0.0, 0u32);
    let (mut t, mut trace) = (Vec::new(), Vec::new());
    // `--agitate`: kicks free of momentum and of angular momentum about the drop's
    // centroid, as the Young–Laplace melt, their size falling linearly to 0.
    let kick = agitation.kick * dx * fps as f32;
    let mut agitated = |sim: &mut Simulation| {
        let size = kick * (1.0 - sim.time() as f32 / agitation.anneal).max(0.0);
        if size > 0.0 {
            kick_randomly(sim, &mut state, size);
        }
    };
    agitated(&mut sim);
    let history = run_mut(&mut sim, &mut agitated, |sim| {
        let m = analysis::contact_angle(&sim.fluid().position, 0.0, dx as f64, kh);
        t.push(sim.time());
        trace.push(0.5 * (m.cap_deg + m.sphere_deg));
        if sim.frame() + fps > frames {
            cap_sum += m.cap_deg;
            sphere_sum += m.sphere_deg;
            samples += 1;
        }
    })?;
    let outside = analysis::outside_main_body(&positions(&sim), 2.0 * dx as f64);
    // A drop that spread into a film and broke up (more than 1 % of its particles outside
    // the main body) has no angle: the fits of its fragments mean nothing.
    let broke_up = 100 * outside > sim.fluid().len();
    let (cap, sphere) =
        if broke_up { (f64::NAN, f64::NAN) } else { (cap_sum / samples as f64, sphere_sum / samples as f64) };
    let end = positions(&sim);
    let layers =
        [analysis::wall_layer(&end, 0.0, dx as f64, 0.0, 1.0), analysis::wall_layer(&end, 0.0, dx as f64, 1.0, 2.0)];
    Ok(Settled { cap, sphere, t, trace, outside, fps, history, layers })
}

/// Per case: the measured angle against what each relation predicts.
fn print_summary(rows: &[ContactRow]) {
    println!(
        "\n| c_σβ/c_ββ | measured θ (mean of advancing and receding, cap and sphere) | hysteresis | measured relation θ | error | vacuum θ | error | paper θ | error |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for row in rows {
        let cells: Vec<String> = row.predicted.iter().map(|p| format!("{p:.1}° | {:+.1}°", row.measured - p)).collect();
        println!("| {:.4} | {:.1}° | {:.1}° | {} |", row.ratio, row.measured, row.hysteresis, cells.join(" | "));
    }
}
