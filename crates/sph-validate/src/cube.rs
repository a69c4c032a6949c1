//! Cube → sphere (Fig. 2, docs/validation.md): a cube of fluid under cohesion alone must pull
//! itself round without clustering, and the relaxed shape dropped on a plate must not leave
//! the isolated "cobweb" particles of the original support radius.

use crate::Options;
use crate::analysis;
use crate::args::text_argument;
use crate::setup::{Setup, positions, run, snapshot_positions};
use sph_core::glam::Vec3;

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
pub fn cube_to_sphere(options: Options) -> Vec<CubeRow> {
    let quick = options.quick;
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
        let setup =
            Setup { k, model, ..Setup::zero_gravity(options.backend, dx, duration, "c = -1400.0".into(), cube) };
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
