//! Validation shapes for the surface detectors (sph_core::surface) with their ground truth,
//! and the comparison table of tests/surface_detection.rs.
//!
//! Every shape is a set of simple-cubic lattice sites (index p ∈ ℤ³, position p·Δx),
//! optionally jittered by a uniform offset in [−a, a]³ per point (seeded `sph_core::rng`, so a
//! seed gives the same shape everywhere).
//!
//! **Ground truth.** A body of lattice particles ends where its sites' Δx³ cells end: half a
//! spacing outside the outer sites of a block (the faces at −Δx/2 and (N − ½)Δx), and at R for
//! the sites |p|Δx < R of a ball (their cells fill it: the count is within 2 % of
//! (4/3)πR³/Δx³, a volume-matched radius within 0.07Δx of R). A point is *truth-surface* if
//! its actual (jittered) position lies less than s·Δx inside that boundary, with s =
//! [`TRUTH_DEPTH`] = 1. On a block, face sites lie Δx/2 deep and the next layer 3Δx/2, each
//! ± the jitter, so every s in (0.6, 1.4] gives exactly the lattice's outer shell of index,
//! the N³ − (N − 2)³ sites with an index 0 or N − 1; s = 1 is the middle of that range and
//! keeps the layer one particle per Δx² of surface thick on a curved surface too. (On a
//! sphere no rule reproduces a lattice "first layer" exactly: the depth of the sites with an
//! exposed lattice face varies with direction, from Δx/√3 along the diagonals to Δx along
//! the axes.) The cavity's inner layer is the same rule towards the cavity: |x| − R_in < s·Δx.
//!
//! Δx = 1/64 (a binary fraction) keeps perfect-lattice coordinates and distances exact in f32.
//! The neighbour-count baseline counts neighbours within r < h = 2Δx, and six lattice
//! neighbours sit at exactly 2Δx: with a spacing like 0.01 rounding would decide whether each
//! counts, and the perfect-block rows would measure rounding, not the detector.

use sph_core::glam::{IVec3, Vec3};
use sph_core::rng;
use sph_core::surface::{DetectorChoice, SurfaceClassifier};
use std::fmt::Write;

/// Particle spacing of the table's shapes (module doc: why a binary fraction).
pub const DX: f32 = 1.0 / 64.0;

/// Jitter amplitude of the jittered shapes, as a fraction of Δx.
pub const JITTER: f32 = 0.1;

/// s of the ground truth: a point less than s·Δx inside the boundary is surface (module doc).
pub const TRUTH_DEPTH: f32 = 1.0;

/// Lattice sites with their positions and ground truth.
pub struct Shape {
    /// Positions, possibly jittered.
    pub positions: Vec<Vec3>,
    /// Lattice index of each point.
    pub index: Vec<IVec3>,
    /// Truth: a point of the outer surface layer (module doc).
    pub outer: Vec<bool>,
    /// Truth: a point of the inner (cavity) surface layer; all false without a cavity.
    pub inner: Vec<bool>,
}

/// The sites p of the box `lo..=hi` with `solid(p)`, at spacing `dx`, jittered by
/// `jitter`·Δx with `seed`; `outer_depth(x)` and `inner_depth(x)` are how far a position lies
/// inside the outer boundary and the cavity's (infinite without one).
#[allow(clippy::too_many_arguments)]
fn lattice_shape(
    lo: IVec3,
    hi: IVec3,
    dx: f32,
    jitter: f32,
    seed: u64,
    solid: impl Fn(IVec3) -> bool,
    outer_depth: impl Fn(Vec3) -> f32,
    inner_depth: impl Fn(Vec3) -> f32,
) -> Shape {
    let mut state = seed;
    let mut shape = Shape { positions: Vec::new(), index: Vec::new(), outer: Vec::new(), inner: Vec::new() };
    for z in lo.z..=hi.z {
        for y in lo.y..=hi.y {
            for x in lo.x..=hi.x {
                let p = IVec3::new(x, y, z);
                if !solid(p) {
                    continue;
                }
                let mut offset = Vec3::ZERO;
                if jitter > 0.0 {
                    for k in 0..3 {
                        offset[k] = (2.0 * rng::unit(&mut state) - 1.0) * jitter * dx;
                    }
                }
                let position = p.as_vec3() * dx + offset;
                shape.positions.push(position);
                shape.index.push(p);
                shape.outer.push(outer_depth(position) < TRUTH_DEPTH * dx);
                shape.inner.push(inner_depth(position) < TRUTH_DEPTH * dx);
            }
        }
    }
    shape
}

