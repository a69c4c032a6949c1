// One PCISPH iteration's density and pressure update (crates/sph-gpu/src/passes/density.rs),
// the CPU's `backend::cpu::solver::pcisph` in its number-density form:
//   ρ*_i = m_i (W(0) + Σ_j W(|x*_i − x*_j|) + the solids' share: Σ_b n0 V_b W(|x*_i − x_b|)
//   over boundary particles, n0·number(d*) per smooth wall),
//   p_i += δ·max(ρ*_i − ρ0_i, 0),   error_i = max(ρ*_i − ρ0_i, 0)/ρ0_i,
// over the neighbours of x(t) within h (the CPU's h-lists), each at its predicted distance.

@group(0) @binding(5) var<storage, read> control: Control;
@group(0) @binding(8) var<storage, read> x: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read> predicted: array<vec4<f32>>;
// x: ρ, y: p, z: the relative compression, w: unused.
@group(0) @binding(11) var<storage, read_write> solve: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = particle_index(group, local);
    if (i >= constants.n || control.stopped != 0u) {
        return;
    }
    let xi = x[i].xyz;
    let pi = predicted[i].xyz;
    let h2 = constants.h * constants.h;
    let c = grid_cell(xi);
    var number = kernel_w(0.0);
    for (var k = 0u; k < search_rows(); k = k + 1u) {
        let row = fluid_row(c, k);
        for (var j = row.x; j < row.y; j = j + 1u) {
            let now = xi - x[j].xyz;
            if (j == i || dot(now, now) >= h2) {
                continue;
            }
            let d = pi - predicted[j].xyz;
            let d2 = dot(d, d);
            if (d2 < h2) {
                number = number + kernel_w(sqrt(d2));
            }
        }
    }
    // After every fluid neighbour, as the CPU sums its lists (both in ascending index order).
    number = number + solid_number(c, xi, pi);
    let phase = phase_data(phase_of(x[i]));
    let rho = phase.x * number;
    let compression = max(rho - phase.y, 0.0);
    solve[i] = vec4<f32>(rho, solve[i].y + constants.delta * compression, compression / phase.y, 0.0);
}
