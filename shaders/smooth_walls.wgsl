// The solid terms of the particle passes on smooth walls (after walls.wgsl), the CPU's
// `SmoothWalls`: each sum over boundary particles becomes one profile lookup per contact
// found this step (wall_contacts.wgsl), along the contact's normal. The same functions over
// boundary particles are boundary_particles.wgsl's; a pass is built with one or the other.

@group(0) @binding(22) var<storage, read> contacts: array<vec4<f32>>;

// Contact k of particle i: (normal, distance at x(t)) and (coverage, wall bits, 0, 0).
fn contact_at(i: u32, k: u32) -> vec4<f32> {
    return contacts[2u * (MAX_CONTACTS * i + k)];
}

fn contact_info(i: u32, k: u32) -> vec4<f32> {
    return contacts[2u * (MAX_CONTACTS * i + k) + 1u];
}

fn contact_wall(info: vec4<f32>) -> u32 {
    return bitcast<u32>(info.y);
}

// Contacts of particle i (the used slots come first).
fn contact_count(i: u32) -> u32 {
    var k = 0u;
    for (; k < MAX_CONTACTS; k = k + 1u) {
        if (contact_info(i, k).x == 0.0) {
            break;
        }
    }
    return k;
}

// The distance at the predicted position xp of a particle at xi (static walls: no advance).
fn predicted_distance(c: vec4<f32>, xi: vec3<f32>, xp: vec3<f32>) -> f32 {
    return c.w + dot(c.xyz, xp - xi);
}

// Whether contacts a and b of particle i are two faces of one box container with an edge
// correction.
fn is_edge(i: u32, a: u32, b: u32) -> bool {
    let wa = contact_wall(contact_info(i, a));
    return walls.edge_params.w != 0.0 && walls.items[wa].kind.x == 1u && contact_wall(contact_info(i, b)) == wa;
}

// The walls' share of the number density (times n0) at the predicted position xp.
fn solid_number(c: vec3<i32>, i: u32, xi: vec3<f32>, xp: vec3<f32>) -> f32 {
    let count = contact_count(i);
    var number = 0.0;
    for (var k = 0u; k < count; k = k + 1u) {
        let d = predicted_distance(contact_at(i, k), xi, xp);
        number = number + profile_at(d, 0u).x * contact_info(i, k).x;
    }
    for (var a = 0u; a < count; a = a + 1u) {
        for (var b = a + 1u; b < count; b = b + 1u) {
            if (is_edge(i, a, b)) {
                let da = predicted_distance(contact_at(i, a), xi, xp);
                let db = predicted_distance(contact_at(i, b), xi, xp);
                if (da < walls.edge_params.z && db < walls.edge_params.z) {
                    number = number - edge_bilinear(da, db).x;
                }
            }
        }
    }
    return constants.n0 * number;
}

// The walls' pressure term: −n0 Σ [(p_i + p̄_i)·gradient(d)·n + ρ0 H(d)·g], the boundary's
// pressure extrapolated hydrostatically from the Shepard average p̄_i.
fn solid_pressure(c: vec3<i32>, i: u32, xi: vec3<f32>, p_i: f32, mean_p: f32, rho0_g: vec3<f32>) -> vec3<f32> {
    let count = contact_count(i);
    let sum_p = p_i + mean_p;
    var sum = vec3<f32>(0.0);
    for (var k = 0u; k < count; k = k + 1u) {
        let at = contact_at(i, k);
        let coverage = contact_info(i, k).x;
        let n = at.xyz;
        let t0 = profile_at(at.w, 0u) * coverage;
        let t1 = profile_at(at.w, 1u) * coverage;
        let gn = n * dot(rho0_g, n);
        sum = sum + (n * (sum_p * t0.y) + (gn * t1.y + (rho0_g - gn) * t1.z));
    }
    for (var a = 0u; a < count; a = a + 1u) {
        for (var b = a + 1u; b < count; b = b + 1u) {
            if (is_edge(i, a, b)) {
                let ca = contact_at(i, a);
                let cb = contact_at(i, b);
                if (ca.w < walls.edge_params.z && cb.w < walls.edge_params.z) {
                    let gradient = ca.xyz * edge_bilinear(ca.w, cb.w).y + cb.xyz * edge_bilinear(cb.w, ca.w).y;
                    sum = sum - gradient * sum_p;
                }
            }
        }
    }
    return -sum * constants.n0;
}

// The walls' pairwise force on i (phase `a`) at its predicted position xp: −c·m·ρ0·adhesion(d*)·n.
fn solid_adhesion(c: vec3<i32>, i: u32, a: u32, xi: vec3<f32>, xp: vec3<f32>) -> vec3<f32> {
    let count = contact_count(i);
    var force = vec3<f32>(0.0);
    for (var k = 0u; k < count; k = k + 1u) {
        let info = contact_info(i, k);
        let f = pair_factor(a, walls.items[contact_wall(info)].kind.z);
        if (f != 0.0) {
            let at = contact_at(i, k);
            let d = predicted_distance(at, xi, xp);
            force = force - at.xyz * (f * (profile_at(d, 0u).z * info.x));
        }
    }
    return force;
}

// The walls' friction sum Σ ν F(d)·v_i (before the viscosity's factor 10).
fn solid_friction(c: vec3<i32>, i: u32, xi: vec3<f32>, vi: vec3<f32>) -> vec3<f32> {
    let count = contact_count(i);
    var sum = vec3<f32>(0.0);
    for (var k = 0u; k < count; k = k + 1u) {
        let info = contact_info(i, k);
        let nu = phase_data(walls.items[contact_wall(info)].kind.z).z;
        if (nu != 0.0) {
            let at = contact_at(i, k);
            let n = at.xyz;
            let fn_ = profile_at(at.w, 0u).w * info.x;
            let ft = profile_at(at.w, 1u).x * info.x;
            let vn = n * dot(vi, n);
            sum = sum + (vn * fn_ + (vi - vn) * ft) * nu;
        }
    }
    return sum;
}
