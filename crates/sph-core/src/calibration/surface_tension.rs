//! Physical calibration (docs/interaction.md#calibration): the surface tension γ (N/m) a pair
//! coefficient c means.
//!
//! For a pair force c·m_i·m_j·S(r) along the pair at number density n = ρ0/m, the continuum
//! estimate (Kirkwood–Buff with g(r) = 1) is
//!
//!   γ = (π/8)·ρ0²·c·I_S,   I_S = ∫₀^R r⁴ S(r) dr,
//!
//! and the particle mass cancels. Cohesive shapes have I_S < 0, so a positive γ needs a
//! negative c, the paper's sign. For the cosine shape I_S = −0.107862·R⁵, i.e.
//! γ = 0.04236·|c|·ρ0²·R⁵: at fixed γ, c scales as R⁻⁵.

use super::InteractionSetup;
use super::contact_angle::{self, CalibrationConditions};
use crate::interaction::dpd::DpdSettings;
use crate::interaction::{InteractionModel, MeasuredRatio, PairShape};

/// Intervals of the Simpson rule: S is continuous and piecewise smooth, so this is exact to
/// about 1e-12 relative.
const INTERVALS: usize = 20_000;

/// I_S = ∫₀^R r⁴ S(r) dr (m⁵).
pub fn fourth_moment(shape: &impl PairShape) -> f64 {
    let big_r = shape.radius() as f64;
    let step = big_r / INTERVALS as f64;
    let f = |r: f64| r.powi(4) * shape.value(r as f32) as f64;
    let mut sum = f(0.0) + f(big_r);
    for k in 1..INTERVALS {
        sum += f(k as f64 * step) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * step / 3.0
}

/// The continuum estimate of γ (N/m) for coefficient `c` in a fluid of rest density `rho0`.
pub fn continuum_surface_tension(shape: &impl PairShape, c: f64, rho0: f64) -> f64 {
    std::f64::consts::PI / 8.0 * rho0 * rho0 * c * fourth_moment(shape)
}

/// The coefficient c whose continuum γ is `gamma`.
pub fn continuum_coefficient(shape: &impl PairShape, gamma: f64, rho0: f64) -> f64 {
    8.0 * gamma / (std::f64::consts::PI * rho0 * rho0 * fourth_moment(shape))
}

/// The measured discrete ratios of `model`, in increasing k, all with the cubic spline at
/// h = 2Δx and, for `dpd`, the default `[simulation.dpd]` (docs/validation.md, "Young–Laplace
/// and the calibration").
///
/// Each point is the slope of the mechanical interior pressure against 1/R of melted drops of
/// 8–16Δx (random momentum-free kicks of 0.3Δx per frame over the first quarter of a run of
/// 126 capillary times √(ρΔx³/γ)), each radius carved anew per seed, the scene's
/// `surface_tension` converted with the ratio shipped before the point was measured: the
/// point is that ratio times the γ the slope read over the γ asked. A point is shipped only
/// where the fit has R² > 0.99 (docs/validation.md). The protocol is exactly scale
/// invariant, so Δx = 0.01 and 0.005 m give the same ratio.
///
/// - Cosine at k = 1.4: 1.05 (`cargo run --release --example validate -- laplace --seeds 3`):
///   with the earlier 0.86 the slope read 1.224 × the γ asked, R² 0.9942, intercept −1.9 Pa.
///   One drop's P·R/2 reads 5–11 % below the slope's γ (the fit's small negative intercept);
///   twice the kick amplitude read about 10 % less. The earlier 0.86 came from one carving per
///   radius and the non-central force of before 2026-12-17, the 1.37 before it from unmelted
///   lattice drops.
/// - Akinci 2013 (cohesion kernel and curvature term) at k = 1.4: 2.57 (`--model akinci2013`,
///   two seeds of one carving each): the curvature term adds 1.57 × the cohesion's continuum
///   γ. Slope R² 0.9985, intercept −5.3 Pa. Uncalibrated, its l = 2 oscillation rings at the
///   γ its Young–Laplace drops show.
/// - DPD (the default `[simulation.dpd]`) and the bare Akinci cohesion at k = 1.4: 1.07 and
///   0.948 (`validate -- laplace --spacings 0.01 --seeds 4 --model dpd|akinci`, from ratio 1:
///   R² 0.9992 and 0.9991, intercepts −2.1 and −1.3 Pa).
/// - The other points: `validate -- laplace --spacings 0.01 --seeds 2 --model M --k K`, two
///   seeds per radius (the table in docs/validation.md). `akinci2013` at k = 1.2 and `dpd`
///   at k = 1.7 read with R² 0.976 and are not shipped. The cosine point at k = 1.3 checked the interpolation
///   between 1.2 and 1.4, which was 7 % high there.
pub fn measured_ratios(model: InteractionModel) -> &'static [MeasuredRatio] {
    model.entry().measured_ratios
}

