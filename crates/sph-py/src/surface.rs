//! The engine's surface detectors (`sph_core::surface`) on any point set: the paper's cover
//! vector (Eqs. 12–13) and the two baselines, plus layer peeling. `sphrs/surface.py` gives the
//! functions their Python signatures and documentation.
//!
//! Parameters use the scene file's units (`[simulation.surface]`): r1 and r2 in multiples of
//! h = support_ratio·spacing, the cone angle in degrees. They are checked here in those units,
//! so that a message quotes what the caller wrote.

use crate::arrays::{array1, read_vec3, shape_text};
use crate::errors::value_error;
use glam::Vec3;
use numpy::{AllowTypeChange, PyArray1, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use sph_core::surface::colour_gradient::DEFAULT_FACE_FRACTION;
use sph_core::surface::neighbour_count::DEFAULT_COUNT_FRACTION;
use sph_core::surface::{
    ColourGradientDetector, CoverVectorDetector, CoverVectorParams, Detector, DetectorChoice, NOT_PEELED,
    NeighbourCountDetector, SurfaceClassifier, peel_layers,
};

/// A point set may span at most this many detection radii along an axis. Far beyond any
/// particle set (10⁶ radii is 20 km of 1 cm particles), and it keeps the engine's grid
/// arithmetic (cells per axis, their product) far from integer overflow.
const MAX_SPAN_IN_RADII: f32 = 1.0e6;

/// Detector options as Python passes them (None = the engine's default).
pub struct Options {
    pub detector: String,
    pub support_ratio: f32,
    pub r1: Option<f32>,
    pub r2: Option<f32>,
    pub cone_angle_deg: Option<f32>,
    pub min_neighbours: Option<i64>,
    pub b_tolerance: Option<f32>,
    pub face_fraction: Option<f32>,
    pub count_fraction: Option<f32>,
}

fn check(name: &str, value: f32, ok: bool, valid: &str) -> PyResult<()> {
    if ok { Ok(()) } else { Err(value_error(format!("{name} must be {valid}, got {value}"))) }
}

/// The detector and the radius its neighbour scan uses.
fn build(spacing: f32, o: &Options) -> PyResult<(Detector, f32)> {
    check("spacing", spacing, spacing.is_finite() && spacing > 0.0, "a finite length > 0 (m)")?;
    let ratio = o.support_ratio;
    check("support_ratio", ratio, ratio.is_finite() && ratio > 0.0, "finite and > 0 (h = support_ratio·spacing)")?;
    let h = ratio * spacing;
    let choice = DetectorChoice::ALL.into_iter().find(|c| c.name() == o.detector).ok_or_else(|| {
        let names: Vec<&str> = DetectorChoice::ALL.iter().map(|c| c.name()).collect();
        value_error(format!("detector must be one of {names:?}, got {:?}", o.detector))
    })?;
    // An option of another detector is an error, not silently ignored.
    let only = |given: bool, option: &str, owner: DetectorChoice| -> PyResult<()> {
        if given && choice != owner {
            return Err(value_error(format!(
                "{option} applies to detector=\"{}\" only, not \"{}\"",
                owner.name(),
                choice.name()
            )));
        }
        Ok(())
    };
    let cv = DetectorChoice::CoverVector;
    only(o.r1.is_some(), "r1", cv)?;
    only(o.r2.is_some(), "r2", cv)?;
    only(o.cone_angle_deg.is_some(), "cone_angle_deg", cv)?;
    only(o.min_neighbours.is_some(), "min_neighbours", cv)?;
    only(o.b_tolerance.is_some(), "b_tolerance", cv)?;
    only(o.face_fraction.is_some(), "face_fraction", DetectorChoice::ColourGradient)?;
    only(o.count_fraction.is_some(), "count_fraction", DetectorChoice::NeighbourCount)?;
    let params_error = |e: sph_core::surface::SurfaceParamsError| value_error(e.to_string());
    Ok(match choice {
        DetectorChoice::CoverVector => {
            let defaults = CoverVectorParams::for_support(h);
            let r1 = o.r1.unwrap_or(defaults.r1 / h);
            let r2 = o.r2.unwrap_or(defaults.r2 / h);
            let cone = o.cone_angle_deg.unwrap_or(defaults.phi.to_degrees());
            check("r1", r1, r1.is_finite() && r1 > 0.0, "finite and > 0 (a multiple of h)")?;
            check("r2", r2, r2.is_finite() && r2 >= r1, &format!("finite and ≥ r1 = {r1} (a multiple of h)"))?;
            check("cone_angle_deg", cone, cone > 0.0 && cone < 360.0, "in (0, 360) degrees")?;
            let min_neighbours = match o.min_neighbours {
                None => defaults.min_neighbours,
                Some(m) => u32::try_from(m).map_err(|_| value_error(format!("min_neighbours must be ≥ 0, got {m}")))?,
            };
            let params = CoverVectorParams {
                r1: r1 * h,
                r2: r2 * h,
                phi: cone.to_radians(),
                min_neighbours,
                b_tolerance: o.b_tolerance.unwrap_or(defaults.b_tolerance),
            };
            (Detector::CoverVector(CoverVectorDetector::new(params).map_err(params_error)?), params.r2)
        }
        DetectorChoice::ColourGradient => {
            let fraction = o.face_fraction.unwrap_or(DEFAULT_FACE_FRACTION);
            let d = ColourGradientDetector::new(spacing, h, fraction).map_err(params_error)?;
            (Detector::ColourGradient(d), h)
        }
        DetectorChoice::NeighbourCount => {
            let fraction = o.count_fraction.unwrap_or(DEFAULT_COUNT_FRACTION);
            let d = NeighbourCountDetector::new(spacing, h, fraction).map_err(params_error)?;
            (Detector::NeighbourCount(d), h)
        }
    })
}

/// Checks that the finite points do not span an absurd number of radii (see
/// [`MAX_SPAN_IN_RADII`]).
fn check_span(positions: &[Vec3], radius: f32) -> PyResult<()> {
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for p in positions.iter().filter(|p| p.is_finite()) {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    if lo.x > hi.x {
        return Ok(());
    }
    // In f64: the span of two finite f32 can overflow f32.
    let span = (hi.as_dvec3() - lo.as_dvec3()).max_element();
    if span / radius as f64 > MAX_SPAN_IN_RADII as f64 {
        return Err(value_error(format!(
            "the positions span {span:.3e} m, more than {MAX_SPAN_IN_RADII:.0e} detection radii ({radius:.3e} m): \
             check that spacing is in the positions' units"
        )));
    }
    Ok(())
}

fn read_bodies(bodies: Option<PyArrayLikeDyn<'_, i64, AllowTypeChange>>, n: usize) -> PyResult<Option<Vec<u32>>> {
    let Some(b) = bodies else { return Ok(None) };
    if b.shape() != [n] {
        return Err(value_error(format!(
            "bodies must have shape ({n},), one body id per position; got shape {}",
            shape_text(b.shape())
        )));
    }
    b.as_array()
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            u32::try_from(v).map_err(|_| value_error(format!("bodies[{i}] = {v}: body ids must lie in 0..=4294967295")))
        })
        .collect::<PyResult<Vec<u32>>>()
        .map(Some)
}

