// Smooth walls (crates/sph-gpu/src/walls.rs), after sph.wgsl: each solid's signed distance and
// fluid-side normal, the slab profile of the continuum wall's sums in the distance and the
// edge correction of box containers, as the CPU's `wall` module has them. Static walls only:
// a keyframed solid is refused before a GPU run.

// The tables' sizes: the profile's 1024 intervals (+1 node, +1 trailing zero), the edge
// grid's 49² nodes two floats each. `Walls` holds at most 16 walls and 32 cuts
// (crates/sph-gpu/src/walls.rs).
const PROFILE_SAMPLES: u32 = 1026u;
const EDGE_NODES: u32 = 49u;
// Contacts a particle keeps, as the CPU's MAX_TOUCHES.
const MAX_CONTACTS: u32 = 4u;

struct Wall {
    // x: kind (0 plane, 1 box container, 2 box obstacle, 3 sphere, 4 ellipsoid, 5 cylinder),
    // y: 1 when the fluid is inside, z: solid phase, w: first cut in its low 16 bits, the
    // number of cuts above them.
    kind: vec4<u32>,
    // plane: point; boxes: min; sphere: centre, w the radius; ellipsoid: centre; cylinder:
    // base, w its height.
    a: vec4<f32>,
    // plane: normal; boxes: max; ellipsoid: semi-axes; cylinder: unit axis, w the radius.
    b: vec4<f32>,
    // plane: first in-plane axis, w its half size; cylinder: x 1 when capped.
    c: vec4<f32>,
    // plane: second in-plane axis, w its half size.
    d: vec4<f32>,
    // x: thickness, y: boundary spacing Δx, z: 1 when the guard acts on it.
    guard: vec4<f32>,
}

struct Walls {
    // x: slab thickness t, y: reach, z: samples per metre, w: behind (t + reach).
    profile_params: vec4<f32>,
    // x: first distance, y: nodes per metre, z: reach, w: 1 when box containers need it.
    edge_params: vec4<f32>,
    // x: walls, y: 1 when the guard runs on them, z: the rim's fade width (f32 bits).
    counts: vec4<u32>,
    items: array<Wall, 16>,
    // Per cut: a point on its plane, then its normal into the kept side.
    cuts: array<vec4<f32>, 64>,
    // Per sample: (number, gradient, adhesion, friction along n), (friction along a tangent,
    // hydrostatic along n, hydrostatic along a tangent, 0).
    profile: array<vec4<f32>, 2052>,
    // Two nodes per vec4: (number, gradient along n_A) of node 2k, then of node 2k + 1.
    edge: array<vec4<f32>, 1201>,
}

@group(0) @binding(17) var<uniform> walls: Walls;

// Up to six surfaces of one wall within a window: xyz the fluid-side normal, w the distance;
// with each one's coverage.
struct Touches {
    count: u32,
    at: array<vec4<f32>, 6>,
    coverage: array<f32, 6>,
}

// The CPU's `surface::rim`: the smoothstep over ±width of the in-plane distance e.
fn rim(e: f32, width: f32) -> f32 {
    if (width <= 0.0) {
        return select(0.0, 1.0, e >= 0.0);
    }
    let s = clamp((e + width) / (2.0 * width), 0.0, 1.0);
    return s * s * (3.0 - 2.0 * s);
}

fn ellipsoid_distance(q: vec3<f32>, radii: vec3<f32>) -> f32 {
    let k0 = length(q / radii);
    let k1 = length(q / (radii * radii));
    if (k1 > 0.0) {
        return k0 * (k0 - 1.0) / k1;
    }
    return -min(radii.x, min(radii.y, radii.z));
}

// A cylinder's signed distance; an uncapped one's is +∞ beyond its end planes (bits 0x7f800000).
fn cylinder_distance(w: Wall, p: vec3<f32>) -> f32 {
    let q = p - w.a.xyz;
    let axis = w.b.xyz;
    let t = dot(q, axis);
    let radial = length(q - axis * t) - w.b.w;
    let height = w.a.w;
    if (w.c.x == 0.0) {
        if (t >= 0.0 && t <= height) {
            return radial;
        }
        return bitcast<f32>(0x7f800000u);
    }
    let axial = abs(t - 0.5 * height) - 0.5 * height;
    let outside = length(vec2<f32>(max(radial, 0.0), max(axial, 0.0)));
    return outside + min(max(radial, axial), 0.0);
}

