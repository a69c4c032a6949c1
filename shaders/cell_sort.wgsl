// The grid's counting sort (crates/sph-gpu/src/passes/cell_sort.rs), the same function as the
// CPU's `neighbours::grid::CellSort::sort`: `count` finds each particle's cell (x fastest,
// clamped into the grid as on the CPU) and counts the cells; an exclusive prefix sum turns the
// counts into `cell_start`; `scatter` places each particle in its cell's range; `order_cells`
// sorts each range by particle index, which makes the order stable (atomics place particles of
// one cell in any order) and so equal to the CPU's.

struct Grid {
    origin: vec3<f32>,
    inv_cell: f32,
    dims: vec3<u32>,
    // Particles.
    n: u32,
    // Workgroups along x of a particle dispatch (2D beyond 65,535 groups).
    groups_x: u32,
    n_cells: u32,
    // Workgroups along x of a cell dispatch.
    cell_groups_x: u32,
    _pad: u32,
}

const SIZE: u32 = 256u;

@group(0) @binding(0) var<uniform> grid: Grid;
@group(0) @binding(1) var<storage, read> positions: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> cell_of: array<u32>;
@group(0) @binding(3) var<storage, read_write> counts: array<atomic<u32>>;
@group(0) @binding(4) var<storage, read_write> cursor: array<atomic<u32>>;
@group(0) @binding(5) var<storage, read_write> order: array<u32>;
@group(0) @binding(6) var<storage, read> cell_start: array<u32>;

// The linear cell of `p`: floor((p − origin)/cell) clamped into the grid, NaN to 0.
fn cell_index(p: vec3<f32>) -> u32 {
    let c = floor((p - grid.origin) * grid.inv_cell);
    let finite = select(c, vec3<f32>(0.0), c != c);
    let k = vec3<u32>(clamp(finite, vec3<f32>(0.0), vec3<f32>(grid.dims) - vec3<f32>(1.0)));
    return k.x + grid.dims.x * (k.y + grid.dims.y * k.z);
}

@compute @workgroup_size(256)
fn count(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = (group.x + group.y * grid.groups_x) * SIZE + local;
    if (i >= grid.n) {
        return;
    }
    let c = cell_index(positions[i].xyz);
    cell_of[i] = c;
    atomicAdd(&counts[c], 1u);
}

@compute @workgroup_size(256)
fn scatter(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = (group.x + group.y * grid.groups_x) * SIZE + local;
    if (i >= grid.n) {
        return;
    }
    order[atomicAdd(&cursor[cell_of[i]], 1u)] = i;
}

@compute @workgroup_size(256)
fn order_cells(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let c = (group.x + group.y * grid.cell_groups_x) * SIZE + local;
    if (c >= grid.n_cells) {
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
