// XSPH velocity smoothing after integration (crates/sph-gpu/src/passes/xsph.rs), the CPU's
// `backend::cpu::forces::xsph`: v_i ← v_i + (ε/n0) Σ_j W(|x_i − x_j|) (v_j − v_i) over the
// neighbours of x(t) within h, W at the integrated positions; into `smoothed`, which the wall
// guard reads.

@group(0) @binding(5) var<storage, read> control: Control;
@group(0) @binding(8) var<storage, read> x: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read> moved: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read> v: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read_write> smoothed: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = particle_index(group, local);
    if (i >= constants.n || control.stopped == 0u || control.integrated != 0u) {
        return;
    }
    let xi = x[i].xyz;
    let yi = moved[i].xyz;
    let vi = v[i].xyz;
    let h2 = constants.h * constants.h;
    let c = grid_cell(xi);
    var dv = vec3<f32>(0.0);
    for (var k = 0u; k < search_rows(); k = k + 1u) {
        let row = fluid_row(c, k);
        for (var j = row.x; j < row.y; j = j + 1u) {
            let now = xi - x[j].xyz;
            if (j == i || dot(now, now) >= h2) {
                continue;
            }
            dv = dv + (v[j].xyz - vi) * kernel_w(length(yi - moved[j].xyz));
        }
    }
    smoothed[i] = vec4<f32>(vi + dv * constants.xsph_scale, 0.0);
}
