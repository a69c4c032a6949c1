// The largest value and the sum of an f32 buffer (crates/sph-gpu/src/passes/reduce.rs), for
// the figures a step reports without reading particles back (the density error's maximum and
// mean). `blocks` reduces each block of 256 in workgroup memory to one (max, sum) pair;
// `finish` reduces those pairs in one workgroup. The sum is a pairwise tree in f32, where the
// CPU sums in f64: they agree to f32 rounding.

struct Params {
    n: u32,
    groups_x: u32,
    // Blocks written by `blocks`.
    blocks: u32,
    _pad: u32,
}

const SIZE: u32 = 256u;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> values: array<f32>;
@group(0) @binding(2) var<storage, read_write> partial: array<vec2<f32>>;
@group(0) @binding(3) var<storage, read_write> result: array<vec2<f32>>;

var<workgroup> tile: array<vec2<f32>, SIZE>;

// Tree reduction of `tile`: (max, sum) of its 256 pairs in tile[0].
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
    let block = group.x + group.y * params.groups_x;
    let i = block * SIZE + local;
    // −∞ would do for the maximum, but every reduced buffer here is ≥ 0.
    var v = vec2<f32>(0.0, 0.0);
    if (i < params.n) {
        v = vec2<f32>(values[i], values[i]);
    }
    tile[local] = v;
    workgroupBarrier();
    reduce_tile(local);
    if (local == 0u && block < params.blocks) {
        partial[block] = tile[0];
    }
}

@compute @workgroup_size(256)
fn finish(@builtin(local_invocation_index) local: u32) {
    var v = vec2<f32>(0.0, 0.0);
    for (var k = local; k < params.blocks; k = k + SIZE) {
        let p = partial[k];
        v = vec2<f32>(max(v.x, p.x), v.y + p.y);
    }
    tile[local] = v;
    workgroupBarrier();
    reduce_tile(local);
    if (local == 0u) {
        result[0] = tile[0];
    }
}

// The sum of a vec4<f32> buffer alike (the wall force the fluid feels, summed over particles).
@group(0) @binding(4) var<storage, read> values4: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> partial4: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> result4: array<vec4<f32>>;

var<workgroup> tile4: array<vec4<f32>, SIZE>;

fn sum_tile4(local: u32) {
    for (var stride = SIZE / 2u; stride > 0u; stride = stride / 2u) {
        if (local < stride) {
            tile4[local] = tile4[local] + tile4[local + stride];
        }
        workgroupBarrier();
    }
}

@compute @workgroup_size(256)
fn sum4_blocks(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let block = group.x + group.y * params.groups_x;
    let i = block * SIZE + local;
    var v = vec4<f32>(0.0);
    if (i < params.n) {
        v = values4[i];
    }
    tile4[local] = v;
    workgroupBarrier();
    sum_tile4(local);
    if (local == 0u && block < params.blocks) {
        partial4[block] = tile4[0];
    }
}

@compute @workgroup_size(256)
fn sum4_finish(@builtin(local_invocation_index) local: u32) {
    var v = vec4<f32>(0.0);
    for (var k = local; k < params.blocks; k = k + SIZE) {
        v = v + partial4[k];
    }
    tile4[local] = v;
    workgroupBarrier();
    sum_tile4(local);
    if (local == 0u) {
        result4[0] = tile4[0];
    }
}