/// The smallest and largest k `model`'s ratio was measured at; None if never measured.
pub fn measured_range(model: InteractionModel) -> Option<(f32, f32)> {
    let points = measured_ratios(model);
    Some((points.first()?.interaction_ratio, points.last()?.interaction_ratio))
}

/// γ of the discrete model over the continuum estimate at R = `interaction_ratio`·h: how much
/// more surface tension a coefficient gives in the simulation than the formula says. A
/// `surface_tension` entry is divided by it, so that the simulated drop has the γ asked for.
/// Linear in k between the [`measured_ratios`], the nearest measured value beyond them
/// ([`unmeasured_settings`] names such set-ups, and the scene loader warns about them), 1
/// (the continuum estimate) for a model never measured.
pub fn discrete_ratio(model: InteractionModel, interaction_ratio: f32) -> f64 {
    let points = measured_ratios(model);
    let (Some(&first), Some(&last)) = (points.first(), points.last()) else { return 1.0 };
    if interaction_ratio <= first.interaction_ratio {
        return first.ratio;
    }
    points.windows(2).find(|pair| interaction_ratio <= pair[1].interaction_ratio).map_or(last.ratio, |pair| {
        let (a, b) = (pair[0], pair[1]);
        let t = ((interaction_ratio - a.interaction_ratio) / (b.interaction_ratio - a.interaction_ratio)) as f64;
        a.ratio + t * (b.ratio - a.ratio)
    })
}

/// The settings of `setup` that lie outside the set-up its model's [`measured_ratios`] were
/// measured with, as a scene file spells them: another kernel or h/Δx than the wetting
/// sweep's, a k outside the measured range, or `[simulation.dpd]` weights or supports of its
/// own. Empty when `surface_tension` means what it says to the accuracy of the measurement.
pub fn unmeasured_settings(setup: &InteractionSetup) -> Vec<String> {
    let sim = setup;
    // The model and k are the scene's own here: k is checked against the measured range below.
    let conditions = CalibrationConditions {
        model: sim.interaction_model,
        interaction_ratio: sim.interaction_ratio,
        // The boundary moves contact angles, not γ.
        boundary: sim.boundary,
        ..contact_angle::CONDITIONS
    };
    let mut outside = conditions.differences(setup);
    let Some((low, high)) = measured_range(sim.interaction_model) else {
        return vec![format!(
            "interaction_model = \"{}\", whose ratio was never measured",
            sim.interaction_model.name()
        )];
    };
    if !(low - 1e-4..=high + 1e-4).contains(&sim.interaction_ratio) {
        let range = if low == high { format!("{low:.1}") } else { format!("{low:.1}–{high:.1}") };
        outside.push(format!("interaction_ratio = {} (measured: {range})", sim.interaction_ratio));
    }
    if sim.interaction_model == InteractionModel::Dpd && sim.dpd != DpdSettings::default() {
        outside.push("a [simulation.dpd] of its own".into());
    }
    outside
}

/// The cosine model's ratio at the default k = 1.4.
pub const COSINE_DISCRETE_RATIO: f64 = crate::interaction::cosine::RATIO_AT_DEFAULT_K;

/// The Akinci 2013 model's ratio at the default k = 1.4.
pub const AKINCI2013_DISCRETE_RATIO: f64 = crate::interaction::akinci2013::RATIO_AT_DEFAULT_K;

