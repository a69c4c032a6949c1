//! The backend-neutral model of a scene: [`Model::build`] resolves a validated [`Scene`] into
//! everything a backend needs and nothing it owns — resolution constants, the phase table as
//! plain data, the coefficient table, the interaction shapes, solver and clock settings, the
//! grid's extent, the surface detector and the particle capacity — and the [`InitialState`]
//! it starts from. The scene's serde types stop here: backends and the modules they call take
//! these resolved values (docs/design.md, "The backend seam").

pub mod initial;

pub use initial::{InitialState, ParticleState};

use crate::calibration::surface_tension;
use crate::error::SceneError;
use crate::interaction::{InteractionShape, PairShape, ShapeTable};
use crate::kernels::KernelPair;
use crate::phase::coefficients::{CoefficientSetup, CoefficientTable, PairEntry, PairValue};
use crate::phase::{Phase, PhaseTable};
use crate::scene::validate::{TimeStepBounds, scene_bounds, time_step_bounds};
use crate::scene::{InteractionModel, KernelChoice, PhaseKind, Scene, TimeStepMode};
use crate::surface::{
    ColourGradientDetector, CoverVectorDetector, CoverVectorParams, Detector, DetectorChoice, NeighbourCountDetector,
};
use glam::Vec3;

/// `PhaseData::kind` of a fluid phase.
pub const PHASE_FLUID: u32 = 0;
/// `PhaseData::kind` of a solid phase.
pub const PHASE_SOLID: u32 = 1;

/// One phase as plain data, in the layout a device buffer takes (names stay on the host, in
/// [`PhaseTable`]).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct PhaseData {
    /// Particle mass m = ρ0/n0 (kg).
    pub mass: f32,
    /// Rest density ρ0 (kg/m³).
    pub rest_density: f32,
    /// Kinematic viscosity ν (m²/s); for a solid, its wall friction.
    pub viscosity: f32,
    /// [`PHASE_FLUID`] or [`PHASE_SOLID`].
    pub kind: u32,
}

/// Spacing, supports and the constants derived from them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resolution {
    /// Particle spacing Δx (m).
    pub dx: f32,
    /// Kernel support h (m).
    pub h: f32,
    /// Rest number density n0 = Σ_j W_ij of the prototype lattice (1/m³).
    pub n0: f32,
    /// The kernel pair.
    pub kernel: KernelChoice,
    /// PCISPH's δ·Δt² with the gradient normalisation applied (independent of the phase).
    pub delta_dt2: f32,
    /// The lattice normalisation C of the pressure gradient.
    pub gradient_normalisation: f32,
}

impl Resolution {
    /// The kernels, as concrete types.
    pub fn kernels(&self) -> KernelPair {
        KernelPair::new(self.kernel, self.h)
    }
}

/// The pairwise interaction force a scene uses (present when a coefficient involving a fluid
/// is non-zero).
#[derive(Clone, Debug, PartialEq)]
pub struct InteractionParams {
    /// The model.
    pub model: InteractionModel,
    /// k = R/h.
    pub ratio: f32,
    /// The fluid–fluid shape.
    pub shape: InteractionShape,
    /// The fluid–solid shape (Akinci's adhesion kernel for `akinci2013`, else `shape`).
    pub solid_shape: InteractionShape,
    /// `shape` sampled as S(r)/r in r², the form the force loops read.
    pub table: ShapeTable,
    /// `solid_shape` sampled alike.
    pub solid_table: ShapeTable,
    /// Whether particles carry films (bubbles): pairs then mix the table by Eq. 11.
    pub films: bool,
}

impl InteractionParams {
    /// The interaction radius R (m).
    pub fn radius(&self) -> f32 {
        self.shape.radius()
    }
}

/// The PCISPH loop's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverParams {
    /// The density error tolerance (fraction of ρ0).
    pub max_density_error: f32,
    /// Iterations done at least.
    pub min_iterations: u32,
    /// Iterations done at most.
    pub max_iterations: u32,
}

