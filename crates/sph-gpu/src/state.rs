//! The buffers of a GPU run: the fluid's fields (sorted by cell in every step), the boundary
//! (sorted once), the uniforms and the step's control record. Positions and velocities are
//! `vec4<f32>` (16 bytes, WGSL's stride for a `vec3`), a position's w carrying its phase.

use crate::buffers::{storage, storage_from, uniform};
use crate::context::GpuContext;
use crate::passes::grid::grid_buffer;
use crate::uniforms::{self, Constants, Tables};
use sph_core::geometry::collide::Collider;
use sph_core::model::Model;
use sph_core::neighbours::grid::{CellSort, UniformGrid};
use sph_core::particles::{BoundaryParticles, FluidParticles};
use sph_core::wall::SmoothWalls;

/// `Control` of `shaders/sph.wgsl`: the step's progress and figures, read back once per
/// submission.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Control {
    pub iterations: u32,
    pub finished: u32,
    pub stopped: u32,
    pub integrated: u32,
    pub max_error: f32,
    pub mean_error: f32,
    pub max_speed2: f32,
    pub wall_corrections: u32,
    pub wall_force: [f32; 4],
}

/// Every buffer the passes of a step bind.
pub struct DeviceState {
    /// Fluid particles.
    pub n: u32,
    /// Workgroups of a particle dispatch.
    pub groups: (u32, u32),
    /// xyz: position x(t), w: phase.
    pub x: wgpu::Buffer,
    /// xyz: velocity.
    pub v: wgpu::Buffer,
    /// Stable ids.
    pub id: wgpu::Buffer,
    /// x* during the loop, the integrated positions after it; the reorder's scratch before it.
    pub predicted: wgpu::Buffer,
    pub nonpressure: wgpu::Buffer,
    pub pressure_accel: wgpu::Buffer,
    pub interaction_accel: wgpu::Buffer,
    /// ρ, p, compression per particle.
    pub solve: wgpu::Buffer,
    pub wall_force: wgpu::Buffer,
    /// |v|² after the step; the ids' reorder scratch before it.
    pub speed2: wgpu::Buffer,
    /// The curvature term's normals (akinci2013 only).
    pub normals: Option<wgpu::Buffer>,
    /// XSPH's smoothed velocities (XSPH on only).
    pub smoothed: Option<wgpu::Buffer>,
    /// The fluid's cell ranges (the cell sort's, shared).
    pub fluid_start: wgpu::Buffer,
    /// Boundary particles sorted by cell: xyz position, w the Akinci volume.
    pub boundary: wgpu::Buffer,
    pub boundary_phase: wgpu::Buffer,
    pub boundary_start: wgpu::Buffer,
    pub grid: wgpu::Buffer,
    pub constants: wgpu::Buffer,
    pub tables: wgpu::Buffer,
    pub shapes: wgpu::Buffer,
    pub colliders: wgpu::Buffer,
    /// The smooth walls (`Walls` of `shaders/walls.wgsl`; one placeholder vec4 without them).
    pub walls: wgpu::Buffer,
    /// Whether the solids are smooth walls (else boundary particles).
    pub smooth_walls: bool,
    pub control: wgpu::Buffer,
}

