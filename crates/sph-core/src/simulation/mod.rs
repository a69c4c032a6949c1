//! The host loop of a run: the clock and Δt, emitters, bubbles, pops, frames and the user's
//! reads and writes, over a [`Backend`] that owns the particles and steps them (Algorithm 1).
//! [`info`] says what a scene resolves to; [`stats`] holds the figures a run reports;
//! [`checkpoint`] saves the whole run to a file and resumes it (`sph_core::checkpoint`).

pub mod checkpoint;
pub mod divergence;
pub mod info;
pub mod stats;

pub use info::{CoefficientInfo, InteractionInfo, PhaseInfo, SimulationInfo};
pub use stats::{BodyStats, FrameStats, StageTimes, StepStats};

use crate::backend::{
    Accelerations, Backend, BackendChoice, BackendError, BackendFactory, Clock, NewParticle, Removal, VectorField,
};
use crate::bubbles::Bubble;
use crate::checkpoint::{BubbleProgress, Checkpoint, CheckpointError, EmitterProgress, HostState, WRITTEN_BY};
use crate::emitter::Emitter;
use crate::error::{SceneError, SimulationError};
use crate::io::{KIND_BOUNDARY, KIND_FLUID, Snapshot};
use crate::model::{InitialState, Model};
use crate::particles::{BoundaryParticles, FluidParticles};
use crate::phase::PhaseTable;
use crate::phase::coefficients::CoefficientTable;
use crate::scene::{Scene, TimeStepMode};
use divergence::DivergenceWatch;
use glam::Vec3;
use std::cell::OnceCell;
use std::time::Instant;

/// Why a simulation could not start.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    /// The scene is invalid.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The backend cannot run it.
    #[error(transparent)]
    Backend(#[from] BackendError),
    /// The checkpoint cannot resume it.
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
}

/// Host copies of the backend's fields in id order, read on first use after each change.
#[derive(Default)]
struct HostCopies {
    fluid: OnceCell<FluidParticles>,
    boundary: OnceCell<BoundaryParticles>,
    accelerations: OnceCell<Accelerations>,
}

/// A simulation in progress.
pub struct Simulation {
    scene: Scene,
    model: Model,
    backend: Box<dyn Backend>,
    time: f64,
    steps: u64,
    frame: u64,
    last: StepStats,
    watch: DivergenceWatch,
    bubbles: Vec<Bubble>,
    /// (time, index into `bubbles`) of pops not yet done.
    pending_pops: Vec<(f64, usize)>,
    emitters: Vec<Emitter>,
    /// The id the next emitted particle takes.
    next_id: u32,
    /// The particles the emitters place in a step, reused.
    new_particles: Vec<NewParticle>,
    body_names: Vec<String>,
    removed_overlapping: usize,
    removed: Removed,
    capacity_note: Option<String>,
    host: HostCopies,
}

/// Fluid particles that left a run after it started, by cause (for mass bookkeeping: the fluid
/// count is the initial count plus the emitted minus these).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Removed {
    /// With their popped bubbles.
    pub popped: u64,
    /// Outside `simulation.domain`.
    pub left_domain: u64,
}

impl Simulation {
    /// Loads, validates and builds a scene file with `--set` style overrides, on the CPU.
    pub fn from_file(
        path: impl AsRef<std::path::Path>,
        overrides: &[crate::scene::Override],
    ) -> Result<Self, SceneError> {
        let (scene, _warnings) = crate::scene::SceneSource::from_file(path)?.load(overrides)?;
        Self::new(scene)
    }

    /// Builds a validated scene on the CPU backend.
    pub fn new(scene: Scene) -> Result<Self, SceneError> {
        Self::with_backend(scene, BackendChoice::Cpu).map_err(|e| match e {
            StartError::Scene(e) => e,
            StartError::Backend(e) => unreachable!("the CPU backend always starts: {e}"),
            StartError::Checkpoint(e) => unreachable!("no checkpoint is read: {e}"),
        })
    }

    /// Builds a validated scene on the backend `choice` names.
    pub fn with_backend(scene: Scene, choice: BackendChoice) -> Result<Self, StartError> {
        Self::with_backend_from(scene, &mut |model, particles| choice.build(model, particles))
    }