/// The clock: frames, steps and the bounds of Δt.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClockParams {
    /// Fixed or adaptive steps.
    pub mode: TimeStepMode,
    /// Frames per second.
    pub fps: f32,
    /// Steps per frame (fixed) or at least (adaptive).
    pub substeps: u32,
    /// Simulated duration (s).
    pub duration: f32,
    /// λ of Δt ≤ λΔx/v.
    pub cfl_number: f32,
    /// The fixed Δt (or the largest adaptive one) and the CFL bound at load.
    pub bounds: TimeStepBounds,
    /// The speed that stops a run, if the scene sets one (else h/Δt of each step).
    pub max_speed: Option<f32>,
    /// The capillary step √(ρ0Δx³/(2πγ)) of the strongest surface tension (s).
    pub capillary_dt: Option<f64>,
    /// Whether the scene asks for contact angles (`contact_angle_deg`), whose conversion holds
    /// only at short steps.
    pub asks_contact_angles: bool,
}

impl ClockParams {
    /// The largest fraction of the capillary step an adaptive step takes: half, or less for a
    /// scene that asks for contact angles
    /// ([`crate::calibration::contact_angle::ADAPTIVE_CAPILLARY_FRACTION`]).
    pub fn capillary_fraction(&self) -> f64 {
        if self.asks_contact_angles { crate::calibration::contact_angle::ADAPTIVE_CAPILLARY_FRACTION } else { 0.5 }
    }

    /// Frames in the duration.
    pub fn frame_count(&self) -> u64 {
        (self.duration * self.fps).round().max(1.0) as u64
    }

    /// Time between frames (s).
    pub fn frame_dt(&self) -> f64 {
        1.0 / self.fps as f64
    }

    /// The speed bound at a step of `dt` with support `h`.
    pub fn max_speed_bound(&self, dt: f32, h: f32) -> f32 {
        self.max_speed.unwrap_or(h / dt)
    }
}

/// The extent and cell size of the uniform grid every search uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridParams {
    /// Lower corner (m).
    pub lo: Vec3,
    /// Upper corner (m).
    pub hi: Vec3,
    /// The largest search radius (m): max(h, R).
    pub reach: f32,
    /// Cells per `reach` (2: half-size cells when the interaction radius sets the scan).
    pub cells_per_radius: u32,
}

/// Where and how surface particles are detected.
#[derive(Clone, Debug)]
pub struct SurfaceParams {
    /// The detector with its parameters.
    pub detector: Detector,
    /// Detect in every step (bubbles, or `every_step`), not only at load and after frames.
    pub detect_each_step: bool,
    /// Detect per body, so that touching bodies each keep their surface.
    pub per_body: bool,
}

/// How many of the scene's parts the host loop drives through a backend's append and remove
/// calls: a backend that does not have one of them refuses the scene before it runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HostDriven {
    /// `[[emitter]]` entries (fluid appended during the run).
    pub emitters: usize,
    /// `[[bubble]]` entries (films shared out in every step).
    pub bubbles: usize,
    /// Scheduled pops (fluid removed by body).
    pub pops: usize,
}

/// Everything a backend needs to run a scene.
#[derive(Clone, Debug)]
pub struct Model {
    /// The scene's name.
    pub name: String,
    /// Spacing, supports and derived constants.
    pub resolution: Resolution,
    /// The phases, with names (host side).
    pub phases: PhaseTable,
    /// The phases as plain data, indexed like `phases`.
    pub phase_data: Vec<PhaseData>,
    /// The phase-pair coefficients c_ab.
    pub coefficients: CoefficientTable,
    /// The pairwise interaction force, if any.
    pub interaction: Option<InteractionParams>,
    /// The pressure solver's settings.
    pub solver: SolverParams,
    /// The clock.
    pub clock: ClockParams,
    /// Gravity (m/s²).
    pub gravity: Vec3,
    /// XSPH ε (0: off).
    pub xsph: f32,
    /// Whether the wall guard puts crossing particles back.
    pub wall_guard: bool,
    /// How solids act on the fluid.
    pub boundary: crate::wall::BoundaryMethod,
    /// How many solids act as smooth walls (set with the initial particles).
    pub smooth_walls: usize,
    /// Fluid leaving this box is removed.
    pub domain: Option<(Vec3, Vec3)>,
    /// The grid.
    pub grid: GridParams,
    /// Surface detection.
    pub surface: SurfaceParams,
    /// The most fluid particles the run holds; fluid ids are below it, boundary ids from it.
    pub capacity: usize,
    /// The parts of the scene the host loop drives.
    pub host_driven: HostDriven,
}

