// Exclusive prefix sum of a u32 array, one level of the multi-level scan
// (crates/sph-gpu/src/passes/prefix_sum.rs): `scan_blocks` scans each block of 256 elements
// in workgroup memory and writes the block's total to `sums`; once `sums` is scanned the same
// way, `add_offsets` adds each block's offset back.

struct Level {
    // Elements in `data`.
    n: u32,
    // Workgroups along x of the dispatch (the dispatch is 2D beyond 65,535 groups).
    groups_x: u32,
}

const BLOCK: u32 = 256u;

@group(0) @binding(0) var<storage, read_write> data: array<u32>;
@group(0) @binding(1) var<storage, read_write> sums: array<u32>;
@group(0) @binding(2) var<uniform> level: Level;

var<workgroup> tile: array<u32, BLOCK>;

@compute @workgroup_size(256)
fn scan_blocks(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let block = group.x + group.y * level.groups_x;
    let i = block * BLOCK + local;
    var own = 0u;
    if (i < level.n) {
        own = data[i];
    }
    tile[local] = own;
    workgroupBarrier();
    // Hillis–Steele: after the step of `offset`, tile[k] sums the 2·offset elements up to k.
    for (var offset = 1u; offset < BLOCK; offset = offset * 2u) {
        var before = 0u;
        if (local >= offset) {
            before = tile[local - offset];
        }
        workgroupBarrier();
        tile[local] = tile[local] + before;
        workgroupBarrier();
    }
    if (i < level.n) {
        data[i] = tile[local] - own;
    }
    if (local == BLOCK - 1u && block * BLOCK < level.n) {
        sums[block] = tile[local];
    }
}

@compute @workgroup_size(256)
fn add_offsets(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let block = group.x + group.y * level.groups_x;
    let i = block * BLOCK + local;
    if (i < level.n) {
        data[i] = data[i] + sums[block];
    }
}
