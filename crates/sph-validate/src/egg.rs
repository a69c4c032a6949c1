//! The cracked egg (Fig. 1 of the paper; docs/validation.md, "Cracking an egg"): where the
//! white and the yolk come to rest on the plate, measured, and the yolk's angle under the
//! white against the three-phase wetting relation (Eq. 6).
//!
//! - **On the shells**: white particles within 2Δx of a shell particle, as a share of the white.
//! - **The sheet**: the white that is not on a shell, in components (link 2Δx) that reach the
//!   plate (a particle within Δx of it). Its footprint is cut into 2Δx × 2Δx columns; a column
//!   is *two particles thick* when its white spans at least 0.75Δx in height (a single layer's
//!   centres scatter by less; a second layer sits about Δx above the first). Columns the yolk
//!   stands in are left out: the white under a non-wetting yolk is its own matter.
//! - **Round the yolk**: 24 sectors about the yolk's vertical axis; a sector is touched when one
//!   of its yolk particles has sheet white within 2Δx.
//! - **The yolk's angle**: [`contact_angle`] on the yolk's main body against the plate's surface
//!   y = 0 (the cap formula and the sphere fit above 2Δx).

use crate::Options;
use crate::analysis::{
    CapMeasure, component_labels, component_sizes, contact_angle, in_largest_component, isolated_count, near,
};
use sph_core::Simulation;
use sph_core::calibration::wetting::{ThreePhase, WettingRelation, contact_angle_three_phase};
use sph_core::glam::Vec3;
use std::collections::HashMap;
use std::fmt::Write;

/// Sectors about the yolk's axis for [`EggFigures::ring_coverage`].
const SECTORS: usize = 24;

/// Where the egg's fluid is at one time.
#[derive(Clone, Debug, PartialEq)]
pub struct EggFigures {
    /// Simulated time (s).
    pub time: f64,
    /// Particle spacing Δx (m).
    pub spacing: f64,
    /// White particles in the scene.
    pub white: usize,
    /// Yolk particles in the scene.
    pub yolk: usize,
    /// Share of the white within 2Δx of a shell particle.
    pub white_on_shells: f64,
    /// White particles in the sheet on the plate.
    pub sheet: usize,
    /// The sheet's footprint (m²): its 2Δx columns without yolk.
    pub sheet_area: f64,
    /// Share of those columns at least two particles thick.
    pub two_thick: f64,
    /// The sheet's mean thickness in particles: its volume NΔx³ over its footprint, per Δx.
    pub mean_layers: f64,
    /// Share of the sheet in its largest connected piece (link 2Δx).
    pub sheet_connected: f64,
    /// White particles with no other white within 2Δx.
    pub isolated_white: usize,
    /// Share of the sectors about the yolk in which the sheet touches it.
    pub ring_coverage: f64,
    /// Share of the yolk in its largest connected piece (link 2Δx).
    pub yolk_connected: f64,
    /// The yolk's cap on the plate.
    pub yolk_cap: CapMeasure,
}

/// The egg's run: figures at each asked time and the yolk's predicted angles.
#[derive(Clone, Debug, PartialEq)]
pub struct EggReport {
    /// One row per measured time.
    pub figures: Vec<EggFigures>,
    /// θ of the yolk on the plate under the white from Eq. 6 (vacuum relation, degrees).
    pub predicted_vacuum_deg: f64,
    /// The same with the paper's ghost air (degrees).
    pub predicted_paper_deg: f64,
}

