//! The paper's surface detector (Yang et al. 2016 §4.3): the cover vector b_i (Eq. 12) points
//! to where neighbours are missing, and particle i is interior if a neighbour within R2 lies
//! in the cone of opening angle φ around b_i (Eq. 13).
//!
//! Two rules the paper leaves implicit, chosen here:
//!
//! - **|b_i| ≈ 0 is interior.** A fully surrounded particle has b_i = 0 up to rounding, and the
//!   cone around a zero vector is undefined. |b_i| is a sum of unit vectors, so it is measured
//!   in "neighbours": at h = 2Δx a particle on a flat lattice face reads 1 + 4/√2 + 4/√3 = 6.14
//!   (its 9 neighbours in the layer below), one missing lattice neighbour reads 1, and the
//!   rounding of 26 f32 unit vectors stays below 1e-5. The default tolerance 0.01 lies orders
//!   of magnitude from both.
//! - **Too few neighbours is surface.** A particle with fewer than `min_neighbours` neighbours
//!   within R1 is surface whatever b_i says. Without it a lone particle (b = 0) and the middle
//!   particles of a flat sheet or a filament (b = 0 by symmetry, nothing covering them across)
//!   would read interior. The default 9 is one more than a lattice sheet gives (3×3 − 1 = 8
//!   within R1 = 1.9Δx) and far below the 26 of the bulk and the 17 of a face, so it changes
//!   nothing in a fluid at h = 2Δx; scale it with (R1/Δx)³ for other ratios.
//!
//! One deviation in arithmetic, none in the parameters: the cone test of Eq. 13 includes the
//! boundary (angle ≤ φ/2), and on a perfect lattice the boundary is hit exactly. Where a
//! curved lattice surface leaves b_i along a lattice diagonal such as (1, 1, 0), the covering
//! neighbours (1, 0, 0) and (0, 1, 0) lie at exactly 45° = φ/2. On lattice spheres of radius
//! 10–18Δx that is 12–14 % of the flagged particles: counted inside they are interior, left
//! out they are surface, and only rounding would choose. The test therefore compares cosines
//! with a slack of [`CONE_COS_SLACK`] (0.006° at 45°), far above f32 rounding and far below
//! any physical angle, so the inclusive boundary of Eq. 13 holds whatever the rounding. The
//! radii need no such care: R1 = 1.9Δx and R2 = 2.2Δx keep a margin from every lattice
//! distance at h = 2Δx (module [`super`]).
//!
//! With these rules the paper's R1, R2 and φ reproduce a block's outer shell exactly, also
//! with ±0.1Δx jitter (tests/surface_detection.rs).

use super::{PAR_MIN_LEN, SortedScratch, SurfaceClassifier, SurfaceParamsError, check_length};
use crate::neighbours::NeighbourList;
use glam::Vec3;
use rayon::prelude::*;
use std::f32::consts::{PI, TAU};

/// Slack on cos(φ/2) in the cone test, so that a neighbour at exactly φ/2 counts as inside
/// whatever the rounding (module doc): 1e-4 in the cosine is 0.006° at φ/2 = 45°, against a
/// rounding error of the dot products near 1e-6.
pub const CONE_COS_SLACK: f32 = 1e-4;

/// Parameters of the cover-vector detector; lengths in scene units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoverVectorParams {
    /// Cover radius R1 of Eq. 12: the neighbours that define b_i.
    pub r1: f32,
    /// Scan radius R2 of Eq. 13: how far the cone looks for a covering neighbour.
    pub r2: f32,
    /// Full opening angle φ of the scan cone, radians, in (0, 2π).
    pub phi: f32,
    /// Fewer neighbours than this within R1 make a particle surface (module doc).
    pub min_neighbours: u32,
    /// |b_i| at or below this (in units of one neighbour's unit vector) means fully
    /// surrounded: interior (module doc).
    pub b_tolerance: f32,
}

impl CoverVectorParams {
    /// The paper's defaults for kernel support `h`: R1 = 0.95h, R2 = 1.1h, φ = π/2, with
    /// `min_neighbours` = 9 and `b_tolerance` = 0.01 (module doc).
    pub fn for_support(h: f32) -> Self {
        Self { r1: 0.95 * h, r2: 1.1 * h, phi: PI / 2.0, min_neighbours: 9, b_tolerance: 0.01 }
    }

