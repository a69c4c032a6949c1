//! The state a run starts from: boundary samples of every solid with their Akinci volumes,
//! the fluid volumes filled (minus what overlaps a solid), the bubbles, the emitters and the
//! pops, and the id layout (fluid ids below the capacity, boundary ids from it).

use super::Model;
use crate::bubbles::Bubble;
use crate::emitter::Emitter;
use crate::error::SceneError;
use crate::geometry::boundary::{akinci_volumes, sample_solid};
use crate::geometry::collide::Collider;
use crate::geometry::fill::fill_fluid;
use crate::geometry::sdf::{LoadedMesh, Sdf};
use crate::geometry::{Shape, shape_bounds};
use crate::kernels::KernelPair;
use crate::kinematics::Motion;
use crate::neighbours::grid::{CellSort, UniformGrid};
use crate::particles::{BoundaryParticles, FluidParticles, PermuteScratch};
use crate::scene::Scene;
use crate::wall::{BoundaryMethod, WallSolid};
use glam::Vec3;

/// What a backend takes over: the particles and the solids that move or guard.
#[derive(Clone, Debug, Default)]
pub struct ParticleState {
    /// Fluid particles (ids 0..), reserved for the capacity.
    pub fluid: FluidParticles,
    /// Boundary particles with their volumes, sorted by grid cell, ids from the capacity.
    pub boundary: BoundaryParticles,
    /// Each solid's keyframed motion (None = static).
    pub motions: Vec<Option<Motion>>,
    /// The solids that act as smooth walls (`simulation.boundary = "smooth"`) instead of
    /// boundary particles.
    pub walls: Vec<WallSolid>,
    /// The wall guard's colliders (empty when the guard is off).
    pub colliders: Vec<Collider>,
}

/// The initial state of a run: the backend's particles and the host's bookkeeping.
#[derive(Clone, Debug)]
pub struct InitialState {
    /// The particles and solids.
    pub particles: ParticleState,
    /// The nozzles.
    pub emitters: Vec<Emitter>,
    /// The bubbles (scene bubbles first, then one per film-forming emitter).
    pub bubbles: Vec<Bubble>,
    /// (time, index into `bubbles`) of the scene's pops, in time order.
    pub pops: Vec<(f64, usize)>,
    /// Per body: its display name.
    pub body_names: Vec<String>,
    /// Fluid particles dropped because they lay inside a solid or on its particles.
    pub removed_overlapping: usize,
    /// When the capacity stops an emitter early, which and when.
    pub capacity_note: Option<String>,
    /// The id the next emitted particle takes.
    pub next_id: u32,
}

