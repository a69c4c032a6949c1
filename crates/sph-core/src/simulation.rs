//! A running simulation: builds particles from a validated scene and advances them with
//! Algorithm 1 (neighbour search, non-pressure forces, pressure loop, integration).

use crate::boundary::{akinci_volumes, sample_solid};
use crate::bubble::{Bubble, FilmScratch, update_films};
use crate::collide::Collider;
use crate::emitter::{Emitter, layer_count};
use crate::error::{SceneError, SimulationError};
use crate::fill::fill_fluid;
use crate::forces::interaction::{AkinciCurvature, InteractionShape, PairShape, PairwiseForce, calibration};
use crate::forces::viscosity::Viscosity;
use crate::forces::{FluidContext, NonPressureForce, PredictedForce, xsph};
use crate::grid::{CellSort, UniformGrid};
use crate::io::{KIND_BOUNDARY, KIND_FLUID, Snapshot};
use crate::kernels::{
    CubicSpline, Kernel, Poly6, Spiky, lattice_gradient_normalisation, lattice_neighbourhood, lattice_number_density,
    pcisph_delta,
};
use crate::kinematics::Motion;
use crate::neighbours::NeighbourList;
use crate::particles::{BoundaryParticles, FluidParticles, PermuteScratch};
use crate::phase::PhaseTable;
use crate::phase::coefficients::CoefficientTable;
use crate::scene::Shape;
use crate::scene::validate::{TimeStepBounds, scene_bounds, time_step_bounds};
use crate::scene::{InteractionModel, KernelChoice, PhaseKind, Scene, TimeStepMode};
use crate::sdf::{LoadedMesh, Sdf};
use crate::solver::pcisph::{Pcisph, PcisphSettings};
use crate::solver::{PressureOutput, PressureSolver, SolveStats};
use crate::surface::{
    ColourGradientDetector, CoverVectorDetector, CoverVectorParams, Detector, DetectorChoice, NeighbourCountDetector,
    SurfaceClassifier,
};
use glam::Vec3;
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

/// The kernels a scene selected, resolved to concrete types so hot loops are monomorphic.
#[derive(Clone, Copy, Debug)]
enum Kernels {
    Poly6Spiky { density: Poly6, gradient: Spiky },
    Cubic(CubicSpline),
}

/// Wall-clock time of each stage of a step, in ms.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StageTimes {
    /// Cell sort, reordering and neighbour lists.
    pub neighbours_ms: f64,
    /// Surface detection and film fractions (0 when not run in this step).
    pub surface_ms: f64,
    /// Gravity, viscosity, wall friction.
    pub non_pressure_ms: f64,
    /// The PCISPH loop.
    pub pressure_ms: f64,
    /// Integration, XSPH and the stability check.
    pub integrate_ms: f64,
}

/// Figures of one step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StepStats {
    /// Index of the step (0-based).
    pub step: u64,
    /// Δt used (s).
    pub dt: f32,
    /// PCISPH iterations.
    pub iterations: u32,
    /// Largest compression (ρ* − ρ0)/ρ0 over fluid particles after the last iteration.
    pub max_density_error: f32,
    /// Mean compression over fluid particles.
    pub mean_density_error: f32,
    /// Largest fluid speed after the step (m/s).
    pub max_speed: f32,
    /// Fluid particles the wall guard put back on a solid's surface in this step.
    pub wall_corrections: u32,
    /// Fluid particles removed in this step because they left `simulation.domain`.
    pub left_domain: u32,
    /// Total pressure force of the boundary on the fluid in this step (N).
    pub wall_force: [f64; 3],
    /// Stage timings.
    pub times: StageTimes,
}

/// Figures of one frame (the steps between two outputs).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct FrameStats {
    /// Frame index (1 = the first frame after the initial state).
    pub frame: u64,
    /// Simulated time at the end of the frame (s).
    pub time: f64,
    /// Steps in this frame.
    pub steps: u32,
    /// Fluid plus boundary particles.
    pub particles: usize,
    /// Mean PCISPH iterations per step.
    pub avg_iterations: f64,
    /// Largest max density error of the frame's steps.
    pub max_density_error: f32,
    /// Mean of the steps' mean density errors.
    pub mean_density_error: f32,
    /// Wall-clock ms per step.
    pub ms_per_step: f64,
    /// Wall-guard interventions in this frame (particle-steps).
    pub wall_corrections: u64,
    /// Fluid particles removed in the frame because they left `simulation.domain`.
    pub left_domain: u64,
    /// Per body (each `[[fluid]]`, then each `[[bubble]]`): particles and surface particles
    /// at the end of the frame.
    pub bodies: Vec<BodyStats>,
}

/// Figures of one body (a `[[fluid]]` or `[[bubble]]` entry) at the end of a frame.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct BodyStats {
    /// `fluid[k]` (with its phase) or the bubble's name.
    pub name: String,
    /// Particles left in the body.
    pub particles: usize,
    /// Of which the surface detector flagged.
    pub surface: usize,
    /// For a bubble: the film fraction a of its surface particles.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub film_fraction: Option<f32>,
    /// For a bubble: the film volume its particles hold, a·N_surface·V (m³).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub film_volume: Option<f64>,
    /// For a bubble: popped.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub popped: bool,
}

/// Per-phase figures for `sphrs info`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PhaseInfo {
    /// Phase name.
    pub name: String,
    /// `fluid` or `solid`.
    pub kind: PhaseKind,
    /// Particles of this phase.
    pub particles: usize,
    /// Rest density (kg/m³).
    pub rest_density: f32,
    /// Particle mass (kg); for solids, the mass a fluid particle of this ρ0 would have.
    pub mass: f32,
    /// Kinematic viscosity ν (m²/s); for a solid, the wall friction it exerts (0: free slip).
    pub viscosity: f32,
    /// For a fluid with a self-coefficient: the surface tension (N/m) c_αα means, by the
    /// calibration of SPEC §6.3 (continuum estimate × the measured discrete ratio).
    pub surface_tension: Option<f64>,
}

/// One entry of the coefficient table for `sphrs info`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CoefficientInfo {
    /// The two phases.
    pub phases: [String; 2],
    /// c_ab.
    pub c: f32,
    /// `c`, `surface_tension = …`, `contact_angle_deg = … (relation)` or `unset`.
    pub source: String,
}

/// The interaction force of a scene for `sphrs info`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InteractionInfo {
    /// Model name.
    pub model: &'static str,
    /// k = R/h.
    pub ratio: f32,
    /// R (m).
    pub radius: f32,
    /// Neighbours of the prototype lattice particle within R.
    pub prototype_neighbours: usize,
    /// The model's γ over the continuum estimate at this k (SPEC §6.3), which
    /// `surface_tension` entries are divided by.
    pub discrete_ratio: f64,
    /// The smallest and largest k that ratio was measured at (NaN if never measured).
    pub measured_k_range: [f32; 2],
    /// Every pair involving a fluid, a ≤ b.
    pub coefficients: Vec<CoefficientInfo>,
}

