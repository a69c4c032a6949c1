// The pair force's shapes S(r) (crates/sph-gpu/src/passes/interaction.rs), read as the CPU's
// `interaction::table::ShapeTable` reads them: samples of S at equal steps of r² over [0, R²],
// linearly interpolated, and the shape itself evaluated below the table's near limit. Table 0
// is the fluid–fluid shape, table 1 the fluid–solid one.

const TABLE_INTERVALS: f32 = 2048.0;

struct ShapeParams {
    // Samples per unit r², the near limit r², R², and the shape's kind
    // (0 cosine, 1 dpd, 2 akinci cohesion, 3 akinci adhesion).
    steps_per_r2: f32,
    near_r2: f32,
    radius2: f32,
    kind: u32,
    // cosine: (3π/(2R), R); dpd: (A, B, s1², s2²); akinci: see `shape_exact`; adhesion: (R).
    shape: vec4<f32>,
}

struct Shapes {
    // 2050 samples each (N + 1 and a trailing 0), four to a vec4.
    fluid: array<vec4<f32>, 513>,
    solid: array<vec4<f32>, 513>,
    params: array<ShapeParams, 2>,
    // Whether any fluid pair, any fluid–solid pair has a coefficient.
    fluid_pairs: u32,
    solid_pairs: u32,
    _pad0: u32,
    _pad1: u32,
}

@group(0) @binding(6) var<uniform> shapes: Shapes;

fn shape_sample(table: u32, k: u32) -> f32 {
    if (table == 0u) {
        return shapes.fluid[k / 4u][k % 4u];
    }
    return shapes.solid[k / 4u][k % 4u];
}

// S(r) itself (the CPU's `PairShape::value`).
fn shape_exact(p: ShapeParams, r: f32) -> f32 {
    let s = p.shape;
    switch p.kind {
        case 0u: {
            if (r < s.y) {
                return cos(s.x * r);
            }
            return 0.0;
        }
        case 1u: {
            let r2 = r * r;
            var v = 0.0;
            if (r2 < s.z) {
                let t = 1.0 - r2 / s.z;
                v = v + s.x * t * t * t;
            }
            if (r2 < s.w) {
                let t = 1.0 - r2 / s.w;
                v = v + s.y * t * t * t;
            }
            return v;
        }
        case 2u: {
            // −C(r; R)/C(0; R): s = (R, 32/(πR⁹), R⁶/64, C(0; R)), computed on the host as
            // the CPU computes them.
            let big_r = s.x;
            if (r >= big_r) {
                return 0.0;
            }
            let d = big_r - r;
            let core = d * d * d * (r * r * r);
            var c = s.y * core;
            if (2.0 * r <= big_r) {
                c = s.y * (2.0 * core - s.z);
            }
            return -c / s.w;
        }
        default: {
            let big_r = s.x;
            if (2.0 * r <= big_r || r >= big_r) {
                return 0.0;
            }
            let bracket = max(-4.0 * r * r / big_r + 6.0 * r - 2.0 * big_r, 0.0);
            return -sqrt(sqrt(bracket / (0.25 * big_r)));
        }
    }
}

// S at squared distance r2 from `table`: 0 from R² on.
fn shape_value(table: u32, r2: f32) -> f32 {
    let p = shapes.params[table];
    if (r2 < p.near_r2) {
        return shape_exact(p, sqrt(max(r2, 0.0)));
    }
    let t = min(r2 * p.steps_per_r2, TABLE_INTERVALS);
    let k = min(u32(t), u32(TABLE_INTERVALS));
    let f = t - f32(k);
    let a = shape_sample(table, k);
    return a + f * (shape_sample(table, k + 1u) - a);
}