impl InitialState {
    /// Builds the particles of `scene`, setting `model.capacity`.
    pub(super) fn build(scene: &Scene, model: &mut Model) -> Result<Self, SceneError> {
        let g = &model.grid;
        let grid = UniformGrid::new(g.lo, g.hi, g.reach, g.cells_per_radius);
        let dx = model.resolution.dx;
        let origin = model.name.clone();
        let load_mesh = |shape: &Shape, section: &str, index: usize| {
            LoadedMesh::of(shape).map_err(|e| {
                SceneError::single(origin.clone(), format!("{section}[{index}].shape"), None, e.to_string())
            })
        };
        let solid_meshes: Vec<_> =
            scene.solids.iter().enumerate().map(|(i, s)| load_mesh(&s.shape, "solid", i)).collect::<Result<_, _>>()?;
        let fluid_meshes: Vec<_> =
            scene.fluids.iter().enumerate().map(|(i, f)| load_mesh(&f.shape, "fluid", i)).collect::<Result<_, _>>()?;

        let walls = smooth_walls(scene, model, &solid_meshes);
        model.smooth_walls = walls.iter().flatten().count();
        let (mut boundary, boundary_cells, motions) =
            sample_boundary(scene, model, &grid, &solid_meshes, model.resolution.kernels(), &walls);
        let colliders: Vec<Collider> = scene.solids.iter().filter_map(|s| Collider::of(&s.surface())).collect();
        let solids = Solids { scene, meshes: &solid_meshes, colliders: &colliders, grid: &grid, walls: &walls };
        let (mut fluid, removed_overlapping) =
            fill_volumes(scene, model, &fluid_meshes, &solids, &boundary, &boundary_cells);
        let mut body_names: Vec<String> =
            scene.fluids.iter().enumerate().map(|(k, f)| format!("fluid[{k}] ({})", f.phase)).collect();
        let mut bubbles = fill_bubbles(scene, model, &mut fluid, &mut body_names);
        let (emitters, stream_particles) = build_emitters(scene, model, &mut bubbles, &mut body_names);

        let initial = fluid.len() as u64;
        let capacity = scene.simulation.max_fluid_particles.unwrap_or(initial + stream_particles).max(initial);
        let capacity_note = (initial + stream_particles > capacity).then(|| {
            // Emitters run side by side; a stream stops when the next layer does not fit.
            let per_second: f64 = scene
                .emitters
                .iter()
                .zip(&emitters)
                .map(|(e, em)| e.speed as f64 / dx as f64 * em.layer_size() as f64)
                .sum();
            let first_start = scene.emitters.iter().map(|e| e.start).fold(f32::MAX, f32::min) as f64;
            format!(
                "the emitters' streams ({stream_particles} particles) do not fit the capacity of {capacity} fluid \
                 particles ({initial} at the start): they stop at about t = {:.3} s",
                first_start + (capacity - initial) as f64 / per_second
            )
        });
        let capacity = usize::try_from(capacity).unwrap_or(usize::MAX);
        if fluid.is_empty() && emitters.is_empty() {
            return Err(SceneError::single(
                model.name.clone(),
                "fluid",
                None,
                "no fluid particle is left: every [[fluid]] volume is empty at this spacing or lies inside a solid",
            ));
        }
        // Boundary ids follow every fluid id the run can give out, emitted ones included.
        let next_id = fluid.len() as u32;
        for (k, id) in boundary.id.iter_mut().enumerate() {
            *id = capacity as u32 + boundary_cells.order[k];
        }
        reserve_fluid(&mut fluid, capacity);
        model.capacity = capacity;

        let mut pops: Vec<(f64, usize)> = scene
            .pops
            .iter()
            .map(|p| (p.time as f64, bubbles.iter().position(|b| b.name == p.bubble).expect("validated bubble")))
            .collect();
        pops.sort_by(|a, b| a.0.total_cmp(&b.0));
        let colliders = if model.wall_guard { colliders } else { Vec::new() };
        Ok(Self {
            particles: ParticleState {
                fluid,
                boundary,
                motions,
                colliders,
                walls: walls.into_iter().flatten().collect(),
            },
            emitters,
            bubbles,
            pops,
            body_names,
            removed_overlapping,
            capacity_note,
            next_id,
        })
    }
}

/// The solids as the fluid fill sees them.
struct Solids<'a> {
    scene: &'a Scene,
    meshes: &'a [Option<LoadedMesh>],
    colliders: &'a [Collider],
    grid: &'a UniformGrid,
    /// Per solid, its smooth wall (None: boundary particles).
    walls: &'a [Option<WallSolid>],
}

/// Per solid, its smooth wall where the scene asks for smooth walls and the solid allows one.
fn smooth_walls(scene: &Scene, model: &Model, meshes: &[Option<LoadedMesh>]) -> Vec<Option<WallSolid>> {
    scene
        .solids
        .iter()
        .zip(meshes)
        .map(|(solid, mesh)| {
            if model.boundary != BoundaryMethod::Smooth {
                return None;
            }
            let phase = model.phases.index_of(&solid.phase).expect("validated phase") as u16;
            WallSolid::of(&solid.surface(), phase, model.resolution.dx, mesh.as_ref(), solid_motion(solid))
        })
        .collect()
}

/// The keyframed motion of `solid` (None: static).
fn solid_motion(solid: &crate::scene::SolidSpec) -> Option<Motion> {
    (!solid.keyframes.is_empty()).then(|| {
        let (lo, hi) = shape_bounds(&solid.shape);
        Motion::new(&solid.keyframes, solid.pivot.map_or(0.5 * (lo + hi), Vec3::from))
    })
}