/// The inputs of both entry points, read and checked.
fn prepare(
    positions: &PyArrayLikeDyn<'_, f32, AllowTypeChange>,
    spacing: f32,
    options: &Options,
    bodies: Option<PyArrayLikeDyn<'_, i64, AllowTypeChange>>,
) -> PyResult<(Vec<Vec3>, Detector, Option<Vec<u32>>)> {
    let points = read_vec3(positions, "positions", None)?;
    let (detector, radius) = build(spacing, options)?;
    check_span(&points, radius)?;
    let bodies = read_bodies(bodies, points.len())?;
    Ok((points, detector, bodies))
}

/// Surface flags of a point set.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (positions, spacing, detector, support_ratio, r1, r2, cone_angle_deg, min_neighbours, b_tolerance, face_fraction, count_fraction, bodies))]
fn _surface_detect<'py>(
    py: Python<'py>,
    positions: PyArrayLikeDyn<'py, f32, AllowTypeChange>,
    spacing: f32,
    detector: String,
    support_ratio: f32,
    r1: Option<f32>,
    r2: Option<f32>,
    cone_angle_deg: Option<f32>,
    min_neighbours: Option<i64>,
    b_tolerance: Option<f32>,
    face_fraction: Option<f32>,
    count_fraction: Option<f32>,
    bodies: Option<PyArrayLikeDyn<'py, i64, AllowTypeChange>>,
) -> PyResult<Bound<'py, PyArray1<bool>>> {
    let options = Options {
        detector,
        support_ratio,
        r1,
        r2,
        cone_angle_deg,
        min_neighbours,
        b_tolerance,
        face_fraction,
        count_fraction,
    };
    let (points, mut detector, bodies) = prepare(&positions, spacing, &options, bodies)?;
    let flags = py.detach(|| {
        let mut flags = vec![false; points.len()];
        detector.classify(&points, bodies.as_deref(), &mut flags);
        flags
    });
    Ok(array1(py, flags))
}

/// Surface layer of each point (Fig. 6).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (positions, spacing, max_layers, detector, support_ratio, r1, r2, cone_angle_deg, min_neighbours, b_tolerance, face_fraction, count_fraction, bodies))]
fn _surface_layers<'py>(
    py: Python<'py>,
    positions: PyArrayLikeDyn<'py, f32, AllowTypeChange>,
    spacing: f32,
    max_layers: u32,
    detector: String,
    support_ratio: f32,
    r1: Option<f32>,
    r2: Option<f32>,
    cone_angle_deg: Option<f32>,
    min_neighbours: Option<i64>,
    b_tolerance: Option<f32>,
    face_fraction: Option<f32>,
    count_fraction: Option<f32>,
    bodies: Option<PyArrayLikeDyn<'py, i64, AllowTypeChange>>,
) -> PyResult<Bound<'py, PyArray1<u32>>> {
    let options = Options {
        detector,
        support_ratio,
        r1,
        r2,
        cone_angle_deg,
        min_neighbours,
        b_tolerance,
        face_fraction,
        count_fraction,
    };
    let (points, mut detector, bodies) = prepare(&positions, spacing, &options, bodies)?;
    let layers = py.detach(|| peel_layers(&mut detector, &points, bodies.as_deref(), max_layers));
    Ok(array1(py, layers))
}

/// Registers the functions and constants.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_surface_detect, m)?)?;
    m.add_function(wrap_pyfunction!(_surface_layers, m)?)?;
    m.add("NOT_PEELED", NOT_PEELED)?;
    let names: Vec<&str> = DetectorChoice::ALL.iter().map(|c| c.name()).collect();
    m.add("DETECTORS", names)?;
    Ok(())
}