    /// Builds a validated scene on the backend `make` returns for its model and particles (a
    /// backend of the caller's own, or one wrapping another).
    pub fn with_backend_from(scene: Scene, make: &mut BackendFactory<'_>) -> Result<Self, StartError> {
        let (model, initial) = Model::build(&scene)?;
        let InitialState {
            particles,
            emitters,
            bubbles,
            pops,
            body_names,
            removed_overlapping,
            capacity_note,
            next_id,
        } = initial;
        let backend = make(&model, particles)?;
        let new_particles = Vec::with_capacity(emitters.iter().map(Emitter::layer_size).sum::<usize>() * 4);
        let mut sim = Self {
            scene,
            model,
            backend,
            time: 0.0,
            steps: 0,
            frame: 0,
            last: StepStats::default(),
            watch: DivergenceWatch::default(),
            bubbles,
            pending_pops: pops,
            emitters,
            next_id,
            new_particles,
            body_names,
            removed_overlapping,
            removed: Removed::default(),
            capacity_note,
            host: HostCopies::default(),
        };
        sim.backend.detect_surface(&mut sim.bubbles);
        sim.overfull_bubble_error()?;
        Ok(sim)
    }

    /// Continues the run `checkpoint` holds on the backend `choice` names.
    pub fn resume(checkpoint: Checkpoint, choice: BackendChoice) -> Result<Self, StartError> {
        Self::resume_from(checkpoint, &mut |model, particles| choice.build(model, particles))
    }

    /// Continues the run `checkpoint` holds on the backend `make` returns. The scene is built
    /// again (tables, colliders, motions) and must build to the state the checkpoint holds;
    /// the particles, the clock and the emitters', bubbles' and pops' progress are the
    /// checkpoint's. On the backend that wrote it, the run goes on bit for bit as it would have.
    pub fn resume_from(checkpoint: Checkpoint, make: &mut BackendFactory<'_>) -> Result<Self, StartError> {
        let (model, initial) = Model::build(&checkpoint.scene)?;
        let InitialState {
            mut particles,
            mut emitters,
            mut bubbles,
            body_names,
            removed_overlapping,
            capacity_note,
            ..
        } = initial;
        let host = &checkpoint.host;
        let counts = [
            ("emitters", emitters.len(), host.emitters.len()),
            ("bubbles", bubbles.len(), host.bubbles.len()),
            ("boundary particles", particles.boundary.len(), checkpoint.boundary.len()),
        ];
        if let Some((what, now, held)) = counts.into_iter().find(|(_, now, held)| now != held) {
            let hint = if what == "boundary particles" { " (a mesh file it samples has changed?)" } else { "" };
            let message = format!("its scene now builds {now} {what}, the checkpoint holds {held}{hint}");
            return Err(checkpoint.mismatch(message).into());
        }
        let capacity = model.capacity;
        let beyond = |id: u32| id as usize >= capacity;
        let moving = particles.motions.iter().any(Option::is_some);
        let problem = if host.next_id as usize > capacity || checkpoint.fluid.id.iter().any(|&id| beyond(id)) {
            Some(format!("it holds fluid ids beyond the scene's capacity of {capacity}"))
        } else if host.pending_pops.iter().any(|&(_, k)| k >= bubbles.len()) {
            Some("it holds a pop of a bubble the scene does not have".to_owned())
        } else if moving == checkpoint.boundary.rest_position.is_empty() {
            Some("its solids move where the scene's do not, or the other way round".to_owned())
        } else {
            None
        };
        if let Some(message) = problem {
            return Err(checkpoint.mismatch(message).into());
        }
        let Checkpoint { scene, host, fluid, boundary, .. } = checkpoint;
        particles.fluid = fluid;
        crate::model::initial::reserve_fluid(&mut particles.fluid, capacity);
        particles.boundary = boundary;
        for (e, progress) in emitters.iter_mut().zip(&host.emitters) {
            progress.restore(e);
        }
        for (b, progress) in bubbles.iter_mut().zip(&host.bubbles) {
            progress.restore(b);
        }
        let backend = make(&model, particles)?;
        let new_particles = Vec::with_capacity(emitters.iter().map(Emitter::layer_size).sum::<usize>() * 4);
        // No detection here: the surface flags and films are the checkpoint's.
        Ok(Self {
            scene,
            model,
            backend,
            time: host.time,
            steps: host.steps,
            frame: host.frame,
            last: host.last,
            watch: host.watch,
            bubbles,
            pending_pops: host.pending_pops,
            emitters,
            next_id: host.next_id,
            new_particles,
            body_names,
            removed_overlapping,
            removed: host.removed,
            capacity_note,
            host: HostCopies::default(),
        })
    }

