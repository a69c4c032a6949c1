// The step's end (crates/sph-gpu/src/passes/integrate.rs): `integrate` is the CPU's
// symplectic Euler, v ← v + Δt (a^np + a^p + a^int), x ← x + Δt v, written to `moved` (the
// predicted positions are no longer needed) so that x(t) stays for XSPH's neighbours and the
// wall guard writes the final positions; `complete` records the step's largest speed and wall
// force and marks the step integrated. Both run only once the loop has stopped and only once:
// a submission may end before the loop does, and the next one carries these passes again.

@group(0) @binding(5) var<storage, read_write> control: Control;
@group(0) @binding(8) var<storage, read> x: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read_write> v: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read> nonpressure: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> pressure_accel: array<vec4<f32>>;
@group(0) @binding(12) var<storage, read> interaction_accel: array<vec4<f32>>;
@group(0) @binding(13) var<storage, read_write> moved: array<vec4<f32>>;
// (max, sum) of |v|² and the wall force's sum, from the reductions after the guard.
@group(0) @binding(14) var<storage, read> speed2: array<vec2<f32>>;
@group(0) @binding(15) var<storage, read> wall_sum: array<vec4<f32>>;

@compute @workgroup_size(256)
fn integrate(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = particle_index(group, local);
    if (i >= constants.n || control.stopped == 0u || control.integrated != 0u) {
        return;
    }
    let dt = constants.dt;
    let a = nonpressure[i].xyz + pressure_accel[i].xyz + interaction_accel[i].xyz;
    let vi = v[i].xyz + dt * a;
    v[i] = vec4<f32>(vi, 0.0);
    moved[i] = vec4<f32>(x[i].xyz + dt * vi, x[i].w);
}

@compute @workgroup_size(1)
fn complete() {
    if (control.stopped != 0u && control.integrated == 0u) {
        control.max_speed2 = speed2[0].x;
        control.wall_force = wall_sum[0];
        control.integrated = 1u;
    }
}