/// The coefficient that gives γ = `gamma` in the simulation: the continuum coefficient
/// divided by the [`discrete_ratio`] of `model` at `interaction_ratio`.
pub fn coefficient_for_surface_tension(
    shape: &impl PairShape,
    model: InteractionModel,
    interaction_ratio: f32,
    gamma: f64,
    rho0: f64,
) -> f64 {
    continuum_coefficient(shape, gamma, rho0) / discrete_ratio(model, interaction_ratio)
}

/// The γ (N/m) coefficient `c` gives in the simulation (inverse of
/// [`coefficient_for_surface_tension`]).
pub fn surface_tension_for_coefficient(
    shape: &impl PairShape,
    model: InteractionModel,
    interaction_ratio: f32,
    c: f64,
    rho0: f64,
) -> f64 {
    continuum_surface_tension(shape, c, rho0) * discrete_ratio(model, interaction_ratio)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interaction::{AkinciCohesion, Cosine};

    #[test]
    fn cosine_and_akinci_moments_match_the_closed_forms() {
        let big_r = 0.028f32;
        let cosine = fourth_moment(&Cosine::new(big_r)) / (big_r as f64).powi(5);
        println!("I_S / R⁵: cosine {cosine:.6} (closed form −0.107862)");
        assert!((cosine + 0.107862).abs() < 1e-5);
        // Akinci: ∫ r⁴ C dr = 0.0075960 R² (docs/interaction.md#calibration), S = −C/|C(0)| with |C(0)| = 1/(2πR³).
        let akinci = fourth_moment(&AkinciCohesion::new(big_r));
        let expected = -0.0075960 * (big_r as f64).powi(2) * 2.0 * std::f64::consts::PI * (big_r as f64).powi(3);
        println!("I_S akinci {akinci:.6e} (expected {expected:.6e})");
        assert!((akinci / expected - 1.0).abs() < 1e-4);
        // γ = 0.04236·|c|·ρ0²·R⁵ for the cosine shape.
        let gamma = continuum_surface_tension(&Cosine::new(big_r), -100.0, 1000.0);
        let closed = 0.04236 * 100.0 * 1e6 * (big_r as f64).powi(5);
        println!("γ(c = −100, R = {big_r}) = {gamma:.5} N/m (0.04236|c|ρ0²R⁵ = {closed:.5})");
        assert!((gamma / closed - 1.0).abs() < 1e-3);
        let c = continuum_coefficient(&Cosine::new(big_r), gamma, 1000.0);
        assert!((c + 100.0).abs() < 1e-6);
    }

    #[test]
    fn the_discrete_ratio_is_the_measured_one_at_each_measured_k_and_linear_between() {
        use InteractionModel::*;
        for model in [Cosine, Dpd, Akinci, Akinci2013] {
            let points = measured_ratios(model);
            let (Some(&first), Some(&last)) = (points.first(), points.last()) else {
                assert_eq!(discrete_ratio(model, 1.4), 1.0, "{model:?} was never measured");
                continue;
            };
            assert!(
                points.windows(2).all(|p| p[0].interaction_ratio < p[1].interaction_ratio),
                "{model:?}: k increasing"
            );
            assert!(points.iter().any(|p| p.interaction_ratio == 1.4), "{model:?}: the default k is measured");
            for p in points {
                assert_eq!(
                    discrete_ratio(model, p.interaction_ratio),
                    p.ratio,
                    "{model:?} at k = {}",
                    p.interaction_ratio
                );
            }
            for pair in points.windows(2) {
                let middle = 0.5 * (pair[0].interaction_ratio + pair[1].interaction_ratio);
                let expected = 0.5 * (pair[0].ratio + pair[1].ratio);
                assert!((discrete_ratio(model, middle) - expected).abs() < 1e-6, "{model:?} at k = {middle}");
            }
            assert_eq!(discrete_ratio(model, first.interaction_ratio - 0.3), first.ratio);
            assert_eq!(discrete_ratio(model, last.interaction_ratio + 0.5), last.ratio);
            println!(
                "{model:?}: {}",
                points
                    .iter()
                    .map(|p| format!("k = {}: {}", p.interaction_ratio, p.ratio))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
    }
}
