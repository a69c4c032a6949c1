//! Surface particle detection: which particles form the free surface of a particle set.
//!
//! The method is the paper's (Yang et al. 2016 §4.3; docs/surface.md). For each particle i the
//! *cover vector* (Eq. 12)
//!
//! ```text
//! b_i = Σ_{j: 0 < |x_i − x_j| < R1} (x_i − x_j) / |x_i − x_j|
//! ```
//!
//! sums the unit vectors from the neighbours to i, so it points to the side where neighbours
//! are missing. Particle i is *interior* if some neighbour j with |x_j − x_i| < R2 lies in the
//! scan cone around b_i, angle(x_j − x_i, b_i) ≤ φ/2 (Eq. 13): something covers the open side.
//! Otherwise it is a *surface* particle. Defaults: R1 = 0.95h, R2 = 1.1h, φ = π/2.
//!
//! Why R1 < h < R2: with h = 2Δx the cover radius R1 = 1.9Δx takes exactly the 26 particles of
//! the 3×3×3 lattice block around i (|o| ≤ √3Δx = 1.73Δx) and none of the 6 at 2Δx, which sit
//! exactly at the kernel support h, where a perfect lattice's rounding would decide membership;
//! b_i stays a property of the nearest shell. The scan radius R2 = 2.2Δx reaches one shell
//! further (the 6 at 2Δx, still clear of √5Δx = 2.24Δx), so the cone can find a cover that the
//! sum of Eq. 12 does not count: a particle beside a vacancy has b_i pointing into the hole and
//! finds the particle 2Δx away straight along b_i, and disorder that pushes a covering
//! neighbour just past R1 does not open the surface. Both radii keep a margin from every
//! lattice distance; the cone angle needs a rounding slack instead ([`cover_vector`]).
//!
//! Two choices the paper leaves open (see [`cover_vector`]): |b_i| below a small tolerance
//! means a fully surrounded particle and is interior, and a particle with fewer than
//! `min_neighbours` neighbours within R1 is surface (that also covers sheets and filaments,
//! whose middle particles have b_i = 0 without being covered).
//!
//! Two baselines the paper argues against share the interface: [`colour_gradient`] (large
//! |∇c|) and [`neighbour_count`] (few neighbours). [`peel_layers`] applies any detector layer by
//! layer (the paper's Fig. 6). Every detector optionally restricts neighbours to the particle's
//! own body, so two touching bodies each keep their surface.
//!
//! Each detector keeps a cell sort of the positions (a [`UniformGrid`] and a [`CellSort`]) and
//! the sorted copies between calls, so that a call on no more particles, spread over no more
//! grid cells, than an earlier one allocates nothing in this module.

pub mod colour_gradient;
pub mod cover_vector;
pub mod layers;
pub mod neighbour_count;

pub use colour_gradient::ColourGradientDetector;
pub use cover_vector::{CoverVectorDetector, CoverVectorParams};
pub use layers::{NOT_PEELED, peel_layers};
pub use neighbour_count::NeighbourCountDetector;

use crate::neighbours::grid::{CellSort, UniformGrid};
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// Largest support-to-spacing ratio h/Δx the lattice-calibrated baselines accept: their
/// thresholds come from a lattice sum over (2h/Δx + 1)³ sites, and SPH uses h of 2–4 Δx.
pub const MAX_SUPPORT_RATIO: f32 = 16.0;

/// Classifies each particle of a set as surface (`true`) or interior (`false`).
pub trait SurfaceClassifier {
    /// The detector's name as written in scene files (`cover_vector`, …).
    fn name(&self) -> &'static str;

    /// Writes `surface[i]` for every `positions[i]`. With `bodies`, only particles of the same
    /// body id count as neighbours. Non-finite positions have no neighbours and are surface.
    ///
    /// # Panics
    ///
    /// If `surface` (or `bodies`, when given) is not as long as `positions`.
    fn classify(&mut self, positions: &[Vec3], bodies: Option<&[u32]>, surface: &mut [bool]);
}

