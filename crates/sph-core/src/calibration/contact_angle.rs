//! The measured wetting calibration: the contact angle this simulator produces against
//! c_σβ/c_ββ, for [`super::wetting::WettingRelation::Measured`]
//! (docs/interaction.md#contact-angles: where neither analytic relation holds within ±5°,
//! `contact_angle_deg` uses the measured curve).
//!
//! The data is the contact-angle sweep itself (`contact_angle.csv` beside this file, the
//! raw runs of `cargo run --release --example validate -- contact`, with the commands in its
//! header), not a fit to it: per ratio the angle is the mean of the advancing and receding
//! runs' cap and sphere fits, the angles are made monotone in the ratio by pooling adjacent
//! violators (a stronger adhesion never wets less), and the curve is piecewise linear in
//! (c_σβ/c_ββ, cos θ) between the pooled points. It starts at no adhesion (ratio 0, where the
//! drop leaves the plate: 180°) and ends at the strongest adhesion swept (1.2: the drops still
//! bead there, at 25°, where the vacuum relation has long reached full wetting). Past
//! either end it continues linearly, so a cosine beyond ±1 still says how far past full or no
//! wetting the coefficients are, as the analytic relations' cosines do.
//!
//! The sweep ran with one interaction set-up; [`CONDITIONS`] names it, and a scene with another
//! (kernel, shape, k or h/Δx) converts its contact angles with the vacuum relation instead, with a
//! warning at load (the wall stand-off behind the measured offset depends on the shape of the
//! force, docs/validation.md).

use std::sync::OnceLock;

use super::InteractionSetup;
use crate::interaction::InteractionModel;
use crate::kernels::KernelChoice;

/// The set-up the shipped calibration was measured with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CalibrationConditions {
    /// `simulation.kernel`.
    pub kernel: KernelChoice,
    /// `simulation.interaction_model`.
    pub model: InteractionModel,
    /// `simulation.interaction_ratio`, k in R = k·h.
    pub interaction_ratio: f32,
    /// `simulation.support_ratio`, h/Δx.
    pub support_ratio: f32,
    /// `simulation.boundary`.
    pub boundary: crate::wall::BoundaryMethod,
}

/// The conditions of `contact_angle.csv`: the scene defaults, except the cubic-spline
/// kernel that surface-tension scenes use (docs/interaction.md).
pub const CONDITIONS: CalibrationConditions = CalibrationConditions {
    kernel: KernelChoice::Cubic,
    model: InteractionModel::Cosine,
    interaction_ratio: 1.4,
    support_ratio: 2.0,
    boundary: crate::wall::BoundaryMethod::Particles,
};

/// The conditions of `contact_angle_smooth.csv`: those of [`CONDITIONS`] on smooth walls.
pub const CONDITIONS_SMOOTH: CalibrationConditions =
    CalibrationConditions { boundary: crate::wall::BoundaryMethod::Smooth, ..CONDITIONS };

/// The asked angles that `validate -- starts` measured within ±5° of the asked, in the mean of
/// a flat sheet, a hemisphere and a column, on smooth walls without agitation, at every drop
/// damping (docs/validation.md, "Smooth walls"); scenes asking for angles outside get a
/// warning. 140° holds too, but only for a well-damped drop (Oh ≈ 0.2): a less damped one
/// retracting to it jumps off the plate.
pub const VALIDATED_SMOOTH_DEG: (f32, f32) = (60.0, 130.0);

/// The fraction of the capillary step √(ρ0Δx³/(2πγ)) at which both wetting calibrations were
/// measured (Δt = 2 ms for the drop of Δx = 1 cm and c_ββ = −1400).
pub const CALIBRATED_CAPILLARY_FRACTION: f64 = 0.16;

/// Up to this fraction of the capillary step an asked angle comes out as at the calibration's
/// step: a hemisphere on a smooth wall asked 90° reads 90.7°–90.8° from 0.08 to 0.29 of it, but
/// at 0.33 every asked angle from 70° to 110° reads about 20° too wetting, and at 0.49 the
/// drops break up (docs/validation.md, "Smooth walls").
pub const HOLDS_TO_CAPILLARY_FRACTION: f64 = 0.29;

/// The largest fraction of the capillary step an adaptive step takes in a scene that asks for
/// contact angles (0.5 without them): within [`HOLDS_TO_CAPILLARY_FRACTION`], with a margin.
pub const ADAPTIVE_CAPILLARY_FRACTION: f64 = 0.2;