impl Model {
    /// Validates and resolves `scene`, and builds its initial particles.
    pub fn build(scene: &Scene) -> Result<(Model, InitialState), SceneError> {
        let origin = scene.name.clone().unwrap_or_default();
        if let Err(issues) = crate::scene::validate::validate(scene) {
            return Err(crate::scene::validate::issues_error(&origin, issues, &|_| None));
        }
        let sim = &scene.simulation;
        let resolution = resolution(sim.particle_spacing, sim.support_ratio * sim.particle_spacing, sim.kernel);
        let h = resolution.h;
        let phases = phase_table(scene, resolution.n0);
        let shape = sim.interaction_shape(h);
        let coefficients = coefficient_table(scene, &phases, &shape)?;
        let films = !scene.bubbles.is_empty() || scene.emitters.iter().any(|e| e.film_phase.is_some());
        let interaction = coefficients.involves_fluid(&phases).then(|| {
            let solid_shape = sim.solid_interaction_shape(h);
            InteractionParams {
                model: sim.interaction_model,
                ratio: sim.interaction_ratio,
                shape,
                solid_shape,
                table: ShapeTable::new(&shape),
                solid_table: ShapeTable::new(&solid_shape),
                films,
            }
        });
        // One grid serves both lists: its cell is the larger radius.
        let reach = interaction.as_ref().map_or(h, |f| f.radius().max(h));
        let (lo, hi) = scene_bounds(scene);
        // Room for the deepest boundary layers (8 at most, (l + ½)Δx behind a surface) plus
        // the largest radius.
        let pad = Vec3::splat(reach + 9.0 * resolution.dx);
        let grid = GridParams {
            lo: lo - pad,
            hi: hi + pad,
            reach,
            // Half-size cells when the interaction radius sets the scan (see `neighbours::grid`).
            cells_per_radius: if interaction.is_some() { 2 } else { 1 },
        };
        let detector = surface_detector(scene, resolution.dx, h)
            .map_err(|e| SceneError::single(origin.clone(), "simulation.surface", None, e.to_string()))?;
        let phase_data = phases
            .iter()
            .map(|p| PhaseData {
                mass: p.mass,
                rest_density: p.rest_density,
                viscosity: p.viscosity,
                kind: if p.kind == PhaseKind::Fluid { PHASE_FLUID } else { PHASE_SOLID },
            })
            .collect();
        let mut model = Model {
            name: origin,
            resolution,
            phases,
            phase_data,
            coefficients,
            interaction,
            solver: SolverParams {
                max_density_error: sim.solver.max_density_error,
                min_iterations: sim.solver.min_iterations,
                max_iterations: sim.solver.max_iterations,
            },
            clock: ClockParams {
                mode: sim.time_step,
                fps: sim.fps,
                substeps: sim.substeps,
                duration: sim.duration,
                cfl_number: sim.cfl_number,
                bounds: time_step_bounds(scene),
                max_speed: sim.max_speed,
                capillary_dt: None,
                asks_contact_angles: scene.interactions.iter().any(|e| e.contact_angle_deg.is_some()),
            },
            gravity: Vec3::from(sim.gravity),
            xsph: sim.xsph,
            wall_guard: sim.wall_guard,
            boundary: sim.boundary,
            smooth_walls: 0,
            domain: sim.domain.as_ref().map(|d| (Vec3::from(d.min), Vec3::from(d.max))),
            grid,
            surface: SurfaceParams {
                detector,
                detect_each_step: films || sim.surface.every_step,
                per_body: sim.surface.per_body,
            },
            capacity: 0,
            host_driven: HostDriven {
                emitters: scene.emitters.len(),
                bubbles: scene.bubbles.len(),
                pops: scene.pops.len(),
            },
        };
        model.clock.capillary_dt = model.capillary_time_step();
        // Before the particles are made: a run that cannot fit stops here, not on an
        // allocation partway.
        let budget = crate::scene::validate::budget::available_memory()
            .and_then(|available| crate::scene::validate::budget::memory_shortfall(scene, available));
        if let Some(message) = budget {
            return Err(SceneError::single(model.name.clone(), "simulation.particle_spacing", None, message));
        }
        let initial = InitialState::build(scene, &mut model)?;
        Ok((model, initial))
    }

