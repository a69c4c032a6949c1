// The non-pressure acceleration at x(t) (crates/sph-gpu/src/passes/viscosity.rs): gravity plus
// the standard SPH viscosity and the wall friction of the CPU's
// `backend::cpu::forces::viscosity`, with the same expression per pair:
//   a_i = g + 10 Σ_j ν̄_ij (2m_j/(m_i + m_j)) (1/n0) (v_ij·x_ij)/(|x_ij|² + 0.01h²) ∇W_ij
//           + 10 Σ_b ν_σ V_b (v_i·x_ib)/(|x_ib|² + 0.01h²) ∇W_ib.
// Solids are static on this backend, so v_b = 0.

@group(0) @binding(8) var<storage, read> x: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read> v: array<vec4<f32>>;
@group(0) @binding(12) var<storage, read_write> accel: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = particle_index(group, local);
    if (i >= constants.n) {
        return;
    }
    let xi = x[i].xyz;
    let vi = v[i].xyz;
    let pi = phase_data(phase_of(x[i]));
    let h2 = constants.h * constants.h;
    let eps = 0.01 * h2;
    let c = grid_cell(xi);
    var sum = vec3<f32>(0.0);
    for (var k = 0u; k < search_rows(); k = k + 1u) {
        let row = fluid_row(c, k);
        for (var j = row.x; j < row.y; j = j + 1u) {
            let xij = xi - x[j].xyz;
            let d2 = dot(xij, xij);
            if (j == i || d2 >= h2) {
                continue;
            }
            let pj = phase_data(phase_of(x[j]));
            let nu = 0.5 * (pi.z + pj.z);
            if (nu == 0.0) {
                continue;
            }
            let gradient = kernel_gradient(xij, sqrt(d2));
            let vij = vi - v[j].xyz;
            let w = 2.0 * pj.x / (pi.x + pj.x);
            sum = sum + gradient * (nu * w * constants.inv_n0 * dot(vij, xij) / (d2 + eps));
        }
    }
    // After every fluid neighbour, as the CPU sums them.
    sum = sum + solid_friction(c, xi, vi);
    accel[i] = vec4<f32>(constants.gravity + 10.0 * sum, 0.0);
}
