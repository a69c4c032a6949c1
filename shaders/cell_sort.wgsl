// The grid's counting sort (crates/sph-gpu/src/passes/cell_sort.rs), the same function as the
// CPU's `neighbours::grid::CellSort::sort`, after the grid header (grid.wgsl): `count` finds
// each particle's cell and counts the cells; an exclusive prefix sum turns the
// counts into `cell_start`; `scatter` places each particle in its cell's range; `order_cells`
// sorts each range by particle index, which makes the order stable (atomics place particles of
// one cell in any order) and so equal to the CPU's.

struct Params {
    // Particles.
    n: u32,
    // Workgroups along x of a particle dispatch (2D beyond 65,535 groups).
    groups_x: u32,
    n_cells: u32,
    // Workgroups along x of a cell dispatch.
    cell_groups_x: u32,
}

const SIZE: u32 = 256u;

@group(0) @binding(7) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> positions: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> cell_of: array<u32>;
@group(0) @binding(3) var<storage, read_write> counts: array<atomic<u32>>;
@group(0) @binding(4) var<storage, read_write> cursor: array<atomic<u32>>;
@group(0) @binding(5) var<storage, read_write> order: array<u32>;
@group(0) @binding(6) var<storage, read> cell_start: array<u32>;

@compute @workgroup_size(256)
fn count(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = (group.x + group.y * params.groups_x) * SIZE + local;
    if (i >= params.n) {
        return;
    }
    let c = grid_linear(grid_cell(positions[i].xyz));
    cell_of[i] = c;
    atomicAdd(&counts[c], 1u);
}

@compute @workgroup_size(256)
fn scatter(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = (group.x + group.y * params.groups_x) * SIZE + local;
    if (i >= params.n) {
        return;
    }
    order[atomicAdd(&cursor[cell_of[i]], 1u)] = i;
}

@compute @workgroup_size(256)
fn order_cells(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let c = (group.x + group.y * params.cell_groups_x) * SIZE + local;
    if (c >= params.n_cells) {
        return;
    }
    let start = cell_start[c];
    let end = cell_start[c + 1u];
    // Insertion sort: cells hold a handful of particles (border cells that collect clamped
    // particles more, rarely).
    for (var k = start + 1u; k < end; k = k + 1u) {
        let v = order[k];
        var j = k;
        while (j > start && order[j - 1u] > v) {
            order[j] = order[j - 1u];
            j = j - 1u;
        }
        order[j] = v;
    }
}
