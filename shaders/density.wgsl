// The predicted density of PCISPH in its number-density form
// (crates/sph-gpu/src/passes/density.rs), the CPU's function in
// crates/sph-core/src/backend/cpu/solver/pcisph.rs:
//   ρ_i = m_i (W(0) + Σ_{j≠i} W(|x_i − x_j|) + Σ_b n0 V_b W(|x_i − x_b|)),
// gathered over the grid cells within h of each particle (the grid header, grid.wgsl, comes
// first), fluid and boundary sorted by cell.

struct Params {
    // Fluid particles.
    n: u32,
    groups_x: u32,
    // 0: Poly6, W = norm (h² − r²)³; 1: cubic spline, W = norm f(r/h).
    kernel: u32,
    h: f32,
    norm: f32,
    n0: f32,
}

const SIZE: u32 = 256u;

@group(0) @binding(6) var<uniform> params: Params;
// xyz: position (sorted by cell); w: the particle's mass.
@group(0) @binding(1) var<storage, read> fluid: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> fluid_start: array<u32>;
// xyz: position (sorted by cell); w: the Akinci volume V_b.
@group(0) @binding(3) var<storage, read> boundary: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> boundary_start: array<u32>;
@group(0) @binding(5) var<storage, read_write> density: array<f32>;

// W(r), with r = √d² as on the CPU (whose kernels take the distance, not its square).
fn kernel_value(r: f32) -> f32 {
    let h = params.h;
    if (r >= h) {
        return 0.0;
    }
    if (params.kernel == 0u) {
        let r2 = r * r;
        let d = h * h - r2;
        return params.norm * d * d * d;
    }
    let q = r * (1.0 / h);
    if (q <= 0.5) {
        return params.norm * (6.0 * q * q * q - 6.0 * q * q + 1.0);
    }
    let d = 1.0 - q;
    return params.norm * 2.0 * d * d * d;
}

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = (group.x + group.y * params.groups_x) * SIZE + local;
    if (i >= params.n) {
        return;
    }
    let xi = fluid[i].xyz;
    let h2 = params.h * params.h;
    let c = grid_cell(xi);
    let reach = i32(grid.reach);
    let dims = vec3<i32>(grid.dims);
    var number = kernel_value(0.0);
    var walls = 0.0;
    for (var z = max(c.z - reach, 0); z <= min(c.z + reach, dims.z - 1); z = z + 1) {
        for (var y = max(c.y - reach, 0); y <= min(c.y + reach, dims.y - 1); y = y + 1) {
            // A row of x-adjacent cells is one contiguous range of sorted particles.
            let row = u32(dims.x * (y + dims.y * z));
            let first = row + u32(max(c.x - reach, 0));
            let last = row + u32(min(c.x + reach, dims.x - 1)) + 1u;
            for (var j = fluid_start[first]; j < fluid_start[last]; j = j + 1u) {
                let d2 = dot(xi - fluid[j].xyz, xi - fluid[j].xyz);
                if (j != i && d2 < h2) {
                    number = number + kernel_value(sqrt(d2));
                }
            }
            for (var b = boundary_start[first]; b < boundary_start[last]; b = b + 1u) {
                let d = xi - boundary[b].xyz;
                let d2 = dot(d, d);
                if (d2 < h2) {
                    walls = walls + params.n0 * boundary[b].w * kernel_value(sqrt(d2));
                }
            }
        }
    }
    density[i] = fluid[i].w * (number + walls);
}