/// Boundary particles in their rest pose, sorted by cell, with their volumes; the cell sort;
/// each solid's motion.
fn sample_boundary(
    scene: &Scene,
    model: &Model,
    grid: &UniformGrid,
    meshes: &[Option<LoadedMesh>],
    kernels: KernelPair,
    walls: &[Option<WallSolid>],
) -> (BoundaryParticles, CellSort, Vec<Option<Motion>>) {
    let dx = model.resolution.dx;
    let mut boundary = BoundaryParticles::default();
    let mut motions = Vec::with_capacity(scene.solids.len());
    for (i, solid) in scene.solids.iter().enumerate() {
        if walls[i].is_none() {
            sample_solid(&solid.surface(), dx, meshes[i].as_ref(), &mut boundary.position);
        }
        let phase = model.phases.index_of(&solid.phase).expect("validated phase") as u16;
        boundary.phase.resize(boundary.position.len(), phase);
        boundary.solid.resize(boundary.position.len(), i as u16);
        motions.push(solid_motion(solid));
    }
    if motions.iter().any(Option::is_some) {
        boundary.rest_position = boundary.position.clone();
    }
    boundary.velocity = vec![Vec3::ZERO; boundary.position.len()];
    let mut cells = CellSort::default();
    cells.sort(grid, &boundary.position);
    boundary.volume = vec![0.0; boundary.position.len()];
    boundary.id = vec![0; boundary.position.len()];
    boundary.permute(&cells.order, &mut PermuteScratch::default());
    let n0 = model.resolution.n0;
    boundary.volume = match kernels {
        KernelPair::Poly6Spiky { density, .. } => akinci_volumes(&boundary.position, &cells, grid, &density, n0),
        KernelPair::Cubic(k) => akinci_volumes(&boundary.position, &cells, grid, &k, n0),
    };
    (boundary, cells, motions)
}

/// The `[[fluid]]` volumes' particles, minus any that would sit inside a solid or its
/// particle layer (how many were dropped is the second value).
fn fill_volumes(
    scene: &Scene,
    model: &Model,
    meshes: &[Option<LoadedMesh>],
    solids: &Solids<'_>,
    boundary: &BoundaryParticles,
    boundary_cells: &CellSort,
) -> (FluidParticles, usize) {
    let dx = model.resolution.dx;
    let mut fluid = FluidParticles::default();
    let mut removed_overlapping = 0;
    let min_gap2 = (0.5 * dx) * (0.5 * dx);
    let obstacles: Vec<(usize, Option<Sdf>)> = scene
        .solids
        .iter()
        .enumerate()
        .filter(|(_, s)| {
            !s.inside && matches!(s.shape, Shape::Ellipsoid { .. } | Shape::Cylinder { .. } | Shape::Mesh { .. })
        })
        .map(|(i, s)| (i, Sdf::of(&s.shape)))
        .collect();
    let inside_obstacle = |x: Vec3| {
        obstacles.iter().any(|&(i, sdf)| {
            let inside = match (sdf, &solids.meshes[i]) {
                (Some(sdf), _) => sdf.distance(x) < 0.0,
                (None, Some(mesh)) => mesh.query.contains(x),
                (None, None) => false,
            };
            inside && solids.scene.solids[i].keeps(x)
        })
    };
    // Inside a smooth wall or nearer its surface than the half spacing at which a fluid lattice
    // meets a wall (a particle nearer than that reads far above ρ0 from the wall alone; the
    // tolerance keeps a lattice that fills a box, whose first layer is at exactly Δx/2).
    let closest = (0.5 - 1e-3) * dx;
    let inside_wall = |x: Vec3| {
        solids.walls.iter().flatten().any(|w| {
            let mut inside = false;
            w.touches(x, w.thickness, closest, |t| inside |= t.coverage >= 0.5);
            inside
        })
    };
    for (f, spec) in scene.fluids.iter().enumerate() {
        let mut positions = Vec::new();
        let seed = scene.simulation.seed.wrapping_add(f as u64);
        fill_fluid(&spec.shape, spec.jitter, dx, seed, meshes[f].as_ref(), &mut positions);
        let phase = model.phases.index_of(&spec.phase).expect("validated phase");
        let rest_density = model.phases.get(phase).rest_density;
        // Where volumes overlap the later entry wins (a yolk inside the white).
        let later = &scene.fluids[f + 1..];
        let later_meshes = &meshes[f + 1..];
        for x in positions {
            let mut overlaps = false;
            boundary_cells.for_each_candidate(solids.grid, x, |b| {
                overlaps |= (x - boundary.position[b]).length_squared() < min_gap2;
            });
            // Inside a solid (behind its surface) is as wrong as on top of its particles.
            overlaps |= solids.colliders.iter().any(|c| c.is_behind(x)) || inside_obstacle(x) || inside_wall(x);
            let covered = later.iter().zip(later_meshes).any(|(g, mesh)| g.shape.contains(x, mesh.as_ref()));
            if covered {
                continue;
            }
            if overlaps {
                removed_overlapping += 1;
                continue;
            }
            let id = fluid.len() as u32;
            fluid.push(x, Vec3::from(spec.velocity), id, phase as u16, rest_density, f as u32);
        }
    }
    (fluid, removed_overlapping)
}

