//! # sph-core
//!
//! The engine of sphrs: an SPH fluid simulator after Yang et al., *Versatile Interactions at
//! Interfaces for SPH-Based Simulations* (SCA 2016), on a PCISPH solver.
//!
//! Modules follow the method: [`kernels`], [`grid`] and [`neighbours`] (neighbour search),
//! [`solver`] (PCISPH), [`forces`] (non-pressure forces), [`boundary`] (solid sampling and
//! Akinci 2012 volumes), [`collide`] (the wall guard), [`fill`] (fluid volumes), [`sdf`] and
//! [`mesh`] (curved and OBJ shapes), [`kinematics`] (keyframed solids), [`emitter`] (nozzles),
//! [`analysis`] (measurements on particle sets), [`scene`] (the serde model and its
//! validation), [`phase`] (the phase table), [`io`] (PLY/VTK), [`surface`] (surface particle
//! detection, §4.3), and [`simulation`], which runs Algorithm 1.

pub mod analysis;
pub mod boundary;
pub mod bubble;
pub mod collide;
pub mod emitter;
pub mod error;
pub mod fill;
pub mod forces;
pub mod grid;
pub mod io;
pub mod kernels;
pub mod kinematics;
pub mod mesh;
pub mod neighbours;
pub mod particles;
pub mod phase;
pub mod rng;
pub mod scene;
pub mod sdf;
pub mod simulation;
pub mod solver;
pub mod surface;

/// The vector types of the public API.
pub use glam;

pub use error::{SceneError, SimulationError};
pub use scene::Scene;
pub use simulation::{BodyStats, FrameStats, Simulation, SimulationInfo, StepStats};
