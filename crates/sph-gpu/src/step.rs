//! The compiled passes of a step and the order they run in (docs/gpu.md, "One step"):
//!
//! 1. the cell sort of x(t), and x, v and the ids put in its order;
//! 2. the non-pressure acceleration (gravity, viscosity, wall friction; the curvature term);
//! 3. the prediction, then PCISPH iterations, each: density and pressure update, the
//!    convergence test, the interaction force, the pressure force, the next prediction, the
//!    stop;
//! 4. integration, XSPH, the wall guard, the reductions of the speed and the wall force, the
//!    completion.
//!
//! A submission holds 1–4 with a batch of iterations; the host reads the control record back
//! and, while the loop has not stopped, submits more iterations with 4 again. Passes of an
//! iteration after the stop do nothing, and 4 runs once, so what is computed does not depend
//! on how the iterations are batched.

use crate::context::GpuContext;
use crate::passes::cell_sort::CellSortPass;
use crate::passes::convergence::ConvergencePass;
use crate::passes::curvature::CurvaturePass;
use crate::passes::density::DensityPass;
use crate::passes::guard::GuardPass;
use crate::passes::integrate::{CompletePass, IntegratePass};
use crate::passes::interaction::InteractionPass;
use crate::passes::predict::PredictPass;
use crate::passes::pressure::PressurePass;
use crate::passes::reduce::ReducePass;
use crate::passes::reorder::ReorderPass;
use crate::passes::viscosity::ViscosityPass;
use crate::passes::xsph::XsphPass;
use crate::state::DeviceState;
use sph_core::neighbours::grid::UniformGrid;

/// Every pass of a step, compiled and bound to one [`DeviceState`].
pub struct StepPasses {
    sort: CellSortPass,
    reorder_x: ReorderPass,
    reorder_v: ReorderPass,
    reorder_id: ReorderPass,
    viscosity: ViscosityPass,
    curvature: Option<CurvaturePass>,
    predict: PredictPass,
    density: DensityPass,
    convergence: ConvergencePass,
    interaction: Option<InteractionPass>,
    pressure: PressurePass,
    integrate: IntegratePass,
    xsph: Option<XsphPass>,
    guard: GuardPass,
    speed: ReducePass,
    wall: ReducePass,
    complete: CompletePass,
}

impl StepPasses {
    /// The passes over `grid` for `s`; `interaction` says whether the model has a pair force.
    pub fn new(ctx: &GpuContext, s: &DeviceState, grid: &UniformGrid, interaction: bool) -> Self {
        let sort = CellSortPass::with_ranges(ctx, grid, &s.x, s.n, s.fluid_start.clone());
        let speed = ReducePass::new(ctx, &s.speed2, s.n);
        let wall = ReducePass::vector_sum(ctx, &s.wall_force, s.n);
        let complete = CompletePass::new(ctx, s, &speed.result, &wall.result);
        Self {
            // The reorders go through the buffers the step rewrites before reading.
            reorder_x: ReorderPass::new(ctx, &sort.order, &s.x, &s.predicted, s.n),
            reorder_v: ReorderPass::new(ctx, &sort.order, &s.v, &s.nonpressure, s.n),
            reorder_id: ReorderPass::new_u32(ctx, &sort.order, &s.id, &s.speed2, s.n),
            sort,
            viscosity: ViscosityPass::new(ctx, s),
            curvature: CurvaturePass::new(ctx, s),
            predict: PredictPass::new(ctx, s),
            density: DensityPass::new(ctx, s),
            convergence: ConvergencePass::new(ctx, s),
            interaction: interaction.then(|| InteractionPass::new(ctx, s)),
            pressure: PressurePass::new(ctx, s),
            integrate: IntegratePass::new(ctx, s),
            xsph: XsphPass::new(ctx, s),
            guard: GuardPass::new(ctx, s),
            speed,
            wall,
            complete,
        }
    }

    /// Records 1–3 of a step with `iterations` iterations (the control record must be zeroed
    /// before it runs).
    pub fn record_start(&self, encoder: &mut wgpu::CommandEncoder, s: &DeviceState, iterations: u32) {
        self.sort.record(encoder);
        let bytes = s.n as u64 * 16;
        self.reorder_x.record(encoder);
        self.reorder_v.record(encoder);
        encoder.copy_buffer_to_buffer(&s.predicted, 0, &s.x, 0, bytes);
        encoder.copy_buffer_to_buffer(&s.nonpressure, 0, &s.v, 0, bytes);
        self.reorder_id.record(encoder);
        encoder.copy_buffer_to_buffer(&s.speed2, 0, &s.id, 0, s.n as u64 * 4);
        self.viscosity.record(encoder);
        if let Some(curvature) = &self.curvature {
            curvature.record(encoder);
        }
        encoder.clear_buffer(&s.pressure_accel, 0, None);
        encoder.clear_buffer(&s.interaction_accel, 0, None);
        encoder.clear_buffer(&s.solve, 0, None);
        self.predict.record(encoder);
        self.record_iterations(encoder, iterations);
    }

    /// Records `count` iterations of the loop.
    pub fn record_iterations(&self, encoder: &mut wgpu::CommandEncoder, count: u32) {
        for _ in 0..count {
            self.density.record(encoder);
            self.convergence.record_test(encoder);
            if let Some(interaction) = &self.interaction {
                interaction.record(encoder);
            }
            self.pressure.record(encoder);
            self.predict.record(encoder);
            self.convergence.record_close(encoder);
        }
    }

    /// Records 4 (which does nothing until the loop has stopped).
    pub fn record_end(&self, encoder: &mut wgpu::CommandEncoder) {
        self.integrate.record(encoder);
        if let Some(xsph) = &self.xsph {
            xsph.record(encoder);
        }
        self.guard.record(encoder);
        self.speed.record(encoder);
        self.wall.record(encoder);
        self.complete.record(encoder);
    }
}
