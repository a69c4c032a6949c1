// The uniform grid the neighbour passes share (crates/sph-gpu/src/passes/grid.rs), the CPU's
// `neighbours::grid::UniformGrid`: a point's cell is floor((p − origin)/cell) clamped into the
// grid (NaN to 0), cells numbered x fastest. Prepended to the shaders that use it, which keep
// binding 0 for it.

struct Grid {
    origin: vec3<f32>,
    inv_cell: f32,
    dims: vec3<u32>,
    // Cells per search radius along each axis.
    reach: u32,
}

@group(0) @binding(0) var<uniform> grid: Grid;

fn grid_cell(p: vec3<f32>) -> vec3<i32> {
    let c = floor((p - grid.origin) * grid.inv_cell);
    let finite = select(c, vec3<f32>(0.0), c != c);
    return vec3<i32>(clamp(finite, vec3<f32>(0.0), vec3<f32>(grid.dims) - vec3<f32>(1.0)));
}

fn grid_linear(c: vec3<i32>) -> u32 {
    return u32(c.x) + grid.dims.x * (u32(c.y) + grid.dims.y * u32(c.z));
}
