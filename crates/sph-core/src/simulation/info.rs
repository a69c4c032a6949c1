//! What a scene resolves to, for `sphrs info` and `Simulation.info()` in Python: counts,
//! scales, solver constants, the coefficient table and what each entry means.

use super::Simulation;
use crate::calibration::surface_tension;
use crate::kernels::lattice_neighbourhood;
use crate::model::InteractionParams;
use crate::scene::{KernelChoice, PhaseKind, TimeStepMode};
use crate::surface::SurfaceClassifier;
use serde::Serialize;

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
    /// calibration of docs/interaction.md (continuum estimate × the measured discrete ratio).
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
    /// The model's γ over the continuum estimate at this k (docs/interaction.md), which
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
    /// The backend that steps it.
    pub backend: &'static str,
    /// Fluid particles.
    pub n_fluid: usize,
    /// Boundary particles.
    pub n_boundary: usize,
    /// Solids that act as smooth walls (`simulation.boundary = "smooth"`).
    pub n_smooth_walls: usize,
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
    /// interaction force's stability bound), or above the fraction of it at which asked
    /// contact angles hold, what Δt would do.
    pub time_step_note: Option<String>,
}

impl Simulation {
    /// Counts, scales and solver constants.
    pub fn info(&self) -> SimulationInfo {
        let model = &self.model;
        let fluid = self.fluid();
        let mut counts = vec![0usize; model.phases.len()];
        for &p in fluid.phase.iter().chain(&self.boundary().phase) {
            counts[p as usize] += 1;
        }
        let (res, clock) = (&model.resolution, &model.clock);
        let dt = clock.bounds.dt;
        SimulationInfo {
            name: model.name.clone(),
            backend: self.backend.name(),
            n_fluid: fluid.len(),
            n_boundary: self.backend.boundary_len(),
            n_smooth_walls: model.smooth_walls,
            phases: model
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
                    surface_tension: model.surface_tension_of(k),
                })
                .collect(),
            particle_spacing: res.dx,
            support_radius: res.h,
            kernel: res.kernel,
            rest_number_density: res.n0,
            prototype_neighbours: lattice_neighbourhood(res.dx, res.h).len(),
            delta: res.delta_dt2 / (dt * dt),
            delta_dt2_over_dx2: res.delta_dt2 / res.gradient_normalisation / (res.dx * res.dx),
            gradient_normalisation: res.gradient_normalisation,
            time_step: clock.mode,
            dt,
            cfl_dt: clock.bounds.cfl_dt,
            speed_estimate: clock.bounds.speed_estimate,
            max_speed: clock.max_speed_bound(dt, res.h),
            substeps: clock.substeps,
            wall_guard: model.wall_guard,
            frames: clock.frame_count(),
            removed_overlapping: self.removed_overlapping,
            interaction: model.interaction.as_ref().map(|force| self.interaction_info(force)),
            capacity: model.capacity,
            capacity_note: self.capacity_note.clone(),
            time_step_note: self.time_step_note(),
            surface_detection: format!(
                "{} detector{}, {}",
                model.surface.detector.name(),
                if model.surface.per_body { " per body" } else { "" },
                if model.surface.detect_each_step {
                    "every step (Algorithm 1)"
                } else {
                    "at load and after each frame"
                }
            ),
        }
    }

    /// The warning for a fixed Δt above the capillary step, or, in a scene that asks for
    /// contact angles, above the fraction of it at which they hold (the adaptive step keeps
    /// within both by itself).
    fn time_step_note(&self) -> Option<String> {
        use crate::calibration::contact_angle::{CALIBRATED_CAPILLARY_FRACTION, HOLDS_TO_CAPILLARY_FRACTION};
        let clock = &self.model.clock;
        let capillary = clock.capillary_dt?;
        if clock.mode != TimeStepMode::Fixed {
            return None;
        }
        let dt = clock.bounds.dt as f64;
        let fraction = dt / capillary;
        // What the adaptive step would keep, and the substeps that keep it.
        let keep = clock.capillary_fraction();
        let substeps = (1.0 / (clock.fps as f64 * keep * capillary)).ceil();
        if fraction > 1.0 {
            Some(format!(
                "Δt = {dt:.3e} s is above the capillary step √(ρ0Δx³/(2πγ)) = {capillary:.3e} s of the strongest \
                 surface tension the coefficients mean, where the interaction forces can blow up (scenes/egg.toml \
                 does at 1.0×); Δt ≤ {:.3e} s (simulation.substeps ≥ {substeps:.0}) has a margin, and \
                 time_step = \"adaptive\" keeps it",
                keep * capillary
            ))
        } else if clock.asks_contact_angles && fraction > HOLDS_TO_CAPILLARY_FRACTION {
            Some(format!(
                "Δt = {dt:.3e} s is {fraction:.2} of the capillary step √(ρ0Δx³/(2πγ)) = {capillary:.3e} s: the \
                 contact_angle_deg entries are converted by a calibration measured at {CALIBRATED_CAPILLARY_FRACTION} \
                 of it, which holds up to {HOLDS_TO_CAPILLARY_FRACTION}; at 0.33 drops came out about 20° more \
                 wetting than asked and at 0.49 they broke up (docs/validation.md); Δt ≤ {:.3e} s \
                 (simulation.substeps ≥ {substeps:.0}) or time_step = \"adaptive\" keeps {keep} of it",
                keep * capillary
            ))
        } else {
            None
        }
    }

    fn interaction_info(&self, force: &InteractionParams) -> InteractionInfo {
        let (phases, coefficients) = (&self.model.phases, &self.model.coefficients);
        let n = phases.len();
        let coefficients = (0..n)
            .flat_map(|a| (a..n).map(move |b| (a, b)))
            .filter(|&(a, b)| phases.get(a).kind == PhaseKind::Fluid || phases.get(b).kind == PhaseKind::Fluid)
            .map(|(a, b)| CoefficientInfo {
                phases: [phases.get(a).name.clone(), phases.get(b).name.clone()],
                c: coefficients.get(a, b),
                source: coefficients.source(a, b).to_string(),
            })
            .collect();
        let dx = self.model.resolution.dx;
        InteractionInfo {
            model: force.model.name(),
            ratio: force.ratio,
            radius: force.radius(),
            prototype_neighbours: lattice_neighbourhood(dx, force.radius()).len(),
            discrete_ratio: surface_tension::discrete_ratio(force.model, force.ratio),
            measured_k_range: surface_tension::measured_range(force.model)
                .map_or([f32::NAN; 2], |(low, high)| [low, high]),
            coefficients,
        }
    }
}