    /// `Ok` if the detector can run with these parameters; otherwise what is wrong.
    pub fn validate(&self) -> Result<(), SurfaceParamsError> {
        check_length("r1", self.r1)?;
        check_length("r2", self.r2)?;
        if self.r2 < self.r1 {
            return Err(SurfaceParamsError::ScanInsideCover { r1: self.r1, r2: self.r2 });
        }
        if !(self.phi > 0.0 && self.phi < TAU) {
            return Err(SurfaceParamsError::ConeAngle(self.phi));
        }
        if !(self.b_tolerance.is_finite() && self.b_tolerance >= 0.0) {
            return Err(SurfaceParamsError::Negative { name: "b_tolerance", value: self.b_tolerance });
        }
        Ok(())
    }
}

/// The cover-vector detector with its reusable scratch.
#[derive(Clone, Debug)]
pub struct CoverVectorDetector {
    params: CoverVectorParams,
    scratch: SortedScratch,
    /// b_i in cell order, for [`CoverVectorDetector::cover_vectors`].
    vectors: Vec<Vec3>,
}

impl CoverVectorDetector {
    /// A detector with validated parameters.
    pub fn new(params: CoverVectorParams) -> Result<Self, SurfaceParamsError> {
        params.validate()?;
        Ok(Self { params, scratch: SortedScratch::default(), vectors: Vec::new() })
    }

    /// The parameters in use.
    pub fn params(&self) -> &CoverVectorParams {
        &self.params
    }

    /// Writes b_i of Eq. 12 for every `positions[i]` into `out` (same body only, with
    /// `bodies`): the unnormalised direction towards the uncovered side.
    ///
    /// # Panics
    ///
    /// If `out` (or `bodies`, when given) is not as long as `positions`.
    pub fn cover_vectors(&mut self, positions: &[Vec3], bodies: Option<&[u32]>, out: &mut [Vec3]) {
        assert_eq!(out.len(), positions.len(), "one output vector per position");
        let r1_sq = self.params.r1 * self.params.r1;
        let (sorted, _) = self.scratch.prepare(positions, bodies, self.params.r2);
        self.vectors.clear();
        self.vectors.resize(positions.len(), Vec3::ZERO);
        self.vectors
            .par_iter_mut()
            .with_min_len(PAR_MIN_LEN)
            .enumerate()
            .for_each(|(i, b)| *b = cover(&sorted, i, r1_sq).0);
        for (&k, &b) in self.scratch.order().iter().zip(&self.vectors) {
            out[k as usize] = b;
        }
    }
}

/// b_i of Eq. 12 and the number of neighbours within R1 that make it, for sorted particle i.
#[inline]
fn cover(sorted: &super::Sorted<'_>, i: usize, r1_sq: f32) -> (Vec3, u32) {
    let (mut b, mut count) = (Vec3::ZERO, 0u32);
    sorted.for_each_candidate(i, |_, xji| {
        let r_sq = xji.length_squared();
        // Coincident particles have no direction and cover nothing.
        if r_sq > 0.0 && r_sq < r1_sq {
            // x_i − x_j = −x_ji.
            b -= xji / r_sq.sqrt();
            count += 1;
        }
    });
    (b, count)
}

impl SurfaceClassifier for CoverVectorDetector {
    fn name(&self) -> &'static str {
        "cover_vector"
    }

    fn classify(&mut self, positions: &[Vec3], bodies: Option<&[u32]>, surface: &mut [bool]) {
        assert_eq!(surface.len(), positions.len(), "one output flag per position");
        let test = ConeTest::new(&self.params);
        let (sorted, flags) = self.scratch.prepare(positions, bodies, self.params.r2);
        flags.par_iter_mut().with_min_len(PAR_MIN_LEN).enumerate().for_each(|(i, is_surface)| {
            *is_surface = test.is_surface(&GridOffsets { sorted: &sorted, i });
        });
        self.scratch.scatter(surface);
    }
}

impl CoverVectorDetector {
    /// [`SurfaceClassifier::classify`] from a neighbour list that a simulation already holds
    /// (no grid of its own: the interaction force's R-list, R = kh ≥ R2, serves in every
    /// step). `neighbours` must list, for every particle, at least all others within R2.
    ///
    /// # Panics
    ///
    /// If the list, `surface` (or `bodies`, when given) does not match `positions`.
    pub fn classify_with_list(
        &self,
        positions: &[Vec3],
        neighbours: &NeighbourList,
        bodies: Option<&[u32]>,
        surface: &mut [bool],
    ) {
        assert_eq!(surface.len(), positions.len(), "one output flag per position");
        let test = ConeTest::new(&self.params);
        surface.par_iter_mut().with_min_len(PAR_MIN_LEN).enumerate().for_each(|(i, is_surface)| {
            *is_surface = test.is_surface(&ListOffsets { positions, neighbours, bodies, i });
        });
    }
}

