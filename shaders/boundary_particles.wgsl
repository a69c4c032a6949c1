// The solid terms of the particle passes on boundary particles (Akinci et al. 2012), the
// CPU's sums over each particle's boundary neighbours within h (R for the pair force) at
// x(t), in ascending index order after the fluid's. The same functions on smooth walls are
// smooth_walls.wgsl's; a pass is built with one or the other.

// xyz: position; w: the Akinci volume V_b.
@group(0) @binding(20) var<storage, read> boundary: array<vec4<f32>>;
@group(0) @binding(21) var<storage, read> boundary_phase: array<u32>;

// Σ_b n0 V_b W(|x*_i − x_b|) over the boundary neighbours of x(t) within h.
fn solid_number(c: vec3<i32>, xi: vec3<f32>, xp: vec3<f32>) -> f32 {
    let h2 = constants.h * constants.h;
    var number = 0.0;
    for (var k = 0u; k < search_rows(); k = k + 1u) {
        let row = boundary_row(c, k);
        for (var b = row.x; b < row.y; b = b + 1u) {
            let xb = boundary[b].xyz;
            let now = xi - xb;
            if (dot(now, now) >= h2) {
                continue;
            }
            let d = xp - xb;
            let d2 = dot(d, d);
            if (d2 < h2) {
                number = number + constants.n0 * boundary[b].w * kernel_w(sqrt(d2));
            }
        }
    }
    return number;
}

// −Σ_b n0 V_b (p_i + p_b) ∇W_ib with p_b = max(p̄_i + ρ0_i g·(x_b − x_i), 0).
fn solid_pressure(c: vec3<i32>, xi: vec3<f32>, p_i: f32, mean_p: f32, rho0_g: vec3<f32>) -> vec3<f32> {
    let h2 = constants.h * constants.h;
    var wall = vec3<f32>(0.0);
    for (var k = 0u; k < search_rows(); k = k + 1u) {
        let row = boundary_row(c, k);
        for (var b = row.x; b < row.y; b = b + 1u) {
            let xb = boundary[b].xyz;
            let xib = xi - xb;
            let d2 = dot(xib, xib);
            if (d2 >= h2) {
                continue;
            }
            let p_b = max(mean_p + dot(rho0_g, xb - xi), 0.0);
            wall = wall - kernel_gradient(xib, sqrt(d2)) * ((p_i + p_b) * constants.n0 * boundary[b].w);
        }
    }
    return wall;
}

// Σ_b factor_aσ V_b S_σ(|x_b − x*_i|) (x_b − x_i)/|x_b − x_i| over the neighbours within R.
fn solid_adhesion(c: vec3<i32>, a: u32, xi: vec3<f32>, xp: vec3<f32>) -> vec3<f32> {
    let solid_r2 = shapes.params[1].radius2;
    var force = vec3<f32>(0.0);
    for (var k = 0u; k < search_rows(); k = k + 1u) {
        let row = boundary_row(c, k);
        for (var b = row.x; b < row.y; b = b + 1u) {
            let xb = boundary[b].xyz;
            let d = xb - xi;
            let d2 = dot(d, d);
            if (d2 >= solid_r2) {
                continue;
            }
            let dp = xb - xp;
            let w = pair_factor(a, boundary_phase[b]) * boundary[b].w * inverse_distance(d2);
            force = force + d * (w * shape_value(1u, dot(dp, dp)));
        }
    }
    return force;
}

// Σ_b ν_σ V_b (v_i·x_ib)/(|x_ib|² + 0.01h²) ∇W_ib (static solids: v_b = 0), before the factor 10.
fn solid_friction(c: vec3<i32>, xi: vec3<f32>, vi: vec3<f32>) -> vec3<f32> {
    let h2 = constants.h * constants.h;
    let eps = 0.01 * h2;
    var sum = vec3<f32>(0.0);
    for (var k = 0u; k < search_rows(); k = k + 1u) {
        let row = boundary_row(c, k);
        for (var b = row.x; b < row.y; b = b + 1u) {
            let xib = xi - boundary[b].xyz;
            let d2 = dot(xib, xib);
            if (d2 >= h2) {
                continue;
            }
            let nu = phase_data(boundary_phase[b]).z;
            if (nu == 0.0) {
                continue;
            }
            let gradient = kernel_gradient(xib, sqrt(d2));
            sum = sum + gradient * (nu * boundary[b].w * dot(vi, xib) / (d2 + eps));
        }
    }
    return sum;
}

// Boundary particles need no guard of their own: their solids' colliders guard them
// (guard.wgsl).
fn guard_solids(x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>) -> bool {
    return false;
}
