//! Validation of a deserialized scene: everything a run relies on is checked before it starts,
//! and every problem names its key and what would be valid.

use super::load::{Segment, display_path};
use super::{CameraSettings, FORMAT, PhaseKind, Scene, Shape, TimeStepMode};
use crate::error::{Problem, SceneError};
use crate::forces::interaction::calibration;
use crate::phase::contact_calibration;
use crate::phase::wetting::WettingRelation;
use std::collections::HashMap;

/// A problem found by validation, before it is given a line.
#[derive(Clone, Debug, PartialEq)]
pub struct Issue {
    /// Key path of the offending value.
    pub path: Vec<Segment>,
    /// What is wrong and what would be valid.
    pub message: String,
}

/// The error for validation issues, each given the line `locate` finds for its path.
pub fn issues_error(origin: &str, issues: Vec<Issue>, locate: &dyn Fn(&[Segment]) -> Option<usize>) -> SceneError {
    SceneError {
        origin: origin.to_owned(),
        problems: issues
            .into_iter()
            .map(|i| Problem { line: locate(&i.path), key: display_path(&i.path), message: i.message })
            .collect(),
    }
}

/// Something legal but probably unintended.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning(pub String);

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// The most particles a scene may create (fluid and boundary), so that a typo in the spacing
/// fails at load instead of exhausting memory.
pub const MAX_PARTICLES: f64 = 5.0e7;

fn key(k: &str) -> Segment {
    Segment::Key(k.to_owned())
}

/// The time-step figures a scene implies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeStepBounds {
    /// Δt of a fixed step, or the largest Δt of an adaptive one: 1/(fps·substeps).
    pub dt: f32,
    /// The speed the CFL bound assumes: fastest initial velocity plus free fall over the
    /// scene's extent along gravity.
    pub speed_estimate: f32,
    /// cfl_number·Δx / speed_estimate.
    pub cfl_dt: f32,
}

/// The time step in use and the CFL bound Δt ≤ λΔx/v (docs/solver.md, "Time stepping").
pub fn time_step_bounds(scene: &Scene) -> TimeStepBounds {
    let sim = &scene.simulation;
    let dt = 1.0 / (sim.fps * sim.substeps as f32);
    let g = glam::Vec3::from(sim.gravity);
    let (lo, hi) = scene_bounds(scene);
    let height = if g.length() > 0.0 {
        let d = g.normalize();
        let corners = (0..8).map(|c| {
            glam::Vec3::new(
                if c & 1 == 0 { lo.x } else { hi.x },
                if c & 2 == 0 { lo.y } else { hi.y },
                if c & 4 == 0 { lo.z } else { hi.z },
            )
            .dot(d)
        });
        let (mn, mx) = corners.fold((f32::MAX, f32::MIN), |(a, b), v| (a.min(v), b.max(v)));
        mx - mn
    } else {
        0.0
    };
    let initial = scene
        .fluids
        .iter()
        .map(|f| f.velocity)
        .chain(scene.bubbles.iter().map(|b| b.velocity))
        .map(|v| glam::Vec3::from(v).length())
        .chain(scene.emitters.iter().map(|e| e.speed))
        .fold(0.0f32, f32::max);
    let speed = initial + (2.0 * g.length() * height).sqrt();
    let cfl_dt = if speed > 0.0 { sim.cfl_number * sim.particle_spacing / speed } else { f32::INFINITY };
    TimeStepBounds { dt, speed_estimate: speed, cfl_dt }
}

/// Axis-aligned bounds of every shape in the scene (planes by their sampled rectangle).
pub fn scene_bounds(scene: &Scene) -> (glam::Vec3, glam::Vec3) {
    let mut lo = glam::Vec3::splat(f32::MAX);
    let mut hi = glam::Vec3::splat(f32::MIN);
    let mut bubbles: Vec<Shape> = scene.bubbles.iter().map(|b| b.as_fluid().shape).collect();
    // An emitter's nozzle is part of the scene; its stream goes where the solids are.
    bubbles.extend(scene.emitters.iter().map(|e| Shape::Sphere { centre: e.centre, radius: e.radius }));
    let shapes = scene.fluids.iter().map(|f| &f.shape).chain(&bubbles);
    for shape in shapes {
        let (a, b) = shape_bounds(shape);
        lo = lo.min(a);
        hi = hi.max(b);
    }
    for solid in &scene.solids {
        let (a, b) = solid_bounds(solid);
        lo = lo.min(a);
        hi = hi.max(b);
    }
    if lo.x > hi.x { (glam::Vec3::ZERO, glam::Vec3::ZERO) } else { (lo, hi) }
}