/// What a scene resolves to: counts, scales and solver constants.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimulationInfo {
    /// Scene name.
    pub name: String,
    /// Fluid particles.
    pub n_fluid: usize,
    /// Boundary particles.
    pub n_boundary: usize,
    /// Per phase.
    pub phases: Vec<PhaseInfo>,
    /// Δx (m).
    pub particle_spacing: f32,
    /// h (m).
    pub support_radius: f32,
    /// Kernel pair.
    pub kernel: KernelChoice,
    /// n0 = Σ W of the prototype lattice (1/m³).
    pub rest_number_density: f32,
    /// Neighbours of the prototype particle within h (self excluded).
    pub prototype_neighbours: usize,
    /// PCISPH δ in use at the scene's Δt (Pa·m³/kg), the same for every phase.
    pub delta: f32,
    /// δ·Δt²/Δx² of the prototype before the gradient normalisation (dimensionless; 1.339 for
    /// Spiky with h = 2Δx and m = ρ0Δx³, 1.365 with the lattice mass).
    pub delta_dt2_over_dx2: f32,
    /// Lattice normalisation C of the pressure gradient (see `kernels`).
    pub gradient_normalisation: f32,
    /// Fixed or adaptive.
    pub time_step: TimeStepMode,
    /// Δt in use, or the largest adaptive Δt (s).
    pub dt: f32,
    /// CFL bound cfl_number·Δx/v (s).
    pub cfl_dt: f32,
    /// The speed v the CFL bound assumes (m/s).
    pub speed_estimate: f32,
    /// Speed that stops the run (m/s), at Δt (adaptive steps use h/Δt of each step unless
    /// the scene sets `max_speed`).
    pub max_speed: f32,
    /// Steps per frame (fixed step) or the minimum (adaptive).
    pub substeps: u32,
    /// Whether the wall guard is on.
    pub wall_guard: bool,
    /// Frames in `duration`.
    pub frames: u64,
    /// Fluid particles dropped because they lay inside a solid or within 0.5Δx of a boundary
    /// particle.
    pub removed_overlapping: usize,
    /// The pairwise interaction force, when any coefficient involving a fluid is non-zero.
    pub interaction: Option<InteractionInfo>,
    /// The surface detector and when it runs.
    pub surface_detection: String,
    /// Fluid particles the run may hold (initial fluid plus emitted streams, or
    /// `simulation.max_fluid_particles`).
    pub capacity: usize,
    /// When the capacity stops an emitter early, which and when.
    pub capacity_note: Option<String>,
    /// When a fixed Δt is above the capillary step of the strongest surface tension (the
    /// interaction force's stability bound), what Δt would be stable.
    pub time_step_note: Option<String>,
}

/// A simulation in progress.
pub struct Simulation {
    scene: Scene,
    phases: PhaseTable,
    dx: f32,
    h: f32,
    n0: f32,
    kernels: Kernels,
    grid: UniformGrid,
    fluid: FluidParticles,
    boundary: BoundaryParticles,
    fluid_cells: CellSort,
    boundary_cells: CellSort,
    fluid_neighbours: NeighbourList,
    boundary_neighbours: NeighbourList,
    fluid_interaction_neighbours: NeighbourList,
    boundary_interaction_neighbours: NeighbourList,
    coefficients: CoefficientTable,
    interaction: Option<PairwiseForce>,
    solver: Box<dyn PressureSolver>,
    forces: Vec<Box<dyn NonPressureForce>>,
    colliders: Vec<Collider>,
    /// Each solid's keyframed motion (None = static).
    motions: Vec<Option<Motion>>,
    /// True when some solid has keyframes.
    kinematic: bool,
    /// Per solid: whether it moves in the current step.
    solid_moving: Vec<bool>,
    /// Which fluid particles stay, for removals (reserved at the capacity).
    keep_scratch: Vec<bool>,
    accel: Vec<Vec3>,
    permute_scratch: PermuteScratch,
    xsph_scratch: Vec<Vec3>,
    delta_dt2: f32,
    gradient_normalisation: f32,
    bounds: TimeStepBounds,
    removed_overlapping: usize,
    time: f64,
    steps: u64,
    frame: u64,
    last: StepStats,
    detector: Detector,
    /// Detect in every step (bubbles, or `every_step`), not only at load and after each frame.
    detect_each_step: bool,
    per_body: bool,
    body_names: Vec<String>,
    bubbles: Vec<Bubble>,
    film_scratch: FilmScratch,
    /// (time, index into `bubbles`) of pops not yet done.
    pending_pops: Vec<(f64, usize)>,
    emitters: Vec<Emitter>,
    /// The fixed capacity of fluid particles (`simulation.max_fluid_particles`).
    capacity: usize,
    /// The id the next emitted particle takes.
    next_id: u32,
    /// When the capacity will stop an emitter, for `info`.
    capacity_note: Option<String>,
}

/// The detector `[simulation.surface]` selects, for spacing `dx` and support `h`.
fn surface_detector(scene: &Scene, dx: f32, h: f32) -> Result<Detector, crate::surface::SurfaceParamsError> {
    let s = &scene.simulation.surface;
    Ok(match s.detector {
        DetectorChoice::CoverVector => Detector::CoverVector(CoverVectorDetector::new(CoverVectorParams {
            r1: s.r1 * h,
            r2: s.r2 * h,
            phi: s.cone_angle_deg.to_radians(),
            ..CoverVectorParams::for_support(h)
        })?),
        DetectorChoice::ColourGradient => Detector::ColourGradient(ColourGradientDetector::for_lattice(dx, h)?),
        DetectorChoice::NeighbourCount => Detector::NeighbourCount(NeighbourCountDetector::for_lattice(dx, h)?),
    })
}

impl Simulation {
    /// Loads, validates and builds a scene file with `--set` style overrides.
    pub fn from_file(
        path: impl AsRef<std::path::Path>,
        overrides: &[crate::scene::Override],
    ) -> Result<Self, SceneError> {
        let (scene, _warnings) = crate::scene::SceneSource::from_file(path)?.load(overrides)?;
        Self::new(scene)
    }