/// Which detector to use, by its scene-file name.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DetectorChoice {
    /// The paper's cover vector and scan cone (Eqs. 12–13).
    #[default]
    CoverVector,
    /// Baseline: |∇c| above a fraction of a flat lattice face's value.
    ColourGradient,
    /// Baseline: fewer neighbours within h than a fraction of the full lattice's count.
    NeighbourCount,
}

impl DetectorChoice {
    /// Every choice, in the order of the comparison tables.
    pub const ALL: [DetectorChoice; 3] =
        [DetectorChoice::CoverVector, DetectorChoice::ColourGradient, DetectorChoice::NeighbourCount];

    /// The name used in scene files.
    pub fn name(self) -> &'static str {
        match self {
            DetectorChoice::CoverVector => "cover_vector",
            DetectorChoice::ColourGradient => "colour_gradient",
            DetectorChoice::NeighbourCount => "neighbour_count",
        }
    }

    /// The detector with its default parameters for particle spacing `dx` and kernel support
    /// `h` (the cover vector only needs `h`; the baselines calibrate on a lattice of `dx`).
    pub fn build(self, dx: f32, h: f32) -> Result<Detector, SurfaceParamsError> {
        Ok(match self {
            DetectorChoice::CoverVector => {
                Detector::CoverVector(CoverVectorDetector::new(CoverVectorParams::for_support(h))?)
            }
            DetectorChoice::ColourGradient => Detector::ColourGradient(ColourGradientDetector::for_lattice(dx, h)?),
            DetectorChoice::NeighbourCount => Detector::NeighbourCount(NeighbourCountDetector::for_lattice(dx, h)?),
        })
    }
}

/// A detector of any kind, dispatched without boxing.
#[derive(Clone, Debug)]
pub enum Detector {
    /// See [`CoverVectorDetector`].
    CoverVector(CoverVectorDetector),
    /// See [`ColourGradientDetector`].
    ColourGradient(ColourGradientDetector),
    /// See [`NeighbourCountDetector`].
    NeighbourCount(NeighbourCountDetector),
}

impl SurfaceClassifier for Detector {
    fn name(&self) -> &'static str {
        match self {
            Detector::CoverVector(d) => d.name(),
            Detector::ColourGradient(d) => d.name(),
            Detector::NeighbourCount(d) => d.name(),
        }
    }

    fn classify(&mut self, positions: &[Vec3], bodies: Option<&[u32]>, surface: &mut [bool]) {
        match self {
            Detector::CoverVector(d) => d.classify(positions, bodies, surface),
            Detector::ColourGradient(d) => d.classify(positions, bodies, surface),
            Detector::NeighbourCount(d) => d.classify(positions, bodies, surface),
        }
    }
}

/// A detector parameter that cannot work, with the value that was given.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SurfaceParamsError {
    /// A length (radius, spacing, support) that is zero, negative or not finite.
    #[error("{name} must be a finite length > 0, got {value}")]
    NonPositiveLength {
        /// Which parameter.
        name: &'static str,
        /// The value given.
        value: f32,
    },
    /// The scan radius is shorter than the cover radius.
    #[error("r2 = {r2} must be at least r1 = {r1}: the scan cone has to reach past the neighbours that define b")]
    ScanInsideCover {
        /// Cover radius R1.
        r1: f32,
        /// Scan radius R2.
        r2: f32,
    },
    /// The cone's opening angle is outside (0, 2π).
    #[error("phi = {0} must lie in (0, 2π) radians (the paper uses π/2)")]
    ConeAngle(f32),
    /// A tolerance or threshold fraction that is negative or not finite.
    #[error("{name} must be finite and ≥ 0, got {value}")]
    Negative {
        /// Which parameter.
        name: &'static str,
        /// The value given.
        value: f32,
    },
    /// A threshold fraction that is not a finite positive number.
    #[error("{name} must be a finite fraction > 0, got {value}")]
    Fraction {
        /// Which parameter.
        name: &'static str,
        /// The value given.
        value: f32,
    },
    /// h/Δx outside (1, [`MAX_SUPPORT_RATIO`]]: a lattice of spacing Δx has no neighbour
    /// within h ≤ Δx, and a huge ratio makes the calibration sum enormous.
    #[error("h/dx = {ratio} must lie in (1, {MAX_SUPPORT_RATIO}] for a lattice calibration")]
    SupportRatio {
        /// h / Δx as given.
        ratio: f32,
    },
}