/// Axis-aligned bounds of the region a solid occupies over the run: its rest pose, and every
/// keyframe's pose of that box's corners (a moving solid sweeps between them; with rotations
/// below a half turn per segment the corners' hull holds the sweep closely enough for the
/// neighbour grid, which clamps anything outside into its border cells).
pub fn solid_bounds(solid: &super::SolidSpec) -> (glam::Vec3, glam::Vec3) {
    let (lo, hi) = shape_bounds(&solid.shape);
    if solid.keyframes.is_empty() || lo.x > hi.x {
        return (lo, hi);
    }
    let pivot = solid.pivot.map_or(0.5 * (lo + hi), glam::Vec3::from);
    let motion = crate::kinematics::Motion::new(&solid.keyframes, pivot);
    let corners: Vec<glam::Vec3> = (0..8)
        .map(|c| {
            glam::Vec3::new(
                if c & 1 == 0 { lo.x } else { hi.x },
                if c & 2 == 0 { lo.y } else { hi.y },
                if c & 4 == 0 { lo.z } else { hi.z },
            )
        })
        .collect();
    let (mut a, mut b) = (lo, hi);
    for (translation, rotation) in motion.poses() {
        for &c in &corners {
            let p = pivot + translation + rotation * (c - pivot);
            a = a.min(p);
            b = b.max(p);
        }
    }
    (a, b)
}

/// Axis-aligned bounds of one shape (a mesh's from its file; an unreadable one has none).
pub fn shape_bounds(shape: &Shape) -> (glam::Vec3, glam::Vec3) {
    match shape {
        Shape::Ellipsoid { .. } | Shape::Cylinder { .. } => {
            let (_, lo, hi) = crate::sdf::Sdf::of(shape).expect("an analytic shape").frame();
            (lo, hi)
        }
        Shape::Mesh { path, scale, translation } => {
            match crate::mesh::TriMesh::from_obj_file(std::path::Path::new(path)) {
                Ok(mesh) => mesh.transformed(*scale, glam::Vec3::from(*translation)).bounds(),
                Err(_) => (glam::Vec3::splat(f32::MAX), glam::Vec3::splat(f32::MIN)),
            }
        }
        Shape::Box { min, max } => (glam::Vec3::from(*min), glam::Vec3::from(*max)),
        Shape::Sphere { centre, radius } => {
            let c = glam::Vec3::from(*centre);
            (c - glam::Vec3::splat(*radius), c + glam::Vec3::splat(*radius))
        }
        Shape::Plane { point, size, .. } => {
            let c = glam::Vec3::from(*point);
            let r = glam::Vec3::splat(0.5 * size[0].hypot(size[1]));
            (c - r, c + r)
        }
    }
}

fn approx_volume(shape: &Shape) -> f64 {
    match shape {
        Shape::Box { min, max } => box_volume(((*min).into(), (*max).into())),
        Shape::Sphere { radius, .. } => 4.0 / 3.0 * std::f64::consts::PI * (*radius as f64).powi(3),
        Shape::Ellipsoid { radii, .. } => {
            4.0 / 3.0 * std::f64::consts::PI * radii.iter().map(|r| *r as f64).product::<f64>()
        }
        Shape::Cylinder { axis, radius, .. } => {
            std::f64::consts::PI * (*radius as f64).powi(2) * glam::Vec3::from(*axis).length() as f64
        }
        Shape::Mesh { .. } => box_volume(shape_bounds(shape)),
        Shape::Plane { .. } => 0.0,
    }
}

fn box_volume((lo, hi): (glam::Vec3, glam::Vec3)) -> f64 {
    (0..3).map(|a| (hi[a] - lo[a]).max(0.0) as f64).product()
}

fn box_area((lo, hi): (glam::Vec3, glam::Vec3)) -> f64 {
    let d = (hi - lo).max(glam::Vec3::ZERO).as_dvec3();
    2.0 * (d.x * d.y + d.y * d.z + d.x * d.z)
}

fn approx_area(shape: &Shape) -> f64 {
    match shape {
        Shape::Box { min, max } => box_area(((*min).into(), (*max).into())),
        Shape::Sphere { radius, .. } => 4.0 * std::f64::consts::PI * (*radius as f64).powi(2),
        Shape::Plane { size, .. } => size[0] as f64 * size[1] as f64,
        Shape::Ellipsoid { radii, .. } => {
            // Knud Thomsen's approximation (within 1.1 %).
            let p = 1.6075;
            let [a, b, c] = radii.map(|r| (r as f64).powf(p));
            4.0 * std::f64::consts::PI * ((a * b + a * c + b * c) / 3.0).powf(1.0 / p)
        }
        Shape::Cylinder { axis, radius, .. } => {
            let r = *radius as f64;
            2.0 * std::f64::consts::PI * r * (glam::Vec3::from(*axis).length() as f64 + r)
        }
        // The bounding box's area: an upper bound, enough for the particle budget.
        Shape::Mesh { .. } => box_area(shape_bounds(shape)),
    }
}