/// An n³ block of sites 0..n on each axis, jittered by `jitter`·Δx (0 for a perfect lattice).
pub fn block(n: i32, dx: f32, jitter: f32, seed: u64) -> Shape {
    let inside = move |p: IVec3| p.cmpge(IVec3::ZERO).all() && p.cmplt(IVec3::splat(n)).all();
    // Distance inside the box [−Δx/2, (n − ½)Δx]³ the sites' cells fill.
    let (lo, hi) = (-0.5 * dx, (n as f32 - 0.5) * dx);
    let depth = move |x: Vec3| (x - Vec3::splat(lo)).min(Vec3::splat(hi) - x).min_element();
    lattice_shape(IVec3::ZERO, IVec3::splat(n - 1), dx, jitter, seed, inside, depth, |_| f32::INFINITY)
}

/// Two perfect n³ blocks side by side along x, sites 0..2n (the lattice continues across the
/// contact), with body id 0 for x < n and 1 beyond. The truth is each block's own outer shell.
pub fn touching_blocks(n: i32, dx: f32) -> (Shape, Vec<u32>) {
    let mut shape = block(n, dx, 0.0, 0);
    let mut second = block(n, dx, 0.0, 0);
    for (p, i) in second.positions.iter_mut().zip(&mut second.index) {
        *p += Vec3::X * (n as f32 * dx);
        *i += IVec3::X * n;
    }
    let bodies = [vec![0; shape.positions.len()], vec![1; second.positions.len()]].concat();
    shape.positions.append(&mut second.positions);
    shape.index.append(&mut second.index);
    shape.outer.append(&mut second.outer);
    shape.inner.append(&mut second.inner);
    (shape, bodies)
}

/// Sites with |p| < `radius_cells` and, with a cavity, |p| > `cavity_cells` (radii in units
/// of Δx), centred on the origin and jittered by `jitter`·Δx.
pub fn sphere(radius_cells: f64, cavity_cells: Option<f64>, dx: f32, jitter: f32, seed: u64) -> Shape {
    let r2 = radius_cells * radius_cells;
    let c2 = cavity_cells.map_or(-1.0, |c| c * c);
    // Exact in integers, so sites on a sphere of integer radius are decided without rounding.
    let norm2 = |p: IVec3| (p.x as f64).powi(2) + (p.y as f64).powi(2) + (p.z as f64).powi(2);
    let solid = move |p: IVec3| norm2(p) < r2 && norm2(p) > c2;
    let (radius, cavity) = (radius_cells as f32 * dx, cavity_cells.map(|c| c as f32 * dx));
    let outer_depth = move |x: Vec3| radius - x.length();
    let inner_depth = move |x: Vec3| cavity.map_or(f32::INFINITY, |c| x.length() - c);
    let m = radius_cells.ceil() as i32 + 1;
    lattice_shape(IVec3::splat(-m), IVec3::splat(m), dx, jitter, seed, solid, outer_depth, inner_depth)
}

/// True/false positives and negatives, summed over any number of samples.
#[derive(Clone, Copy, Debug, Default)]
pub struct Tally {
    /// Truth-surface and flagged.
    pub true_pos: usize,
    /// Interior but flagged.
    pub false_pos: usize,
    /// Truth-surface but not flagged.
    pub false_neg: usize,
    /// Interior and not flagged.
    pub true_neg: usize,
}

impl Tally {
    /// Adds the points of one sample.
    pub fn add(&mut self, truth: &[bool], predicted: &[bool]) {
        assert_eq!(truth.len(), predicted.len());
        for (&t, &p) in truth.iter().zip(predicted) {
            match (t, p) {
                (true, true) => self.true_pos += 1,
                (false, true) => self.false_pos += 1,
                (true, false) => self.false_neg += 1,
                (false, false) => self.true_neg += 1,
            }
        }
    }

