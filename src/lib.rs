//! # sphrs
//!
//! SPH fluids that behave right at their interfaces, after Yang et al., *Versatile
//! Interactions at Interfaces for SPH-Based Simulations* (SCA 2016), on a PCISPH solver.
//!
//! This facade re-exports the engine ([`sph_core`]) and the GPU backend ([`gpu`], whose
//! [`gpu::start`] builds a scene on any `BackendChoice`), and adds the preview renderer
//! ([`render`]); the `sphrs` binary runs scene files.
//!
//! ```no_run
//! let mut sim = sphrs::Simulation::from_file("scenes/dam_break.toml", &[]).unwrap();
//! for _ in 0..10 {
//!     let frame = sim.advance_frame().unwrap();
//!     println!("t = {:.2} s, {:.1} iterations/step", frame.time, frame.avg_iterations);
//! }
//! ```

pub mod failure;
pub mod paper;
pub mod render;
pub mod runner;
pub mod signals;
pub mod surfaces;

pub use sph_core::*;
pub use sph_gpu as gpu;
pub use sph_mesh as mesh;