impl DeviceState {
    /// The buffers of `model` holding `fluid`, `boundary` already sorted by `boundary_cells`
    /// over `grid`, and the smooth `walls`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        ctx: &GpuContext,
        model: &Model,
        constants: &Constants,
        fluid: &FluidParticles,
        boundary: &BoundaryParticles,
        boundary_cells: &CellSort,
        grid: &UniformGrid,
        colliders: &[Collider],
        walls: &SmoothWalls,
    ) -> Self {
        let n = fluid.len();
        let vec4 = |label: &str| storage::<[f32; 4]>(ctx, label, n);
        let x: Vec<[f32; 4]> =
            fluid.position.iter().zip(&fluid.phase).map(|(p, &phase)| [p.x, p.y, p.z, phase as f32]).collect();
        let v: Vec<[f32; 4]> = fluid.velocity.iter().map(|v| [v.x, v.y, v.z, 0.0]).collect();
        let solve: Vec<[f32; 4]> = fluid.density.iter().zip(&fluid.pressure).map(|(&r, &p)| [r, p, 0.0, 0.0]).collect();
        let boundary_xv: Vec<[f32; 4]> =
            boundary.position.iter().zip(&boundary.volume).map(|(p, &vol)| [p.x, p.y, p.z, vol]).collect();
        let wall_phase: Vec<u32> = boundary.phase.iter().map(|&p| p as u32).collect();
        let curvature = model.interaction.as_ref().is_some_and(|p| p.model.entry().curvature_term);
        Self {
            n: n as u32,
            groups: crate::context::workgroups(n as u32, crate::passes::WORKGROUP_SIZE),
            x: storage_from(ctx, "x", &x),
            v: storage_from(ctx, "v", &v),
            id: storage_from(ctx, "id", &fluid.id),
            predicted: vec4("predicted"),
            nonpressure: vec4("nonpressure"),
            pressure_accel: vec4("pressure_accel"),
            interaction_accel: vec4("interaction_accel"),
            solve: storage_from(ctx, "solve", &solve),
            wall_force: vec4("wall_force"),
            speed2: storage::<f32>(ctx, "speed2", n),
            normals: curvature.then(|| vec4("normals")),
            smoothed: (model.xsph > 0.0).then(|| vec4("smoothed")),
            fluid_start: storage::<u32>(ctx, "fluid_start", grid.cell_count() + 1),
            boundary: storage_from(ctx, "boundary", &boundary_xv),
            boundary_phase: storage_from(ctx, "boundary_phase", &wall_phase),
            boundary_start: storage_from(ctx, "boundary_start", &boundary_cells.cell_start),
            grid: grid_buffer(ctx, grid),
            constants: uniform(ctx, "constants", constants),
            tables: uniform(ctx, "tables", &Tables::new(model)),
            shapes: uniform_words(ctx, "shapes", &uniforms::shapes(model)),
            colliders: uniform(ctx, "colliders", &uniforms::colliders(colliders)),
            walls: uniform_words(ctx, "walls", &crate::walls::uniform_words(walls, model.wall_guard)),
            smooth_walls: !walls.walls().is_empty(),
            control: storage::<Control>(ctx, "control", 1),
        }
    }

    /// The buffers of the shared headers' bindings: the grid, the constants, the cell ranges,
    /// the tables, the control record and the shapes (0–6), the smooth walls (17) and the
    /// boundary particles (20, 21).
    pub fn header(&self) -> [(u32, &wgpu::Buffer); 10] {
        [
            (0, &self.grid),
            (1, &self.constants),
            (2, &self.fluid_start),
            (3, &self.boundary_start),
            (4, &self.tables),
            (5, &self.control),
            (6, &self.shapes),
            (17, &self.walls),
            (20, &self.boundary),
            (21, &self.boundary_phase),
        ]
    }

    /// What the prediction and the integration read and write (bindings 8–13): x, v, the
    /// three accelerations, and the predicted (or integrated) positions.
    pub fn motion(&self) -> [(u32, &wgpu::Buffer); 6] {
        [
            (8, &self.x),
            (9, &self.v),
            (10, &self.nonpressure),
            (11, &self.pressure_accel),
            (12, &self.interaction_accel),
            (13, &self.predicted),
        ]
    }

    /// Bytes of every buffer the backend holds on the device.
    pub fn memory_bytes(&self) -> usize {
        let buffers = [
            &self.x,
            &self.v,
            &self.id,
            &self.predicted,
            &self.nonpressure,
            &self.pressure_accel,
            &self.interaction_accel,
            &self.solve,
            &self.wall_force,
            &self.speed2,
            &self.fluid_start,
            &self.boundary,
            &self.boundary_phase,
            &self.boundary_start,
            &self.grid,
            &self.constants,
            &self.tables,
            &self.shapes,
            &self.colliders,
            &self.walls,
            &self.control,
        ];
        let optional = [&self.normals, &self.smoothed].into_iter().flatten();
        buffers.into_iter().chain(optional).map(|b| b.size() as usize).sum()
    }
}

/// A uniform buffer of 32-bit `words`.
fn uniform_words(ctx: &GpuContext, label: &str, words: &[u32]) -> wgpu::Buffer {
    use wgpu::util::DeviceExt;
    ctx.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytemuck::cast_slice(words),
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
    })
}