/// Fills every `[[bubble]]` with gas particles carrying its film phase, and returns the
/// bubbles.
fn fill_bubbles(scene: &Scene, model: &Model, fluid: &mut FluidParticles, body_names: &mut Vec<String>) -> Vec<Bubble> {
    let phases = &model.phases;
    let mut bubbles = Vec::with_capacity(scene.bubbles.len());
    for (k, spec) in scene.bubbles.iter().enumerate() {
        let body = (scene.fluids.len() + k) as u32;
        let mut positions = Vec::new();
        let seed = scene.simulation.seed.wrapping_add(body as u64);
        let volume = spec.as_fluid();
        fill_fluid(&volume.shape, volume.jitter, model.resolution.dx, seed, None, &mut positions);
        let gas = phases.index_of(&spec.gas_phase).expect("validated phase");
        let film = phases.index_of(&spec.film_phase).expect("validated phase") as u16;
        let rest_density = phases.get(gas).rest_density;
        for x in positions {
            let id = fluid.len() as u32;
            fluid.push(x, Vec3::from(spec.velocity), id, gas as u16, rest_density, body);
            *fluid.film_phase.last_mut().expect("just pushed") = film;
        }
        body_names.push(spec.name_at(k));
        bubbles.push(Bubble {
            name: spec.name_at(k),
            body,
            film_phase: film,
            gas_phase: gas as u16,
            film_volume: spec.film_volume(),
            particle_volume: (phases.get(gas).mass / rest_density) as f64,
            surface_count: 0,
            film_fraction: 0.0,
            overfull: false,
            popped: false,
            fixed_fraction: None,
        });
    }
    bubbles
}

/// The emitters (a film-forming one also adds its stream as a bubble), and the particles
/// their whole streams hold.
fn build_emitters(
    scene: &Scene,
    model: &Model,
    bubbles: &mut Vec<Bubble>,
    body_names: &mut Vec<String>,
) -> (Vec<Emitter>, u64) {
    let (phases, sim) = (&model.phases, &scene.simulation);
    let mut emitters = Vec::with_capacity(scene.emitters.len());
    let mut stream_particles = 0u64;
    for (k, spec) in scene.emitters.iter().enumerate() {
        let body = (scene.fluids.len() + scene.bubbles.len() + k) as u32;
        let phase = phases.index_of(&spec.phase).expect("validated phase") as u16;
        let nozzle = spec.nozzle(sim.duration);
        let mut emitter = Emitter::new(&nozzle, sim.particle_spacing, phase, body);
        if let (Some(film), Some(a)) = (&spec.film_phase, spec.film_fraction) {
            let film = phases.index_of(film).expect("validated phase") as u16;
            emitter.film_phase = Some(film);
            let p = phases.get(phase as usize);
            bubbles.push(Bubble {
                name: format!("emitter[{k}]"),
                body,
                film_phase: film,
                gas_phase: phase,
                film_volume: 0.0,
                particle_volume: (p.mass / p.rest_density) as f64,
                surface_count: 0,
                film_fraction: a,
                overfull: false,
                popped: false,
                fixed_fraction: Some(a),
            });
        }
        stream_particles += nozzle.layer_count(sim.particle_spacing) * emitter.layer_size() as u64;
        body_names.push(format!("emitter[{k}] ({})", spec.phase));
        emitters.push(emitter);
    }
    (emitters, stream_particles)
}

/// Reserves every fluid array for `capacity` particles, so emitting never reallocates.
pub(crate) fn reserve_fluid(fluid: &mut FluidParticles, capacity: usize) {
    let extra = capacity.saturating_sub(fluid.len());
    fluid.position.reserve_exact(extra);
    fluid.velocity.reserve_exact(extra);
    fluid.id.reserve_exact(extra);
    fluid.phase.reserve_exact(extra);
    fluid.density.reserve_exact(extra);
    fluid.pressure.reserve_exact(extra);
    fluid.body.reserve_exact(extra);
    fluid.surface.reserve_exact(extra);
    fluid.film.reserve_exact(extra);
    fluid.film_phase.reserve_exact(extra);
}