/// The asked angles that `validate -- contact --angles 40,50,55,60,80,100,120,140` measured
/// within ±5° of the asked (docs/validation.md). Scenes asking for angles outside get a
/// warning.
pub const VALIDATED_DEG: (f32, f32) = (40.0, 140.0);

/// Below this asked angle (c_σβ/c_ββ ≥ 0.85) the sweep and its check ran on a plate with wall
/// friction [`VALIDATION_WALL_VISCOSITY`]: without it, the strong vibration those ratios need
/// made the flat start run away along the plate (Algorithm 1 evaluates the adhesion at
/// predicted positions, which gives a sliding particle a negative friction). Scenes asking for
/// such angles on a frictionless solid get a warning.
pub const WALL_FRICTION_BELOW_DEG: f32 = 60.0;

/// The plate's `viscosity` (m²/s) in the strongly adhesive part of the sweep.
pub const VALIDATION_WALL_VISCOSITY: f32 = 1e-3;

impl CalibrationConditions {
    /// Whether `setup` is these conditions; if not, what differs, as a sentence part.
    pub fn check(&self, setup: &InteractionSetup) -> Result<(), String> {
        let differences = self.differences(setup);
        if differences.is_empty() {
            return Ok(());
        }
        Err(format!(
            "the measured wetting calibration was made with {}, and this scene has {}",
            self.describe(),
            differences.join(", ")
        ))
    }

    /// The settings as a scene file spells them.
    pub fn describe(&self) -> String {
        format!(
            "kernel = \"{}\", interaction_model = \"{}\", interaction_ratio = {}, support_ratio = {}, boundary = \"{}\"",
            self.kernel.name(),
            self.model.name(),
            self.interaction_ratio,
            self.support_ratio,
            self.boundary.name()
        )
    }

    /// The settings of `setup` that differ from these, as a scene file spells them.
    pub fn differences(&self, setup: &InteractionSetup) -> Vec<String> {
        let sim = setup;
        let mut differences = Vec::new();
        if sim.kernel != self.kernel {
            differences.push(format!("kernel = \"{}\"", sim.kernel.name()));
        }
        if sim.interaction_model != self.model {
            differences.push(format!("interaction_model = \"{}\"", sim.interaction_model.name()));
        }
        if (sim.interaction_ratio - self.interaction_ratio).abs() > 1e-4 {
            differences.push(format!("interaction_ratio = {}", sim.interaction_ratio));
        }
        if (sim.support_ratio - self.support_ratio).abs() > 1e-4 {
            differences.push(format!("support_ratio = {}", sim.support_ratio));
        }
        if sim.boundary != self.boundary {
            differences.push(format!("boundary = \"{}\"", sim.boundary.name()));
        }
        differences
    }
}

/// One run of a contact-angle sweep: c_σβ/c_ββ, which start (receding: taller than expected,
/// else advancing: flatter), and the cap and sphere-fit angles in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepRun {
    pub ratio: f64,
    pub receding: bool,
    pub cap_deg: f64,
    pub sphere_deg: f64,
}

/// A sweep's runs from its CSV: lines `ratio,start,cap_deg,sphere_deg` (start `advancing` or
/// `receding`), a header line and `#` comments; at most one run per ratio and start.
pub fn parse_sweep(text: &str) -> Result<Vec<SweepRun>, String> {
    let mut runs: Vec<SweepRun> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || line.starts_with("ratio,") {
            continue;
        }
        let at = || format!("contact calibration, line {}", n + 1);
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let [ratio, start, cap, sphere] = fields[..] else {
            return Err(format!("{}: expected ratio,start,cap_deg,sphere_deg, got {line:?}", at()));
        };
        let number = |s: &str| s.parse::<f64>().map_err(|_| format!("{}: {s:?} is not a number", at()));
        let (ratio, cap_deg, sphere_deg) = (number(ratio)?, number(cap)?, number(sphere)?);
        let receding = match start {
            "advancing" => false,
            "receding" => true,
            _ => return Err(format!("{}: start must be advancing or receding, got {start:?}", at())),
        };
        if runs.iter().any(|r| r.ratio == ratio && r.receding == receding) {
            return Err(format!("{}: a second {start} run for ratio {ratio}", at()));
        }
        runs.push(SweepRun { ratio, receding, cap_deg, sphere_deg });
    }
    Ok(runs)
}

