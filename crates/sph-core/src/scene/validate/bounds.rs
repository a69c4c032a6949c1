//! The extent of a scene and the time step it implies: the axis-aligned bounds of shapes,
//! solids (over their motion) and the whole scene, and the CFL figures derived from them.
//! The camera check and the CFL check need them here, and the run sizes its grid with them.

pub use crate::geometry::shape_bounds;
use crate::scene::{Scene, Shape, SolidSpec};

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

/// The time step in use and the CFL bound Δt ≤ λΔx/v (the load-time CFL check of
/// docs/scene-format.md).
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
pub fn solid_bounds(solid: &SolidSpec) -> (glam::Vec3, glam::Vec3) {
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
