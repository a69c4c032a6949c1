//! # sph-core
//!
//! The engine of sphrs: an SPH fluid simulator after Yang et al., *Versatile Interactions at
//! Interfaces for SPH-Based Simulations* (SCA 2016), on a PCISPH solver.
//!
//! A scene is resolved into a backend-neutral [`model`]; a [`backend`] owns the particles and
//! steps them ([`backend::cpu`]: rayon, with the PCISPH solver and the forces); the
//! [`simulation`] host loop drives it. Modules follow the method: [`kernels`], [`neighbours`]
//! (grid and neighbour lists), [`interaction`] (the paper's pair-force shapes and the
//! model registry), [`calibration`] (what coefficients mean: surface tension,
//! contact angles, the wetting algebra), [`geometry`] (shapes, signed distances, OBJ meshes,
//! boundary sampling with Akinci 2012 volumes, fluid fill, the wall guard), [`bubbles`]
//! (bubbles and their films), [`kinematics`] (keyframed solids), [`emitter`] (nozzles),
//! [`scene`] (the serde model and its validation), [`phase`] (the phase table and its
//! coefficients), [`io`] (PLY/VTK), [`surface`] (surface particle detection, §4.3).
//! docs/design.md describes the data flow of a step and the backend seam; the measurements
//! and validation drivers are the sph-validate crate.

pub mod backend;
pub mod bubbles;
pub mod calibration;
pub mod emitter;
pub mod error;
pub mod geometry;
pub mod interaction;
pub mod io;
pub mod kernels;
pub mod kinematics;
pub mod model;
pub mod neighbours;
pub mod particles;
pub mod phase;
pub mod rng;
pub mod scene;
pub mod simulation;
pub mod surface;
pub mod wall;

/// The vector types of the public API.
pub use glam;

pub use backend::{Backend, BackendChoice, BackendError};
pub use error::{SceneError, SimulationError};
pub use model::Model;
pub use scene::Scene;
pub use simulation::checkpoint;
pub use simulation::{BodyStats, FrameStats, Simulation, SimulationInfo, StartError, StepStats};