    /// (precision, recall): TP/(TP + FP) and TP/(TP + FN). An empty denominator gives 1
    /// (nothing claimed, or nothing to find).
    pub fn precision_recall(&self) -> (f64, f64) {
        let ratio = |a: usize, b: usize| if a + b == 0 { 1.0 } else { a as f64 / (a + b) as f64 };
        (ratio(self.true_pos, self.false_pos), ratio(self.true_pos, self.false_neg))
    }

    /// Points counted.
    pub fn points(&self) -> usize {
        self.true_pos + self.false_pos + self.false_neg + self.true_neg
    }

    /// Points flagged.
    pub fn flagged(&self) -> usize {
        self.true_pos + self.false_pos
    }

    /// Truth-surface points.
    pub fn truth(&self) -> usize {
        self.true_pos + self.false_neg
    }

    /// Points whose flag differs from the truth.
    pub fn misclassified(&self) -> usize {
        self.false_pos + self.false_neg
    }
}

/// (precision, recall) of `predicted` against `truth`: TP/(TP + FP) and TP/(TP + FN). An empty
/// denominator gives 1 (nothing claimed, or nothing to find).
pub fn precision_recall(truth: &[bool], predicted: &[bool]) -> (f64, f64) {
    let mut tally = Tally::default();
    tally.add(truth, predicted);
    tally.precision_recall()
}

/// F1 = 2PR/(P + R), the harmonic mean of precision and recall (0 if both are 0). "Detector A
/// beats B on a shape" means a higher F1: it punishes missed and false surface particles
/// alike, so neither flagging everything nor flagging nothing wins.
pub fn f1(precision: f64, recall: f64) -> f64 {
    if precision + recall == 0.0 { 0.0 } else { 2.0 * precision * recall / (precision + recall) }
}

/// One detector's result on one row.
pub struct Score {
    /// Which detector.
    pub detector: DetectorChoice,
    /// Its counts against the truth (within the row's scope, summed over the row's samples).
    pub tally: Tally,
}

impl Score {
    /// See [`f1`].
    pub fn f1(&self) -> f64 {
        let (p, r) = self.tally.precision_recall();
        f1(p, r)
    }
}

/// One shape (or one layer of it) against every detector.
pub struct Row {
    /// Shape label.
    pub shape: String,
    /// Whether the row is a block (the table then shows flagged vs N³ − (N − 2)³).
    pub is_block: bool,
    /// One score per detector, in [`DetectorChoice::ALL`] order.
    pub scores: Vec<Score>,
}

impl Row {
    fn new(shape: String, is_block: bool) -> Self {
        let scores = DetectorChoice::ALL.iter().map(|&detector| Score { detector, tally: Tally::default() }).collect();
        Self { shape, is_block, scores }
    }

    /// Adds one sample: the truth, the points in scope, and every detector's flags.
    fn add(&mut self, truth: &[bool], scope: &[bool], flags: &[(DetectorChoice, Vec<bool>)]) {
        let pick = |v: &[bool]| v.iter().zip(scope).filter(|&(_, &s)| s).map(|(&x, _)| x).collect::<Vec<bool>>();
        let t = pick(truth);
        for (score, (detector, f)) in self.scores.iter_mut().zip(flags) {
            assert_eq!(score.detector, *detector);
            score.tally.add(&t, &pick(f));
        }
    }

    /// The score of one detector.
    pub fn score(&self, detector: DetectorChoice) -> &Score {
        self.scores.iter().find(|s| s.detector == detector).expect("every detector is scored")
    }
}

/// Every detector's flags on `positions` (defaults at spacing `dx`, h = 2Δx).
pub fn classify_all(positions: &[Vec3], dx: f32) -> Vec<(DetectorChoice, Vec<bool>)> {
    DetectorChoice::ALL
        .iter()
        .map(|&choice| {
            let mut detector = choice.build(dx, 2.0 * dx).expect("default parameters are valid");
            let mut flags = vec![false; positions.len()];
            detector.classify(positions, None, &mut flags);
            (choice, flags)
        })
        .collect()
}

/// Sizes of the curved shapes: (sphere R, cavity sphere R, cavity R_in) in units of Δx, and
/// the number of jitter seeds summed per row. `quick` halves the work.
pub fn curved_setup(quick: bool) -> ((f64, f64, f64), u64) {
    if quick { ((10.0, 12.0, 6.0), 2) } else { ((16.0, 18.0, 9.0), 4) }
}

