// The PCISPH loop's convergence test on the GPU (crates/sph-gpu/src/passes/convergence.rs):
// `blocks` reduces each block of 256 compressions to (max, sum); `finish` (one workgroup)
// counts the iteration, records the maximum and the mean, and marks the loop finished once the
// CPU's stopping rule holds (at least min_iterations and max ≤ tolerance, or max_iterations);
// `close`, after that iteration's force and prediction, stops the loop. Every pass of an
// iteration does nothing once it is stopped, so a submission may hold more iterations than the
// loop needs and still compute what the CPU computes.

@group(0) @binding(5) var<storage, read_write> control: Control;
@group(0) @binding(8) var<storage, read> solve: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read_write> partial: array<vec2<f32>>;

var<workgroup> tile: array<vec2<f32>, 256>;

fn reduce_tile(local: u32) {
    for (var stride = SIZE / 2u; stride > 0u; stride = stride / 2u) {
        if (local < stride) {
            let a = tile[local];
            let b = tile[local + stride];
            tile[local] = vec2<f32>(max(a.x, b.x), a.y + b.y);
        }
        workgroupBarrier();
    }
}

@compute @workgroup_size(256)
fn blocks(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = particle_index(group, local);
    var v = vec2<f32>(0.0, 0.0);
    if (i < constants.n) {
        v = vec2<f32>(solve[i].z, solve[i].z);
    }
    tile[local] = v;
    workgroupBarrier();
    reduce_tile(local);
    if (local == 0u) {
        partial[group.x + group.y * constants.groups_x] = tile[0];
    }
}

@compute @workgroup_size(256)
fn finish(@builtin(local_invocation_index) local: u32) {
    let block_count = (constants.n + SIZE - 1u) / SIZE;
    var v = vec2<f32>(0.0, 0.0);
    for (var k = local; k < block_count; k = k + SIZE) {
        let p = partial[k];
        v = vec2<f32>(max(v.x, p.x), v.y + p.y);
    }
    tile[local] = v;
    workgroupBarrier();
    reduce_tile(local);
    if (local == 0u && control.stopped == 0u && control.finished == 0u) {
        let iterations = control.iterations + 1u;
        let max_error = tile[0].x;
        control.iterations = iterations;
        control.max_error = max_error;
        control.mean_error = tile[0].y / f32(max(constants.n, 1u));
        let converged = iterations >= constants.min_iterations && max_error <= constants.max_density_error;
        if (converged || iterations >= constants.max_iterations) {
            control.finished = 1u;
        }
    }
}

@compute @workgroup_size(1)
fn close() {
    control.stopped = control.finished;
}