fn analytic_distance(w: Wall, p: vec3<f32>) -> f32 {
    if (w.kind.x == 4u) {
        return ellipsoid_distance(p - w.a.xyz, w.b.xyz);
    }
    return cylinder_distance(w, p);
}

// glam's signum: +1 at +0.
fn signum(v: vec3<f32>) -> vec3<f32> {
    return select(vec3<f32>(-1.0), vec3<f32>(1.0), v >= vec3<f32>(0.0));
}

fn add_touch(t: ptr<function, Touches>, normal: vec3<f32>, distance: f32, coverage: f32) {
    if ((*t).count < 6u) {
        (*t).at[(*t).count] = vec4<f32>(normal, distance);
        (*t).coverage[(*t).count] = coverage;
        (*t).count = (*t).count + 1u;
    }
}

// The CPU's `WallSolid::touches`: each part of wall k within (−behind, reach) of x, its
// coverage faded over the wall's cuts; parts with no coverage left are dropped.
fn wall_touches(k: u32, x: vec3<f32>, behind: f32, reach: f32) -> Touches {
    let w = walls.items[k];
    let fade = bitcast<f32>(walls.counts.z);
    var raw: Touches;
    raw.count = 0u;
    switch w.kind.x {
        case 0u: {
            let q = x - w.a.xyz;
            let distance = dot(q, w.b.xyz);
            if (distance > -behind && distance < reach) {
                let coverage = rim(w.c.w - abs(dot(q, w.c.xyz)), fade) * rim(w.d.w - abs(dot(q, w.d.xyz)), fade);
                if (coverage > 0.0) {
                    add_touch(&raw, w.b.xyz, distance, coverage);
                }
            }
        }
        case 1u: {
            for (var a = 0u; a < 3u; a = a + 1u) {
                var n = vec3<f32>(0.0);
                n[a] = 1.0;
                let below = x[a] - w.a[a];
                if (below > -behind && below < reach) {
                    add_touch(&raw, n, below, 1.0);
                }
                let above = w.b[a] - x[a];
                if (above > -behind && above < reach) {
                    add_touch(&raw, -n, above, 1.0);
                }
            }
        }
        case 2u: {
            let centre = 0.5 * (w.a.xyz + w.b.xyz);
            let q = abs(x - centre) - 0.5 * (w.b.xyz - w.a.xyz);
            let outside = max(q, vec3<f32>(0.0));
            let sign = signum(x - centre);
            var distance: f32;
            var normal = vec3<f32>(0.0);
            if (any(outside != vec3<f32>(0.0))) {
                distance = length(outside);
                normal = normalize(outside * sign);
            } else {
                var a = 2u;
                if (q.x >= q.y && q.x >= q.z) {
                    a = 0u;
                } else if (q.y >= q.z) {
                    a = 1u;
                }
                normal[a] = sign[a];
                distance = q[a];
            }
            if (distance > -behind && distance < reach) {
                add_touch(&raw, normal, distance, 1.0);
            }
        }
        case 3u: {
            let q = x - w.a.xyz;
            let r = length(q);
            var outward = vec3<f32>(0.0, 1.0, 0.0);
            if (r > 0.0) {
                outward = q / r;
            }
            var distance = r - w.a.w;
            var normal = outward;
            if (w.kind.y != 0u) {
                distance = w.a.w - r;
                normal = -outward;
            }
            if (distance > -behind && distance < reach) {
                add_touch(&raw, normal, distance, 1.0);
            }
        }
        default: {
            let d = analytic_distance(w, x);
            if (non_finite(vec3<f32>(d))) {
                return raw;
            }
            var distance = d;
            if (w.kind.y != 0u) {
                distance = -d;
            }
            if (distance > -behind && distance < reach) {
                // Central differences with the CPU's step.
                let e = max(abs(reach), fade) * 1e-3;
                let g = vec3<f32>(
                    analytic_distance(w, x + vec3<f32>(e, 0.0, 0.0)) - analytic_distance(w, x - vec3<f32>(e, 0.0, 0.0)),
                    analytic_distance(w, x + vec3<f32>(0.0, e, 0.0)) - analytic_distance(w, x - vec3<f32>(0.0, e, 0.0)),
                    analytic_distance(w, x + vec3<f32>(0.0, 0.0, e)) - analytic_distance(w, x - vec3<f32>(0.0, 0.0, e)),
                );
                var normal = vec3<f32>(0.0, 1.0, 0.0);
                let g2 = dot(g, g);
                if (g2 > 0.0 && !non_finite(g)) {
                    normal = g / sqrt(g2);
                }
                if (w.kind.y != 0u) {
                    normal = -normal;
                }
                add_touch(&raw, normal, distance, 1.0);
            }
        }
    }
    // Fade across the cuts, at the foot of each touch.
    let first = w.kind.w & 0xffffu;
    let cuts = w.kind.w >> 16u;
    var out: Touches;
    out.count = 0u;
    for (var t = 0u; t < raw.count; t = t + 1u) {
        var coverage = raw.coverage[t];
        let foot = x - raw.at[t].xyz * raw.at[t].w;
        for (var c = first; c < first + cuts; c = c + 1u) {
            let point = walls.cuts[2u * c].xyz;
            let normal = walls.cuts[2u * c + 1u].xyz;
            coverage = coverage * rim(dot(foot - point, normal), fade);
        }
        if (coverage > 0.0) {
            add_touch(&out, raw.at[t].xyz, raw.at[t].w, coverage);
        }
    }
    return out;
}

