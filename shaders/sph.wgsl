// Shared by the particle passes of a step (crates/sph-gpu/src/passes/), after the grid header
// (grid.wgsl): the step's constants, the phase table and the pair tables, the cell ranges of
// the fluid and of the boundary, the kernels (the same expressions as the CPU's `kernels`
// module), the walk over the cells within the search radius, and the step's control record.
// Bindings 0–7 belong to the headers; a pass's own buffers start at 8.

struct Constants {
    // Fluid particles.
    n: u32,
    // Workgroups along x of a particle dispatch (2D beyond 65,535 groups).
    groups_x: u32,
    // 0: Poly6 density kernel with the Spiky gradient; 1: the cubic spline for both.
    kernel: u32,
    n_phases: u32,
    h: f32,
    inv_h: f32,
    // W = w_norm·(h² − r²)³ (Poly6) or w_norm·f(q) (cubic).
    w_norm: f32,
    // ∇W = grad_norm·(h − r)²·r̂ (Spiky) or grad_norm·g(q)/h·r̂ (cubic).
    grad_norm: f32,
    gravity: vec3<f32>,
    dt: f32,
    // Rest number density n0 and 1/n0.
    n0: f32,
    inv_n0: f32,
    // PCISPH's δ for this Δt.
    delta: f32,
    // 1/(C·n0²): the pressure force's scale with the lattice normalisation C.
    force_scale: f32,
    max_density_error: f32,
    min_iterations: u32,
    max_iterations: u32,
    // XSPH's ε/n0 (0: off).
    xsph_scale: f32,
    // h/n0, the scale of the curvature term's normals.
    normal_scale: f32,
    n_colliders: u32,
    _pad0: u32,
    _pad1: u32,
}

// Row stride of the pair tables.
const MAX_PHASES: u32 = 16u;

struct Tables {
    // Per phase: mass, rest density, viscosity, kind (0 fluid, 1 solid).
    phases: array<vec4<f32>, 16>,
    // The pair force's factor of phases (a, b), a fluid: c_ab·m_a·m_b with a fluid b,
    // c_ab·m_a·ρ0_a with a solid b; packed four to a vec4, row stride MAX_PHASES.
    pair_factor: array<vec4<f32>, 64>,
    // The curvature term's γ_ab·2m_b/(m_a + m_b) (akinci2013), packed alike.
    curvature: array<vec4<f32>, 64>,
}

// The step's progress, written by the solver's passes and read back once per submission.
struct Control {
    // PCISPH iterations done.
    iterations: u32,
    // Set by the iteration that met the tolerance (or reached the most iterations).
    finished: u32,
    // Set after that iteration's force and prediction: later iterations do nothing.
    stopped: u32,
    // Set once the step is integrated.
    integrated: u32,
    max_error: f32,
    mean_error: f32,
    max_speed2: f32,
    wall_corrections: u32,
    wall_force: vec4<f32>,
}

@group(0) @binding(1) var<uniform> constants: Constants;
@group(0) @binding(2) var<storage, read> fluid_start: array<u32>;
@group(0) @binding(3) var<storage, read> boundary_start: array<u32>;
@group(0) @binding(4) var<uniform> tables: Tables;

const SIZE: u32 = 256u;

// The particle of this invocation (≥ n: none).
fn particle_index(group: vec3<u32>, local: u32) -> u32 {
    return (group.x + group.y * constants.groups_x) * SIZE + local;
}

// mass, rest density, viscosity, kind of phase p.
fn phase_data(p: u32) -> vec4<f32> {
    return tables.phases[p];
}

// The phase a particle's position carries in w.
fn phase_of(x: vec4<f32>) -> u32 {
    return u32(x.w);
}

fn pair_factor(a: u32, b: u32) -> f32 {
    let k = a * MAX_PHASES + b;
    return tables.pair_factor[k / 4u][k % 4u];
}

fn curvature_factor(a: u32, b: u32) -> f32 {
    let k = a * MAX_PHASES + b;
    return tables.curvature[k / 4u][k % 4u];
}

