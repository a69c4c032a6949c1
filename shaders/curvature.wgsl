// The curvature term of the akinci2013 baseline at x(t) (crates/sph-gpu/src/passes/curvature.rs),
// the CPU's `backend::cpu::forces::curvature`: `normals` computes n_i = (h/n0) Σ_j ∇W_ij,
// `curvature` adds −Σ_j γ_ab·(2m_j/(m_i + m_j))·(n_i − n_j) to the acceleration, j within h.

@group(0) @binding(8) var<storage, read> x: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read_write> normals: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read> normals_in: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read_write> accel: array<vec4<f32>>;

@compute @workgroup_size(256)
fn compute_normals(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = particle_index(group, local);
    if (i >= constants.n) {
        return;
    }
    let xi = x[i].xyz;
    let h2 = constants.h * constants.h;
    let c = grid_cell(xi);
    var sum = vec3<f32>(0.0);
    for (var k = 0u; k < search_rows(); k = k + 1u) {
        let row = fluid_row(c, k);
        for (var j = row.x; j < row.y; j = j + 1u) {
            let xij = xi - x[j].xyz;
            let d2 = dot(xij, xij);
            if (j != i && d2 < h2) {
                sum = sum + kernel_gradient(xij, sqrt(d2));
            }
        }
    }
    normals[i] = vec4<f32>(sum * constants.normal_scale, 0.0);
}

@compute @workgroup_size(256)
fn add_curvature(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = particle_index(group, local);
    if (i >= constants.n) {
        return;
    }
    let xi = x[i].xyz;
    let ni = normals_in[i].xyz;
    let a = phase_of(x[i]);
    let h2 = constants.h * constants.h;
    let c = grid_cell(xi);
    var sum = vec3<f32>(0.0);
    for (var k = 0u; k < search_rows(); k = k + 1u) {
        let row = fluid_row(c, k);
        for (var j = row.x; j < row.y; j = j + 1u) {
            let xij = xi - x[j].xyz;
            if (j != i && dot(xij, xij) < h2) {
                sum = sum - (ni - normals_in[j].xyz) * curvature_factor(a, phase_of(x[j]));
            }
        }
    }
    accel[i] = vec4<f32>(accel[i].xyz + sum, 0.0);
}
