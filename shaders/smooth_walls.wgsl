// The solid terms of the particle passes on smooth walls (after walls.wgsl), the CPU's
// `SmoothWalls`: each sum over boundary particles becomes one profile lookup per contact with
// a wall, along the contact's normal. The same functions over boundary particles are
// boundary_particles.wgsl's; a pass is built with one or the other.

// A particle's contacts: the first MAX_CONTACTS parts of the walls within (−behind, reach) of
// x(t), in wall order, as the CPU's `SmoothWalls::update` keeps them once per step. Nothing
// moves x(t) within a step, so each pass finds them again rather than keeping 128 bytes per
// particle on the device.
struct Contacts {
    count: u32,
    // xyz: the fluid-side normal, w: the distance at x(t).
    at: array<vec4<f32>, 4>,
    coverage: array<f32, 4>,
    wall: array<u32, 4>,
}

// (The loops test the count inside: with it in a compound loop condition, llvmpipe of Mesa
// 22.3 crashed running the passes.)
fn find_contacts(xi: vec3<f32>) -> Contacts {
    var found: Contacts;
    found.count = 0u;
    let behind = walls.profile_params.w;
    let reach = walls.profile_params.y;
    for (var w = 0u; w < walls.counts.x; w = w + 1u) {
        let touches = wall_touches(w, xi, behind, reach);
        for (var t = 0u; t < touches.count; t = t + 1u) {
            let k = found.count;
            if (k < MAX_CONTACTS) {
                found.at[k] = touches.at[t];
                found.coverage[k] = touches.coverage[t];
                found.wall[k] = w;
                found.count = k + 1u;
            }
        }
    }
    return found;
}

// The distance at the predicted position xp of a particle at xi (static walls: no advance).
fn predicted_distance(c: vec4<f32>, xi: vec3<f32>, xp: vec3<f32>) -> f32 {
    return c.w + dot(c.xyz, xp - xi);
}

// Whether contacts a and b are two faces of one box container with an edge correction.
fn is_edge(found: Contacts, a: u32, b: u32) -> bool {
    let wa = found.wall[a];
    return walls.edge_params.w != 0.0 && walls.items[wa].kind.x == 1u && found.wall[b] == wa;
}

// The walls' share of the number density (times n0) at the predicted position xp.
fn solid_number(c: vec3<i32>, xi: vec3<f32>, xp: vec3<f32>) -> f32 {
    let found = find_contacts(xi);
    let count = found.count;
    var number = 0.0;
    for (var k = 0u; k < count; k = k + 1u) {
        let d = predicted_distance(found.at[k], xi, xp);
        number = number + profile_at(d, 0u).x * found.coverage[k];
    }
    for (var a = 0u; a < count; a = a + 1u) {
        for (var b = a + 1u; b < count; b = b + 1u) {
            if (is_edge(found, a, b)) {
                let da = predicted_distance(found.at[a], xi, xp);
                let db = predicted_distance(found.at[b], xi, xp);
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
fn solid_pressure(c: vec3<i32>, xi: vec3<f32>, p_i: f32, mean_p: f32, rho0_g: vec3<f32>) -> vec3<f32> {
    let found = find_contacts(xi);
    let count = found.count;
    let sum_p = p_i + mean_p;
    var sum = vec3<f32>(0.0);
    for (var k = 0u; k < count; k = k + 1u) {
        let at = found.at[k];
        let coverage = found.coverage[k];
        let n = at.xyz;
        let t0 = profile_at(at.w, 0u) * coverage;
        let t1 = profile_at(at.w, 1u) * coverage;
        let gn = n * dot(rho0_g, n);
        sum = sum + (n * (sum_p * t0.y) + (gn * t1.y + (rho0_g - gn) * t1.z));
    }
    for (var a = 0u; a < count; a = a + 1u) {
        for (var b = a + 1u; b < count; b = b + 1u) {
            if (is_edge(found, a, b)) {
                let ca = found.at[a];
                let cb = found.at[b];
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
fn solid_adhesion(c: vec3<i32>, a: u32, xi: vec3<f32>, xp: vec3<f32>) -> vec3<f32> {
    let found = find_contacts(xi);
    let count = found.count;
    var force = vec3<f32>(0.0);
    for (var k = 0u; k < count; k = k + 1u) {
        let f = pair_factor(a, walls.items[found.wall[k]].kind.z);
        if (f != 0.0) {
            let at = found.at[k];
            let d = predicted_distance(at, xi, xp);
            force = force - at.xyz * (f * (profile_at(d, 0u).z * found.coverage[k]));
        }
    }
    return force;
}

// The walls' friction sum Σ ν F(d)·v_i (before the viscosity's factor 10).
fn solid_friction(c: vec3<i32>, xi: vec3<f32>, vi: vec3<f32>) -> vec3<f32> {
    let found = find_contacts(xi);
    let count = found.count;
    var sum = vec3<f32>(0.0);
    for (var k = 0u; k < count; k = k + 1u) {
        let nu = phase_data(walls.items[found.wall[k]].kind.z).z;
        if (nu != 0.0) {
            let at = found.at[k];
            let n = at.xyz;
            let fn_ = profile_at(at.w, 0u).w * found.coverage[k];
            let ft = profile_at(at.w, 1u).x * found.coverage[k];
            let vn = n * dot(vi, n);
            sum = sum + (vn * fn_ + (vi - vn) * ft) * nu;
        }
    }
    return sum;
}

// The CPU's `SmoothWalls::resolve` for smooth wall k (curved or cut): a particle whose centre
// is deeper than Δx/2 in it goes back to that depth on the nearer side and loses its velocity
// into the wall.
fn resolve_wall(k: u32, x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>) -> bool {
    let g = walls.items[k].guard;
    if (g.z == 0.0) {
        return false;
    }
    let thickness = g.x;
    let first = 0.5 * g.y;
    let touches = wall_touches(k, *x, thickness - first, -first);
    var hit = -1;
    for (var t = 0u; t < touches.count; t = t + 1u) {
        if (touches.coverage[t] >= 0.5) {
            hit = i32(t);
        }
    }
    if (hit < 0) {
        return false;
    }
    let distance = touches.at[hit].w;
    let normal = touches.at[hit].xyz;
    // Back through the nearer face: the fluid side, or the far side of a thin wall.
    if (distance > -0.5 * thickness) {
        push(x, v, normal, -first - distance);
    } else {
        push(x, v, -normal, thickness - first + distance);
    }
    return true;
}

// The walls' own guard after the colliders' (guard.wgsl): the curved and cut walls'.
fn guard_solids(x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>) -> bool {
    var crossed = false;
    if (walls.counts.y != 0u) {
        for (var k = 0u; k < walls.counts.x; k = k + 1u) {
            crossed = resolve_wall(k, x, v) || crossed;
        }
    }
    return crossed;
}
