//! `[simulation]` and its tables: resolution, time stepping, the interaction range,
//! `[simulation.dpd]`, `[simulation.solver]`, `[simulation.surface]`, and the CFL bound of a
//! fixed step.

use super::bounds::time_step_bounds;
use super::{Issue, Segment, key, positive};
use crate::scene::{InteractionModel, Scene, SimulationSettings, SolverSettings, SurfaceSettings, TimeStepMode};

/// The particle spacings sphrs accepts (m): from a micrometre to a kilometre, so that the
/// support, the kernels' normalisations (∝ 1/h³, gradients 1/h⁴) and the lattice sums stay
/// within single precision.
const MIN_SPACING: f32 = 1e-6;
const MAX_SPACING: f32 = 1e3;

fn spacing_in_range(dx: f32) -> bool {
    dx.is_finite() && (MIN_SPACING..=MAX_SPACING).contains(&dx)
}

/// `[simulation]`'s own keys: positive lengths and times, ratios within the ranges the solver
/// and the interaction forces were built for.
pub(super) fn check_settings(sim: &SimulationSettings, issues: &mut Vec<Issue>) {
    let mut bad = |path: Vec<Segment>, message: String| issues.push(Issue { path, message });
    let at = |k: &str| vec![key("simulation"), key(k)];
    if !spacing_in_range(sim.particle_spacing) {
        bad(
            at("particle_spacing"),
            format!("must be a positive length in m within [1e-6, 1000] (e.g. 0.02), got {}", sim.particle_spacing),
        );
    }
    if !(sim.support_ratio.is_finite() && (1.0..=5.0).contains(&sim.support_ratio)) {
        bad(
            at("support_ratio"),
            format!(
                "h/Δx must be within [1, 5] (2.0 gives 26 neighbours on a cubic lattice), got {}",
                sim.support_ratio
            ),
        );
    }
    if sim.coefficient_spacing.is_some_and(|s| !spacing_in_range(s)) {
        bad(
            at("coefficient_spacing"),
            "must be a positive length in m within [1e-6, 1000] (the spacing the c values were set at)".into(),
        );
    }
    if let Some(d) = &sim.domain
        && !(d.min.iter().chain(&d.max).all(|c| c.is_finite()) && (0..3).all(|a| d.min[a] < d.max[a]))
    {
        bad(at("domain"), format!("needs finite min < max on every axis, got min {:?} max {:?}", d.min, d.max));
    }
    if !positive(sim.fps) {
        bad(at("fps"), format!("must be positive, got {}", sim.fps));
    }
    if sim.substeps == 0 {
        bad(at("substeps"), "must be at least 1".into());
    }
    if !positive(sim.duration) {
        bad(at("duration"), format!("must be a positive time in s, got {}", sim.duration));
    }
    if !(sim.cfl_number.is_finite() && sim.cfl_number > 0.0 && sim.cfl_number <= 1.0) {
        bad(at("cfl_number"), format!("must be within (0, 1] (0.4 is usual), got {}", sim.cfl_number));
    }
    let g2: f64 = sim.gravity.iter().map(|&g| g as f64 * g as f64).sum();
    if sim.gravity.iter().any(|g| !g.is_finite()) {
        bad(at("gravity"), "must be three finite numbers in m/s²".into());
    } else if g2.sqrt() > MAX_GRAVITY {
        bad(
            at("gravity"),
            format!("|g| = {:.3e} m/s² is beyond {MAX_GRAVITY:e} m/s² (10⁵ g), which no step can resolve", g2.sqrt()),
        );
    }
    if let Some(v) = sim.max_speed
        && !positive(v)
    {
        bad(at("max_speed"), format!("must be a positive speed in m/s, got {v}"));
    }
    if sim.boundary == crate::wall::BoundaryMethod::Smooth && !sim.wall_guard {
        bad(
            at("wall_guard"),
            "smooth walls (boundary = \"smooth\") need the wall guard: a splash that reaches deep into a smooth \
             wall is stopped by the guard, not by the wall's pressure (without it the dam break diverged at step \
             911); set wall_guard = true, or boundary = \"particles\""
                .into(),
        );
    }
    if !(sim.xsph.is_finite() && (0.0..=1.0).contains(&sim.xsph)) {
        bad(at("xsph"), format!("must be within [0, 1] (0 = off, 0.01–0.1 typical), got {}", sim.xsph));
    }
    if !(sim.interaction_ratio.is_finite() && (1.0..=3.0).contains(&sim.interaction_ratio)) {
        bad(
            at("interaction_ratio"),
            format!(
                "k = R/h must be within [1, 3] (1.4 is the paper's Eq. 3; 1.0 the original models), got {}",
                sim.interaction_ratio
            ),
        );
    }
}