/// Checks a scene. Returns its warnings, or every problem found.
pub fn validate(scene: &Scene) -> Result<Vec<Warning>, Vec<Issue>> {
    let mut issues = Vec::new();
    let mut warnings = Vec::new();
    let mut bad = |path: Vec<Segment>, message: String| issues.push(Issue { path, message });

    if scene.format != FORMAT {
        bad(vec![key("format")], format!("unsupported format \"{}\": this version reads \"{FORMAT}\"", scene.format));
    }
    let sim = &scene.simulation;
    let at = |k: &str| vec![key("simulation"), key(k)];
    let positive = |v: f32| v.is_finite() && v > 0.0;
    if !positive(sim.particle_spacing) {
        bad(
            at("particle_spacing"),
            format!("must be a positive length in m (e.g. 0.02), got {}", sim.particle_spacing),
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
    if sim.coefficient_spacing.is_some_and(|s| !positive(s)) {
        bad(at("coefficient_spacing"), "must be a positive length in m (the spacing the c values were set at)".into());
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
    if sim.gravity.iter().any(|g| !g.is_finite()) {
        bad(at("gravity"), "must be three finite numbers in m/s²".into());
    }
    if let Some(v) = sim.max_speed
        && !positive(v)
    {
        bad(at("max_speed"), format!("must be a positive speed in m/s, got {v}"));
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
    let at_dpd = |k: &str| vec![key("simulation"), key("dpd"), key(k)];
    for (name, v) in [("k1", sim.dpd.k1), ("k2", sim.dpd.k2)] {
        if let Some(v) = v
            && !(v.is_finite() && (0.5..=3.0).contains(&v))
        {
            bad(at_dpd(name), format!("must be a support over h within [0.5, 3], got {v}"));
        }
    }
    let k1 = sim.dpd.k1.unwrap_or(sim.interaction_ratio);
    let k2 = sim.dpd.k2.unwrap_or(crate::forces::interaction::default_dpd_k2(sim.interaction_ratio));
    if k1.max(k2) < 1.0 {
        bad(at_dpd("k1"), "the larger of k1 and k2 must be at least 1: the interaction reaches at least h".into());
    } else if sim.interaction_model == super::InteractionModel::Dpd && sim.dpd.a.is_none() && (k1 - k2).abs() < 0.05 {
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
    let solver = &sim.solver;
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

    let mut phase_kinds: HashMap<&str, PhaseKind> = HashMap::new();
    for (i, p) in scene.phases.iter().enumerate() {
        let at = |k: &str| vec![key("phase"), Segment::Index(i), key(k)];
        if p.name.is_empty() {
            bad(at("name"), "must not be empty".into());
        } else if phase_kinds.insert(&p.name, p.kind).is_some() {
            bad(at("name"), format!("phase \"{}\" is defined twice; names must be unique", p.name));
        }
        if !positive(p.rest_density) {
            bad(at("rest_density"), format!("must be a positive density in kg/m³, got {}", p.rest_density));
        }
        if !(p.viscosity.is_finite() && p.viscosity >= 0.0) {
            bad(at("viscosity"), format!("must be a kinematic viscosity ≥ 0 in m²/s, got {}", p.viscosity));
        }
        if p.color.iter().any(|c| !(0.0..=1.0).contains(c)) {
            bad(at("color"), "must be three numbers within [0, 1]".into());
        }
    }
    let names: Vec<&str> = scene.phases.iter().map(|p| p.name.as_str()).collect();
    let check_phase = |path: Vec<Segment>, name: &str, want: PhaseKind, issues: &mut Vec<Issue>| match phase_kinds
        .get(name)
    {
        None => issues.push(Issue { path, message: format!("unknown phase \"{name}\"; the scene defines {names:?}") }),
        Some(k) if *k != want => issues.push(Issue {
            path,
            message: format!("phase \"{name}\" is a {k:?} phase; a {want:?} phase is needed here"),
        }),
        _ => {}
    };
    let mut estimated = 0.0f64;
    let dx = sim.particle_spacing.max(1e-9) as f64;
    if scene.fluids.is_empty() && scene.bubbles.is_empty() && scene.emitters.is_empty() {
        bad(
            vec![key("fluid")],
            "the scene has no [[fluid]], [[bubble]] or [[emitter]] entry: nothing to simulate".into(),
        );
    }
    for (i, f) in scene.fluids.iter().enumerate() {
        let at = |k: &str| vec![key("fluid"), Segment::Index(i), key(k)];
        check_phase(at("phase"), &f.phase, PhaseKind::Fluid, &mut issues);
        if let Err(m) = check_shape(&f.shape, false) {
            issues.push(Issue { path: at("shape"), message: m });
        }
        if !(f.jitter.is_finite() && (0.0..0.5).contains(&f.jitter)) {
            issues.push(Issue {
                path: at("jitter"),
                message: format!("must be a fraction of Δx within [0, 0.5), got {}", f.jitter),
            });
        }
        if f.velocity.iter().any(|v| !v.is_finite()) {
            issues.push(Issue { path: at("velocity"), message: "must be three finite numbers in m/s".into() });
        }
        estimated += approx_volume(&f.shape) / dx.powi(3);
    }
    for (i, s) in scene.solids.iter().enumerate() {
        let at = |k: &str| vec![key("solid"), Segment::Index(i), key(k)];
        check_phase(at("phase"), &s.phase, PhaseKind::Solid, &mut issues);
        if let Err(m) = check_shape(&s.shape, true) {
            issues.push(Issue { path: at("shape"), message: m });
        }
        if !(1..=8).contains(&s.layers) {
            issues.push(Issue { path: at("layers"), message: format!("must be within 1..=8, got {}", s.layers) });
        }
        if matches!(s.shape, Shape::Plane { .. }) && s.inside {
            issues.push(Issue { path: at("inside"), message: "a plane has no inside; remove `inside`".into() });
        }
        for (k, h) in s.keep.iter().enumerate() {
            let n = glam::Vec3::from(h.normal);
            if !(h.point.iter().all(|c| c.is_finite()) && n.is_finite() && n.length() > 1e-6) {
                issues.push(Issue {
                    path: vec![key("solid"), Segment::Index(i), key("keep"), Segment::Index(k)],
                    message: "needs a finite point and a finite, non-zero normal pointing into the kept side".into(),
                });
            }
        }
        check_keyframes(
            &s.keyframes,
            |k, field| vec![key("solid"), Segment::Index(i), key("keyframes"), Segment::Index(k), key(field)],
            &mut issues,
        );
        if s.pivot.is_some_and(|p| p.iter().any(|c| !c.is_finite())) {
            issues.push(Issue { path: at("pivot"), message: "must be three finite numbers in m".into() });
        }
        estimated += approx_area(&s.shape) * s.layers as f64 / dx.powi(2);
    }
    for (i, b) in scene.bubbles.iter().enumerate() {
        let at = |k: &str| vec![key("bubble"), Segment::Index(i), key(k)];
        check_phase(at("film_phase"), &b.film_phase, PhaseKind::Fluid, &mut issues);
        check_phase(at("gas_phase"), &b.gas_phase, PhaseKind::Fluid, &mut issues);
        estimated += approx_volume(&b.as_fluid().shape) / dx.powi(3);
    }

    check_interactions(scene, &phase_kinds, &mut issues);
    check_surface(&sim.surface, &mut issues);
    check_bubbles(scene, &mut issues);
    for (i, e) in scene.emitters.iter().enumerate() {
        let at = |k: &str| vec![key("emitter"), Segment::Index(i), key(k)];
        check_phase(at("phase"), &e.phase, PhaseKind::Fluid, &mut issues);
        match (&e.film_phase, e.film_fraction) {
            (Some(film), Some(a)) => {
                check_phase(at("film_phase"), film, PhaseKind::Fluid, &mut issues);
                if !(a.is_finite() && a > 0.0 && a <= 1.0) {
                    issues
                        .push(Issue { path: at("film_fraction"), message: format!("must be within (0, 1], got {a}") });
                }
            }
            (None, None) => {}
            (Some(_), None) => issues.push(Issue {
                path: at("film_fraction"),
                message: "a film-forming emitter needs film_fraction, in (0, 1], with its film_phase".into(),
            }),
            (None, Some(_)) => issues.push(Issue {
                path: at("film_phase"),
                message: "film_fraction needs the film_phase (a fluid phase) it is a fraction of".into(),
            }),
        }
        let mut bad = |k: &str, message: String| issues.push(Issue { path: at(k), message });
        if e.centre.iter().any(|c| !c.is_finite()) {
            bad("centre", "must be three finite numbers in m".into());
        }
        let d = glam::Vec3::from(e.direction);
        if !(d.is_finite() && d.length() > 1e-6) {
            bad("direction", format!("must be a finite, non-zero vector, got {:?}", e.direction));
        }
        if !(e.radius.is_finite() && e.radius >= 0.5 * sim.particle_spacing) {
            bad(
                "radius",
                format!(
                    "must be at least half a particle spacing ({} m) so a layer holds a particle, got {}",
                    0.5 * sim.particle_spacing,
                    e.radius
                ),
            );
        }
        if !positive(e.speed) {
            bad("speed", format!("must be a positive speed in m/s, got {}", e.speed));
        }
        if !(e.start.is_finite() && e.start >= 0.0 && e.start < sim.duration) {
            bad("start", format!("must be a time within [0, duration = {} s), got {}", sim.duration, e.start));
        }
        if let Some(end) = e.end
            && !(end.is_finite() && end > e.start)
        {
            bad("end", format!("must be after start ({} s), got {end}", e.start));
        }
        if positive(e.radius) && positive(e.speed) && positive(sim.particle_spacing) && e.start.is_finite() {
            estimated += crate::emitter::layer_count(e, sim) as f64
                * crate::emitter::disc_offsets(e.radius, sim.particle_spacing).len() as f64;
        }
    }
    if positive(sim.particle_spacing) && estimated > MAX_PARTICLES {
        issues.push(Issue {
            path: vec![key("simulation"), key("particle_spacing")],
            message: format!(
                "this spacing makes about {estimated:.3e} particles, above the limit of {MAX_PARTICLES:.0e}; use a larger spacing"
            ),
        });
    }
    if let Some(m) = sim.max_fluid_particles
        && !(1..=MAX_PARTICLES as u64).contains(&m)
    {
        issues.push(Issue {
            path: vec![key("simulation"), key("max_fluid_particles")],
            message: format!(
                "must be within 1..={MAX_PARTICLES:.0e} (or absent: the initial fluid plus every emitter's stream), got {m}"
            ),
        });
    }
    if let Some(camera) = &scene.camera {
        check_camera(camera, scene_bounds(scene), &mut issues);
    }

    if issues.is_empty() {
        if !scene.interactions.is_empty() {
            let unset = unset_fluid_pairs(scene);
            if !unset.is_empty() {
                warnings.push(Warning(format!(
                    "no [[interaction]] for {}: these pairs do not interact (c = 0)",
                    unset.join(", ")
                )));
            }
        }
        if let Some(k) = scene.interactions.iter().position(|e| e.surface_tension.is_some()) {
            let pair = scene.interactions[k].phases.join("–");
            let outside = calibration::unmeasured_settings(scene);
            if !outside.is_empty() {
                warnings.push(Warning(format!(
                    "interaction[{k}] ({pair}): surface_tension's calibration for interaction_model = \"{}\" was \
                     measured with kernel = \"{}\" and support_ratio = {}, and this scene has {}: its γ may \
                     differ from the one asked (docs/validation.md)",
                    sim.interaction_model.name(),
                    contact_calibration::CONDITIONS.kernel.name(),
                    contact_calibration::CONDITIONS.support_ratio,
                    outside.join(", ")
                )));
            }
        }
        if sim.wetting_relation == WettingRelation::Measured
            && scene.interactions.iter().any(|e| e.contact_angle_deg.is_some())
        {
            match contact_calibration::CONDITIONS.check(scene) {
                Err(why) => warnings.push(Warning(format!(
                    "{why}: its contact_angle_deg entries are converted with the vacuum relation instead, which the \
                     simulator follows some 15° too wetting (set simulation.wetting_relation = \"vacuum\" to choose it)"
                ))),
                Ok(()) => {
                    let (low, high) = contact_calibration::VALIDATED_DEG;
                    let frictionless = |name: &str| {
                        scene.phases.iter().any(|p| p.name == name && p.kind == PhaseKind::Solid && p.viscosity == 0.0)
                    };
                    for (k, e) in scene.interactions.iter().enumerate() {
                        let Some(theta) = e.contact_angle_deg else { continue };
                        let pair = e.phases.join("–");
                        if !(low..=high).contains(&theta) {
                            warnings.push(Warning(format!(
                                "interaction[{k}] ({pair}): contact_angle_deg = {theta} is outside {low}°–{high}°, where \
                                 asked angles were measured to come out within ±5° (docs/validation.md)"
                            )));
                        }
                        if theta < contact_calibration::WALL_FRICTION_BELOW_DEG
                            && e.phases.iter().any(|p| frictionless(p))
                        {
                            warnings.push(Warning(format!(
                                "interaction[{k}] ({pair}): contact_angle_deg = {theta} below {}° was measured on a solid \
                                 with wall friction (viscosity = {} m²/s); on this frictionless solid a drop started \
                                 flatter than {theta}° can run away along it (docs/validation.md)",
                                contact_calibration::WALL_FRICTION_BELOW_DEG,
                                contact_calibration::VALIDATION_WALL_VISCOSITY
                            )));
                        }
                    }
                }
            }
        }
        let bounds = time_step_bounds(scene);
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
        if scene.solids.is_empty() && glam::Vec3::from(sim.gravity).length() > 0.0 {
            warnings.push(Warning("the scene has gravity but no solids: the fluid falls forever".into()));
        }
    }
    if issues.is_empty() { Ok(warnings) } else { Err(issues) }
}

/// The smallest bubble radius in particle spacings: below it a bubble has no interior
/// particles, so nothing separates its film from its gas (§4.2; docs/surface.md#bubbles).
pub const MIN_BUBBLE_RADIUS_DX: f32 = 3.0;

fn check_surface(surface: &super::SurfaceSettings, issues: &mut Vec<Issue>) {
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

fn check_bubbles(scene: &Scene, issues: &mut Vec<Issue>) {
    let dx = scene.simulation.particle_spacing;
    let mut names: HashMap<String, usize> = HashMap::new();
    for (i, b) in scene.bubbles.iter().enumerate() {
        let at = |k: &str| vec![key("bubble"), Segment::Index(i), key(k)];
        let mut bad = |k: &str, message: String| issues.push(Issue { path: at(k), message });
        let name = b.name_at(i);
        if name.is_empty() {
            bad("name", "must not be empty".into());
        } else if let Some(first) = names.insert(name.clone(), i) {
            bad("name", format!("bubble \"{name}\" is already bubble[{first}]; names must be unique"));
        }
        if b.centre.iter().any(|c| !c.is_finite()) {
            bad("centre", "must be three finite numbers in m".into());
        }
        if !(b.radius.is_finite() && b.radius >= MIN_BUBBLE_RADIUS_DX * dx) {
            bad(
                "radius",
                format!(
                    "must be at least {MIN_BUBBLE_RADIUS_DX} particle spacings ({:.4} m) so the bubble has an interior, got {}",
                    MIN_BUBBLE_RADIUS_DX * dx,
                    b.radius
                ),
            );
        }
        match (b.film_volume, b.film_thickness) {
            (Some(_), Some(_)) | (None, None) => {
                bad("film_volume", "give exactly one of `film_volume` (m³) and `film_thickness` (m)".into())
            }
            (Some(v), None) if !(v.is_finite() && v > 0.0) => {
                bad("film_volume", format!("must be a positive volume in m³, got {v}"))
            }
            (None, Some(t)) if !(t.is_finite() && t > 0.0) => {
                bad("film_thickness", format!("must be a positive thickness in m, got {t}"))
            }
            _ => {}
        }
        if b.film_phase == b.gas_phase {
            bad("film_phase", format!("must differ from gas_phase (both are \"{}\")", b.gas_phase));
        }
        if !(b.jitter.is_finite() && (0.0..0.5).contains(&b.jitter)) {
            bad("jitter", format!("must be a fraction of Δx within [0, 0.5), got {}", b.jitter));
        }
        if b.velocity.iter().any(|v| !v.is_finite()) {
            bad("velocity", "must be three finite numbers in m/s".into());
        }
    }
    for (i, p) in scene.pops.iter().enumerate() {
        let at = |k: &str| vec![key("pop"), Segment::Index(i), key(k)];
        if !names.contains_key(&p.bubble) {
            let known: Vec<&String> = names.keys().collect();
            let message = if known.is_empty() {
                format!("bubble \"{}\" does not exist: the scene has no [[bubble]]", p.bubble)
            } else {
                let mut known = known;
                known.sort();
                format!("bubble \"{}\" does not exist; the scene's bubbles are {known:?}", p.bubble)
            };
            issues.push(Issue { path: at("bubble"), message });
        }
        if !(p.time.is_finite() && p.time >= 0.0 && p.time <= scene.simulation.duration) {
            issues.push(Issue {
                path: at("time"),
                message: format!(
                    "must be a time within [0, duration = {} s], got {}",
                    scene.simulation.duration, p.time
                ),
            });
        }
    }
}

/// `[camera]`: finite vectors, a view direction (the eye away from the point it looks at), an
/// up vector not along it, a field of view and an image size the renderer can use. Where
/// `look_at` or `position` is omitted, the automatic choice stands in for it (the centre of
/// `bounds`, the oblique [`CameraSettings::AUTO_DIRECTION`]).
pub fn check_camera(camera: &CameraSettings, bounds: (glam::Vec3, glam::Vec3), issues: &mut Vec<Issue>) {
    let at = |k: &str| vec![key("camera"), key(k)];
    let mut bad = |k: &str, message: String| issues.push(Issue { path: at(k), message });
    let finite = |v: &[f32; 3]| v.iter().all(|x| x.is_finite());
    let mut vectors_ok = true;
    for (name, v) in [("position", camera.position), ("look_at", camera.look_at), ("up", Some(camera.up))] {
        if let Some(v) = v
            && !finite(&v)
        {
            bad(name, format!("must be three finite numbers in m, got {v:?}"));
            vectors_ok = false;
        }
    }
    let up = glam::Vec3::from(camera.up);
    if vectors_ok && up.length() < 1e-6 {
        bad("up", "must be a non-zero vector (default [0, 1, 0])".into());
    } else if vectors_ok {
        let target = camera.look_at.map(glam::Vec3::from).unwrap_or(0.5 * (bounds.0 + bounds.1));
        let view = match camera.position {
            Some(p) => target - glam::Vec3::from(p),
            None => -glam::Vec3::from(CameraSettings::AUTO_DIRECTION),
        };
        if view.length() < 1e-6 {
            let what = if camera.look_at.is_some() { "look_at" } else { "the centre of the scene's bounds" };
            bad(
                "position",
                format!("must differ from {what} ({:?}): the camera needs a direction to look in", target.to_array()),
            );
        } else if view.normalize().cross(up.normalize()).length() < 1e-3 {
            bad(
                "up",
                format!(
                    "{:?} is parallel to the view direction {:?}; give an up vector across it (e.g. [0, 0, 1] for a camera looking down)",
                    camera.up,
                    view.normalize().to_array()
                ),
            );
        }
    }
    if !(camera.fov_deg.is_finite() && camera.fov_deg > 1.0 && camera.fov_deg < 170.0) {
        bad(
            "fov_deg",
            format!("the vertical field of view must be within (1°, 170°) (default 40), got {}", camera.fov_deg),
        );
    }
    let sizes = CameraSettings::MIN_SIZE..=CameraSettings::MAX_SIZE;
    for (name, v) in [("width", camera.width), ("height", camera.height)] {
        if !sizes.contains(&v) {
            bad(
                name,
                format!(
                    "must be within {}..={} pixels (default 640×480), got {v}",
                    CameraSettings::MIN_SIZE,
                    CameraSettings::MAX_SIZE
                ),
            );
        }
    }
    if let Some([lo, hi]) = camera.colour_range
        && !(lo.is_finite() && hi.is_finite() && lo < hi)
    {
        bad("colour_range", format!("must be [low, high] with finite low < high, got [{lo}, {hi}]"));
    }
}

/// Pairs involving a fluid that no `[[interaction]]` names, as "a–b".
fn unset_fluid_pairs(scene: &Scene) -> Vec<String> {
    let named = |a: &str, b: &str| scene.interactions.iter().any(|e| e.names(a, b));
    let phases = &scene.phases;
    let mut unset = Vec::new();
    for (i, p) in phases.iter().enumerate() {
        for q in &phases[i..] {
            let involves_fluid = p.kind == PhaseKind::Fluid || q.kind == PhaseKind::Fluid;
            if involves_fluid && !named(&p.name, &q.name) {
                unset.push(format!("{}–{}", p.name, q.name));
            }
        }
    }
    unset
}

/// `[[interaction]]` entries: known phases, one value of a kind that fits the pair, no pair
/// twice, and a contact angle only where the fluid has its own cohesion to be relative to.
fn check_interactions(scene: &Scene, kinds: &HashMap<&str, PhaseKind>, issues: &mut Vec<Issue>) {
    let mut seen: HashMap<(String, String), usize> = HashMap::new();
    let self_cohesive = |fluid: &str| {
        scene
            .interactions
            .iter()
            .any(|e| e.names(fluid, fluid) && (e.c.is_some_and(|c| c != 0.0) || e.surface_tension.is_some()))
    };
    for (i, e) in scene.interactions.iter().enumerate() {
        let at = |k: &str| vec![key("interaction"), Segment::Index(i), key(k)];
        let mut bad = |k: &str, message: String| issues.push(Issue { path: at(k), message });
        if e.phases.len() != 2 {
            bad(
                "phases",
                format!(
                    "must name exactly two phases (the same one twice for a phase with itself), got {}",
                    e.phases.len()
                ),
            );
            continue;
        }
        let (a, b) = (e.phases[0].as_str(), e.phases[1].as_str());
        let (Some(&ka), Some(&kb)) = (kinds.get(a), kinds.get(b)) else {
            let unknown = if kinds.contains_key(a) { b } else { a };
            let names: Vec<&str> = scene.phases.iter().map(|p| p.name.as_str()).collect();
            bad("phases", format!("unknown phase \"{unknown}\"; the scene defines {names:?}"));
            continue;
        };
        let pair = if a <= b { (a.to_owned(), b.to_owned()) } else { (b.to_owned(), a.to_owned()) };
        if let Some(first) = seen.insert(pair, i) {
            bad("phases", format!("the pair {a}–{b} is already given by interaction[{first}]; give each pair once"));
        }
        if ka == PhaseKind::Solid && kb == PhaseKind::Solid {
            bad("phases", format!("{a}–{b} are both solids: static boundary particles exert no force on each other"));
            continue;
        }
        let given = [e.c.is_some(), e.contact_angle_deg.is_some(), e.surface_tension.is_some()];
        if given.iter().filter(|g| **g).count() != 1 {
            bad("c", "give exactly one of `c` (the coefficient), `contact_angle_deg` (fluid–solid) or `surface_tension` (N/m, a fluid with itself)".into());
            continue;
        }
        if let Some(c) = e.c
            && !c.is_finite()
        {
            bad("c", format!("must be a finite coefficient (negative = cohesive), got {c}"));
        }
        if let Some(gamma) = e.surface_tension {
            if a != b {
                bad(
                    "surface_tension",
                    format!("is for a fluid with itself; for {a}–{b} give `c` or `contact_angle_deg`"),
                );
            } else if !(gamma.is_finite() && gamma > 0.0) {
                bad(
                    "surface_tension",
                    format!("must be a positive surface tension in N/m (water: 0.0728), got {gamma}"),
                );
            }
        }
        if let Some(theta) = e.contact_angle_deg {
            let fluid = match (ka, kb) {
                (PhaseKind::Fluid, PhaseKind::Solid) => Some(a),
                (PhaseKind::Solid, PhaseKind::Fluid) => Some(b),
                _ => None,
            };
            match fluid {
                None => bad("contact_angle_deg", format!("is for a fluid–solid pair; {a}–{b} needs `c`")),
                Some(_) if !(theta.is_finite() && (0.0..=180.0).contains(&theta)) => {
                    bad("contact_angle_deg", format!("must be an angle within [0, 180] degrees, got {theta}"))
                }
                Some(f) if !self_cohesive(f) => bad(
                    "contact_angle_deg",
                    format!(
                        "a contact angle is relative to the fluid's own cohesion: add an [[interaction]] for {f}–{f} with a non-zero `c` or a `surface_tension`"
                    ),
                ),
                _ => {}
            }
        }
    }
}

/// Keyframes: finite values, a rotation axis when there is an angle, times strictly
/// increasing and not negative.
fn check_keyframes(keys: &[super::KeyframeSpec], at: impl Fn(usize, &str) -> Vec<Segment>, issues: &mut Vec<Issue>) {
    for (k, key) in keys.iter().enumerate() {
        if !(key.time.is_finite() && key.time >= 0.0) {
            issues.push(Issue { path: at(k, "time"), message: format!("must be a time ≥ 0 in s, got {}", key.time) });
        } else if k > 0 && key.time <= keys[k - 1].time {
            issues.push(Issue {
                path: at(k, "time"),
                message: format!(
                    "keyframes must be in increasing time order: {} s follows {} s",
                    key.time,
                    keys[k - 1].time
                ),
            });
        }
        if key.translation.iter().any(|c| !c.is_finite()) {
            issues.push(Issue { path: at(k, "translation"), message: "must be three finite numbers in m".into() });
        }
        if !key.angle_deg.is_finite() {
            issues.push(Issue { path: at(k, "angle_deg"), message: format!("must be finite, got {}", key.angle_deg) });
        }
        let axis = glam::Vec3::from(key.axis);
        if !(axis.is_finite() && (axis.length() > 1e-6 || key.angle_deg == 0.0)) {
            issues.push(Issue { path: at(k, "axis"), message: "must be a finite, non-zero vector".into() });
        }
    }
}

fn check_shape(shape: &Shape, solid: bool) -> Result<(), String> {
    let finite = |v: &[f32]| v.iter().all(|x| x.is_finite());
    match shape {
        Shape::Ellipsoid { centre, radii } => {
            if !(finite(centre) && radii.iter().all(|r| r.is_finite() && *r > 0.0)) {
                return Err(format!("ellipsoid needs a finite centre and three positive radii, got radii {radii:?}"));
            }
        }
        Shape::Cylinder { base, axis, radius, .. } => {
            if !(finite(base) && finite(axis) && glam::Vec3::from(*axis).length() > 0.0) {
                return Err(format!(
                    "cylinder needs a finite base and a non-zero axis (base to top), got axis {axis:?}"
                ));
            }
            if !(radius.is_finite() && *radius > 0.0) {
                return Err(format!("cylinder needs a positive radius, got {radius}"));
            }
        }
        Shape::Mesh { path, scale, translation } => {
            if !(scale.is_finite() && *scale > 0.0 && finite(translation)) {
                return Err(format!("mesh needs a positive scale and a finite translation, got scale {scale}"));
            }
            // Containers and fluid volumes need an inside, and a mesh solid's band is placed
            // by inside/outside queries too: every mesh must be closed.
            let mesh = crate::mesh::TriMesh::from_obj_file(std::path::Path::new(path)).map_err(|e| e.to_string())?;
            mesh.check_closed(path).map_err(|e| e.to_string())?;
        }
        Shape::Box { min, max } => {
            if !finite(min) || !finite(max) || (0..3).any(|a| max[a] <= min[a]) {
                return Err(format!("box needs finite min < max on every axis, got min {min:?} max {max:?}"));
            }
        }
        Shape::Sphere { centre, radius } => {
            if !(finite(centre) && radius.is_finite() && *radius > 0.0) {
                return Err(format!("sphere needs a finite centre and a positive radius, got radius {radius}"));
            }
        }
        Shape::Plane { point, normal, size } => {
            if !solid {
                return Err("a fluid cannot be a plane; use a box, sphere, ellipsoid, cylinder or mesh".into());
            }
            if !finite(point) || !finite(normal) || glam::Vec3::from(*normal).length() < 1e-6 {
                return Err("plane needs a finite point and a non-zero normal".into());
            }
            if !(size.iter().all(|s| s.is_finite() && *s > 0.0)) {
                return Err(format!("plane size must be two positive lengths in m, got {size:?}"));
            }
        }
    }
    Ok(())
}
