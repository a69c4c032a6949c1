// A field put in the order of a sort (crates/sph-gpu/src/passes/reorder.rs): sorted[k] =
// unsorted[order[k]], as the CPU's `FluidParticles::permute` does with `CellSort::order`.

struct Params {
    n: u32,
    groups_x: u32,
}

const SIZE: u32 = 256u;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> order: array<u32>;
@group(0) @binding(2) var<storage, read> unsorted: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> sorted: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let k = (group.x + group.y * params.groups_x) * SIZE + local;
    if (k < params.n) {
        sorted[k] = unsorted[order[k]];
    }
}

// The same for a u32 field (the particle ids).
@group(0) @binding(4) var<storage, read> unsorted_u32: array<u32>;
@group(0) @binding(5) var<storage, read_write> sorted_u32: array<u32>;

@compute @workgroup_size(256)
fn main_u32(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let k = (group.x + group.y * params.groups_x) * SIZE + local;
    if (k < params.n) {
        sorted_u32[k] = unsorted_u32[order[k]];
    }
}
