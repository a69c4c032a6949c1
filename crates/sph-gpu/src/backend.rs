//! [`GpuBackend`]: sph-core's [`Backend`] on a wgpu device. The particles live in a
//! [`DeviceState`]; each step is recorded by [`StepPasses`] and read back as one small control
//! record (the iterations, the density error, the largest speed, the wall guard's count and
//! the wall force) per submission. Fields come back only when the host asks (a frame, Python),
//! put in id order here. What stays on the host: the ids' bodies and the surface flags (the
//! detector runs on the CPU on positions read back, at load and after frames).

use crate::buffers::{Readback, read_back};
use crate::context::{AdapterSummary, GpuContext, GpuError};
use crate::state::{Control, DeviceState};
use crate::step::StepPasses;
use crate::support;
use crate::uniforms::Constants;
use sph_core::SimulationError;
use sph_core::backend::stability::unstable_error;
use sph_core::backend::{
    Accelerations, Backend, BackendError, Clock, NewParticle, Removal, StageTimes, StepStats, VectorField,
};
use sph_core::bubbles::Bubble;
use sph_core::glam::Vec3;
use sph_core::model::{Model, ParticleState};
use sph_core::neighbours::grid::{CellSort, UniformGrid};
use sph_core::particles::{BoundaryParticles, FluidParticles, PermuteScratch};
use sph_core::surface::{Detector, SurfaceClassifier};
use sph_core::wall::SmoothWalls;
use std::time::Instant;

/// Iterations recorded after a submission whose loop had not stopped.
const FOLLOW_UP_ITERATIONS: u32 = 2;

/// The GPU backend of one run.
pub struct GpuBackend {
    ctx: GpuContext,
    model: Model,
    state: DeviceState,
    passes: StepPasses,
    constants: Constants,
    readback: Readback,
    /// The run's fluid ids, ascending, with each one's body, phase and surface flag.
    ids: Vec<u32>,
    body: Vec<u32>,
    phase: Vec<u16>,
    surface: Vec<bool>,
    /// The boundary as uploaded (sorted by cell), for reads.
    boundary: BoundaryParticles,
    detector: Detector,
    /// Iterations of the last step: the next step's first batch.
    last_iterations: u32,
    /// Whether a step has run (accelerations exist).
    stepped: bool,
}

impl GpuBackend {
    /// The backend for `model` on `ctx`, taking over `particles`; an error names the first
    /// feature of the scene this backend does not have.
    pub fn new(ctx: GpuContext, model: &Model, particles: ParticleState) -> Result<Self, BackendError> {
        support::check(model, &particles, &ctx)?;
        let ParticleState { mut fluid, mut boundary, colliders, walls, .. } = particles;
        let adhesion = model.interaction.as_ref().map(|p| &p.solid_shape);
        let walls = SmoothWalls::for_kernels(walls, model.resolution.kernels(), adhesion, 0);
        let g = &model.grid;
        let grid = UniformGrid::new(g.lo, g.hi, g.reach, g.cells_per_radius);
        let mut boundary_cells = CellSort::default();
        boundary_cells.sort(&grid, &boundary.position);
        let mut scratch = PermuteScratch::default();
        boundary.permute(&boundary_cells.order, &mut scratch);
        // Host bookkeeping in id order.
        let mut order: Vec<u32> = (0..fluid.len() as u32).collect();
        order.sort_unstable_by_key(|&k| fluid.id[k as usize]);
        fluid.permute(&order, &mut scratch);
        let n = fluid.len() as u32;
        let groups = crate::context::workgroups(n, crate::passes::WORKGROUP_SIZE);
        let mut constants = Constants::new(model, n, groups.0, colliders.len());
        constants.set_dt(model, model.clock.bounds.dt.max(f32::MIN_POSITIVE));
        let state =
            DeviceState::new(&ctx, model, &constants, &fluid, &boundary, &boundary_cells, &grid, &colliders, &walls);
        let passes = StepPasses::new(&ctx, &state, &grid, model.interaction.is_some());
        let readback = Readback::new::<Control>(&ctx, "control.readback");
        Ok(Self {
            readback,
            passes,
            state,
            constants,
            model: model.clone(),
            ids: fluid.id.clone(),
            body: fluid.body.clone(),
            phase: fluid.phase.clone(),
            surface: fluid.surface.clone(),
            boundary,
            detector: model.surface.detector.clone(),
            last_iterations: model.solver.min_iterations,
            stepped: false,
            ctx,
        })
    }

    /// The adapter this backend runs on.
    pub fn adapter(&self) -> &AdapterSummary {
        &self.ctx.adapter
    }

