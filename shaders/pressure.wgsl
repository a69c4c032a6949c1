// PCISPH's pressure acceleration of one iteration (crates/sph-gpu/src/passes/pressure.rs), the
// CPU's `backend::cpu::solver::pcisph`: with the kernel gradients at x(t),
//   m_i a^p_i = −(1/(C n0²)) (Σ_j (p_i + p_j) ∇W_ij + Σ_b n0 V_b (p_i + p_b) ∇W_ib),
// a boundary particle carrying p_b = max(p̄_i + ρ0_i g·(x_b − x_i), 0), p̄_i the Shepard
// average of the pressure around i (i included). Also writes the wall's force on i.

@group(0) @binding(5) var<storage, read> control: Control;
@group(0) @binding(8) var<storage, read> x: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read> solve: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read_write> accel: array<vec4<f32>>;
@group(0) @binding(12) var<storage, read_write> wall_force: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = particle_index(group, local);
    if (i >= constants.n || control.stopped != 0u) {
        return;
    }
    let xi = x[i].xyz;
    let p_i = solve[i].y;
    let phase = phase_data(phase_of(x[i]));
    let h2 = constants.h * constants.h;
    let c = grid_cell(xi);
    let w0 = kernel_w(0.0);
    var force = vec3<f32>(0.0);
    var weighted_p = p_i * w0;
    var weight = w0;
    for (var k = 0u; k < search_rows(); k = k + 1u) {
        let row = fluid_row(c, k);
        for (var j = row.x; j < row.y; j = j + 1u) {
            let xij = xi - x[j].xyz;
            let d2 = dot(xij, xij);
            if (j == i || d2 >= h2) {
                continue;
            }
            let r = sqrt(d2);
            let p_j = solve[j].y;
            force = force - kernel_gradient(xij, r) * (p_i + p_j);
            let w = kernel_w(r);
            weighted_p = weighted_p + p_j * w;
            weight = weight + w;
        }
    }
    let mean_p = weighted_p / weight;
    let rho0_g = phase.y * constants.gravity;
    let wall = solid_pressure(c, xi, p_i, mean_p, rho0_g);
    wall_force[i] = vec4<f32>(wall * constants.force_scale, 0.0);
    accel[i] = vec4<f32>((force + wall) * (constants.force_scale / phase.x), 0.0);
}