/// The comparison rows: perfect blocks N = 10 and 20, a jittered 20³ block (seed 1), a
/// jittered sphere, and a jittered sphere with a cavity scored separately on its outer and
/// inner layers (points nearer the outer radius than the cavity's belong to the outer row);
/// the curved rows sum several jitter seeds ([`curved_setup`]).
pub fn detection_rows(quick: bool) -> Vec<Row> {
    let mut rows = Vec::new();
    for n in [10, 20] {
        let shape = block(n, DX, 0.0, 0);
        let mut r = Row::new(format!("block N = {n}"), true);
        r.add(&shape.outer, &vec![true; shape.positions.len()], &classify_all(&shape.positions, DX));
        rows.push(r);
    }
    let jittered = block(20, DX, JITTER, 1);
    let mut r = Row::new(format!("jittered block N = 20 (±{JITTER}Δx)"), true);
    r.add(&jittered.outer, &vec![true; jittered.positions.len()], &classify_all(&jittered.positions, DX));
    rows.push(r);

    let ((r_sphere, r_outer, r_inner), seeds) = curved_setup(quick);
    let mut ball = Row::new(format!("jittered sphere R = {r_sphere}Δx ({seeds} seeds)"), false);
    let shell = format!("cavity R = {r_outer}Δx, R_in = {r_inner}Δx ({seeds} seeds)");
    let mut outer = Row::new(format!("{shell}, outer layer"), false);
    let mut inner = Row::new(format!("{shell}, inner layer"), false);
    for seed in 1..=seeds {
        let shape = sphere(r_sphere, None, DX, JITTER, seed);
        ball.add(&shape.outer, &vec![true; shape.positions.len()], &classify_all(&shape.positions, DX));

        let hollow = sphere(r_outer, Some(r_inner), DX, JITTER, 100 + seed);
        let flags = classify_all(&hollow.positions, DX);
        let middle = 0.5 * (r_outer + r_inner) as f32 * DX;
        let outer_half: Vec<bool> = hollow.positions.iter().map(|x| x.length() >= middle).collect();
        let inner_half: Vec<bool> = outer_half.iter().map(|&o| !o).collect();
        outer.add(&hollow.outer, &outer_half, &flags);
        inner.add(&hollow.inner, &inner_half, &flags);
    }
    rows.extend([ball, outer, inner]);
    rows
}

/// The rows as a Markdown table: precision / recall per detector, and for the blocks the
/// flagged count against N³ − (N − 2)³ and the misclassified share (F1 for the others).
pub fn format_table(rows: &[Row]) -> String {
    let mut out = String::new();
    let names: Vec<&str> = DetectorChoice::ALL.iter().map(|d| d.name()).collect();
    let _ = writeln!(out, "| shape | points | truth | {} |", names.join(" | "));
    let _ = writeln!(out, "|---|---:|---:|{}", ":---|".repeat(names.len()));
    for r in rows {
        let first = &r.scores[0].tally;
        let cells: Vec<String> = r
            .scores
            .iter()
            .map(|s| {
                let (p, rec) = s.tally.precision_recall();
                let mut cell = format!("P {p:.3} / R {rec:.3}");
                if r.is_block {
                    let share = 100.0 * s.tally.misclassified() as f64 / s.tally.points() as f64;
                    let _ = write!(cell, " ({}/{}, {share:.2} % wrong)", s.tally.flagged(), s.tally.truth());
                } else {
                    let _ = write!(cell, ", F1 {:.3}", s.f1());
                }
                cell
            })
            .collect();
        let _ = writeln!(out, "| {} | {} | {} | {} |", r.shape, first.points(), first.truth(), cells.join(" | "));
    }
    out
}

/// [`detection_rows`] as a Markdown table ([`format_table`]) with the setup in a caption.
pub fn detection_table(quick: bool) -> String {
    let mut out = format!(
        "Surface detectors at their defaults, Δx = 1/64, h = 2Δx, jitter ±{JITTER}Δx per axis; truth = \
         points less than {TRUTH_DEPTH}Δx inside the body's boundary (crates/sph-validate/src/surface_shapes.rs).\n\n"
    );
    out.push_str(&format_table(&detection_rows(quick)));
    out
}
