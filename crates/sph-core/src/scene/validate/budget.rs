//! The particle budget: an estimate of how many particles a scene creates (fluid volumes,
//! boundary layers, bubbles, every emitter's stream) against [`MAX_PARTICLES`], the
//! `simulation.max_fluid_particles` cap, and the memory that many need against the machine's
//! ([`memory_shortfall`], checked when a run is built).

use super::bounds::shape_bounds;
use super::{Issue, key, positive};
use crate::scene::{Scene, Shape};

/// The most particles a scene may create (fluid and boundary), so that a typo in the spacing
/// fails at load instead of exhausting memory.
pub const MAX_PARTICLES: f64 = 5.0e7;

/// `simulation.particle_spacing` against the particle count it implies, and
/// `simulation.max_fluid_particles`.
pub(super) fn check_budget(scene: &Scene, issues: &mut Vec<Issue>) {
    let sim = &scene.simulation;
    let estimated = estimate_particles(scene);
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
}

/// Bytes a run holds per particle on the CPU backend, neighbour lists included: about 900
/// measured without an interaction force (docs/performance.md, "Memory"), whose R-lists hold
/// about k³ ≈ 2.7 times the pairs at k = 1.4.
pub const BYTES_PER_PARTICLE: f64 = 1024.0;
/// The same with an interaction force.
pub const BYTES_PER_PARTICLE_WITH_INTERACTION: f64 = 3072.0;

/// The memory a run of `scene` needs (bytes) against `available` (the machine's, e.g.
/// MemAvailable): the message of a run that would abort on allocation partway, or None.
pub fn memory_shortfall(scene: &Scene, available: u64) -> Option<String> {
    let particles = estimate_particles(scene);
    let per = if scene.interactions.is_empty() { BYTES_PER_PARTICLE } else { BYTES_PER_PARTICLE_WITH_INTERACTION };
    let needed = particles * per;
    let gib = |b: f64| b / (1u64 << 30) as f64;
    (needed > available as f64).then(|| {
        format!(
            "this scene needs about {:.1} GiB ({particles:.3e} particles × {per} bytes, neighbour lists included), more \
             than the {:.1} GiB this machine has available; use a larger spacing or a smaller scene",
            gib(needed),
            gib(available as f64)
        )
    })
}

/// The memory this machine has available now (Linux: MemAvailable), if it can tell.
pub fn available_memory() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Fluid and boundary particles the scene creates over the run. Summed section by section in
/// a fixed order, so that the figure an error reports rounds the same way every time.
pub fn estimate_particles(scene: &Scene) -> f64 {
    let sim = &scene.simulation;
    let dx = sim.particle_spacing.max(1e-9) as f64;
    let mut estimated = 0.0f64;
    for f in &scene.fluids {
        estimated += approx_volume(&f.shape) / dx.powi(3);
    }
    for s in &scene.solids {
        estimated += approx_area(&s.shape) * s.layers as f64 / dx.powi(2);
    }
    for b in &scene.bubbles {
        estimated += approx_volume(&b.as_fluid().shape) / dx.powi(3);
    }
    for e in &scene.emitters {
        // An emitter with invalid figures has its own issue; its stream has no size to count.
        if positive(e.radius) && positive(e.speed) && positive(sim.particle_spacing) && e.start.is_finite() {
            // The disc's lattice points by its area: counting them would loop (r/Δx)² times for
            // any radius a typo makes.
            let disc = std::f64::consts::PI * (e.radius as f64 / sim.particle_spacing as f64).powi(2) + 1.0;
            estimated += e.nozzle(sim.duration).layer_count(sim.particle_spacing) as f64 * disc;
        }
    }
    estimated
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
