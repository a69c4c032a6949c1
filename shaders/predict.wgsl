// PCISPH's prediction (crates/sph-gpu/src/passes/predict.rs), the CPU's:
//   x*_i = x_i + Δt (v_i + Δt (a^np_i + a^p_i + a^int_i)),
// w carrying the phase on. At the loop's start a^p = a^int = 0.

@group(0) @binding(5) var<storage, read> control: Control;
@group(0) @binding(8) var<storage, read> x: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read> v: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read> nonpressure: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> pressure_accel: array<vec4<f32>>;
@group(0) @binding(12) var<storage, read> interaction_accel: array<vec4<f32>>;
@group(0) @binding(13) var<storage, read_write> predicted: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = particle_index(group, local);
    if (i >= constants.n || control.stopped != 0u) {
        return;
    }
    let dt = constants.dt;
    let a = nonpressure[i].xyz + pressure_accel[i].xyz + interaction_accel[i].xyz;
    predicted[i] = vec4<f32>(x[i].xyz + dt * (v[i].xyz + dt * a), x[i].w);
}