/// Per ratio, in order of first appearance: the [advancing, receding] angle, each the mean of
/// its run's cap and sphere fit (None where that start has no run).
pub fn angles_per_ratio(runs: &[SweepRun]) -> Vec<(f64, [Option<f64>; 2])> {
    let mut out: Vec<(f64, [Option<f64>; 2])> = Vec::new();
    for run in runs {
        let angle = Some(0.5 * (run.cap_deg + run.sphere_deg));
        match out.iter_mut().find(|(r, _)| *r == run.ratio) {
            Some((_, angles)) => angles[run.receding as usize] = angle,
            None => {
                let mut angles = [None, None];
                angles[run.receding as usize] = angle;
                out.push((run.ratio, angles));
            }
        }
    }
    out
}

/// cos θ against c_σβ/c_ββ, strictly increasing in both, from (0, −1) to the last ratio swept.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactCalibration {
    ratios: Vec<f64>,
    cosines: Vec<f64>,
}

const SHIPPED_CSV: &str = include_str!("contact_angle.csv");
const SHIPPED_SMOOTH_CSV: &str = include_str!("contact_angle_smooth.csv");

/// The calibration shipped with sphrs (particle walls).
pub fn shipped() -> &'static ContactCalibration {
    static CALIBRATION: OnceLock<ContactCalibration> = OnceLock::new();
    CALIBRATION.get_or_init(|| {
        // A unit test parses the same text, so this cannot fail in a released build.
        ContactCalibration::from_sweep_csv(SHIPPED_CSV).expect("the shipped contact_angle.csv is valid")
    })
}

/// The calibration of smooth walls (`simulation.boundary = "smooth"`): drops left alone, no
/// kicks, no plate friction (docs/validation.md, "Smooth walls").
pub fn shipped_smooth() -> &'static ContactCalibration {
    static CALIBRATION: OnceLock<ContactCalibration> = OnceLock::new();
    CALIBRATION.get_or_init(|| {
        ContactCalibration::from_sweep_csv(SHIPPED_SMOOTH_CSV).expect("the shipped contact_angle_smooth.csv is valid")
    })
}

impl ContactCalibration {
    /// From a sweep's CSV ([`parse_sweep`]). A ratio counts where both starts have a finite
    /// angle (a NaN is a drop that left the plate or broke up); those must be above 0.
    pub fn from_sweep_csv(text: &str) -> Result<Self, String> {
        let runs = angles_per_ratio(&parse_sweep(text)?);
        let mut points: Vec<(f64, f64)> = runs
            .into_iter()
            .filter_map(|(ratio, angles)| match angles {
                [Some(a), Some(r)] if a.is_finite() && r.is_finite() => {
                    Some((ratio, (0.5 * (a + r)).to_radians().cos()))
                }
                _ => None,
            })
            .collect();
        if let Some((ratio, _)) = points.iter().find(|(r, _)| r.is_nan() || *r <= 0.0) {
            return Err(format!(
                "contact calibration: ratio {ratio} has an angle, but the curve starts at ratio 0 (no adhesion: 180°)"
            ));
        }
        if points.len() < 2 {
            return Err("contact calibration: fewer than two ratios with both starts measured".into());
        }
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let pooled = pool_adjacent_violators(&points);
        let mut ratios = vec![0.0];
        let mut cosines = vec![-1.0];
        for (r, c) in pooled {
            ratios.push(r);
            cosines.push(c);
        }
        let strictly_increasing = |v: &[f64]| v.windows(2).all(|w| w[0] < w[1]);
        if !strictly_increasing(&ratios) || !strictly_increasing(&cosines) {
            return Err("contact calibration: a measured angle of exactly 180° leaves no room for the end point".into());
        }
        Ok(Self { ratios, cosines })
    }

    /// cos θ at c_σβ/c_ββ = `ratio` (beyond ±1 outside [0, 1]).
    pub fn cosine(&self, ratio: f64) -> f64 {
        interpolate(&self.ratios, &self.cosines, ratio)
    }

    /// The c_σβ/c_ββ that gives cos θ = `cosine`.
    pub fn ratio(&self, cosine: f64) -> f64 {
        interpolate(&self.cosines, &self.ratios, cosine)
    }

    /// The curve's points (c_σβ/c_ββ, θ in degrees), end points included.
    pub fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.ratios.iter().zip(&self.cosines).map(|(&r, &c)| (r, c.clamp(-1.0, 1.0).acos().to_degrees()))
    }
}

/// The non-decreasing least-squares fit of y over sorted x, each pooled block of equal fitted
/// values merged into one point at its mean x, so the result is strictly increasing in y.
fn pool_adjacent_violators(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    // (sum x, sum y, count) per block.
    let mut blocks: Vec<(f64, f64, f64)> = Vec::new();
    for &(x, y) in points {
        blocks.push((x, y, 1.0));
        while let [.., a, b] = blocks[..] {
            if a.1 / a.2 < b.1 / b.2 {
                break;
            }
            blocks.pop();
            *blocks.last_mut().expect("two blocks") = (a.0 + b.0, a.1 + b.1, a.2 + b.2);
        }
    }
    blocks.into_iter().map(|(sx, sy, n)| (sx / n, sy / n)).collect()
}