    /// The complete state now, between two steps (for [`Simulation::resume`]).
    pub fn checkpoint(&self) -> Checkpoint {
        let (mut fluid, mut boundary) = (FluidParticles::default(), BoundaryParticles::default());
        self.backend.read_state(&mut fluid, &mut boundary);
        let host = HostState {
            time: self.time,
            steps: self.steps,
            frame: self.frame,
            next_id: self.next_id,
            watch: self.watch,
            last: self.last,
            emitters: self.emitters.iter().map(EmitterProgress::of).collect(),
            bubbles: self.bubbles.iter().map(BubbleProgress::of).collect(),
            pending_pops: self.pending_pops.clone(),
            removed: self.removed,
        };
        Checkpoint {
            origin: "(in memory)".to_owned(),
            written_by: WRITTEN_BY.to_owned(),
            backend: self.backend.name().to_owned(),
            scene: self.scene.clone(),
            host,
            fluid,
            boundary,
        }
    }

    /// Writes [`Simulation::checkpoint`] to `path`, atomically.
    pub fn save_checkpoint(&self, path: &std::path::Path) -> Result<(), SimulationError> {
        self.checkpoint()
            .write(path)
            .map_err(|e| SimulationError::Io { path: path.display().to_string(), message: e.to_string() })
    }

    /// The error for a bubble whose film its surface particles cannot hold.
    fn overfull_bubble_error(&self) -> Result<(), SceneError> {
        // Bubbles are in scene order, so the index names the entry.
        let Some((k, b)) = self.bubbles.iter().enumerate().find(|(_, b)| b.overfull) else { return Ok(()) };
        let key = if self.scene.bubbles[k].film_volume.is_some() { "film_volume" } else { "film_thickness" };
        let most = b.surface_count as f64 * b.particle_volume;
        Err(SceneError::single(
            self.model.name.clone(),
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
        ))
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
        self.host = HostCopies::default();
        let removed = self.backend.remove_fluid(Removal::Body(self.bubbles[k].body));
        self.removed.popped += removed as u64;
        let bubble = &mut self.bubbles[k];
        bubble.popped = true;
        bubble.surface_count = 0;
        bubble.film_fraction = 0.0;
        removed
    }

    /// The surface layer of every fluid particle, in ascending id order (the order of
    /// [`Simulation::snapshot`]): 0 for the surface, 1 for the surface of the rest, … (Fig. 6),
    /// [`crate::surface::NOT_PEELED`] below `max_layers`; with the scene's detector and body
    /// restriction.
    pub fn surface_layers(&self, max_layers: u32) -> Vec<u32> {
        let mut detector = self.model.surface.detector.clone();
        let fluid = self.fluid();
        let bodies = self.model.surface.per_body.then_some(fluid.body.as_slice());
        crate::surface::peel_layers(&mut detector, &fluid.position, bodies, max_layers)
    }

    /// Adds the particles every open emitter places in the step about to start.
    fn emit(&mut self, dt: f32) {
        let (dx, capacity) = (self.model.resolution.dx, self.model.capacity);
        let new = &mut self.new_particles;
        new.clear();
        for e in &mut self.emitters {
            // Ids are never reused (pops retire theirs) and must stay below the boundary's,
            // so the room is what is left of the id range, not of the arrays.
            let room = capacity.saturating_sub(self.next_id as usize);
            let (phase, body, film_phase) = (e.phase, e.body, e.film_phase.unwrap_or(e.phase));
            let next_id = &mut self.next_id;
            e.emit(self.time, dt, dx, room, |position, velocity| {
                new.push(NewParticle { position, velocity, id: *next_id, phase, film_phase, body });
                *next_id += 1;
            });
        }
        if !new.is_empty() {
            self.backend.append_fluid(new);
        }
    }

    /// The emitters, with what they have emitted.
    pub fn emitters(&self) -> &[Emitter] {
        &self.emitters
    }

    /// Fluid particles removed since the start, by cause.
    pub fn removed(&self) -> Removed {
        self.removed
    }

    /// The bubbles, with their film bookkeeping as of the last detection.
    pub fn bubbles(&self) -> &[Bubble] {
        &self.bubbles
    }