impl EggReport {
    /// The Markdown table of docs/validation.md.
    pub fn table(&self) -> String {
        let mut s = String::from(
            "| t (s) | white on shells | sheet particles | sheet area (cm²) | columns ≥ 2 thick | mean layers | sheet connected | isolated white | round the yolk | yolk connected | yolk height | yolk cap θ | yolk sphere θ |\n\
             |---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        );
        for f in &self.figures {
            let _ = writeln!(
                s,
                "| {:.2} | {:.1} % | {} of {} | {:.1} | {:.1} % | {:.2} | {:.1} % | {} | {:.0} % | {:.1} % | {:.1}Δx | {:.1}° | {:.1}° |",
                f.time,
                100.0 * f.white_on_shells,
                f.sheet,
                f.white,
                f.sheet_area * 1e4,
                100.0 * f.two_thick,
                f.mean_layers,
                100.0 * f.sheet_connected,
                f.isolated_white,
                100.0 * f.ring_coverage,
                100.0 * f.yolk_connected,
                f.yolk_cap.height / f.spacing,
                f.yolk_cap.cap_deg,
                f.yolk_cap.sphere_deg,
            );
        }
        let _ = writeln!(
            s,
            "\nThe yolk under the white on the plate, Eq. 6: {:.1}° (vacuum relation), {:.1}° (ghost air).",
            self.predicted_vacuum_deg, self.predicted_paper_deg
        );
        s
    }
}

/// The fluid of `sim` measured as the module documentation says.
pub fn measure(sim: &Simulation) -> EggFigures {
    let phase =
        |name: &str| sim.phases().index_of(name).unwrap_or_else(|| panic!("the egg has no phase {name}")) as u16;
    let (white_phase, yolk_phase, shell_phase) = (phase("white"), phase("yolk"), phase("shell"));
    let dx = sim.model().resolution.dx as f64;
    let fluid = sim.fluid();
    let of = |p: u16| -> Vec<Vec3> {
        (0..fluid.len()).filter(|&k| fluid.phase[k] == p).map(|k| fluid.position[k]).collect()
    };
    let (white, yolk) = (of(white_phase), of(yolk_phase));
    let boundary = sim.boundary();
    let shells: Vec<Vec3> = (0..boundary.position.len())
        .filter(|&k| boundary.phase[k] == shell_phase)
        .map(|k| boundary.position[k])
        .collect();

    let on_shell = near(&white, &shells, 2.0 * dx);
    let free: Vec<Vec3> = white.iter().zip(&on_shell).filter(|(_, s)| !**s).map(|(p, _)| *p).collect();
    let labels = component_labels(&free, 2.0 * dx);
    let mut reaches_plate = vec![false; free.len()];
    for (p, &l) in free.iter().zip(&labels) {
        reaches_plate[l as usize] |= (p.y as f64) < dx;
    }
    let sheet: Vec<Vec3> =
        free.iter().zip(&labels).filter(|(_, l)| reaches_plate[**l as usize]).map(|(p, _)| *p).collect();

    let column = |p: &Vec3| ((p.x as f64 / (2.0 * dx)).floor() as i64, (p.z as f64 / (2.0 * dx)).floor() as i64);
    let mut spans: HashMap<(i64, i64), (f32, f32)> = HashMap::new();
    for p in &sheet {
        let span = spans.entry(column(p)).or_insert((f32::INFINITY, f32::NEG_INFINITY));
        *span = (span.0.min(p.y), span.1.max(p.y));
    }
    for p in &yolk {
        spans.remove(&column(p));
    }
    let thick = spans.values().filter(|(lo, hi)| (hi - lo) as f64 >= 0.75 * dx).count();
    let sheet_area = spans.len() as f64 * 4.0 * dx * dx;

    let main_yolk: Vec<Vec3> =
        yolk.iter().zip(in_largest_component(&yolk, 2.0 * dx)).filter(|(_, main)| *main).map(|(p, _)| *p).collect();
    let axis = crate::analysis::centroid(&main_yolk);
    let touched = near(&main_yolk, &sheet, 2.0 * dx);
    let sector = |p: &Vec3| {
        let a = (p.z as f64 - axis.z).atan2(p.x as f64 - axis.x);
        (((a / std::f64::consts::TAU + 0.5) * SECTORS as f64) as usize).min(SECTORS - 1)
    };
    let mut sectors = [false; SECTORS];
    for (p, _) in main_yolk.iter().zip(&touched).filter(|(_, t)| **t) {
        sectors[sector(p)] = true;
    }

    let share = |part: usize, whole: usize| if whole == 0 { 0.0 } else { part as f64 / whole as f64 };
    EggFigures {
        time: sim.time(),
        spacing: dx,
        white: white.len(),
        yolk: yolk.len(),
        white_on_shells: share(on_shell.iter().filter(|s| **s).count(), white.len()),
        sheet: sheet.len(),
        sheet_area,
        two_thick: share(thick, spans.len()),
        mean_layers: if sheet_area > 0.0 { sheet.len() as f64 * dx * dx / sheet_area } else { 0.0 },
        sheet_connected: share(component_sizes(&sheet, 2.0 * dx).first().copied().unwrap_or(0), sheet.len()),
        isolated_white: isolated_count(&white, 2.0 * dx),
        ring_coverage: share(sectors.iter().filter(|s| **s).count(), SECTORS),
        yolk_connected: share(main_yolk.len(), yolk.len()),
        yolk_cap: contact_angle(&main_yolk, 0.0, dx, 2.0 * dx),
    }
}

/// θ of the yolk on the plate under the white from Eq. 6 under `relation`, from the
/// coefficients the run uses (all three materials share ρ0, so c̄ ∝ c).
fn predicted_yolk_angle(sim: &Simulation, relation: WettingRelation) -> f64 {
    let index = |name: &str| sim.phases().index_of(name).unwrap_or_else(|| panic!("the egg has no phase {name}"));
    let (white, yolk, plate) = (index("white"), index("yolk"), index("plate"));
    let c = |a: usize, b: usize| sim.coefficients().get(a, b) as f64;
    let three = ThreePhase {
        alpha_alpha: c(white, white),
        beta_beta: c(yolk, yolk),
        alpha_beta: c(white, yolk),
        solid_alpha: c(plate, white),
        solid_beta: c(plate, yolk),
    };
    contact_angle_three_phase(relation, &three).map_or(f64::NAN, |a| a.degrees)
}

/// Runs scenes/egg.toml with `overrides` and measures it at each of `times` (s, ascending).
pub fn cracked_egg(options: Options, overrides: &[&str], times: &[f64]) -> EggReport {
    let scene = crate::load_scene(&crate::shipped_scene("egg"), overrides);
    let mut sim = crate::start(scene, options.backend);
    let mut figures = Vec::new();
    for &t in times {
        while sim.time() < t - 1e-9 {
            sim.advance_frame().unwrap_or_else(|e| panic!("egg: {e}"));
        }
        figures.push(measure(&sim));
    }
    EggReport {
        figures,
        predicted_vacuum_deg: predicted_yolk_angle(&sim, WettingRelation::Vacuum),
        predicted_paper_deg: predicted_yolk_angle(&sim, WettingRelation::Paper),
    }
}
