// Each particle's smooth-wall contacts at x(t), found once per step after the cell sort
// (crates/sph-gpu/src/passes/wall_contacts.rs), the CPU's `SmoothWalls::update`: the first
// MAX_CONTACTS parts of the walls within (−behind, reach), in wall order. Slot k of particle
// i is contacts[2(4i + k)] = (fluid-side normal, distance) and contacts[2(4i + k) + 1] =
// (coverage, the wall's index as f32 bits, 0, 0); an unused slot has coverage 0.

@group(0) @binding(8) var<storage, read> x: array<vec4<f32>>;
@group(0) @binding(22) var<storage, read_write> contacts: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = particle_index(group, local);
    if (i >= constants.n) {
        return;
    }
    let xi = x[i].xyz;
    let behind = walls.profile_params.w;
    let reach = walls.profile_params.y;
    var k = 0u;
    for (var w = 0u; w < walls.counts.x; w = w + 1u) {
        let touches = wall_touches(w, xi, behind, reach);
        for (var t = 0u; t < touches.count && k < MAX_CONTACTS; t = t + 1u) {
            let slot = 2u * (MAX_CONTACTS * i + k);
            contacts[slot] = touches.at[t];
            contacts[slot + 1u] = vec4<f32>(touches.coverage[t], bitcast<f32>(w), 0.0, 0.0);
            k = k + 1u;
        }
    }
    for (; k < MAX_CONTACTS; k = k + 1u) {
        contacts[2u * (MAX_CONTACTS * i + k) + 1u] = vec4<f32>(0.0);
    }
}
