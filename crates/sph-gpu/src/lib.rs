//! # sph-gpu
//!
//! The building blocks of sphrs's GPU backend on wgpu: a [`GpuContext`] (adapter, device,
//! queue, the limits in use) and WGSL compute passes, each a small Rust type beside its shader
//! in the workspace's `shaders/` folder and each tested against the CPU engine's function
//! (docs/gpu.md). The passes so far: the [`passes::prefix_sum`] and the grid's counting sort
//! [`passes::cell_sort`], which gives the CPU's `CellSort` exactly (cell ranges and the
//! stable order within each cell).
//!
//! Every pipeline runs within WebGPU's default limits (8 storage buffers per stage, 256
//! invocations per workgroup, 65,535 workgroups per dimension), so what runs on lavapipe in CI
//! runs on any adapter.

pub mod buffers;
pub mod context;
pub mod passes;

pub use context::{GpuContext, GpuError};
