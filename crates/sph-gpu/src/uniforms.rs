//! The uniforms of a step's passes, built from the backend-neutral [`Model`]: the constants
//! (`Constants` of `shaders/sph.wgsl`), the phase and pair tables (`Tables`), the interaction
//! shapes with their sampled tables (`Shapes` of `shaders/shape_table.wgsl`) and the wall
//! guard's colliders (`Colliders` of `shaders/guard.wgsl`). Each Rust struct has its shader
//! struct's layout.

use sph_core::geometry::collide::Collider;
use sph_core::interaction::{InteractionShape, PairShape, ShapeTable};
use sph_core::kernels::KernelPair;
use sph_core::model::{Model, PHASE_FLUID};

/// The pair tables' row stride and the most phases a GPU scene has.
pub const MAX_PHASES: usize = 16;
/// The most wall-guard colliders a GPU scene has.
pub const MAX_COLLIDERS: usize = 32;

/// `Constants` of `shaders/sph.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Constants {
    pub n: u32,
    pub groups_x: u32,
    pub kernel: u32,
    pub n_phases: u32,
    pub h: f32,
    pub inv_h: f32,
    pub w_norm: f32,
    pub grad_norm: f32,
    pub gravity: [f32; 3],
    pub dt: f32,
    pub n0: f32,
    pub inv_n0: f32,
    pub delta: f32,
    pub force_scale: f32,
    pub max_density_error: f32,
    pub min_iterations: u32,
    pub max_iterations: u32,
    pub xsph_scale: f32,
    pub normal_scale: f32,
    pub n_colliders: u32,
    pub _pad: [u32; 2],
}

impl Constants {
    /// The constants of `model` for `n` fluid particles dispatched over `groups_x` workgroups
    /// along x, with `colliders` wall-guard colliders (Δt and δ are set per step).
    pub fn new(model: &Model, n: u32, groups_x: u32, colliders: usize) -> Self {
        let res = &model.resolution;
        let (kernel, w_norm, grad_norm) = match res.kernels() {
            KernelPair::Poly6Spiky { density, gradient } => (0, density.norm(), gradient.grad_norm()),
            KernelPair::Cubic(k) => (1, k.norm(), k.grad_norm()),
        };
        let h = res.h;
        Self {
            n,
            groups_x,
            kernel,
            n_phases: model.phases.len() as u32,
            h,
            inv_h: 1.0 / h,
            w_norm,
            grad_norm,
            gravity: model.gravity.into(),
            dt: 0.0,
            n0: res.n0,
            inv_n0: 1.0 / res.n0,
            delta: 0.0,
            force_scale: (1.0 / res.gradient_normalisation) / (res.n0 * res.n0),
            max_density_error: model.solver.max_density_error,
            min_iterations: model.solver.min_iterations,
            max_iterations: model.solver.max_iterations,
            xsph_scale: model.xsph / res.n0,
            normal_scale: h / res.n0,
            n_colliders: colliders as u32,
            _pad: [0; 2],
        }
    }

    /// Sets the step's Δt and the δ = δΔt²/Δt² it gives.
    pub fn set_dt(&mut self, model: &Model, dt: f32) {
        self.dt = dt;
        self.delta = model.resolution.delta_dt2 / (dt * dt);
    }
}

/// `Tables` of `shaders/sph.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Tables {
    pub phases: [[f32; 4]; MAX_PHASES],
    pub pair_factor: [[f32; 4]; MAX_PHASES * MAX_PHASES / 4],
    pub curvature: [[f32; 4]; MAX_PHASES * MAX_PHASES / 4],
}

impl Tables {
    /// The phase data and pair factors of `model` (at most [`MAX_PHASES`] phases), each
    /// computed with the CPU forces' expressions.
    pub fn new(model: &Model) -> Self {
        let mut tables: Tables = bytemuck::Zeroable::zeroed();
        let n = model.phase_data.len();
        for (slot, p) in tables.phases.iter_mut().zip(&model.phase_data) {
            *slot = [p.mass, p.rest_density, p.viscosity, p.kind as f32];
        }
        let set = |table: &mut [[f32; 4]], a: usize, b: usize, value: f32| {
            let k = a * MAX_PHASES + b;
            table[k / 4][k % 4] = value;
        };
        let curvature_term = model.interaction.as_ref().is_some_and(|p| p.model.entry().curvature_term);
        let c0 = model
            .interaction
            .as_ref()
            .map(|p| sph_core::interaction::AkinciCohesion::new(p.radius()).cohesion_at_zero());
        for a in 0..n {
            for b in 0..n {
                let (pa, pb) = (&model.phase_data[a], &model.phase_data[b]);
                let c = model.coefficients.get(a, b);
                if pa.kind != PHASE_FLUID {
                    continue;
                }
                let fluid_pair = pb.kind == PHASE_FLUID;
                let factor = if fluid_pair { c * (pa.mass * pb.mass) } else { c * (pa.mass * pa.rest_density) };
                set(&mut tables.pair_factor, a, b, factor);
                if let (true, true, Some(c0)) = (curvature_term, fluid_pair, c0) {
                    set(&mut tables.curvature, a, b, -c / c0 * (2.0 * pb.mass / (pa.mass + pb.mass)));
                }
            }
        }
        tables
    }
}