/// The offsets x_j − x_i of particle i's candidate neighbours (a superset of those within R2
/// is fine), from whichever search the caller has.
trait NeighbourOffsets {
    fn for_each(&self, f: impl FnMut(Vec3));
}

/// Candidates from the detector's own cell sort.
struct GridOffsets<'a, 'b> {
    sorted: &'a super::Sorted<'b>,
    i: usize,
}

impl NeighbourOffsets for GridOffsets<'_, '_> {
    #[inline]
    fn for_each(&self, mut f: impl FnMut(Vec3)) {
        self.sorted.for_each_candidate(self.i, |_, xji| f(xji));
    }
}

/// Candidates from a simulation's neighbour list, within the body of i when `bodies` is given.
struct ListOffsets<'a> {
    positions: &'a [Vec3],
    neighbours: &'a NeighbourList,
    bodies: Option<&'a [u32]>,
    i: usize,
}

impl NeighbourOffsets for ListOffsets<'_> {
    #[inline]
    fn for_each(&self, mut f: impl FnMut(Vec3)) {
        let (i, xi) = (self.i, self.positions[self.i]);
        for &j in self.neighbours.neighbours(i) {
            let j = j as usize;
            if self.bodies.is_none_or(|b| b[j] == b[i]) {
                f(self.positions[j] - xi);
            }
        }
    }
}

/// Eqs. 12–13 for one particle, given its neighbours' offsets x_j − x_i.
struct ConeTest {
    params: CoverVectorParams,
    r1_sq: f32,
    r2_sq: f32,
    /// angle(x_ji, b) ≤ φ/2 ⇔ x_ji·b ≥ |x_ji||b| cos(φ/2), since cos falls on [0, π].
    cos_half: f32,
}

impl ConeTest {
    fn new(p: &CoverVectorParams) -> Self {
        Self { params: *p, r1_sq: p.r1 * p.r1, r2_sq: p.r2 * p.r2, cos_half: (0.5 * p.phi).cos() - CONE_COS_SLACK }
    }