    /// The γ (N/m) a fluid phase's self-coefficient means (the calibration of
    /// docs/interaction.md); None for solids, for fluids without one and without interaction.
    pub fn surface_tension_of(&self, phase: usize) -> Option<f64> {
        let force = self.interaction.as_ref()?;
        let c = self.coefficients.get(phase, phase) as f64;
        let p = self.phases.get(phase);
        (p.kind == PhaseKind::Fluid && c != 0.0).then(|| {
            surface_tension::surface_tension_for_coefficient(
                &force.shape,
                force.model,
                force.ratio,
                c,
                p.rest_density as f64,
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
                Some((rho0 * (self.resolution.dx as f64).powi(3) / (2.0 * std::f64::consts::PI * gamma)).sqrt())
            })
            .reduce(f64::min)
    }
}

/// The constants of spacing `dx`, support `h` and kernel pair `kernel`.
fn resolution(dx: f32, h: f32, kernel: KernelChoice) -> Resolution {
    let kernels = KernelPair::new(kernel, h);
    let n0 = kernels.rest_number_density(dx);
    let (raw_delta_dt2, gradient_normalisation) = kernels.delta_dt2_and_normalisation(dx, n0);
    Resolution { dx, h, n0, kernel, delta_dt2: raw_delta_dt2 * gradient_normalisation, gradient_normalisation }
}

/// The phases of `scene`, each particle's mass m = ρ0/n0 so that the prototype lattice at
/// rest reads ρ0 (`rest_number_density` is n0).
fn phase_table(scene: &Scene, rest_number_density: f32) -> PhaseTable {
    PhaseTable::new(
        scene
            .phases
            .iter()
            .map(|p| Phase {
                name: p.name.clone(),
                kind: p.kind,
                rest_density: p.rest_density,
                viscosity: p.viscosity,
                color: p.color,
                mass: p.rest_density / rest_number_density,
            })
            .collect(),
    )
}

/// The coefficient table of `scene`'s `[[interaction]]` entries; `shape` is the fluid shape
/// `surface_tension` entries are calibrated for.
fn coefficient_table(
    scene: &Scene,
    phases: &PhaseTable,
    shape: &InteractionShape,
) -> Result<CoefficientTable, SceneError> {
    let sim = &scene.simulation;
    let index = |name: &String| phases.index_of(name).expect("validated phase");
    let entries: Vec<PairEntry> = scene
        .interactions
        .iter()
        .map(|e| PairEntry {
            a: index(&e.phases[0]),
            b: index(&e.phases[1]),
            value: match (e.c, e.surface_tension, e.contact_angle_deg) {
                (Some(c), _, _) => PairValue::Coefficient(c),
                (None, Some(gamma), _) => PairValue::SurfaceTension(gamma),
                (None, None, Some(theta)) => PairValue::ContactAngle(theta),
                (None, None, None) => unreachable!("validated: one value per entry"),
            },
        })
        .collect();
    let (measured, conditions) = sim.measured_relation();
    let setup = CoefficientSetup {
        shape,
        model: sim.interaction_model,
        ratio: sim.interaction_ratio,
        given_scale: sim
            .coefficient_spacing
            .map_or(1.0, |reference| (reference as f64 / sim.particle_spacing as f64).powi(5)),
        relation: sim.effective_wetting_relation(),
        measured,
        uncalibrated: conditions.check(&sim.interaction_setup()).err(),
    };
    CoefficientTable::new(&entries, phases, &setup).map_err(|e| {
        let origin = scene.name.clone().unwrap_or_default();
        SceneError::single(origin, format!("interaction[{}]", e.index), None, e.message)
    })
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
