// The wall guard and the stability figure (crates/sph-gpu/src/passes/guard.rs), the CPU's
// `geometry::collide::Collider::resolve` applied collider by collider to the integrated
// particles: a particle whose centre crossed a static plane, box or sphere is put back on its
// surface and loses its velocity into the solid (counted); then the solids' own guard
// (`guard_solids`: the curved and cut smooth walls', none on boundary particles). It writes the final x and v, and
// before the guard acts |v|² for the largest speed (+∞ for a non-finite position or velocity,
// found by the bits), as the CPU checks stability before its guard.

struct Collider {
    // x: kind (0 plane, 1 box container, 2 box obstacle, 3 sphere container,
    // 4 sphere obstacle).
    kind: vec4<u32>,
    // plane: point; boxes: min; spheres: centre, w the radius.
    a: vec4<f32>,
    // plane: normal; boxes: max.
    b: vec4<f32>,
    // plane: the in-plane axes, w their half sizes.
    t1: vec4<f32>,
    t2: vec4<f32>,
}

struct Colliders {
    items: array<Collider, 32>,
}

// `Control` up to its counter, which this pass increments.
struct Counters {
    head: array<u32, 7>,
    wall_corrections: atomic<u32>,
}

@group(0) @binding(5) var<storage, read_write> control: Counters;
@group(0) @binding(8) var<storage, read> moved: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read_write> x: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read_write> v: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> smoothed: array<vec4<f32>>;
@group(0) @binding(12) var<storage, read_write> speed2: array<f32>;
@group(0) @binding(16) var<uniform> colliders: Colliders;

fn resolve(c: Collider, x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>) -> bool {
    switch c.kind.x {
        case 0u: {
            let d = *x - c.a.xyz;
            let h = dot(d, c.b.xyz);
            if (h < 0.0 && abs(dot(d, c.t1.xyz)) <= c.t1.w && abs(dot(d, c.t2.xyz)) <= c.t2.w) {
                push(x, v, c.b.xyz, -h);
                return true;
            }
            return false;
        }
        case 1u: {
            var crossed = false;
            for (var a = 0u; a < 3u; a = a + 1u) {
                if ((*x)[a] < c.a[a]) {
                    (*x)[a] = c.a[a];
                    (*v)[a] = max((*v)[a], 0.0);
                    crossed = true;
                } else if ((*x)[a] > c.b[a]) {
                    (*x)[a] = c.b[a];
                    (*v)[a] = min((*v)[a], 0.0);
                    crossed = true;
                }
            }
            return crossed;
        }
        case 2u: {
            for (var a = 0u; a < 3u; a = a + 1u) {
                if ((*x)[a] <= c.a[a] || (*x)[a] >= c.b[a]) {
                    return false;
                }
            }
            // Leave through the nearest face.
            var best = 3.4e38;
            var normal = vec3<f32>(0.0);
            for (var a = 0u; a < 3u; a = a + 1u) {
                let below = (*x)[a] - c.a[a];
                if (below < best) {
                    best = below;
                    normal = vec3<f32>(0.0);
                    normal[a] = -1.0;
                }
                let above = c.b[a] - (*x)[a];
                if (above < best) {
                    best = above;
                    normal = vec3<f32>(0.0);
                    normal[a] = 1.0;
                }
            }
            push(x, v, normal, best);
            return true;
        }
        case 3u: {
            let d = *x - c.a.xyz;
            let r = length(d);
            if (r > c.a.w) {
                push(x, v, -d / r, r - c.a.w);
                return true;
            }
            return false;
        }
        default: {
            let d = *x - c.a.xyz;
            let r = length(d);
            if (r < c.a.w) {
                var n = vec3<f32>(0.0, 1.0, 0.0);
                if (r > 0.0) {
                    n = d / r;
                }
                push(x, v, n, c.a.w - r);
                return true;
            }
            return false;
        }
    }
}

fn guard(i: u32, velocity: vec3<f32>) {
    var xi = moved[i].xyz;
    var vi = velocity;
    // The stability figure first, so that the guard cannot hide a blow-up.
    if (non_finite(xi) || non_finite(vi)) {
        speed2[i] = bitcast<f32>(0x7f800000u);
    } else {
        speed2[i] = dot(vi, vi);
    }
    var crossed = false;
    for (var k = 0u; k < constants.n_colliders; k = k + 1u) {
        crossed = resolve(colliders.items[k], &xi, &vi) || crossed;
    }
    crossed = guard_solids(&xi, &vi) || crossed;
    if (crossed) {
        atomicAdd(&control.wall_corrections, 1u);
    }
    x[i] = vec4<f32>(xi, moved[i].w);
    v[i] = vec4<f32>(vi, 0.0);
}

// Whether this submission integrates the step (the loop stopped, not yet integrated).
fn integrating() -> bool {
    return control.head[2] != 0u && control.head[3] == 0u;
}

@compute @workgroup_size(256)
fn guard_direct(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = particle_index(group, local);
    if (i < constants.n && integrating()) {
        guard(i, v[i].xyz);
    }
}

@compute @workgroup_size(256)
fn guard_smoothed(@builtin(workgroup_id) group: vec3<u32>, @builtin(local_invocation_index) local: u32) {
    let i = particle_index(group, local);
    if (i < constants.n && integrating()) {
        guard(i, smoothed[i].xyz);
    }
}