/// Piecewise-linear y(x) through strictly increasing `xs`, extended linearly past both ends.
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let last = xs.len() - 1;
    let segment = xs[1..last].partition_point(|&v| v < x);
    let (x0, x1, y0, y1) = (xs[segment], xs[segment + 1], ys[segment], ys[segment + 1]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SWEEP: &str = "# a comment\nratio,start,cap_deg,sphere_deg\n\
        0.25,advancing,120,124\n0.25,receding,126,130\n\
        0.5,advancing,104,106\n0.5,receding,106,108\n\
        0.6,advancing,108,108\n0.6,receding,110,110\n\
        0.75,advancing,80,80\n0.75,receding,NaN,NaN\n\
        1.1,advancing,30,30\n1.1,receding,40,40\n";

    #[test]
    fn the_curve_runs_from_no_wetting_to_full_wetting_through_the_sweep() {
        let c = ContactCalibration::from_sweep_csv(SWEEP).unwrap();
        // 0.5 (106°) and 0.6 (109°) violate monotony and pool at 0.55; 0.75 lacks a receding run.
        let points: Vec<(f64, f64)> = c.points().collect();
        assert_eq!(points.len(), 4, "{points:?}");
        assert_eq!(points[0], (0.0, 180.0));
        assert!((points[1].0 - 0.25).abs() < 1e-12 && (points[1].1 - 125.0).abs() < 1e-9, "{points:?}");
        let pooled = 0.5 * (106f64.to_radians().cos() + 109f64.to_radians().cos());
        assert!((points[2].0 - 0.55).abs() < 1e-12 && (points[2].1.to_radians().cos() - pooled).abs() < 1e-12);
        assert!((points[3].0 - 1.1).abs() < 1e-12 && (points[3].1 - 35.0).abs() < 1e-9, "{points:?}");
    }

    #[test]
    fn forward_and_inverse_round_trip_and_extend_past_the_ends() {
        let c = ContactCalibration::from_sweep_csv(SWEEP).unwrap();
        for ratio in [-0.2, 0.0, 0.1, 0.25, 0.4, 0.55, 0.8, 1.0, 1.3] {
            assert!((c.ratio(c.cosine(ratio)) - ratio).abs() < 1e-12, "{ratio}");
        }
        // The last segment (0.55 to 1.1) continued reaches full wetting near 1.19.
        assert!(c.cosine(1.2) > 1.0 && c.cosine(1.15) < 1.0 && c.cosine(-0.1) < -1.0);
        assert!((c.cosine(0.125) - 0.5 * (-1.0 + 125f64.to_radians().cos())).abs() < 1e-12);
    }

    #[test]
    fn the_shipped_calibrations_parse_and_are_monotone() {
        for c in [shipped(), shipped_smooth()] {
            let points: Vec<(f64, f64)> = c.points().collect();
            assert!(points.len() >= 7, "{points:?}");
            assert!(points.windows(2).all(|w| w[0].0 < w[1].0 && w[0].1 > w[1].1), "{points:?}");
        }
        // The smooth walls' curve covers its validated angles, and round-trips there.
        let (low, high) = VALIDATED_SMOOTH_DEG;
        for theta in [low as f64, 90.0, high as f64] {
            let cosine = theta.to_radians().cos();
            let back = shipped_smooth().cosine(shipped_smooth().ratio(cosine)).acos().to_degrees();
            assert!((back - theta).abs() < 1e-6, "{theta} → {back}");
        }
        println!("smooth-wall curve: {:?}", shipped_smooth().points().collect::<Vec<_>>());
    }

    #[test]
    fn bad_data_is_an_error_naming_the_line() {
        let cases = [
            ("0.5,advancing,100\n", "line 1"),
            ("0.5,sideways,100,100\n", "advancing or receding"),
            ("0,advancing,100,100\n0,receding,100,100\n", "ratio 0 has an angle"),
            ("0.5,advancing,x,100\n", "not a number"),
            ("0.5,advancing,100,100\n0.5,advancing,100,100\n", "a second advancing"),
            ("0.5,advancing,100,100\n0.5,receding,100,100\n", "fewer than two"),
        ];
        for (text, expected) in cases {
            let e = ContactCalibration::from_sweep_csv(text).unwrap_err();
            assert!(e.contains(expected), "{text:?}: {e}");
        }
    }
}