    /// Per body: name, particles and surface particles as of the last detection.
    pub fn body_stats(&self) -> Vec<BodyStats> {
        let mut stats: Vec<BodyStats> =
            self.body_names.iter().map(|name| BodyStats { name: name.clone(), ..BodyStats::default() }).collect();
        let fluid = self.fluid();
        for (&body, &s) in fluid.body.iter().zip(&fluid.surface) {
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

    /// The resolved model the backend runs.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The backend.
    pub fn backend(&self) -> &dyn Backend {
        self.backend.as_ref()
    }

    /// The phase table.
    pub fn phases(&self) -> &PhaseTable {
        &self.model.phases
    }

    /// Fluid particles in ascending id order (a host copy, read from the backend once after
    /// each change).
    pub fn fluid(&self) -> &FluidParticles {
        self.host.fluid.get_or_init(|| {
            let mut out = FluidParticles::default();
            self.backend.read_fluid(&mut out);
            out
        })
    }

    /// Boundary particles in ascending id order.
    pub fn boundary(&self) -> &BoundaryParticles {
        self.host.boundary.get_or_init(|| {
            let mut out = BoundaryParticles::default();
            self.backend.read_boundary(&mut out);
            out
        })
    }

    fn accelerations(&self) -> &Accelerations {
        self.host.accelerations.get_or_init(|| {
            let mut out = Accelerations::default();
            self.backend.read_accelerations(&mut out);
            out
        })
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
        self.model.resolution.h
    }

    /// The phase-pair coefficient table.
    pub fn coefficients(&self) -> &CoefficientTable {
        &self.model.coefficients
    }

    /// Pressure acceleration of the last step, per fluid particle in the order of
    /// [`Simulation::fluid`].
    pub fn pressure_acceleration(&self) -> &[Vec3] {
        &self.accelerations().pressure
    }

    /// Pairwise interaction acceleration of the last step (zeros without interaction), in the
    /// order of [`Simulation::fluid`].
    pub fn interaction_acceleration(&self) -> &[Vec3] {
        &self.accelerations().interaction
    }

    /// Replaces the fluid velocities, given in ascending stable-id order (one per fluid
    /// particle).
    pub fn set_velocities(&mut self, velocities: &[Vec3]) -> Result<(), SimulationError> {
        self.set_by_id(VectorField::Velocity, velocities)
    }

    /// Replaces the fluid positions, given in ascending stable-id order (one per fluid
    /// particle).
    pub fn set_positions(&mut self, positions: &[Vec3]) -> Result<(), SimulationError> {
        self.set_by_id(VectorField::Position, positions)
    }

    fn set_by_id(&mut self, field: VectorField, values: &[Vec3]) -> Result<(), SimulationError> {
        let n = self.backend.fluid_len();
        let name = field.name();
        if values.len() != n {
            let message = format!("{} values given, one per fluid particle ({n}) is needed", values.len());
            return Err(SimulationError::InvalidState { field: name, message });
        }
        if let Some(id) = values.iter().position(|v| !v.is_finite()) {
            let message = format!("value {id} (in ascending id order) is not finite");
            return Err(SimulationError::InvalidState { field: name, message });
        }
        self.host = HostCopies::default();
        self.backend.write_fluid(field, values);
        Ok(())
    }

    /// Frames in the scene's duration.
    pub fn frame_count(&self) -> u64 {
        self.model.clock.frame_count()
    }

    /// Bytes the backend holds for particle state, grid, neighbour lists and solver buffers.
    pub fn memory_bytes(&self) -> usize {
        self.backend.memory_bytes()
    }

    /// Δt of the next step: fixed, or CFL-adaptive landing exactly on the next frame time.
    fn next_dt(&self) -> f32 {
        let (clock, dx) = (&self.model.clock, self.model.resolution.dx);
        match clock.mode {
            TimeStepMode::Fixed => clock.bounds.dt,
            TimeStepMode::Adaptive => {
                let frame_dt = clock.frame_dt();
                // The next frame time after now, from the time itself: a caller that steps
                // without `advance_frame` (a bench, Python's `step`) crosses frame times
                // without counting frames. The 1e-9 s is `advance_frame`'s own tolerance.
                let frame_end = (((self.time + 1e-9) / frame_dt).floor() + 1.0) * frame_dt;
                let remaining = (frame_end - self.time).max(1e-9);
                let v = self.last.max_speed.max(if self.steps == 0 { clock.bounds.speed_estimate } else { 0.0 });
                let cfl = if v > 0.0 { clock.cfl_number as f64 * dx as f64 / v as f64 } else { f64::INFINITY };
                // Surface tension is explicit: its capillary bound holds whatever the speeds. At
                // the full bound the egg (scenes/egg.toml, Δx = 2.5 mm) blew up in its first
                // steps; at 0.65 of it, it ran; half leaves a margin. Asked contact angles need
                // shorter steps still.
                let capillary = clock.capillary_fraction() * clock.capillary_dt.unwrap_or(f64::INFINITY);
                let largest = cfl.min(frame_dt / clock.substeps as f64).min(capillary);
                // The tolerance (f32 precision: Δt is f32) keeps rounding from adding a step when `largest` divides the
                // frame exactly.
                (remaining / (remaining / largest * (1.0 - 1e-6)).ceil().max(1.0)) as f32
            }
        }
    }

    /// Advances one step (Algorithm 1): the pops due, the emitters, the solids' motion, then
    /// the backend's step.
    pub fn step(&mut self) -> Result<&StepStats, SimulationError> {
        let dt = self.next_dt();
        self.host = HostCopies::default();
        while let Some(&(time, k)) = self.pending_pops.first()
            && time <= self.time + 1e-9
        {
            self.pending_pops.remove(0);
            self.pop(k);
        }
        self.emit(dt);
        let t = Instant::now();
        self.backend.move_solids(self.time, self.time + dt as f64);
        let moving_ms = t.elapsed().as_secs_f64() * 1e3;
        let clock = Clock { step: self.steps, time: self.time };
        self.last = self.backend.step(dt, clock, &mut self.bubbles)?;
        self.last.times.neighbours_ms += moving_ms;
        self.removed.left_domain += self.last.left_domain as u64;
        let tolerance = self.model.solver.max_density_error;
        if let Some(divergence) = self.watch.check(&self.last, self.backend.fluid_len(), tolerance) {
            return Err(divergence.error(clock, dt, self.fluid(), &self.model));
        }
        self.steps += 1;
        let clock = &self.model.clock;
        self.time = match clock.mode {
            // Counting steps keeps frame times exact (Δt itself is f32, like the state).
            TimeStepMode::Fixed => self.steps as f64 / (clock.fps as f64 * clock.substeps as f64),
            TimeStepMode::Adaptive => self.time + dt as f64,
        };
        Ok(&self.last)
    }

    /// Advances to the next frame time. Returns the frame's figures.
    pub fn advance_frame(&mut self) -> Result<FrameStats, SimulationError> {
        let clock = self.model.clock;
        let frame_end = (self.frame + 1) as f64 * clock.frame_dt();
        let fixed = clock.mode == TimeStepMode::Fixed;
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
            let done = if fixed { steps >= clock.substeps } else { self.time >= frame_end - 1e-9 };
            if done {
                break;
            }
        }
        self.frame += 1;
        if !fixed {
            self.time = frame_end;
        }
        if !self.model.surface.detect_each_step {
            self.host = HostCopies::default();
            self.backend.detect_surface(&mut self.bubbles);
        }
        Ok(FrameStats {
            frame: self.frame,
            time: self.time,
            steps,
            particles: self.backend.fluid_len() + self.backend.boundary_len(),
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
        let f = self.fluid();
        let nf = f.len();
        let b = include_boundary.then(|| self.boundary());
        let n = nf + b.map_or(0, BoundaryParticles::len);
        let mut s = Snapshot {
            time: self.time,
            position: Vec::with_capacity(n),
            velocity: Vec::with_capacity(n),
            density: f.density.clone(),
            pressure: f.pressure.clone(),
            id: f.id.clone(),
            phase: f.phase.iter().map(|&p| p as u32).collect(),
            kind: vec![KIND_FLUID; n],
            surface: f.surface.iter().map(|&s| s as u8).collect(),
            film: f.film.clone(),
        };
        s.position.extend(f.position.iter().map(|&x| <[f32; 3]>::from(x)));
        s.velocity.extend(f.velocity.iter().map(|&v| <[f32; 3]>::from(v)));
        if let Some(b) = b {
            s.position.extend(b.position.iter().map(|&x| <[f32; 3]>::from(x)));
            s.velocity.resize(n, [0.0; 3]);
            s.density.extend(b.phase.iter().map(|&p| self.model.phases.get(p as usize).rest_density));
            s.pressure.resize(n, 0.0);
            s.id.extend(&b.id);
            s.phase.extend(b.phase.iter().map(|&p| p as u32));
            s.kind[nf..].fill(KIND_BOUNDARY);
            s.surface.resize(n, 0);
            s.film.resize(n, 0.0);
        }
        s
    }
}
