//! The seam between the host loop and the machine that steps the particles.
//!
//! A [`Backend`] owns the particle storage of a run, built from a [`Model`] and the
//! [`ParticleState`] of its [`crate::model::InitialState`]. The host loop
//! ([`crate::simulation`]) keeps the clock, chooses Δt, runs emitters, bubbles and pops, and
//! drives the backend through this trait: one step at a given Δt, fluid appended and removed,
//! fields read back in id order (the only order the host ever sees), positions and
//! velocities written, solids moved, the surface detected. [`cpu`] is the rayon backend.
//! docs/design.md describes the seam and what each side owns.

pub mod cpu;
pub mod stability;
pub mod stats;

pub use stats::{StageTimes, StepStats};

use crate::bubbles::Bubble;
use crate::error::SimulationError;
use crate::model::{Model, ParticleState};
use crate::particles::{BoundaryParticles, FluidParticles};
use glam::Vec3;
use std::fmt;
use std::str::FromStr;

/// Where the host loop is when it asks for a step: for messages and moving solids.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clock {
    /// Steps done before this one.
    pub step: u64,
    /// Simulated time at the step's start (s).
    pub time: f64,
}

/// A particle the host adds (an emitter's).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewParticle {
    /// Position (m).
    pub position: Vec3,
    /// Velocity (m/s).
    pub velocity: Vec3,
    /// Its stable id (below the capacity, never used before).
    pub id: u32,
    /// Phase index.
    pub phase: u16,
    /// Film phase (its own phase unless it belongs to a film-forming stream).
    pub film_phase: u16,
    /// Body index.
    pub body: u32,
}

/// Which fluid particles to remove.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Removal {
    /// Every particle of one body (a popped bubble).
    Body(u32),
    /// Every particle outside the box [lo, hi].
    Outside(Vec3, Vec3),
}

/// A per-particle vector field the host may overwrite.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VectorField {
    /// Positions (m).
    Position,
    /// Velocities (m/s).
    Velocity,
}

impl VectorField {
    /// The field's name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Self::Position => "positions",
            Self::Velocity => "velocities",
        }
    }
}

/// The accelerations of the last step, per fluid particle.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Accelerations {
    /// From pressure (m/s²).
    pub pressure: Vec<Vec3>,
    /// From the pairwise interaction force (zeros without one).
    pub interaction: Vec<Vec3>,
}

/// A machine that steps the particles of one run.
pub trait Backend: Send {
    /// Short name (`cpu`, …) for messages and `info`.
    fn name(&self) -> &'static str;

    /// Advances the particles by one step of `dt` (Algorithm 1): neighbour search, surface
    /// detection when the model asks for it in every step (with the bubbles' films shared
    /// out), non-pressure forces, the pressure loop with the interaction force, integration,
    /// XSPH, the wall guard, the domain, the stability check. `clock` says where the run is.
    fn step(&mut self, dt: f32, clock: Clock, bubbles: &mut [Bubble]) -> Result<StepStats, SimulationError>;

    /// Adds fluid particles (within the capacity the model reserved).
    fn append_fluid(&mut self, particles: &[NewParticle]);

    /// Removes fluid particles; their ids are retired. Returns how many.
    fn remove_fluid(&mut self, which: Removal) -> usize;

    /// Puts the keyframed solids at their pose at `t0`, moving so as to reach their pose at
    /// `t1` (before the step from `t0` to `t1`).
    fn move_solids(&mut self, t0: f64, t1: f64);

    /// Runs the surface detector and shares each bubble's film among its surface particles.
    fn detect_surface(&mut self, bubbles: &mut [Bubble]);

    /// Fluid particles now.
    fn fluid_len(&self) -> usize;

    /// Boundary particles.
    fn boundary_len(&self) -> usize;

    /// Every fluid field into `out`, in ascending id order.
    fn read_fluid(&self, out: &mut FluidParticles);

    /// The boundary particles into `out`, in ascending id order.
    fn read_boundary(&self, out: &mut BoundaryParticles);

    /// Every particle array, fluid and boundary, in the order the backend's next step starts
    /// from: a backend built from these arrays (a resumed checkpoint) steps exactly as this one
    /// would. By default, id order.
    fn read_state(&self, fluid: &mut FluidParticles, boundary: &mut BoundaryParticles) {
        self.read_fluid(fluid);
        self.read_boundary(boundary);
    }

    /// The last step's accelerations into `out`, in ascending fluid id order.
    fn read_accelerations(&self, out: &mut Accelerations);

    /// Overwrites a field from `values` given in ascending id order, one per fluid particle
    /// (the host has checked the count and that every value is finite).
    fn write_fluid(&mut self, field: VectorField, values: &[Vec3]);

    /// Bytes the backend holds for particles, grids, lists and solver buffers.
    fn memory_bytes(&self) -> usize;
}

/// A way to build a backend for a model and the particles it takes over (what
/// [`crate::Simulation::with_backend_from`] takes).
pub type BackendFactory<'a> = dyn FnMut(&Model, ParticleState) -> Result<Box<dyn Backend>, BackendError> + 'a;

/// The backends by name. sph-core builds the CPU backend itself; the GPU backend is the
/// `sph-gpu` crate's (which depends on this one), and `sph_gpu::BackendSelector` builds every
/// choice. Here alone, `Gpu` is unavailable and `Auto` is the CPU.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BackendChoice {
    /// The rayon CPU backend.
    #[default]
    Cpu,
    /// The wgpu backend (crate `sph-gpu`).
    Gpu,
    /// The GPU when an adapter exists, else the CPU.
    Auto,
}

impl BackendChoice {
    /// Every choice, in the order messages list them.
    pub const ALL: [BackendChoice; 3] = [BackendChoice::Cpu, BackendChoice::Gpu, BackendChoice::Auto];

    /// Its name as the CLI and Python spell it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Cpu => "cpu",
            Self::Gpu => "gpu",
            Self::Auto => "auto",
        }
    }

    /// The backend for `model`, taking over `particles`, from what sph-core has: the CPU for
    /// `Cpu` and `Auto`, an error naming the crate for `Gpu`.
    pub fn build(self, model: &Model, particles: ParticleState) -> Result<Box<dyn Backend>, BackendError> {
        match self {
            Self::Cpu | Self::Auto => Ok(Box::new(cpu::CpuBackend::new(model, particles))),
            Self::Gpu => Err(BackendError::Unavailable {
                backend: "gpu",
                message: "this program uses sph-core alone; the GPU backend is the sph-gpu crate \
                          (build with sph_gpu::BackendSelector)"
                    .to_owned(),
            }),
        }
    }
}

impl fmt::Display for BackendChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for BackendChoice {
    type Err = BackendError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL.into_iter().find(|c| c.name() == s).ok_or_else(|| {
            let names: Vec<&str> = Self::ALL.iter().map(|c| c.name()).collect();
            BackendError::Unknown { name: s.to_owned(), available: names.join(", ") }
        })
    }
}

/// A backend that cannot be had.
#[derive(Debug, thiserror::Error, Clone, PartialEq, Eq)]
pub enum BackendError {
    /// A name that is no backend.
    #[error("unknown backend \"{name}\"; available: {available}")]
    Unknown {
        /// The name given.
        name: String,
        /// The names there are.
        available: String,
    },
    /// A backend that could not start.
    #[error("the {backend} backend cannot run: {message}")]
    Unavailable {
        /// Which.
        backend: &'static str,
        /// Why, and what would help.
        message: String,
    },
}