/// `Ok` for a finite positive length.
pub(crate) fn check_length(name: &'static str, value: f32) -> Result<(), SurfaceParamsError> {
    if value.is_finite() && value > 0.0 { Ok(()) } else { Err(SurfaceParamsError::NonPositiveLength { name, value }) }
}

/// `Ok` for a spacing and support the lattice calibration can use.
pub(crate) fn check_lattice(dx: f32, h: f32) -> Result<(), SurfaceParamsError> {
    check_length("dx", dx)?;
    check_length("h", h)?;
    let ratio = h / dx;
    if ratio > 1.0 && ratio <= MAX_SUPPORT_RATIO { Ok(()) } else { Err(SurfaceParamsError::SupportRatio { ratio }) }
}

/// `Ok` for a finite positive threshold fraction.
pub(crate) fn check_fraction(name: &'static str, value: f32) -> Result<(), SurfaceParamsError> {
    if value.is_finite() && value > 0.0 { Ok(()) } else { Err(SurfaceParamsError::Fraction { name, value }) }
}

/// The particles sorted by grid cell, with their body ids and one output flag each, kept
/// between calls (buffers only grow).
#[derive(Clone, Debug, Default)]
pub(crate) struct SortedScratch {
    grid: Option<UniformGrid>,
    cells: CellSort,
    /// Positions in cell order.
    positions: Vec<Vec3>,
    /// Body ids in cell order (empty without a body restriction).
    bodies: Vec<u32>,
    /// One result per sorted particle, scattered back by [`SortedScratch::scatter`].
    flags: Vec<bool>,
}

/// Read-only view of the sorted particles for one detection pass.
#[derive(Clone, Copy)]
pub(crate) struct Sorted<'a> {
    grid: &'a UniformGrid,
    cells: &'a CellSort,
    /// Positions in cell order.
    pub positions: &'a [Vec3],
    bodies: &'a [u32],
}

impl Sorted<'_> {
    /// Calls `f(j, x_j − x_i)` for every sorted particle j ≠ i of i's body in the cells around
    /// i (a superset of those within the scratch's radius; the caller tests the distance).
    #[inline]
    pub fn for_each_candidate(&self, i: usize, mut f: impl FnMut(usize, Vec3)) {
        let xi = self.positions[i];
        let body = self.bodies.get(i).copied();
        self.cells.for_each_candidate(self.grid, xi, |j| {
            let same_body = match body {
                Some(b) => self.bodies[j] == b,
                None => true,
            };
            if j != i && same_body {
                f(j, self.positions[j] - xi);
            }
        });
    }
}

