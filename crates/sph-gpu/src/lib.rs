//! # sph-gpu
//!
//! sphrs's GPU backend on wgpu: [`GpuBackend`] implements sph-core's `Backend` with WGSL
//! compute passes, each a small Rust type in [`passes`] beside its shader in the workspace's
//! `shaders/` folder; [`state::DeviceState`] owns the buffers and [`step::StepPasses`] records
//! a step. [`BackendSelector`] builds any `BackendChoice` (cpu, gpu, auto). docs/gpu.md
//! describes the design; `crates/sph-gpu/tests/` checks every pass and whole runs against the
//! CPU backend.
//!
//! Every pipeline runs within WebGPU's default limits (8 storage buffers per stage, 256
//! invocations per workgroup, 65,535 workgroups per dimension), so what runs on lavapipe in CI
//! runs on any adapter.

pub mod backend;
pub mod buffers;
pub mod context;
pub mod passes;
pub mod select;
pub mod state;
pub mod step;
pub mod support;
pub mod uniforms;
pub mod walls;

pub use backend::GpuBackend;
pub use context::{AdapterSummary, GpuContext, GpuError};
pub use select::{BackendSelector, DeviceSummary, resume, start};
