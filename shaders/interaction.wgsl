// The paper's pairwise interaction force at the predicted positions of one PCISPH iteration
// (crates/sph-gpu/src/passes/interaction.rs), the CPU's `backend::cpu::forces::pairwise`
// (Eqs. 3–5 with the phase-pair table): for the neighbours of x(t) within R,
//   m_i a_i = Σ_j factor_ab S(|x*_j − x*_i|) (x_j − x_i)/|x_j − x_i|
//           + Σ_b factor_aσ V_b S_σ(|x_b − x*_i|) (x_b − x_i)/|x_b − x_i|.
// WGSL has no float atomics, so each particle gathers its own side of every pair with the
// expression its partner uses negated (the same r*², 1/r and the negated difference, and a
// symmetric table): f_i←j = −f_j←i, as on the CPU. The shape tables come after this header.

@group(0) @binding(5) var<storage, read> control: Control;
@group(0) @binding(8) var<storage, read> x: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read> predicted: array<vec4<f32>>;
@group(0) @binding(12) var<storage, read_write> accel: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = particle_index(group, local);
    if (i >= constants.n || control.stopped != 0u) {
        return;
    }
    let xi = x[i].xyz;
    let pi = predicted[i].xyz;
    let a = phase_of(x[i]);
    let c = grid_cell(xi);
    let fluid_r2 = shapes.params[0].radius2;
    var force = vec3<f32>(0.0);
    for (var k = 0u; k < search_rows(); k = k + 1u) {
        if (shapes.fluid_pairs != 0u) {
            let row = fluid_row(c, k);
            for (var j = row.x; j < row.y; j = j + 1u) {
                let d = x[j].xyz - xi;
                let d2 = dot(d, d);
                if (j == i || d2 >= fluid_r2) {
                    continue;
                }
                let dp = predicted[j].xyz - pi;
                let w = pair_factor(a, phase_of(x[j])) * inverse_distance(d2);
                force = force + d * (w * shape_value(0u, dot(dp, dp)));
            }
        }
    }
    // After the fluid, as the CPU sums them.
    if (shapes.solid_pairs != 0u) {
        force = force + solid_adhesion(c, a, xi, pi);
    }
    accel[i] = vec4<f32>(force / phase_data(a).x, 0.0);
}