    /// Whether the particle whose candidate neighbours are `neighbours` is surface.
    #[inline]
    fn is_surface(&self, neighbours: &impl NeighbourOffsets) -> bool {
        let (mut b, mut count) = (Vec3::ZERO, 0u32);
        neighbours.for_each(|xji| {
            let r_sq = xji.length_squared();
            // Coincident particles have no direction and cover nothing; x_i − x_j = −x_ji.
            if r_sq > 0.0 && r_sq < self.r1_sq {
                b -= xji / r_sq.sqrt();
                count += 1;
            }
        });
        if count < self.params.min_neighbours {
            return true;
        }
        let b_len = b.length();
        if b_len <= self.params.b_tolerance {
            return false;
        }
        let mut covered = false;
        neighbours.for_each(|xji| {
            let r_sq = xji.length_squared();
            covered |= r_sq > 0.0 && r_sq < self.r2_sq && xji.dot(b) >= self.cos_half * r_sq.sqrt() * b_len;
        });
        !covered
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DX: f32 = 0.01;
    const H: f32 = 2.0 * DX;

    fn detector() -> CoverVectorDetector {
        CoverVectorDetector::new(CoverVectorParams::for_support(H)).expect("defaults are valid")
    }

    fn lattice(n: [i32; 3]) -> Vec<Vec3> {
        crate::surface::test_lattice(n, DX)
    }

    fn classify(positions: &[Vec3]) -> Vec<bool> {
        let mut surface = vec![false; positions.len()];
        detector().classify(positions, None, &mut surface);
        surface
    }

    #[test]
    fn a_simulation_neighbour_list_gives_the_same_flags() {
        use crate::neighbours::grid::{CellSort, UniformGrid};
        // A jittered 12³ block cut by a sphere: faces, edges, a curved part and disorder.
        let mut state = 7u64;
        let points: Vec<Vec3> = lattice([12, 12, 12])
            .into_iter()
            .filter(|p| (*p - Vec3::splat(0.11)).length() < 0.075)
            .map(|p| {
                p + 0.15
                    * DX
                    * Vec3::new(
                        crate::rng::unit(&mut state),
                        crate::rng::unit(&mut state),
                        crate::rng::unit(&mut state),
                    )
                    - Vec3::splat(0.075 * DX)
            })
            .collect();
        let radius = 1.4 * H;
        let grid = UniformGrid::new(Vec3::splat(-0.05), Vec3::splat(0.2), radius, 2);
        let mut cells = CellSort::default();
        cells.sort(&grid, &points);
        let sorted: Vec<Vec3> = cells.order.iter().map(|&o| points[o as usize]).collect();
        let mut list = NeighbourList::default();
        list.build_indices(&sorted, &sorted, &cells, &grid, radius, true);
        let bodies: Vec<u32> = sorted.iter().map(|p| (p.x > 0.11) as u32).collect();
        for b in [None, Some(bodies.as_slice())] {
            let (mut from_grid, mut from_list) = (vec![false; sorted.len()], vec![true; sorted.len()]);
            let mut d = detector();
            d.classify(&sorted, b, &mut from_grid);
            d.classify_with_list(&sorted, &list, b, &mut from_list);
            let surface = from_grid.iter().filter(|s| **s).count();
            assert!(surface > 100 && surface < sorted.len(), "{surface} of {}", sorted.len());
            assert_eq!(from_grid, from_list, "with bodies: {}", b.is_some());
        }
    }

    #[test]
    fn a_lone_particle_and_a_pair_are_surface() {
        assert_eq!(classify(&[Vec3::ONE]), [true]);
        assert_eq!(classify(&[Vec3::ZERO, Vec3::X * DX]), [true, true]);
    }

    #[test]
    fn the_centre_of_a_full_3x3x3_block_is_interior_and_the_rest_surface() {
        let block = lattice([3, 3, 3]);
        let surface = classify(&block);
        for (i, s) in surface.iter().enumerate() {
            assert_eq!(*s, i != 13, "particle {i}");
        }
    }

    #[test]
    fn b_points_outward_on_a_face_and_vanishes_inside() {
        let block = lattice([5, 5, 5]);
        let mut b = vec![Vec3::ZERO; block.len()];
        detector().cover_vectors(&block, None, &mut b);
        let at = |i: i32, j: i32, k: i32| b[(i + 5 * (j + 5 * k)) as usize];
        // Top face centre: the 9 neighbours of the layer below, 1 + 4/√2 + 4/√3 along +z.
        let face = at(2, 2, 4);
        let expected = 1.0 + 4.0 / 2f32.sqrt() + 4.0 / 3f32.sqrt();
        assert!((face - Vec3::Z * expected).length() < 1e-4, "{face}");
        assert!(at(2, 2, 2).length() < 1e-5, "{}", at(2, 2, 2));
        // The −x face points along −x.
        assert!(at(0, 2, 2).normalize().dot(-Vec3::X) > 0.9999);
        // An edge points between its two faces.
        let edge = at(4, 2, 4).normalize();
        assert!((edge - Vec3::new(1.0, 0.0, 1.0).normalize()).length() < 1e-4, "{edge}");
    }

    #[test]
    fn sheets_and_filaments_are_surface_although_b_vanishes() {
        // Middle of a 5×5 sheet and of a 5-particle line: b = 0 by symmetry.
        let sheet = lattice([5, 5, 1]);
        assert!(classify(&sheet).iter().all(|&s| s));
        let line = lattice([5, 1, 1]);
        assert!(classify(&line).iter().all(|&s| s));
    }

    #[test]
    fn a_covering_particle_in_the_cone_makes_interior() {
        // A face particle with one extra particle right above it is covered...
        let mut block = lattice([3, 3, 2]);
        let top = 4 + 9; // (1, 1, 1)
        assert!(classify(&block)[top]);
        block.push(Vec3::new(1.0, 1.0, 2.0) * DX);
        assert!(!classify(&block)[top]);
        // ...but not when it sits outside the cone (60° from the normal).
        let last = block.len() - 1;
        let side = Vec3::new(1.0 + 3f32.sqrt() / 2.0 * 1.5, 1.0, 1.0 + 0.75) * DX;
        block[last] = side;
        assert!(classify(&block)[top]);
    }

    #[test]
    fn a_neighbour_exactly_on_the_cone_boundary_covers() {
        // Symmetric under x ↔ y and z → −z, so b ∝ (1, 1, 0) and the neighbours (1, 0, 0) and
        // (0, 1, 0) lie at exactly 45° = φ/2; nothing else is inside the cone.
        let offsets = [
            [1, 0, 0],
            [0, 1, 0],
            [-1, 0, 0],
            [0, -1, 0],
            [-1, -1, 0],
            [0, 0, 1],
            [0, 0, -1],
            [-1, 0, 1],
            [-1, 0, -1],
            [0, -1, 1],
            [0, -1, -1],
        ];
        let origin = Vec3::new(0.37, -0.21, 0.05);
        let mut points = vec![origin];
        points.extend(offsets.iter().map(|o| origin + Vec3::new(o[0] as f32, o[1] as f32, o[2] as f32) * DX));
        let mut b = vec![Vec3::ZERO; points.len()];
        detector().cover_vectors(&points, None, &mut b);
        assert!((b[0].normalize() - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-5, "{}", b[0]);
        assert!(!classify(&points)[0], "Eq. 13 includes the boundary angle");
        let narrower = CoverVectorParams { phi: 2.0 * 44f32.to_radians(), ..CoverVectorParams::for_support(H) };
        let mut surface = vec![false; points.len()];
        CoverVectorDetector::new(narrower).expect("valid").classify(&points, None, &mut surface);
        assert!(surface[0], "a 44° half-angle leaves the diagonal open");
    }

    #[test]
    fn the_scan_reaches_past_a_vacancy() {
        // The centre of a 5³ block with its +z neighbour missing: b points into the hole, and
        // with a 30° half-angle only the particle 2Δx straight above covers it, which the
        // scan radius R2 = 2.2Δx reaches and R2 = R1 = 1.9Δx does not.
        let mut block = lattice([5, 5, 5]);
        block.remove(2 + 5 * (2 + 5 * 3));
        let centre = 2 + 5 * (2 + 5 * 2);
        let narrow = CoverVectorParams { phi: 2.0 * 30f32.to_radians(), ..CoverVectorParams::for_support(H) };
        let mut surface = vec![false; block.len()];
        CoverVectorDetector::new(narrow).expect("valid").classify(&block, None, &mut surface);
        assert!(!surface[centre]);
        let short = CoverVectorParams { r2: narrow.r1, ..narrow };
        CoverVectorDetector::new(short).expect("valid").classify(&block, None, &mut surface);
        assert!(surface[centre]);
    }

    #[test]
    fn body_restriction_ignores_other_bodies() {
        let block = lattice([3, 3, 3]);
        let mut bodies = vec![0u32; block.len()];
        // The +x layer belongs to another body: the centre loses its cover on that side.
        for (p, b) in block.iter().zip(&mut bodies) {
            if p.x > 1.5 * DX {
                *b = 1;
            }
        }
        let mut surface = vec![false; block.len()];
        let mut d = detector();
        d.classify(&block, None, &mut surface);
        assert!(!surface[13]);
        d.classify(&block, Some(&bodies), &mut surface);
        assert!(surface[13]);
    }

    #[test]
    fn params_validation_names_the_problem() {
        let ok = CoverVectorParams::for_support(H);
        assert_eq!(ok.validate(), Ok(()));
        let bad = |f: fn(&mut CoverVectorParams)| {
            let mut p = ok;
            f(&mut p);
            p.validate().expect_err("should be rejected")
        };
        assert!(matches!(bad(|p| p.r1 = 0.0), SurfaceParamsError::NonPositiveLength { name: "r1", .. }));
        assert!(matches!(bad(|p| p.r1 = -1.0), SurfaceParamsError::NonPositiveLength { name: "r1", .. }));
        assert!(matches!(bad(|p| p.r2 = f32::INFINITY), SurfaceParamsError::NonPositiveLength { name: "r2", .. }));
        assert!(matches!(bad(|p| p.r2 = 0.5 * p.r1), SurfaceParamsError::ScanInsideCover { .. }));
        assert!(matches!(bad(|p| p.phi = 0.0), SurfaceParamsError::ConeAngle(_)));
        assert!(matches!(bad(|p| p.phi = TAU), SurfaceParamsError::ConeAngle(_)));
        assert!(matches!(bad(|p| p.phi = f32::NAN), SurfaceParamsError::ConeAngle(_)));
        assert!(matches!(bad(|p| p.b_tolerance = -1.0), SurfaceParamsError::Negative { .. }));
        assert!(CoverVectorDetector::new(CoverVectorParams { r2: 0.0, ..ok }).is_err());
        let message = bad(|p| p.r2 = 0.5 * p.r1).to_string();
        assert!(message.contains("r2") && message.contains("r1"), "{message}");
    }

    #[test]
    fn repeated_calls_reuse_the_scratch() {
        let block = lattice([6, 6, 6]);
        let mut d = detector();
        let mut first = vec![false; block.len()];
        d.classify(&block, None, &mut first);
        let capacity = d.scratch.capacities();
        let mut second = vec![true; block.len()];
        d.classify(&block, None, &mut second);
        assert_eq!(first, second);
        assert_eq!(d.scratch.capacities(), capacity, "a second call of the same size must not grow a buffer");
        assert_eq!(first.iter().filter(|&&s| s).count(), 6 * 6 * 6 - 4 * 4 * 4);
    }
}