    /// Submits `encoder` with the control record's copy, and reads the record.
    fn submit(&self, mut encoder: wgpu::CommandEncoder) -> Result<Control, GpuError> {
        self.readback.record(&mut encoder, &self.state.control);
        self.ctx.queue.submit([encoder.finish()]);
        self.readback.read(&self.ctx)
    }

    /// The pressure loop and the step's end, in as few submissions as the loop allows.
    fn run_step(&mut self, dt: f32) -> Result<Control, GpuError> {
        if self.constants.dt != dt {
            self.constants.set_dt(&self.model, dt);
            self.ctx.queue.write_buffer(&self.state.constants, 0, bytemuck::bytes_of(&self.constants));
        }
        self.ctx.queue.write_buffer(&self.state.control, 0, bytemuck::bytes_of(&Control::default()));
        let max = self.model.solver.max_iterations;
        let mut recorded = self.last_iterations.max(self.model.solver.min_iterations).clamp(1, max);
        let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
        self.passes.record_start(&mut encoder, &self.state, recorded);
        self.passes.record_end(&mut encoder);
        let mut control = self.submit(encoder)?;
        while control.integrated == 0 {
            if recorded >= max {
                return Err(GpuError::Readback(format!(
                    "the pressure loop did not stop after {recorded} iterations (control record {control:?})"
                )));
            }
            let more = FOLLOW_UP_ITERATIONS.min(max - recorded);
            let mut encoder = self.ctx.device.create_command_encoder(&Default::default());
            self.passes.record_iterations(&mut encoder, more);
            self.passes.record_end(&mut encoder);
            control = self.submit(encoder)?;
            recorded += more;
        }
        Ok(control)
    }

    /// The first `len` elements of `buffer`.
    fn read<T: bytemuck::Pod>(&self, buffer: &wgpu::Buffer, len: usize) -> Vec<T> {
        read_back(&self.ctx, buffer, len).unwrap_or_else(|e| panic!("the GPU backend lost its device: {e}"))
    }

    /// The device order's ids and, for each position in id order, the device index holding it.
    fn id_order(&self) -> (Vec<u32>, Vec<usize>) {
        let ids: Vec<u32> = self.read(&self.state.id, self.ids.len());
        let mut order: Vec<usize> = (0..ids.len()).collect();
        order.sort_unstable_by_key(|&k| ids[k]);
        (ids, order)
    }

    /// A `vec4` field in id order, as Vec3.
    fn read_vec3(&self, buffer: &wgpu::Buffer, order: &[usize]) -> Vec<Vec3> {
        let data: Vec<[f32; 4]> = self.read(buffer, order.len());
        order.iter().map(|&k| Vec3::new(data[k][0], data[k][1], data[k][2])).collect()
    }

    /// Positions in id order.
    fn positions(&self) -> Vec<Vec3> {
        let (_, order) = self.id_order();
        self.read_vec3(&self.state.x, &order)
    }

    /// The error for a step whose largest speed is above the bound, found on the host from
    /// the particles before the wall guard moved them (the integrated positions and |v|², which
    /// the guard pass keeps), as the CPU finds it.
    fn instability(&self, dt: f32, clock: Clock, bound: f32) -> SimulationError {
        let (ids, order) = self.id_order();
        let position = self.read_vec3(&self.state.predicted, &order);
        let speed2: Vec<f32> = self.read(&self.state.speed2, order.len());
        let speed: Vec<f32> = order.iter().map(|&k| speed2[k].sqrt()).collect();
        let sorted_ids: Vec<u32> = order.iter().map(|&k| ids[k]).collect();
        unstable_error(
            &position,
            &speed,
            &sorted_ids,
            bound,
            dt,
            clock,
            (&self.model.phases, self.model.resolution.h, &self.model.clock),
        )
        .unwrap_or_else(|| SimulationError::Device {
            step: clock.step,
            backend: "gpu",
            message: format!("the device reported a speed above {bound} m/s that its particles do not hold"),
        })
    }
}