impl SortedScratch {
    /// Sorts `positions` (and `bodies`) into cells whose scans find every pair within
    /// `radius`, and returns the view and the output flags (one per particle, in cell order).
    ///
    /// # Panics
    ///
    /// If `bodies` is given and not as long as `positions`.
    pub(crate) fn prepare(
        &mut self,
        positions: &[Vec3],
        bodies: Option<&[u32]>,
        radius: f32,
    ) -> (Sorted<'_>, &mut [bool]) {
        if let Some(b) = bodies {
            assert_eq!(b.len(), positions.len(), "one body id per position");
        }
        // Only finite points span the grid: one infinite coordinate would ask for infinitely
        // many cells. The grid clamps the others into its border cells, where their NaN or
        // infinite distances fail every radius test.
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for p in positions.iter().filter(|p| p.is_finite()) {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        if lo.x > hi.x {
            (lo, hi) = (Vec3::ZERO, Vec3::ZERO);
        }
        let grid = self.grid.insert(UniformGrid::new(lo, hi, radius, 2));
        self.cells.sort(grid, positions);
        self.positions.clear();
        self.positions.extend(self.cells.order.iter().map(|&k| positions[k as usize]));
        self.bodies.clear();
        if let Some(b) = bodies {
            self.bodies.extend(self.cells.order.iter().map(|&k| b[k as usize]));
        }
        self.flags.clear();
        self.flags.resize(positions.len(), false);
        let view = Sorted { grid, cells: &self.cells, positions: &self.positions, bodies: &self.bodies };
        (view, &mut self.flags)
    }

    /// order[k] = the caller's index of sorted particle k, for the last prepare.
    pub(crate) fn order(&self) -> &[u32] {
        &self.cells.order
    }

    /// Capacities of the buffers, for the no-allocation tests.
    #[cfg(test)]
    pub(crate) fn capacities(&self) -> [usize; 5] {
        [
            self.cells.cell_start.capacity(),
            self.cells.order.capacity(),
            self.positions.capacity(),
            self.bodies.capacity(),
            self.flags.capacity(),
        ]
    }

    /// Writes the flags of the last [`SortedScratch::prepare`] back in the caller's order.
    ///
    /// # Panics
    ///
    /// If `out` is not as long as the prepared positions.
    pub(crate) fn scatter(&self, out: &mut [bool]) {
        assert_eq!(out.len(), self.flags.len(), "one output flag per position");
        for (&k, &flag) in self.cells.order.iter().zip(&self.flags) {
            out[k as usize] = flag;
        }
    }
}

/// Rows of sorted particles per parallel task: large enough to amortise rayon's task cost
/// over a scan of ~100 candidates each.
pub(crate) const PAR_MIN_LEN: usize = 128;

/// An n_x × n_y × n_z simple-cubic lattice of spacing `dx` from the origin, x fastest (the
/// detectors' unit tests).
#[cfg(test)]
pub(crate) fn test_lattice(n: [i32; 3], dx: f32) -> Vec<Vec3> {
    let mut points = Vec::new();
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                points.push(Vec3::new(i as f32, j as f32, k as f32) * dx);
            }
        }
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn choices_round_trip_through_serde_names() {
        for choice in DetectorChoice::ALL {
            let json = serde_json::to_string(&choice).expect("serialise");
            assert_eq!(json, format!("\"{}\"", choice.name()));
            let back: DetectorChoice = serde_json::from_str(&json).expect("deserialise");
            assert_eq!(back, choice);
            let detector = choice.build(0.01, 0.02).expect("defaults are valid");
            assert_eq!(detector.name(), choice.name());
        }
        assert!(serde_json::from_str::<DetectorChoice>("\"cover\"").is_err());
    }

    #[test]
    fn lattice_calibration_rejects_bad_spacings() {
        for choice in [DetectorChoice::ColourGradient, DetectorChoice::NeighbourCount] {
            assert!(matches!(choice.build(0.0, 0.02), Err(SurfaceParamsError::NonPositiveLength { .. })));
            assert!(matches!(choice.build(0.01, f32::NAN), Err(SurfaceParamsError::NonPositiveLength { .. })));
            assert!(matches!(choice.build(0.02, 0.02), Err(SurfaceParamsError::SupportRatio { .. })));
            assert!(matches!(choice.build(1e-6, 1.0), Err(SurfaceParamsError::SupportRatio { .. })));
        }
    }

    #[test]
    fn every_detector_handles_empty_and_non_finite_input() {
        let positions = [Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 0.0), Vec3::splat(f32::INFINITY)];
        for choice in DetectorChoice::ALL {
            let mut detector = choice.build(0.01, 0.02).expect("defaults are valid");
            detector.classify(&[], None, &mut []);
            let mut surface = [false; 3];
            detector.classify(&positions, None, &mut surface);
            // A particle without neighbours is surface, except for the colour gradient: its
            // |∇c| is 0 there, the baseline's blind spot (colour_gradient module doc).
            let expected = choice != DetectorChoice::ColourGradient;
            assert_eq!(surface, [expected; 3], "{}", choice.name());
        }
    }
}