// W(r) of the density kernel, r ≥ 0.
fn kernel_w(r: f32) -> f32 {
    if (constants.kernel == 0u) {
        let h2 = constants.h * constants.h;
        let r2 = r * r;
        if (r2 >= h2) {
            return 0.0;
        }
        let d = h2 - r2;
        return constants.w_norm * d * d * d;
    }
    let q = r * constants.inv_h;
    if (q >= 1.0) {
        return 0.0;
    }
    if (q <= 0.5) {
        return constants.w_norm * (6.0 * q * q * q - 6.0 * q * q + 1.0);
    }
    let d = 1.0 - q;
    return constants.w_norm * 2.0 * d * d * d;
}

// ∇_i W(x_i − x_j) of the gradient kernel for rij = x_i − x_j, r = |rij| (0 at r = 0).
fn kernel_gradient(rij: vec3<f32>, r: f32) -> vec3<f32> {
    let h = constants.h;
    if (constants.kernel == 0u) {
        if (r >= h || r <= 1e-12 * h) {
            return vec3<f32>(0.0);
        }
        let d = h - r;
        return rij * (constants.grad_norm * d * d / r);
    }
    let q = r * constants.inv_h;
    if (q >= 1.0 || r <= 1e-12 * h) {
        return vec3<f32>(0.0);
    }
    let unit = rij / r;
    var factor: f32;
    if (q <= 0.5) {
        factor = constants.grad_norm * q * (3.0 * q - 2.0);
    } else {
        let d = 1.0 - q;
        factor = -constants.grad_norm * d * d;
    }
    return unit * (factor * constants.inv_h);
}

// Rows of x-adjacent cells around a cell: (2·reach + 1)².
fn search_rows() -> u32 {
    let w = 2u * grid.reach + 1u;
    return w * w;
}

// The linear cells [first, last) of row k around cell c, clipped to the grid (empty outside).
fn row_cells(c: vec3<i32>, k: u32) -> vec2<u32> {
    let reach = i32(grid.reach);
    let w = 2 * reach + 1;
    let y = c.y - reach + i32(k) % w;
    let z = c.z - reach + i32(k) / w;
    let dims = vec3<i32>(grid.dims);
    if (y < 0 || y >= dims.y || z < 0 || z >= dims.z) {
        return vec2<u32>(0u, 0u);
    }
    let row = u32(dims.x * (y + dims.y * z));
    return vec2<u32>(row + u32(max(c.x - reach, 0)), row + u32(min(c.x + reach, dims.x - 1)) + 1u);
}

// The sorted fluid particles in row k around cell c.
fn fluid_row(c: vec3<i32>, k: u32) -> vec2<u32> {
    let cells = row_cells(c, k);
    if (cells.x == cells.y) {
        return vec2<u32>(0u, 0u);
    }
    return vec2<u32>(fluid_start[cells.x], fluid_start[cells.y]);
}

// The sorted boundary particles in row k around cell c.
fn boundary_row(c: vec3<i32>, k: u32) -> vec2<u32> {
    let cells = row_cells(c, k);
    if (cells.x == cells.y) {
        return vec2<u32>(0u, 0u);
    }
    return vec2<u32>(boundary_start[cells.x], boundary_start[cells.y]);
}

// Whether any component is ±∞ or NaN (by the bits: no fast-math folding can drop the test).
fn non_finite(v: vec3<f32>) -> bool {
    let exponent = bitcast<vec3<u32>>(v) & vec3<u32>(0x7f800000u);
    return any(exponent == vec3<u32>(0x7f800000u));
}

// 1/r for a pair at distance² d2, 0 for a pair at one point (the CPU's `inverse_distance`).
fn inverse_distance(d2: f32) -> f32 {
    let r = sqrt(d2);
    if (r > 0.0) {
        return 1.0 / r;
    }
    return 0.0;
}

// The wall guard's correction: x moved `depth` along the unit n, and v's part against n dropped.
fn push(x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>, n: vec3<f32>, depth: f32) {
    *x = *x + n * depth;
    let vn = dot(*v, n);
    if (vn < 0.0) {
        *v = *v - n * vn;
    }
}