/// Samples per table in `Shapes` (N + 1 and a trailing 0), padded to whole vec4s.
const TABLE_WORDS: usize = 513 * 4;

/// `Shapes` of `shaders/shape_table.wgsl` as 32-bit words (its arrays are longer than
/// bytemuck's array impls reach).
pub fn shapes(model: &Model) -> Vec<u32> {
    let mut words = Vec::with_capacity(2 * TABLE_WORDS + 20);
    let Some(p) = &model.interaction else {
        words.resize(2 * TABLE_WORDS + 20, 0);
        return words;
    };
    for table in [&p.table, &p.solid_table] {
        let samples = table.samples();
        words.extend(samples.iter().map(|s| s.to_bits()));
        words.resize(words.len() + TABLE_WORDS - samples.len(), 0);
    }
    for (shape, table) in [(&p.shape, &p.table), (&p.solid_shape, &p.solid_table)] {
        words.extend(shape_params(shape, table));
    }
    let (mut fluid_pairs, mut solid_pairs) = (false, false);
    let n = model.phase_data.len();
    for a in (0..n).filter(|&a| model.phase_data[a].kind == PHASE_FLUID) {
        for b in 0..n {
            if model.coefficients.get(a, b) != 0.0 {
                let fluid = model.phase_data[b].kind == PHASE_FLUID;
                fluid_pairs |= fluid;
                solid_pairs |= !fluid;
            }
        }
    }
    words.extend([fluid_pairs as u32, solid_pairs as u32, 0, 0]);
    words
}

/// `ShapeParams` of one shape and its table.
fn shape_params(shape: &InteractionShape, table: &ShapeTable) -> [u32; 8] {
    let big_r = shape.radius();
    let (kind, params) = match shape {
        InteractionShape::Cosine(s) => (0, [s.wavenumber(), big_r, 0.0, 0.0]),
        InteractionShape::Dpd(s) => {
            let ((a, b), (s1, s2)) = (s.weights(), s.supports_squared());
            (1, [a, b, s1, s2])
        }
        InteractionShape::Akinci(s) => {
            (2, [big_r, 32.0 / (std::f32::consts::PI * big_r.powi(9)), big_r.powi(6) / 64.0, s.cohesion_at_zero()])
        }
        InteractionShape::AkinciAdhesion(_) => (3, [big_r, 0.0, 0.0, 0.0]),
    };
    let head = [table.steps_per_r2().to_bits(), table.near_r2().to_bits(), (big_r * big_r).to_bits(), kind];
    let mut out = [0; 8];
    out[..4].copy_from_slice(&head);
    for (slot, v) in out[4..].iter_mut().zip(params) {
        *slot = v.to_bits();
    }
    out
}

/// One `Collider` of `shaders/guard.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ColliderData {
    pub kind: [u32; 4],
    pub a: [f32; 4],
    pub b: [f32; 4],
    pub t1: [f32; 4],
    pub t2: [f32; 4],
}

/// `Colliders` of `shaders/guard.wgsl` (at most [`MAX_COLLIDERS`]).
pub fn colliders(colliders: &[Collider]) -> [ColliderData; MAX_COLLIDERS] {
    let mut out = [ColliderData::default(); MAX_COLLIDERS];
    let v4 = |v: sph_core::glam::Vec3, w: f32| [v.x, v.y, v.z, w];
    for (slot, c) in out.iter_mut().zip(colliders) {
        *slot = match *c {
            Collider::Plane { point, normal, t1, t2, half } => ColliderData {
                kind: [0; 4],
                a: v4(point, 0.0),
                b: v4(normal, 0.0),
                t1: v4(t1, half[0]),
                t2: v4(t2, half[1]),
            },
            Collider::BoxContainer { min, max } => {
                ColliderData { kind: [1, 0, 0, 0], a: v4(min, 0.0), b: v4(max, 0.0), ..Default::default() }
            }
            Collider::BoxObstacle { min, max } => {
                ColliderData { kind: [2, 0, 0, 0], a: v4(min, 0.0), b: v4(max, 0.0), ..Default::default() }
            }
            Collider::SphereContainer { centre, radius } => {
                ColliderData { kind: [3, 0, 0, 0], a: v4(centre, radius), ..Default::default() }
            }
            Collider::SphereObstacle { centre, radius } => {
                ColliderData { kind: [4, 0, 0, 0], a: v4(centre, radius), ..Default::default() }
            }
        };
    }
    out
}