impl Backend for GpuBackend {
    fn name(&self) -> &'static str {
        "gpu"
    }

    fn step(&mut self, dt: f32, clock: Clock, _bubbles: &mut [Bubble]) -> Result<StepStats, SimulationError> {
        let t = Instant::now();
        let control = self.run_step(dt).map_err(|e| SimulationError::Device {
            step: clock.step,
            backend: "gpu",
            message: e.to_string(),
        })?;
        self.stepped = true;
        self.last_iterations = control.iterations;
        let bound = self.model.clock.max_speed_bound(dt, self.model.resolution.h);
        // NaN (a non-finite particle) is above every bound, as on the CPU.
        let within = control.max_speed2.partial_cmp(&(bound * bound)).is_some_and(|o| o.is_le());
        if !within {
            return Err(self.instability(dt, clock, bound));
        }
        let [fx, fy, fz, _] = control.wall_force;
        Ok(StepStats {
            step: clock.step,
            dt,
            iterations: control.iterations,
            max_density_error: control.max_error,
            mean_density_error: control.mean_error,
            max_speed: control.max_speed2.sqrt(),
            wall_corrections: control.wall_corrections,
            left_domain: 0,
            wall_force: [fx as f64, fy as f64, fz as f64],
            times: StageTimes { device_ms: t.elapsed().as_secs_f64() * 1e3, ..StageTimes::default() },
        })
    }

    fn append_fluid(&mut self, _particles: &[NewParticle]) {
        unreachable!("the GPU backend refuses scenes with emitters before they run (support::check)")
    }

    fn remove_fluid(&mut self, which: Removal) -> usize {
        unreachable!("the GPU backend refuses scenes that remove fluid ({which:?}) before they run (support::check)")
    }

    fn move_solids(&mut self, _t0: f64, _t1: f64) {
        // Every solid is static here: support::check refuses keyframed ones.
    }

    fn detect_surface(&mut self, _bubbles: &mut [Bubble]) {
        let positions = self.positions();
        let bodies = self.model.surface.per_body.then_some(self.body.as_slice());
        self.detector.classify(&positions, bodies, &mut self.surface);
    }

    fn fluid_len(&self) -> usize {
        self.ids.len()
    }

    fn boundary_len(&self) -> usize {
        self.boundary.len()
    }

    fn read_fluid(&self, out: &mut FluidParticles) {
        let (ids, order) = self.id_order();
        let x: Vec<[f32; 4]> = self.read(&self.state.x, order.len());
        let solve: Vec<[f32; 4]> = self.read(&self.state.solve, order.len());
        out.position = order.iter().map(|&k| Vec3::new(x[k][0], x[k][1], x[k][2])).collect();
        out.velocity = self.read_vec3(&self.state.v, &order);
        out.id = order.iter().map(|&k| ids[k]).collect();
        out.phase.clone_from(&self.phase);
        out.density = order.iter().map(|&k| solve[k][0]).collect();
        out.pressure = order.iter().map(|&k| solve[k][1]).collect();
        out.body.clone_from(&self.body);
        out.surface.clone_from(&self.surface);
        out.film = vec![0.0; order.len()];
        out.film_phase.clone_from(&self.phase);
    }

    fn read_boundary(&self, out: &mut BoundaryParticles) {
        let b = &self.boundary;
        let mut order: Vec<usize> = (0..b.len()).collect();
        order.sort_unstable_by_key(|&k| b.id[k]);
        out.position = order.iter().map(|&k| b.position[k]).collect();
        out.volume = order.iter().map(|&k| b.volume[k]).collect();
        out.id = order.iter().map(|&k| b.id[k]).collect();
        out.phase = order.iter().map(|&k| b.phase[k]).collect();
        out.velocity = order.iter().map(|&k| b.velocity[k]).collect();
        out.solid = order.iter().map(|&k| b.solid[k]).collect();
        out.rest_position =
            if b.rest_position.is_empty() { Vec::new() } else { order.iter().map(|&k| b.rest_position[k]).collect() };
    }

    fn read_accelerations(&self, out: &mut Accelerations) {
        let n = self.ids.len();
        if !self.stepped {
            out.pressure = vec![Vec3::ZERO; n];
            out.interaction = vec![Vec3::ZERO; n];
            return;
        }
        let (_, order) = self.id_order();
        out.pressure = self.read_vec3(&self.state.pressure_accel, &order);
        out.interaction = self.read_vec3(&self.state.interaction_accel, &order);
    }

    fn write_fluid(&mut self, field: VectorField, values: &[Vec3]) {
        let (ids, _) = self.id_order();
        let (buffer, w): (&wgpu::Buffer, Vec<f32>) = match field {
            VectorField::Position => {
                let x: Vec<[f32; 4]> = self.read(&self.state.x, ids.len());
                (&self.state.x, x.iter().map(|p| p[3]).collect())
            }
            VectorField::Velocity => (&self.state.v, vec![0.0; ids.len()]),
        };
        // `values` is in ascending id order, as `self.ids` is.
        let data: Vec<[f32; 4]> = ids
            .iter()
            .zip(&w)
            .map(|(id, &w)| {
                let rank = self.ids.binary_search(id).expect("the device holds the run's ids");
                let v = values[rank];
                [v.x, v.y, v.z, w]
            })
            .collect();
        self.ctx.queue.write_buffer(buffer, 0, bytemuck::cast_slice(&data));
    }

    fn memory_bytes(&self) -> usize {
        self.state.memory_bytes()
    }
}