// The profile's sample interval holding d (x: its index, as f32; y: the fraction into it);
// x < 0 outside the table.
fn profile_interval(d: f32) -> vec2<f32> {
    let p = walls.profile_params;
    let s = (d + p.x + p.y) * p.z;
    let intervals = f32(PROFILE_SAMPLES - 2u);
    if (!(s >= 0.0 && s < intervals)) {
        return vec2<f32>(-1.0, 0.0);
    }
    let k = min(floor(s), intervals - 1.0);
    return vec2<f32>(k, s - k);
}

// Half `half` (0: number, gradient, adhesion, friction along n; 1: the rest) of the profile
// at d, interpolated as the CPU's `SlabProfile::at`.
fn profile_at(d: f32, half: u32) -> vec4<f32> {
    let at = profile_interval(d);
    if (at.x < 0.0) {
        return vec4<f32>(0.0);
    }
    let k = u32(at.x);
    let a = walls.profile[2u * k + half];
    let b = walls.profile[2u * (k + 1u) + half];
    return a + (b - a) * at.y;
}

fn edge_node(i: u32, j: u32) -> vec2<f32> {
    let k = i * EDGE_NODES + j;
    let pair = walls.edge[k / 2u];
    if (k % 2u == 0u) {
        return pair.xy;
    }
    return pair.zw;
}

// The CPU's `EdgeProfile::bilinear`.
fn edge_bilinear(a: f32, b: f32) -> vec2<f32> {
    let e = walls.edge_params;
    let steps = f32(EDGE_NODES - 1u);
    let sa = clamp((a - e.x) * e.y, 0.0, steps);
    let sb = clamp((b - e.x) * e.y, 0.0, steps);
    let ka = min(floor(sa), steps - 1.0);
    let kb = min(floor(sb), steps - 1.0);
    let fa = sa - ka;
    let fb = sb - kb;
    let ia = u32(ka);
    let ib = u32(kb);
    let n00 = edge_node(ia, ib);
    let low = n00 + (edge_node(ia, ib + 1u) - n00) * fb;
    let n10 = edge_node(ia + 1u, ib);
    let high = n10 + (edge_node(ia + 1u, ib + 1u) - n10) * fb;
    return low + (high - low) * fa;
}