/// `[simulation.dpd]`: supports within range, the default weights only where k1 and k2 are
/// far enough apart to define them, and explicit weights as a pair that sums to 1.
pub(super) fn check_dpd(sim: &SimulationSettings, issues: &mut Vec<Issue>) {
    let mut bad = |path: Vec<Segment>, message: String| issues.push(Issue { path, message });
    let at_dpd = |k: &str| vec![key("simulation"), key("dpd"), key(k)];
    for (name, v) in [("k1", sim.dpd.k1), ("k2", sim.dpd.k2)] {
        if let Some(v) = v
            && !(v.is_finite() && (0.5..=3.0).contains(&v))
        {
            bad(at_dpd(name), format!("must be a support over h within [0.5, 3], got {v}"));
        }
    }
    let k1 = sim.dpd.k1.unwrap_or(sim.interaction_ratio);
    let k2 = sim.dpd.k2.unwrap_or(crate::interaction::default_dpd_k2(sim.interaction_ratio));
    if k1.max(k2) < 1.0 {
        bad(at_dpd("k1"), "the larger of k1 and k2 must be at least 1: the interaction reaches at least h".into());
    } else if sim.interaction_model == InteractionModel::Dpd && sim.dpd.a.is_none() && (k1 - k2).abs() < 0.05 {
        bad(
            at_dpd("k2"),
            format!(
                "k1 = {k1} and k2 = {k2} are too close for the default weights (S(0) = 1, S(R/3) = 0); set them apart or give a and b"
            ),
        );
    }
    match (sim.dpd.a, sim.dpd.b) {
        (Some(a), Some(b)) if !(a.is_finite() && b.is_finite() && (a + b - 1.0).abs() < 1e-3) => bad(
            at_dpd("a"),
            format!("A + B must be 1 so that S(0) = 1 (coefficients stay comparable across models), got {a} + {b}"),
        ),
        (Some(_), None) | (None, Some(_)) => {
            bad(at_dpd(if sim.dpd.a.is_some() { "a" } else { "b" }), "give both a and b, or neither".into())
        }
        _ => {}
    }
}

/// `[simulation.solver]`: a reachable density tolerance and an iteration range the PCISPH
/// loop can run.
pub(super) fn check_solver(solver: &SolverSettings, issues: &mut Vec<Issue>) {
    let mut bad = |path: Vec<Segment>, message: String| issues.push(Issue { path, message });
    let at_solver = |k: &str| vec![key("simulation"), key("solver"), key(k)];
    if !(solver.max_density_error.is_finite() && solver.max_density_error > 0.0 && solver.max_density_error < 0.5) {
        bad(
            at_solver("max_density_error"),
            format!("must be a fraction within (0, 0.5) (0.01 = 1 %), got {}", solver.max_density_error),
        );
    }
    if !(1..=1000).contains(&solver.max_iterations) {
        bad(at_solver("max_iterations"), format!("must be within 1..=1000, got {}", solver.max_iterations));
    } else if solver.min_iterations == 0 || solver.min_iterations > solver.max_iterations {
        bad(
            at_solver("min_iterations"),
            format!("must be within 1..=max_iterations ({}), got {}", solver.max_iterations, solver.min_iterations),
        );
    }
}

/// `[simulation.surface]`: the detector's radii R1 ≤ R2 and its scan cone φ (the paper's §4.3,
/// docs/surface.md).
pub(super) fn check_surface(surface: &SurfaceSettings, issues: &mut Vec<Issue>) {
    let at = |k: &str| vec![key("simulation"), key("surface"), key(k)];
    if !(surface.r1.is_finite() && surface.r1 > 0.0 && surface.r1 <= 3.0) {
        issues.push(Issue {
            path: at("r1"),
            message: format!("R1/h must be within (0, 3] (0.95 is the paper's choice), got {}", surface.r1),
        });
    } else if !(surface.r2.is_finite() && surface.r2 >= surface.r1 && surface.r2 <= 3.0) {
        issues.push(Issue {
            path: at("r2"),
            message: format!(
                "R2/h must be within [R1/h = {}, 3] (1.1 is the paper's choice), got {}",
                surface.r1, surface.r2
            ),
        });
    }
    if !(surface.cone_angle_deg.is_finite() && surface.cone_angle_deg > 0.0 && surface.cone_angle_deg < 360.0) {
        issues.push(Issue {
            path: at("cone_angle_deg"),
            message: format!("φ must be within (0°, 360°) (90° is the paper's choice), got {}", surface.cone_angle_deg),
        });
    }
}

/// A fixed step above the CFL bound fails at `simulation.substeps`, with the substeps that
/// would do; an adaptive step keeps under the bound by itself.
/// The largest |g| a scene may set (m/s²): 10⁵ standard gravities.
const MAX_GRAVITY: f64 = 9.81e5;

pub(super) fn check_time_step(scene: &Scene, issues: &mut Vec<Issue>) {
    let sim = &scene.simulation;
    let bounds = time_step_bounds(scene);
    // ∞ is a still scene without gravity (no speed to bound Δt); NaN or 0 is out of range.
    if bounds.cfl_dt.is_nan() || bounds.cfl_dt <= 0.0 {
        issues.push(Issue {
            path: vec![key("simulation")],
            message: format!(
                "the CFL bound cfl_number·Δx/v is {:e} s with v ≈ {:e} m/s (the fastest initial speed plus free fall over \
                 the scene's height): the speeds or the gravity are out of range",
                bounds.cfl_dt, bounds.speed_estimate
            ),
        });
        return;
    }
    if sim.time_step == TimeStepMode::Fixed && bounds.dt > bounds.cfl_dt {
        let needed = (1.0 / (sim.fps * bounds.cfl_dt)).ceil() as u32;
        issues.push(Issue {
            path: vec![key("simulation"), key("substeps")],
            message: format!(
                "Δt = 1/(fps·substeps) = {:.3e} s exceeds the CFL bound {:.3e} s (cfl_number·Δx/v with v ≈ {:.2} m/s, \
                 the fastest initial speed plus free fall over the scene's height); use substeps ≥ {needed} or \
                 time_step = \"adaptive\"",
                bounds.dt, bounds.cfl_dt, bounds.speed_estimate
            ),
        });
    }
}