    /// Builds the particles of a validated scene.
    pub fn new(scene: Scene) -> Result<Self, SceneError> {
        if let Err(issues) = crate::scene::validate::validate(&scene) {
            let origin = scene.name.as_deref().unwrap_or("<scene>");
            return Err(crate::scene::validate::issues_error(origin, issues, &|_| None));
        }
        let sim = &scene.simulation;
        let dx = sim.particle_spacing;
        let h = sim.support_ratio * dx;
        let kernels = match sim.kernel {
            KernelChoice::Poly6Spiky => Kernels::Poly6Spiky { density: Poly6::new(h), gradient: Spiky::new(h) },
            KernelChoice::Cubic => Kernels::Cubic(CubicSpline::new(h)),
        };
        let n0 = match kernels {
            Kernels::Poly6Spiky { density, .. } => lattice_number_density(&density, dx),
            Kernels::Cubic(k) => lattice_number_density(&k, dx),
        };
        let phases = PhaseTable::new(&scene, n0);
        // δ·Δt² is independent of the phase (m/ρ0 = 1/n0); evaluate it for unit density.
        let (raw_delta_dt2, gradient_normalisation) = match kernels {
            Kernels::Poly6Spiky { gradient, .. } => {
                (pcisph_delta(&gradient, dx, 1.0, 1.0 / n0, 1.0), lattice_gradient_normalisation(&gradient, dx, n0))
            }
            Kernels::Cubic(k) => (pcisph_delta(&k, dx, 1.0, 1.0 / n0, 1.0), lattice_gradient_normalisation(&k, dx, n0)),
        };
        let delta_dt2 = raw_delta_dt2 * gradient_normalisation;
        let has_films = !scene.bubbles.is_empty() || scene.emitters.iter().any(|e| e.film_phase.is_some());
        let shape = InteractionShape::for_settings(sim, h);
        let coefficients = CoefficientTable::new(&scene, &phases, &shape);
        let solid_shape = InteractionShape::solid_for_settings(sim, h);
        let interaction = PairwiseForce::new(shape, solid_shape, &coefficients, &phases)
            .map(|f| if has_films { f.with_films() } else { f });
        // One grid serves both lists: its cell is the larger radius.
        let reach = interaction.as_ref().map_or(h, |f| f.radius().max(h));

        let (lo, hi) = scene_bounds(&scene);
        // Room for the deepest boundary layers (8 at most, (l + ½)Δx behind a surface) plus
        // the largest radius.
        let pad = Vec3::splat(reach + 9.0 * dx);
        // Half-size cells when the interaction radius sets the scan (see `grid`).
        let cells_per_radius = if interaction.is_some() { 2 } else { 1 };
        let grid = UniformGrid::new(lo - pad, hi + pad, reach, cells_per_radius);

        let origin = scene.name.clone().unwrap_or_default();
        let load_mesh = |shape: &crate::scene::Shape, section: &str, index: usize| {
            LoadedMesh::of(shape).map_err(|e| {
                SceneError::single(origin.clone(), format!("{section}[{index}].shape"), None, e.to_string())
            })
        };
        let solid_meshes = scene
            .solids
            .iter()
            .enumerate()
            .map(|(i, s)| load_mesh(&s.shape, "solid", i))
            .collect::<Result<Vec<_>, _>>()?;
        let fluid_meshes = scene
            .fluids
            .iter()
            .enumerate()
            .map(|(i, f)| load_mesh(&f.shape, "fluid", i))
            .collect::<Result<Vec<_>, _>>()?;

        // Boundary particles in their rest pose, sorted by cell (again after each move of a
        // kinematic solid).
        let mut boundary = BoundaryParticles::default();
        let mut motions = Vec::with_capacity(scene.solids.len());
        for (i, solid) in scene.solids.iter().enumerate() {
            sample_solid(solid, dx, solid_meshes[i].as_ref(), &mut boundary.position);
            let phase = phases.index_of(&solid.phase).expect("validated phase") as u16;
            boundary.phase.resize(boundary.position.len(), phase);
            boundary.solid.resize(boundary.position.len(), i as u16);
            motions.push((!solid.keyframes.is_empty()).then(|| {
                let (lo, hi) = crate::scene::validate::shape_bounds(&solid.shape);
                Motion::new(&solid.keyframes, solid.pivot.map_or(0.5 * (lo + hi), Vec3::from))
            }));
        }
        let kinematic = motions.iter().any(Option::is_some);
        if kinematic {
            boundary.rest_position = boundary.position.clone();
        }
        boundary.velocity = vec![Vec3::ZERO; boundary.position.len()];
        let mut boundary_cells = CellSort::default();
        boundary_cells.sort(&grid, &boundary.position);
        boundary.volume = vec![0.0; boundary.position.len()];
        boundary.id = vec![0; boundary.position.len()];
        let mut permute_scratch = PermuteScratch::default();
        boundary.permute(&boundary_cells.order, &mut permute_scratch);
        boundary.volume = match kernels {
            Kernels::Poly6Spiky { density, .. } => {
                akinci_volumes(&boundary.position, &boundary_cells, &grid, &density, n0)
            }
            Kernels::Cubic(k) => akinci_volumes(&boundary.position, &boundary_cells, &grid, &k, n0),
        };

        // Fluid particles, minus any that would sit inside a solid's particle layer.
        let mut fluid = FluidParticles::default();
        let mut removed_overlapping = 0;
        let min_gap2 = (0.5 * dx) * (0.5 * dx);
        let colliders: Vec<Collider> = scene.solids.iter().filter_map(Collider::of).collect();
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
                let inside = match (sdf, &solid_meshes[i]) {
                    (Some(sdf), _) => sdf.distance(x) < 0.0,
                    (None, Some(mesh)) => mesh.query.contains(x),
                    (None, None) => false,
                };
                inside && scene.solids[i].keeps(x)
            })
        };
        for (f, spec) in scene.fluids.iter().enumerate() {
            let mut positions = Vec::new();
            fill_fluid(spec, dx, sim.seed.wrapping_add(f as u64), fluid_meshes[f].as_ref(), &mut positions);
            let phase = phases.index_of(&spec.phase).expect("validated phase");
            let rest_density = phases.get(phase).rest_density;
            // Where volumes overlap the later entry wins (a yolk inside the white).
            let later = &scene.fluids[f + 1..];
            let later_meshes = &fluid_meshes[f + 1..];
            for x in positions {
                let mut overlaps = false;
                boundary_cells.for_each_candidate(&grid, x, |b| {
                    overlaps |= (x - boundary.position[b]).length_squared() < min_gap2;
                });
                // Inside a solid (behind its surface) is as wrong as on top of its particles.
                overlaps |= colliders.iter().any(|c| c.is_behind(x)) || inside_obstacle(x);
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
        let mut body_names: Vec<String> =
            scene.fluids.iter().enumerate().map(|(k, f)| format!("fluid[{k}] ({})", f.phase)).collect();
        let mut bubbles = Vec::with_capacity(scene.bubbles.len());
        for (k, spec) in scene.bubbles.iter().enumerate() {
            let body = (scene.fluids.len() + k) as u32;
            let mut positions = Vec::new();
            fill_fluid(&spec.as_fluid(), dx, sim.seed.wrapping_add(body as u64), None, &mut positions);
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
        let mut emitters = Vec::with_capacity(scene.emitters.len());
        let mut stream_particles = 0u64;
        for (k, spec) in scene.emitters.iter().enumerate() {
            let body = (scene.fluids.len() + scene.bubbles.len() + k) as u32;
            let phase = phases.index_of(&spec.phase).expect("validated phase") as u16;
            let mut emitter = Emitter::new(spec, sim, phase, body);
            if let (Some(film), Some(a)) = (&spec.film_phase, spec.film_fraction) {
                let film = phases.index_of(film).expect("validated phase") as u16;
                emitter.film_phase = Some(film);
                bubbles.push(Bubble {
                    name: format!("emitter[{k}]"),
                    body,
                    film_phase: film,
                    gas_phase: phase,
                    film_volume: 0.0,
                    particle_volume: (phases.get(phase as usize).mass / phases.get(phase as usize).rest_density) as f64,
                    surface_count: 0,
                    film_fraction: a,
                    overfull: false,
                    popped: false,
                    fixed_fraction: Some(a),
                });
            }
            stream_particles += layer_count(spec, sim) * emitter.layer_size() as u64;
            body_names.push(format!("emitter[{k}] ({})", spec.phase));
            emitters.push(emitter);
        }
        let initial = fluid.len() as u64;
        let capacity = sim.max_fluid_particles.unwrap_or(initial + stream_particles).max(initial);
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
                scene.name.clone().unwrap_or_default(),
                "fluid",
                None,
                "no fluid particle is left: every [[fluid]] volume is empty at this spacing or lies inside a solid",
            ));
        }
        // Boundary ids follow every fluid id the run can give out, emitted ones included.
        let next_id = fluid.len() as u32;
        let n_fluid = capacity as u32;
        for (k, id) in boundary.id.iter_mut().enumerate() {
            *id = n_fluid + boundary_cells.order[k];
        }
        reserve_fluid(&mut fluid, capacity);
        permute_scratch.reserve(capacity);

        let settings = PcisphSettings {
            max_density_error: sim.solver.max_density_error,
            min_iterations: sim.solver.min_iterations,
            max_iterations: sim.solver.max_iterations,
            delta_dt2,
            gradient_scale: 1.0 / gradient_normalisation,
        };
        let solver: Box<dyn PressureSolver> = match kernels {
            Kernels::Poly6Spiky { density, .. } => Box::new(Pcisph::new(settings, density, capacity)),
            Kernels::Cubic(k) => Box::new(Pcisph::new(settings, k, capacity)),
        };
        let bounds = time_step_bounds(&scene);
        let n = capacity;
        let interaction = interaction.map(|f| f.with_capacity(n));
        let mut forces: Vec<Box<dyn NonPressureForce>> = vec![Box::new(Viscosity)];
        if scene.simulation.interaction_model == InteractionModel::Akinci2013
            && let Some(curvature) = AkinciCurvature::new(&coefficients, &phases, shape.radius(), n)
        {
            forces.push(Box::new(curvature));
        }
        let detector = surface_detector(&scene, dx, h).map_err(|e| {
            SceneError::single(scene.name.clone().unwrap_or_default(), "simulation.surface", None, e.to_string())
        })?;
        let mut pending_pops: Vec<(f64, usize)> = scene
            .pops
            .iter()
            .map(|p| (p.time as f64, bubbles.iter().position(|b| b.name == p.bubble).expect("validated bubble")))
            .collect();
        pending_pops.sort_by(|a, b| a.0.total_cmp(&b.0));
        let detect_each_step = has_films || scene.simulation.surface.every_step;
        let per_body = scene.simulation.surface.per_body;
        let mut sim = Self {
            phases,
            dx,
            h,
            n0,
            kernels,
            grid,
            fluid,
            boundary,
            fluid_cells: CellSort::default(),
            boundary_cells,
            fluid_neighbours: NeighbourList::default(),
            boundary_neighbours: NeighbourList::default(),
            fluid_interaction_neighbours: NeighbourList::default(),
            boundary_interaction_neighbours: NeighbourList::default(),
            coefficients,
            interaction,
            solver,
            forces,
            colliders: if scene.simulation.wall_guard { colliders } else { Vec::new() },
            solid_moving: vec![false; motions.len()],
            keep_scratch: Vec::with_capacity(capacity),
            motions,
            kinematic,
            accel: Vec::with_capacity(n),
            permute_scratch,
            xsph_scratch: Vec::with_capacity(n),
            delta_dt2,
            gradient_normalisation,
            bounds,
            removed_overlapping,
            time: 0.0,
            steps: 0,
            frame: 0,
            last: StepStats::default(),
            detector,
            detect_each_step,
            per_body,
            body_names,
            bubbles,
            film_scratch: FilmScratch::default(),
            pending_pops,
            emitters,
            capacity,
            next_id,
            capacity_note,
            scene,
        };
        sim.detect_surface(false);
        // Bubbles are in scene order, so the index names the entry.
        if let Some((k, b)) = sim.bubbles.iter().enumerate().find(|(_, b)| b.overfull) {
            let key = if sim.scene.bubbles[k].film_volume.is_some() { "film_volume" } else { "film_thickness" };
            let most = b.surface_count as f64 * b.particle_volume;
            return Err(SceneError::single(
                sim.scene.name.clone().unwrap_or_default(),
                format!("bubble[{k}].{key}"),
                None,
                format!(
                    "bubble \"{}\" asks for a film of {:.4e} m³, but its {} surface particles hold at most {most:.4e} m³ \
                     (film fraction 1; this one would need {:.2}): use a thinner film or a larger bubble",
                    b.name,
                    b.film_volume,
                    b.surface_count,
                    b.required_fraction(b.surface_count)
                ),
            ));
        }
        Ok(sim)
    }

    /// Runs the surface detector on the fluid particles (per body when `per_body`) and, for
    /// bubbles, shares each film volume among its surface particles (SPEC §7–8). Inside a
    /// step (`lists_current`) the cover-vector detector reads the interaction force's R-list
    /// when it reaches R2, instead of sorting the particles into a grid of its own.
    fn detect_surface(&mut self, lists_current: bool) {
        let from_list = lists_current && self.detector_reads_interaction_list();
        let fluid = &mut self.fluid;
        let bodies = self.per_body.then_some(fluid.body.as_slice());
        match &mut self.detector {
            Detector::CoverVector(d) if from_list => {
                d.classify_with_list(&fluid.position, &self.fluid_interaction_neighbours, bodies, &mut fluid.surface)
            }
            d => d.classify(&fluid.position, bodies, &mut fluid.surface),
        }
        update_films(&mut self.bubbles, &mut self.fluid, &mut self.film_scratch);
    }

    /// Whether the detector, inside a step, reads the fluid R-list (the cover vector, when R
    /// reaches its R2): that list must then hold every pair from both sides.
    fn detector_reads_interaction_list(&self) -> bool {
        let list_radius = self.interaction.as_ref().map_or(0.0, |f| f.radius());
        matches!(&self.detector, Detector::CoverVector(d) if list_radius >= d.params().r2)
    }

    /// Removes a bubble's particles now (its ids are retired) so that the others rearrange
    /// (Fig. 10). Fails for an unknown or already popped bubble.
    pub fn pop_bubble(&mut self, name: &str) -> Result<usize, SimulationError> {
        let Some(k) = self.bubbles.iter().position(|b| b.name == name) else {
            let names: Vec<&str> = self.bubbles.iter().map(|b| b.name.as_str()).collect();
            let message = format!("no bubble \"{name}\"; the scene's bubbles are {names:?}");
            return Err(SimulationError::InvalidState { field: "bubble", message });
        };
        if self.bubbles[k].popped {
            let message = format!("bubble \"{name}\" has already popped");
            return Err(SimulationError::InvalidState { field: "bubble", message });
        }
        Ok(self.pop(k))
    }

    fn pop(&mut self, k: usize) -> usize {
        let body = self.bubbles[k].body;
        let removed = self.retain_fluid(|f, i| f.body[i] != body);
        let bubble = &mut self.bubbles[k];
        bubble.popped = true;
        bubble.surface_count = 0;
        bubble.film_fraction = 0.0;
        removed
    }

    /// Keeps the fluid particles whose flag is true (in array order), through the reserved
    /// scratch; returns how many were removed. Their ids are retired, never handed out again.
    fn retain_fluid(&mut self, keep: impl Fn(&FluidParticles, usize) -> bool) -> usize {
        let before = self.fluid.len();
        let mut flags = std::mem::take(&mut self.keep_scratch);
        flags.clear();
        flags.extend((0..before).map(|i| keep(&self.fluid, i)));
        self.fluid.retain(&flags);
        self.keep_scratch = flags;
        before - self.fluid.len()
    }

    /// The surface layer of every fluid particle, in ascending id order (the order of
    /// [`Simulation::snapshot`]): 0 for the surface, 1 for the surface of the rest, … (Fig. 6),
    /// [`crate::surface::NOT_PEELED`] below `max_layers`; with the scene's detector and body
    /// restriction.
    pub fn surface_layers(&self, max_layers: u32) -> Vec<u32> {
        let mut detector = self.detector.clone();
        let bodies = self.per_body.then_some(self.fluid.body.as_slice());
        let layers = crate::surface::peel_layers(&mut detector, &self.fluid.position, bodies, max_layers);
        let mut by_id = vec![0; layers.len()];
        for (k, &r) in self.id_ranks().iter().enumerate() {
            by_id[r] = layers[k];
        }
        by_id
    }

    /// Adds the particles every open emitter places in the step about to start.
    fn emit(&mut self, dt: f32) {
        let (fluid, dx) = (&mut self.fluid, self.dx);
        for e in &mut self.emitters {
            // Ids are never reused (pops retire theirs) and must stay below the boundary's,
            // so the room is what is left of the id range, not of the arrays.
            let room = self.capacity.saturating_sub(self.next_id as usize);
            let (phase, body, film) = (e.phase, e.body, e.film_phase.unwrap_or(e.phase));
            let rest_density = self.phases.get(phase as usize).rest_density;
            let next_id = &mut self.next_id;
            e.emit(self.time, dt, dx, room, |x, v| {
                fluid.push(x, v, *next_id, phase, rest_density, body);
                *fluid.film_phase.last_mut().expect("just pushed") = film;
                *next_id += 1;
            });
        }
    }

    /// The emitters, with what they have emitted.
    pub fn emitters(&self) -> &[Emitter] {
        &self.emitters
    }

    /// The bubbles, with their film bookkeeping as of the last detection.
    pub fn bubbles(&self) -> &[Bubble] {
        &self.bubbles
    }

    /// Per body: name, particles and surface particles as of the last detection.
    pub fn body_stats(&self) -> Vec<BodyStats> {
        let mut stats: Vec<BodyStats> =
            self.body_names.iter().map(|name| BodyStats { name: name.clone(), ..BodyStats::default() }).collect();
        for (&body, &s) in self.fluid.body.iter().zip(&self.fluid.surface) {
            let b = &mut stats[body as usize];
            b.particles += 1;
            b.surface += s as usize;
        }
        for bubble in &self.bubbles {
            let b = &mut stats[bubble.body as usize];
            b.film_fraction = Some(bubble.film_fraction);
            b.film_volume = Some(bubble.held_volume());
            b.popped = bubble.popped;
        }
        stats
    }

    /// The scene this simulation runs.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The phase table.
    pub fn phases(&self) -> &PhaseTable {
        &self.phases
    }

    /// Fluid particles (in grid order; use [`Simulation::snapshot`] for id order).
    pub fn fluid(&self) -> &FluidParticles {
        &self.fluid
    }

    /// Boundary particles.
    pub fn boundary(&self) -> &BoundaryParticles {
        &self.boundary
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps done.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Frames done.
    pub fn frame(&self) -> u64 {
        self.frame
    }

    /// Figures of the last step.
    pub fn last_step(&self) -> &StepStats {
        &self.last
    }

    /// Support radius h.
    pub fn support_radius(&self) -> f32 {
        self.h
    }

    /// The phase-pair coefficient table.
    pub fn coefficients(&self) -> &CoefficientTable {
        &self.coefficients
    }

    /// The pairwise interaction force, when any coefficient involving a fluid is non-zero.
    pub fn interaction(&self) -> Option<&PairwiseForce> {
        self.interaction.as_ref()
    }

    /// Pressure acceleration of the last step, per fluid particle in the order of
    /// [`Simulation::fluid`].
    pub fn pressure_acceleration(&self) -> &[Vec3] {
        self.solver.pressure_acceleration()
    }

    /// Pairwise interaction acceleration of the last step (zeros without interaction), in the
    /// order of [`Simulation::fluid`].
    pub fn interaction_acceleration(&self) -> &[Vec3] {
        self.solver.predicted_acceleration()
    }

    /// Replaces the fluid velocities, given in ascending stable-id order (one per fluid
    /// particle).
    pub fn set_velocities(&mut self, velocities: &[Vec3]) -> Result<(), SimulationError> {
        self.set_by_id("velocities", velocities, |f| &mut f.velocity)
    }

    /// Replaces the fluid positions, given in ascending stable-id order (one per fluid
    /// particle).
    pub fn set_positions(&mut self, positions: &[Vec3]) -> Result<(), SimulationError> {
        self.set_by_id("positions", positions, |f| &mut f.position)
    }

    fn set_by_id(
        &mut self,
        field: &'static str,
        values: &[Vec3],
        target: impl Fn(&mut FluidParticles) -> &mut Vec<Vec3>,
    ) -> Result<(), SimulationError> {
        let n = self.fluid.len();
        if values.len() != n {
            let message = format!("{} values given, one per fluid particle ({n}) is needed", values.len());
            return Err(SimulationError::InvalidState { field, message });
        }
        if let Some(id) = values.iter().position(|v| !v.is_finite()) {
            let message = format!("value {id} (in ascending id order) is not finite");
            return Err(SimulationError::InvalidState { field, message });
        }
        let ranks = self.id_ranks();
        let out = target(&mut self.fluid);
        for (k, &r) in ranks.iter().enumerate() {
            out[k] = values[r];
        }
        Ok(())
    }

    /// Frames in the scene's duration.
    pub fn frame_count(&self) -> u64 {
        (self.scene.simulation.duration * self.scene.simulation.fps).round().max(1.0) as u64
    }

    fn frame_dt(&self) -> f64 {
        1.0 / self.scene.simulation.fps as f64
    }

    fn max_speed_bound(&self, dt: f32) -> f32 {
        self.scene.simulation.max_speed.unwrap_or(self.h / dt)
    }

    /// Counts, scales and solver constants.
    pub fn info(&self) -> SimulationInfo {
        let mut counts = vec![0usize; self.phases.len()];
        for &p in self.fluid.phase.iter().chain(&self.boundary.phase) {
            counts[p as usize] += 1;
        }
        let sim = &self.scene.simulation;
        let dt = self.bounds.dt;
        SimulationInfo {
            name: self.scene.name.clone().unwrap_or_default(),
            n_fluid: self.fluid.len(),
            n_boundary: self.boundary.len(),
            phases: self
                .phases
                .iter()
                .zip(&counts)
                .enumerate()
                .map(|(k, (p, &c))| PhaseInfo {
                    name: p.name.clone(),
                    kind: p.kind,
                    particles: c,
                    rest_density: p.rest_density,
                    mass: p.mass,
                    viscosity: p.viscosity,
                    surface_tension: self.surface_tension_of(k),
                })
                .collect(),
            particle_spacing: self.dx,
            support_radius: self.h,
            kernel: sim.kernel,
            rest_number_density: self.n0,
            prototype_neighbours: lattice_neighbourhood(self.dx, self.h).len(),
            delta: self.delta_dt2 / (dt * dt),
            delta_dt2_over_dx2: self.delta_dt2 / self.gradient_normalisation / (self.dx * self.dx),
            gradient_normalisation: self.gradient_normalisation,
            time_step: sim.time_step,
            dt,
            cfl_dt: self.bounds.cfl_dt,
            speed_estimate: self.bounds.speed_estimate,
            max_speed: self.max_speed_bound(dt),
            substeps: sim.substeps,
            wall_guard: sim.wall_guard,
            frames: self.frame_count(),
            removed_overlapping: self.removed_overlapping,
            interaction: self.interaction.as_ref().map(|force| self.interaction_info(force)),
            capacity: self.capacity,
            capacity_note: self.capacity_note.clone(),
            time_step_note: self.time_step_note(),
            surface_detection: format!(
                "{} detector{}, {}",
                self.detector.name(),
                if self.per_body { " per body" } else { "" },
                if self.detect_each_step { "every step (Algorithm 1)" } else { "at load and after each frame" }
            ),
        }
    }

    /// The warning for a fixed Δt above the capillary step (the adaptive step keeps half of it
    /// by itself).
    fn time_step_note(&self) -> Option<String> {
        let sim = &self.scene.simulation;
        let capillary = self.capillary_time_step()?;
        let dt = self.bounds.dt as f64;
        (sim.time_step == TimeStepMode::Fixed && dt > capillary).then(|| {
            let substeps = (1.0 / (sim.fps as f64 * 0.5 * capillary)).ceil();
            format!(
                "Δt = {dt:.3e} s is above the capillary step √(ρ0Δx³/(2πγ)) = {capillary:.3e} s of the strongest \
                 surface tension the coefficients mean, where the interaction forces can blow up (scenes/egg.toml \
                 does at 1.0×); Δt ≤ {:.3e} s (simulation.substeps ≥ {substeps:.0}) has a margin, and \
                 time_step = \"adaptive\" keeps it",
                0.5 * capillary
            )
        })
    }

    /// The shortest capillary time step √(ρ0Δx³/(2πγ)) over fluids with surface tension: the
    /// period of the fastest capillary wave the lattice carries.
    fn capillary_time_step(&self) -> Option<f64> {
        (0..self.phases.len())
            .filter_map(|p| {
                let gamma = self.surface_tension_of(p).filter(|g| *g > 0.0)?;
                let rho0 = self.phases.get(p).rest_density as f64;
                Some((rho0 * (self.dx as f64).powi(3) / (2.0 * std::f64::consts::PI * gamma)).sqrt())
            })
            .reduce(f64::min)
    }

    /// The γ (N/m) a fluid phase's self-coefficient means; None for solids and for fluids
    /// without one.
    fn surface_tension_of(&self, phase: usize) -> Option<f64> {
        let force = self.interaction.as_ref()?;
        let c = self.coefficients.get(phase, phase) as f64;
        let p = self.phases.get(phase);
        (p.kind == PhaseKind::Fluid && c != 0.0).then(|| {
            let sim = &self.scene.simulation;
            calibration::surface_tension_for_coefficient(
                force.shape(),
                sim.interaction_model,
                sim.interaction_ratio,
                c,
                p.rest_density as f64,
            )
        })
    }

    fn interaction_info(&self, force: &PairwiseForce) -> InteractionInfo {
        let sim = &self.scene.simulation;
        let n = self.phases.len();
        let coefficients = (0..n)
            .flat_map(|a| (a..n).map(move |b| (a, b)))
            .filter(|&(a, b)| {
                self.phases.get(a).kind == PhaseKind::Fluid || self.phases.get(b).kind == PhaseKind::Fluid
            })
            .map(|(a, b)| CoefficientInfo {
                phases: [self.phases.get(a).name.clone(), self.phases.get(b).name.clone()],
                c: self.coefficients.get(a, b),
                source: self.coefficients.source(a, b).to_string(),
            })
            .collect();
        InteractionInfo {
            model: sim.interaction_model.name(),
            ratio: sim.interaction_ratio,
            radius: force.radius(),
            prototype_neighbours: lattice_neighbourhood(self.dx, force.radius()).len(),
            discrete_ratio: calibration::discrete_ratio(sim.interaction_model, sim.interaction_ratio),
            measured_k_range: calibration::measured_range(sim.interaction_model)
                .map_or([f32::NAN; 2], |(low, high)| [low, high]),
            coefficients,
        }
    }

    /// Bytes held by particle state, grid, neighbour lists and solver buffers.
    pub fn memory_bytes(&self) -> usize {
        let fluid = self.fluid.position.capacity() * (12 + 12 + 4 + 2 + 4 + 4);
        let boundary =
            self.boundary.position.capacity() * (12 + 4 + 4 + 2 + 12 + 2) + self.boundary.rest_position.capacity() * 12;
        fluid
            + boundary
            + self.fluid_neighbours.memory_bytes()
            + self.boundary_neighbours.memory_bytes()
            + self.fluid_interaction_neighbours.memory_bytes()
            + self.boundary_interaction_neighbours.memory_bytes()
            + (self.fluid_cells.cell_start.capacity() + self.boundary_cells.cell_start.capacity()) * 4
            + self.accel.capacity() * 12
    }

    /// Δt of the next step: fixed, or CFL-adaptive landing exactly on the next frame time.
    fn next_dt(&self) -> f32 {
        let sim = &self.scene.simulation;
        match sim.time_step {
            TimeStepMode::Fixed => self.bounds.dt,
            TimeStepMode::Adaptive => {
                let frame_dt = self.frame_dt();
                let frame_end = (self.frame + 1) as f64 * frame_dt;
                let remaining = (frame_end - self.time).max(1e-9);
                let v = self.last.max_speed.max(if self.steps == 0 { self.bounds.speed_estimate } else { 0.0 });
                let cfl = if v > 0.0 { sim.cfl_number as f64 * self.dx as f64 / v as f64 } else { f64::INFINITY };
                // Surface tension is explicit: its capillary bound holds whatever the speeds. At
                // the full bound the egg (scenes/egg.toml, Δx = 2.5 mm) blew up in its first
                // steps; at 0.65 of it, it ran; half leaves a margin.
                let capillary = 0.5 * self.capillary_time_step().unwrap_or(f64::INFINITY);
                let largest = cfl.min(frame_dt / sim.substeps as f64).min(capillary);
                // The tolerance (f32 precision: Δt is f32) keeps rounding from adding a step when `largest` divides the
                // frame exactly.
                (remaining / (remaining / largest * (1.0 - 1e-6)).ceil().max(1.0)) as f32
            }
        }
    }

    /// Advances one step (Algorithm 1).
    pub fn step(&mut self) -> Result<&StepStats, SimulationError> {
        let dt = self.next_dt();
        let mut times = StageTimes::default();

        while let Some(&(time, k)) = self.pending_pops.first()
            && time <= self.time + 1e-9
        {
            self.pending_pops.remove(0);
            self.pop(k);
        }
        self.emit(dt);
        let t = Instant::now();
        if self.kinematic {
            self.move_solids(dt);
        }
        self.fluid_cells.sort(&self.grid, &self.fluid.position);
        self.fluid.permute(&self.fluid_cells.order, &mut self.permute_scratch);
        match self.kernels {
            Kernels::Poly6Spiky { gradient, .. } => self.build_neighbours(&gradient),
            Kernels::Cubic(k) => self.build_neighbours(&k),
        }
        times.neighbours_ms = ms_since(t);
        if self.detect_each_step {
            let t = Instant::now();
            self.detect_surface(true);
            times.surface_ms = ms_since(t);
        }

        let t = Instant::now();
        // The solver writes density and pressure while reading the rest of the state.
        let mut density = std::mem::take(&mut self.fluid.density);
        let mut pressure = std::mem::take(&mut self.fluid.pressure);
        let gravity = Vec3::from(self.scene.simulation.gravity);
        self.accel.clear();
        self.accel.resize(self.fluid.len(), gravity);
        let ctx = FluidContext {
            fluid: &self.fluid,
            boundary: &self.boundary,
            fluid_neighbours: &self.fluid_neighbours,
            boundary_neighbours: &self.boundary_neighbours,
            fluid_interaction_neighbours: &self.fluid_interaction_neighbours,
            boundary_interaction_neighbours: &self.boundary_interaction_neighbours,
            phases: &self.phases,
            h: self.h,
            rest_number_density: self.n0,
            gravity,
        };
        for force in &mut self.forces {
            force.add_acceleration(&ctx, &mut self.accel);
        }
        times.non_pressure_ms = ms_since(t);

        let t = Instant::now();
        let interaction = self.interaction.as_mut().map(|f| f as &mut dyn PredictedForce);
        let solve: SolveStats = self.solver.solve(
            &ctx,
            &self.accel,
            interaction,
            dt,
            PressureOutput { density: &mut density, pressure: &mut pressure },
        );
        self.fluid.density = density;
        self.fluid.pressure = pressure;
        times.pressure_ms = ms_since(t);

        let t = Instant::now();
        let pressure_accel = self.solver.pressure_acceleration();
        let interaction_accel = self.solver.predicted_acceleration();
        let accel = &self.accel;
        self.fluid.velocity.par_iter_mut().zip(self.fluid.position.par_iter_mut()).enumerate().for_each(
            |(i, (v, x))| {
                *v += dt * (accel[i] + pressure_accel[i] + interaction_accel[i]);
                *x += dt * *v;
            },
        );
        let xsph_eps = self.scene.simulation.xsph;
        if xsph_eps > 0.0 {
            let (pos, vel) = (&self.fluid.position, &mut self.fluid.velocity);
            match self.kernels {
                Kernels::Poly6Spiky { density, .. } => {
                    xsph::apply(xsph_eps, &density, self.n0, pos, vel, &self.fluid_neighbours, &mut self.xsph_scratch)
                }
                Kernels::Cubic(k) => {
                    xsph::apply(xsph_eps, &k, self.n0, pos, vel, &self.fluid_neighbours, &mut self.xsph_scratch)
                }
            }
        }
        // After XSPH, so no smoothing gives a corrected particle velocity into a wall again.
        let colliders = &self.colliders;
        let wall_corrections: u32 = if colliders.is_empty() {
            0
        } else {
            self.fluid
                .position
                .par_iter_mut()
                .zip(self.fluid.velocity.par_iter_mut())
                .map(|(x, v)| colliders.iter().fold(false, |crossed, c| c.resolve(x, v) | crossed) as u32)
                .sum()
        };
        let left_domain = self.remove_outside_domain();
        let max_speed = self.check_stability(dt)?;
        times.integrate_ms = ms_since(t);

        self.last = StepStats {
            step: self.steps,
            dt,
            iterations: solve.iterations,
            max_density_error: solve.max_density_error,
            mean_density_error: solve.mean_density_error,
            max_speed,
            wall_corrections,
            left_domain,
            wall_force: solve.wall_force,
            times,
        };
        self.steps += 1;
        let sim = &self.scene.simulation;
        self.time = match sim.time_step {
            // Counting steps keeps frame times exact (Δt itself is f32, like the state).
            TimeStepMode::Fixed => self.steps as f64 / (sim.fps as f64 * sim.substeps as f64),
            TimeStepMode::Adaptive => self.time + dt as f64,
        };
        Ok(&self.last)
    }

    /// Retires the fluid particles outside `simulation.domain` (their ids are not reused).
    fn remove_outside_domain(&mut self) -> u32 {
        let Some(domain) = &self.scene.simulation.domain else { return 0 };
        let (lo, hi) = (Vec3::from(domain.min), Vec3::from(domain.max));
        let inside = |x: &Vec3| x.cmpge(lo).all() && x.cmple(hi).all();
        if self.fluid.position.par_iter().all(inside) {
            return 0;
        }
        self.retain_fluid(|f, i| inside(&f.position[i])) as u32
    }

    /// Puts kinematic solids at their pose at the step's start, with the velocity that takes
    /// them to the next pose at its end, and sorts the boundary again if anything moved.
    fn move_solids(&mut self, dt: f32) {
        let (t0, t1) = (self.time, self.time + dt as f64);
        for (moving, motion) in self.solid_moving.iter_mut().zip(&self.motions) {
            *moving = motion.as_ref().is_some_and(|m| !m.still_between(t0, t1));
        }
        let moving = &self.solid_moving;
        let b = &mut self.boundary;
        let motions = &self.motions;
        let moved: usize = b
            .position
            .par_iter_mut()
            .zip(b.velocity.par_iter_mut())
            .zip(b.rest_position.par_iter().zip(b.solid.par_iter()))
            .map(|((x, v), (rest, &solid))| {
                let Some(motion) = &motions[solid as usize] else { return 0 };
                let at_start = motion.place(*rest, t0);
                let moves = at_start != *x || moving[solid as usize];
                *x = at_start;
                *v = if moving[solid as usize] { (motion.place(*rest, t1) - at_start) / dt } else { Vec3::ZERO };
                moves as usize
            })
            .sum();
        if moved > 0 {
            self.boundary_cells.sort(&self.grid, &self.boundary.position);
            self.boundary.permute(&self.boundary_cells.order, &mut self.permute_scratch);
        }
    }

    fn build_neighbours<G: Kernel>(&mut self, gradient: &G) {
        let pos = &self.fluid.position;
        let boundary = &self.boundary.position;
        let (grid, h) = (&self.grid, self.h);
        match &self.interaction {
            // One grid scan at R gives the R-lists and the h-lists.
            Some(force) => {
                let radii = (force.radius(), h);
                // The force needs each fluid pair once; the detector may need all of them.
                let each_pair_once = !(self.detect_each_step && self.detector_reads_interaction_list());
                self.fluid_interaction_neighbours.build_with_narrower(
                    &mut self.fluid_neighbours,
                    pos,
                    pos,
                    &self.fluid_cells,
                    grid,
                    radii,
                    gradient,
                    (true, each_pair_once),
                );
                self.boundary_interaction_neighbours.build_with_narrower(
                    &mut self.boundary_neighbours,
                    pos,
                    boundary,
                    &self.boundary_cells,
                    grid,
                    radii,
                    gradient,
                    (false, false),
                );
            }
            None => {
                self.fluid_neighbours.build(pos, pos, &self.fluid_cells, grid, h, gradient, true);
                self.boundary_neighbours.build(pos, boundary, &self.boundary_cells, grid, h, gradient, false);
            }
        }
    }

    /// Largest speed after the step, or the error for the first (lowest-id) particle with a
    /// non-finite value or a speed above the bound.
    fn check_stability(&self, dt: f32) -> Result<f32, SimulationError> {
        let fluid = &self.fluid;
        let bad_value = |i: usize| !fluid.position[i].is_finite() || !fluid.velocity[i].is_finite();
        let max_speed2 = fluid
            .velocity
            .par_iter()
            .enumerate()
            .map(|(i, v)| if bad_value(i) { f32::INFINITY } else { v.length_squared() })
            .reduce(|| 0.0, f32::max);
        let bound = self.max_speed_bound(dt);
        if max_speed2 <= bound * bound {
            return Ok(max_speed2.sqrt());
        }
        let offender = (0..fluid.len())
            .filter(|&i| bad_value(i) || fluid.velocity[i].length() > bound)
            .min_by_key(|&i| fluid.id[i])
            .expect("a particle exceeded the bound");
        let (field, what) = if !fluid.position[offender].is_finite() {
            ("position", "a non-finite value".to_owned())
        } else if !fluid.velocity[offender].is_finite() {
            ("velocity", "a non-finite value".to_owned())
        } else {
            ("velocity", format!("speed {:.3} m/s above the bound {bound:.3} m/s", fluid.velocity[offender].length()))
        };
        let capillary =
            self.capillary_time_step().map_or(String::new(), |t| format!(", capillary step √(ρ0Δx³/(2πγ)) {t:.3e} s"));
        let cause = format!(
            "the time step is too large for the forces (Δt = {dt:.3e} s, CFL bound {:.3e} s{capillary}): raise \
             simulation.substeps, use time_step = \"adaptive\", or check for fluid placed inside a solid; \
             simulation.max_speed sets the bound",
            self.bounds.cfl_dt
        );
        Err(SimulationError::Unstable {
            step: self.steps,
            time: self.time,
            particle_id: fluid.id[offender],
            field,
            what,
            cause,
        })
    }

    /// Advances to the next frame time. Returns the frame's figures.
    pub fn advance_frame(&mut self) -> Result<FrameStats, SimulationError> {
        let frame_end = (self.frame + 1) as f64 * self.frame_dt();
        let fixed = self.scene.simulation.time_step == TimeStepMode::Fixed;
        let substeps = self.scene.simulation.substeps;
        let start = Instant::now();
        let (mut steps, mut iterations, mut max_err, mut mean_err, mut corrections, mut left) =
            (0u32, 0u64, 0.0f32, 0.0f64, 0u64, 0u64);
        loop {
            let s = *self.step()?;
            steps += 1;
            iterations += s.iterations as u64;
            max_err = max_err.max(s.max_density_error);
            mean_err += s.mean_density_error as f64;
            corrections += s.wall_corrections as u64;
            left += s.left_domain as u64;
            let done = if fixed { steps >= substeps } else { self.time >= frame_end - 1e-9 };
            if done {
                break;
            }
        }
        self.frame += 1;
        if !fixed {
            self.time = frame_end;
        }
        if !self.detect_each_step {
            self.detect_surface(false);
        }
        Ok(FrameStats {
            frame: self.frame,
            time: self.time,
            steps,
            particles: self.fluid.len() + self.boundary.len(),
            avg_iterations: iterations as f64 / steps as f64,
            max_density_error: max_err,
            mean_density_error: (mean_err / steps as f64) as f32,
            ms_per_step: start.elapsed().as_secs_f64() * 1e3 / steps as f64,
            wall_corrections: corrections,
            left_domain: left,
            bodies: self.body_stats(),
        })
    }

    /// The current state in stable-id order (fluid ids first, then boundary ids when
    /// `include_boundary`). Popped particles are gone, so fluid ids need not be contiguous.
    pub fn snapshot(&self, include_boundary: bool) -> Snapshot {
        let nf = self.fluid.len();
        let n = nf + if include_boundary { self.boundary.len() } else { 0 };
        let mut s = Snapshot {
            time: self.time,
            position: vec![[0.0; 3]; n],
            velocity: vec![[0.0; 3]; n],
            density: vec![0.0; n],
            pressure: vec![0.0; n],
            id: vec![0; n],
            phase: vec![0; n],
            kind: vec![KIND_FLUID; n],
            surface: vec![0; n],
            film: vec![0.0; n],
        };
        let f = &self.fluid;
        for (k, &i) in self.id_ranks().iter().enumerate() {
            s.position[i] = f.position[k].into();
            s.velocity[i] = f.velocity[k].into();
            s.density[i] = f.density[k];
            s.pressure[i] = f.pressure[k];
            s.id[i] = f.id[k];
            s.phase[i] = f.phase[k] as u32;
            s.surface[i] = f.surface[k] as u8;
            s.film[i] = f.film[k];
        }
        if include_boundary {
            let b = &self.boundary;
            // Boundary ids are contiguous from the capacity (every fluid id comes before).
            for k in 0..b.len() {
                let i = nf + (b.id[k] as usize - self.capacity);
                s.position[i] = b.position[k].into();
                s.density[i] = self.phases.get(b.phase[k] as usize).rest_density;
                s.id[i] = b.id[k];
                s.phase[i] = b.phase[k] as u32;
                s.kind[i] = KIND_BOUNDARY;
            }
        }
        s
    }

    /// For each fluid particle (array order) its rank in ascending id order.
    fn id_ranks(&self) -> Vec<usize> {
        let ids = &self.fluid.id;
        let mut order: Vec<usize> = (0..ids.len()).collect();
        order.sort_unstable_by_key(|&k| ids[k]);
        let mut rank = vec![0; ids.len()];
        for (r, &k) in order.iter().enumerate() {
            rank[k] = r;
        }
        rank
    }
}

/// Reserves every fluid array for `capacity` particles, so emitting never reallocates.
fn reserve_fluid(fluid: &mut FluidParticles, capacity: usize) {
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

fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}
