//! The wetting algebra: contact angle ↔ pair-interaction coefficients.
//!
//! Particles of phases a and b attract or repel each other with a pair force of coefficient
//! c_ab (negative = cohesive in this project). What fixes the equilibrium shape of an interface
//! is the weighted coefficient c̄_ab = n_a n_b m_a m_b c_ab = ρ_a ρ_b c_ab (Yang et al. 2016,
//! *Versatile Interactions at Interfaces for SPH-Based Simulations*, Eqs. 6–10): the interaction
//! energy between two regions is a double sum over particle pairs, n_a n_b pairs per unit volume
//! squared, each weighted by m_a m_b c_ab. A solid's boundary particles carry the fluid's rest
//! density as pseudo-density, so for fluid β on solid σ, c̄_σβ = ρ_β² c_σβ. Every relation below
//! is a ratio of linear forms in the c̄, homogeneous of degree 0, so the sign convention (and any
//! common factor such as the kernel integral) cancels.
//!
//! All angles are θ of fluid β on solid σ measured *through β*: 0° full wetting, 180° none.
//!
//! # [`WettingRelation::Measured`]: the simulator's own curve (the default)
//!
//! The contact-angle sweep (docs/validation.md) shows the simulator following the vacuum
//! relation below in slope but some 15° less wetting, outside the ±5° that
//! docs/design.md#calibration asks of the relation `contact_angle_deg` uses. So by default a
//! contact angle is converted with the measured curve, [`super::contact_calibration`]: ask for
//! θ, get θ. It is defined for a fluid alone on a solid ([`WettingError::NotCalibrated`] inside
//! another fluid) and for the calibration's interaction set-up.
//!
//! # [`WettingRelation::Vacuum`]: Young's law with pairwise-additive energies
//!
//! This is the analytic relation the simulator follows, since it has no air particles. With
//! pairwise-additive interactions the work of adhesion between a and b is W_ab = −k c̄_ab for
//! some k > 0 fixed by the kernel, the surface tension is γ_a = W_aa / 2 and the interfacial
//! tension is (Dupré) γ_ab = γ_a + γ_b − W_ab = −k (c̄_aa + c̄_bb − 2c̄_ab) / 2. Young's law for
//! β on σ surrounded by α, cos θ_β = (γ_σα − γ_σβ) / γ_αβ, then gives (c̄_σσ and k cancel)
//!
//! ```text
//! cos θ_β = (c̄_αα − c̄_ββ − 2c̄_σα + 2c̄_σβ) / (c̄_αα + c̄_ββ − 2c̄_αβ)
//! ```
//!
//! With nothing around β (α = vacuum, every c̄_α· = 0) this is Young–Dupré,
//! cos θ = W_σβ / γ_β − 1:
//!
//! ```text
//! cos θ = 2c̄_σβ / c̄_ββ − 1
//! ```
//!
//! # [`WettingRelation::Paper`]: Yang et al.'s relations, air as ghost particles
//!
//! The paper treats air as if it were made of particles with c̄_air,air = c̄_ββ that interact with
//! nothing else. Its Eq. 8 is cos θ' = −c̄_σβ / c̄_ββ, the angle measured through the air; since
//! θ + θ' = π (Eq. 10), the angle through the fluid is its Eq. 9:
//!
//! ```text
//! cos θ = c̄_σβ / c̄_ββ
//! ```
//!
//! For three phases the paper prints (Eq. 6)
//! cos θ = (c̄_αα − c̄_ββ + 2c̄_σα − 2c̄_σβ) / (c̄_αα + c̄_ββ − 2c̄_αβ). Substituting ghost air for
//! α (c̄_αα = c̄_ββ, c̄_αβ = c̄_σα = 0) yields −c̄_σβ / c̄_ββ, i.e. Eq. 8: Eq. 6 measures the angle
//! through α, not β. To keep "through β" throughout, we use θ_β = π − θ(Eq. 6):
//!
//! ```text
//! cos θ_β = (c̄_ββ − c̄_αα + 2c̄_σβ − 2c̄_σα) / (c̄_αα + c̄_ββ − 2c̄_αβ)
//! ```
//!
//! which with ghost air reduces to Eq. 9. Note that the paper's three-phase form with α =
//! *vacuum* (all c̄_α· = 0) does not reduce to Eq. 9; only ghost air does. The two relations
//! differ because the ghost air contributes a cohesion of its own, which the vacuum lacks.
//!
//! # Clamping
//!
//! Outside |cos θ| ≤ 1 Young's law has no solution: the fluid either spreads into a film
//! (cos θ > 1, reported as 0°) or balls up (cos θ < −1, reported as 180°). [`ContactAngle`] keeps
//! the unclamped cosine and says which way it was clamped, since "0°" alone would hide how far
//! past full wetting the coefficients are.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::contact_angle;

/// Which coefficient ↔ angle relation to use (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WettingRelation {
    /// The angle this simulator was measured to produce ([`super::contact_calibration`]): the
    /// default, since neither analytic relation holds within ±5° (docs/validation.md). Defined
    /// for a fluid alone on a solid, under the calibration's conditions.
    #[default]
    Measured,
    /// Young's law with pairwise-additive energies and no air: the analytic relation the
    /// simulator follows, some 15° too wetting.
    Vacuum,
    /// Yang et al. 2016, Eqs. 6/9, with air idealised as ghost particles.
    Paper,
    /// The angle measured on smooth walls (`simulation.boundary = "smooth"`), where drops reach
    /// it without agitation: what `measured` means for a smooth-wall scene.
    MeasuredSmooth,
}

impl WettingRelation {
    /// The relations reports compare at a coefficient ratio (the measured one of particle
    /// walls and the two analytic ones).
    pub const ALL: [WettingRelation; 3] = [WettingRelation::Measured, WettingRelation::Vacuum, WettingRelation::Paper];

    /// The name used in scene files and reports (matches the serde form).
    pub fn name(self) -> &'static str {
        match self {
            WettingRelation::Measured => "measured",
            WettingRelation::Vacuum => "vacuum",
            WettingRelation::Paper => "paper",
            WettingRelation::MeasuredSmooth => "measured_smooth",
        }
    }

    /// The relation a name gives (every one a scene file accepts).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().chain([Self::MeasuredSmooth]).find(|r| r.name() == name)
    }
}

/// c̄_ab = ρ_a ρ_b c_ab, the weighted coefficient (n·m = ρ for each phase). For a solid phase pass
/// the fluid's rest density, which its boundary particles carry as pseudo-density.
pub fn weighted_coefficient(c: f64, density_a: f64, density_b: f64) -> f64 {
    density_a * density_b * c
}

/// Whether, and which way, a contact angle was clamped to [0°, 180°].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Clamp {
    /// |cos θ| ≤ 1: the angle is exact.
    None,
    /// cos θ > 1: the fluid spreads completely; reported as 0°.
    FullWetting,
    /// cos θ < −1: the fluid does not wet at all; reported as 180°.
    NonWetting,
}

/// A contact angle of fluid β on solid σ, measured through β.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactAngle {
    /// θ in degrees, in [0, 180].
    pub degrees: f64,
    /// cos θ as the relation gives it, before clamping (may lie outside [−1, 1]).
    pub cosine: f64,
    /// Whether `degrees` was clamped.
    pub clamp: Clamp,
}

/// Cosines this close past ±1 are rounding error of coefficients chosen for exactly 0° or 180°
/// (e.g. by the inverse functions), not a physical overshoot, so they are not flagged as clamped.
const COSINE_ROUNDING: f64 = 1e-12;

impl ContactAngle {
    fn from_cosine(cosine: f64) -> Result<Self, WettingError> {
        if !cosine.is_finite() {
            return Err(WettingError::CosineNotFinite(cosine));
        }
        let clamp = if cosine > 1.0 + COSINE_ROUNDING {
            Clamp::FullWetting
        } else if cosine < -1.0 - COSINE_ROUNDING {
            Clamp::NonWetting
        } else {
            Clamp::None
        };
        let degrees = cosine.clamp(-1.0, 1.0).acos().to_degrees();
        Ok(Self { degrees, cosine, clamp })
    }
}

/// Formats `x` with a Unicode minus and just enough decimals (at least two) that a value past ±1
/// does not print as "1.00", which would contradict the "> 1" next to it.
fn format_cosine(x: f64) -> String {
    let mut text = format!("{:.2}", x.abs());
    for decimals in 3..=17 {
        if text.parse::<f64>().is_ok_and(|v| v != 1.0) {
            break;
        }
        text = format!("{:.*}", decimals, x.abs());
    }
    if x < 0.0 { format!("\u{2212}{text}") } else { text }
}

impl fmt::Display for ContactAngle {
    /// "112.4°", or for a clamped angle "0° (cos θ = 1.33 > 1: spreads completely)". The precision
    /// (`{:.3}`) sets the decimals of an unclamped angle; the default is one.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.clamp {
            Clamp::None => write!(f, "{:.*}°", f.precision().unwrap_or(1), self.degrees),
            Clamp::FullWetting => {
                write!(f, "0° (cos θ = {} > 1: spreads completely)", format_cosine(self.cosine))
            }
            Clamp::NonWetting => {
                write!(f, "180° (cos θ = {} < \u{2212}1: does not wet)", format_cosine(self.cosine))
            }
        }
    }
}

/// Why no angle (or coefficient) could be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WettingError {
    /// The two-phase denominator c̄_ββ vanished.
    #[error("c̄_ββ is 0: fluid β has no cohesion, so no contact angle is defined")]
    NoFluidCohesion,
    /// The three-phase denominator c̄_αα + c̄_ββ − 2c̄_αβ vanished.
    #[error("c̄_αα + c̄_ββ − 2c̄_αβ = 0: the α–β interface has no tension, so no contact angle is defined")]
    NoInterfaceTension,
    /// An input coefficient was NaN or infinite.
    #[error("{name} is {value}: weighted coefficients must be finite")]
    NonFiniteCoefficient {
        /// Which coefficient, e.g. "c̄_σβ".
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// c̄_αα + c̄_ββ − 2c̄_αβ overflowed although each term was finite.
    #[error("c̄_αα + c̄_ββ − 2c̄_αβ is {0}: the coefficients are too large for f64")]
    InterfaceTensionNotFinite(f64),
    /// The ratio overflowed (e.g. a denominator of subnormal size).
    #[error(
        "cos θ evaluates to {0}: the coefficients differ by too many orders of magnitude for f64 \
         (the interface tension is effectively 0)"
    )]
    CosineNotFinite(f64),
    /// The inverse produced a non-finite c̄_σβ.
    #[error("the c̄_σβ for this angle is {0}: the other coefficients are too large for f64")]
    CoefficientNotFinite(f64),
    /// The measured relation was asked about a case its sweep did not cover.
    #[error(
        "the measured calibration covers a fluid alone on a solid, not one inside another fluid; \
         use the vacuum relation there"
    )]
    NotCalibrated,
    /// The measured relation was asked about a scene run under other conditions.
    #[error("{0}")]
    OtherConditions(String),
    /// A target angle outside [0°, 180°], or not finite.
    #[error("target contact angle {0}° is outside [0°, 180°]")]
    TargetAngleOutOfRange(f64),
}

fn check_finite(name: &'static str, value: f64) -> Result<f64, WettingError> {
    if value.is_finite() { Ok(value) } else { Err(WettingError::NonFiniteCoefficient { name, value }) }
}

fn check_fluid_cohesion(c_bar_fluid_fluid: f64) -> Result<f64, WettingError> {
    let c = check_finite("c̄_ββ", c_bar_fluid_fluid)?;
    if c == 0.0 { Err(WettingError::NoFluidCohesion) } else { Ok(c) }
}

fn target_cosine(theta_deg: f64) -> Result<f64, WettingError> {
    // `contains` is false for NaN, so NaN lands here too.
    if !(0.0..=180.0).contains(&theta_deg) {
        return Err(WettingError::TargetAngleOutOfRange(theta_deg));
    }
    Ok(theta_deg.to_radians().cos())
}

fn check_result(c_bar: f64) -> Result<f64, WettingError> {
    if c_bar.is_finite() { Ok(c_bar) } else { Err(WettingError::CoefficientNotFinite(c_bar)) }
}

/// Fluid β on solid σ with nothing around (two-phase).
pub fn contact_angle(
    relation: WettingRelation,
    c_bar_solid_fluid: f64,
    c_bar_fluid_fluid: f64,
) -> Result<ContactAngle, WettingError> {
    let sb = check_finite("c̄_σβ", c_bar_solid_fluid)?;
    let bb = check_fluid_cohesion(c_bar_fluid_fluid)?;
    let cosine = match relation {
        WettingRelation::Measured => contact_angle::shipped().cosine(sb / bb),
        WettingRelation::MeasuredSmooth => contact_angle::shipped_smooth().cosine(sb / bb),
        WettingRelation::Vacuum => 2.0 * (sb / bb) - 1.0,
        WettingRelation::Paper => sb / bb,
    };
    ContactAngle::from_cosine(cosine)
}

/// The c̄_σβ that gives angle `theta_deg` under `relation` (inverse of contact_angle).
pub fn solid_fluid_coefficient_for_angle(
    relation: WettingRelation,
    theta_deg: f64,
    c_bar_fluid_fluid: f64,
) -> Result<f64, WettingError> {
    let cosine = target_cosine(theta_deg)?;
    let bb = check_fluid_cohesion(c_bar_fluid_fluid)?;
    check_result(match relation {
        WettingRelation::Measured => bb * contact_angle::shipped().ratio(cosine),
        WettingRelation::MeasuredSmooth => bb * contact_angle::shipped_smooth().ratio(cosine),
        WettingRelation::Vacuum => bb * (1.0 + cosine) / 2.0,
        WettingRelation::Paper => bb * cosine,
    })
}

/// The coefficients of a fluid β on solid σ surrounded by fluid α.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThreePhase {
    /// c̄_αα, the surrounding fluid's cohesion.
    pub alpha_alpha: f64,
    /// c̄_ββ, the wetting fluid's cohesion.
    pub beta_beta: f64,
    /// c̄_αβ between the two fluids.
    pub alpha_beta: f64,
    /// c̄_σα, solid–surrounding-fluid adhesion.
    pub solid_alpha: f64,
    /// c̄_σβ, solid–wetting-fluid adhesion.
    pub solid_beta: f64,
}

impl ThreePhase {
    /// The α–β interface term c̄_αα + c̄_ββ − 2c̄_αβ (∝ γ_αβ), checked; it does not involve c̄_σβ,
    /// which is what makes the inverse linear.
    fn interface_denominator(&self) -> Result<f64, WettingError> {
        let aa = check_finite("c̄_αα", self.alpha_alpha)?;
        let bb = check_finite("c̄_ββ", self.beta_beta)?;
        let ab = check_finite("c̄_αβ", self.alpha_beta)?;
        let d = aa + bb - 2.0 * ab;
        if !d.is_finite() {
            Err(WettingError::InterfaceTensionNotFinite(d))
        } else if d == 0.0 {
            Err(WettingError::NoInterfaceTension)
        } else {
            Ok(d)
        }
    }
}

/// θ_β of fluid β on solid σ surrounded by fluid α.
pub fn contact_angle_three_phase(relation: WettingRelation, c: &ThreePhase) -> Result<ContactAngle, WettingError> {
    let d = c.interface_denominator()?;
    let sa = check_finite("c̄_σα", c.solid_alpha)?;
    let sb = check_finite("c̄_σβ", c.solid_beta)?;
    let (aa, bb) = (c.alpha_alpha, c.beta_beta);
    let numerator = match relation {
        WettingRelation::Measured | WettingRelation::MeasuredSmooth => return Err(WettingError::NotCalibrated),
        WettingRelation::Vacuum => aa - bb - 2.0 * sa + 2.0 * sb,
        WettingRelation::Paper => bb - aa + 2.0 * sb - 2.0 * sa,
    };
    ContactAngle::from_cosine(numerator / d)
}

/// The c̄_σβ that gives θ_β = theta_deg, the other four taken from `c` (its solid_beta is ignored).
pub fn solid_beta_coefficient_for_angle(
    relation: WettingRelation,
    theta_deg: f64,
    c: &ThreePhase,
) -> Result<f64, WettingError> {
    let cosine = target_cosine(theta_deg)?;
    let d = c.interface_denominator()?;
    let sa = check_finite("c̄_σα", c.solid_alpha)?;
    let (aa, bb) = (c.alpha_alpha, c.beta_beta);
    check_result(match relation {
        WettingRelation::Measured | WettingRelation::MeasuredSmooth => return Err(WettingError::NotCalibrated),
        WettingRelation::Vacuum => (cosine * d - aa + bb + 2.0 * sa) / 2.0,
        WettingRelation::Paper => (cosine * d + aa - bb + 2.0 * sa) / 2.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const RATIOS: [f64; 6] = [0.0, 0.125, 0.25, 0.5, 0.75, 1.0];

    fn angle(relation: WettingRelation, sb: f64, bb: f64) -> ContactAngle {
        contact_angle(relation, sb, bb).unwrap()
    }

    #[test]
    fn vacuum_table_either_sign() {
        let expected = [180.0, 138.59, 120.0, 90.0, 60.0, 0.0];
        for sign in [-1.0, 1.0] {
            let bb = sign * 1e6;
            for (&r, &want) in RATIOS.iter().zip(&expected) {
                let a = angle(WettingRelation::Vacuum, bb * r, bb);
                println!("vacuum c̄_ββ = {bb:e}, c̄_σβ/c̄_ββ = {r}: cos θ = {:.4}, θ = {a:.2}", a.cosine);
                assert!((a.degrees - want).abs() < 0.01, "ratio {r}: {} vs {want}", a.degrees);
                assert_eq!(a.clamp, Clamp::None);
            }
        }
    }

    #[test]
    fn paper_table_either_sign() {
        let ratios = [0.125, 0.25, 0.5, 0.75];
        let expected = [82.82, 75.52, 60.0, 41.41];
        for sign in [-1.0, 1.0] {
            let bb = sign * 1e6;
            for (&r, &want) in ratios.iter().zip(&expected) {
                let a = angle(WettingRelation::Paper, bb * r, bb);
                println!("paper c̄_ββ = {bb:e}, c̄_σβ/c̄_ββ = {r}: cos θ = {:.4}, θ = {a:.2}", a.cosine);
                assert!((a.degrees - want).abs() < 0.01, "ratio {r}: {} vs {want}", a.degrees);
                assert_eq!(a.clamp, Clamp::None);
            }
        }
    }

    #[test]
    fn paper_angle_plus_eq8_angle_is_pi() {
        // Eq. 10: θ + θ' = π with Eq. 8's cos θ' = −c̄_σβ/c̄_ββ.
        for r in [0.1, 0.4, 0.9] {
            let theta = angle(WettingRelation::Paper, -r, -1.0).degrees;
            let theta_air = (-r).acos().to_degrees();
            assert!((theta + theta_air - 180.0).abs() < 1e-12);
        }
    }

    #[test]
    fn two_phase_round_trips() {
        for relation in WettingRelation::ALL {
            for bb in [-1.6e4, 2.5e7] {
                for step in 1..=35 {
                    let theta = 5.0 * f64::from(step);
                    let sb = solid_fluid_coefficient_for_angle(relation, theta, bb).unwrap();
                    let back = angle(relation, sb, bb);
                    assert!((back.degrees - theta).abs() < 1e-9, "{relation:?} {theta}: {}", back.degrees);
                    assert_eq!(back.clamp, Clamp::None);
                }
            }
        }
    }

    const FIXED: ThreePhase =
        ThreePhase { alpha_alpha: -6.0, beta_beta: -16.0, alpha_beta: 1.0, solid_alpha: -8.0, solid_beta: 0.0 };

    const ANALYTIC: [WettingRelation; 2] = [WettingRelation::Vacuum, WettingRelation::Paper];

    #[test]
    fn three_phase_round_trips() {
        for relation in ANALYTIC {
            for step in 1..=35 {
                let theta = 5.0 * f64::from(step);
                let solid_beta = solid_beta_coefficient_for_angle(relation, theta, &FIXED).unwrap();
                let back = contact_angle_three_phase(relation, &ThreePhase { solid_beta, ..FIXED }).unwrap();
                assert!((back.degrees - theta).abs() < 1e-9, "{relation:?} {theta}: {}", back.degrees);
                assert_eq!(back.clamp, Clamp::None);
            }
        }
        // The endpoints must come back unflagged, despite rounding in the inverse.
        for relation in ANALYTIC {
            for theta in [0.0, 180.0] {
                let solid_beta = solid_beta_coefficient_for_angle(relation, theta, &FIXED).unwrap();
                let back = contact_angle_three_phase(relation, &ThreePhase { solid_beta, ..FIXED }).unwrap();
                assert_eq!(back.clamp, Clamp::None);
                assert!((back.degrees - theta).abs() < 1e-4);
            }
        }
    }

    #[test]
    fn measured_relation_is_two_phase_only_and_less_wetting_than_vacuum() {
        let three = ThreePhase { solid_beta: -4.0, ..FIXED };
        assert_eq!(contact_angle_three_phase(WettingRelation::Measured, &three), Err(WettingError::NotCalibrated));
        assert_eq!(
            solid_beta_coefficient_for_angle(WettingRelation::Measured, 90.0, &FIXED),
            Err(WettingError::NotCalibrated)
        );
        // The sweep's drops wet less than the vacuum relation predicts at every measured ratio.
        for r in [0.2, 0.5, 0.8] {
            let (measured, vacuum) = (angle(WettingRelation::Measured, r, 1.0), angle(WettingRelation::Vacuum, r, 1.0));
            assert!(measured.degrees > vacuum.degrees + 5.0, "{r}: {measured} against {vacuum}");
        }
    }

    #[test]
    fn three_phase_reduces_to_two_phase() {
        for sign in [-1.0, 1.0] {
            let bb = sign * 1e6;
            for r in [0.0, 0.125, 0.3, 0.5, 0.8, 1.0, 1.4] {
                let sb = bb * r;
                let vacuum =
                    ThreePhase { alpha_alpha: 0.0, beta_beta: bb, alpha_beta: 0.0, solid_alpha: 0.0, solid_beta: sb };
                let a3 = contact_angle_three_phase(WettingRelation::Vacuum, &vacuum).unwrap();
                let a2 = angle(WettingRelation::Vacuum, sb, bb);
                assert!((a3.cosine - a2.cosine).abs() < 1e-12 && a3.clamp == a2.clamp);

                let ghost = ThreePhase { alpha_alpha: bb, ..vacuum };
                let p3 = contact_angle_three_phase(WettingRelation::Paper, &ghost).unwrap();
                let p2 = angle(WettingRelation::Paper, sb, bb);
                assert!((p3.cosine - p2.cosine).abs() < 1e-12 && p3.clamp == p2.clamp);
            }
        }
    }

    #[test]
    fn printed_eq6_with_ghost_air_is_eq8() {
        // The reason the paper relation uses π − Eq. 6: printed Eq. 6 with ghost air is Eq. 8.
        let (bb, sb): (f64, f64) = (-1.6e4, -5e3);
        let (aa, ab, sa) = (bb, 0.0, 0.0);
        let eq6 = (aa - bb + 2.0 * sa - 2.0 * sb) / (aa + bb - 2.0 * ab);
        assert!((eq6 - (-sb / bb)).abs() < 1e-15);
        let ours = contact_angle_three_phase(
            WettingRelation::Paper,
            &ThreePhase { alpha_alpha: aa, beta_beta: bb, alpha_beta: ab, solid_alpha: sa, solid_beta: sb },
        )
        .unwrap();
        assert!((ours.cosine + eq6).abs() < 1e-15);
    }

    #[test]
    fn egg_on_the_shell() {
        // Equal densities, so c̄ ∝ c and the ratios are those of the raw coefficients.
        let rho = 1000.0;
        let w = |c: f64| weighted_coefficient(c, rho, rho);
        let relation = WettingRelation::Vacuum;

        let yolk = angle(relation, w(-2e3), w(-1.6e4));
        println!("yolk alone on the shell: cos θ = {:.4}, θ = {yolk:.2}", yolk.cosine);
        assert!((yolk.degrees - 138.59).abs() < 0.01);
        assert_eq!(yolk.clamp, Clamp::None);

        let white = angle(relation, w(-8e3), w(-6e3));
        println!("white alone on the shell: {white}");
        assert!((white.cosine - 5.0 / 3.0).abs() < 1e-12);
        assert_eq!(white.degrees, 0.0);
        assert_eq!(white.clamp, Clamp::FullWetting);

        let under = contact_angle_three_phase(
            relation,
            &ThreePhase {
                alpha_alpha: w(-6e3),
                beta_beta: w(-1.6e4),
                alpha_beta: w(1e3),
                solid_alpha: w(-8e3),
                solid_beta: w(-2e3),
            },
        )
        .unwrap();
        println!("yolk under white on the shell: cos θ = {:.4}, θ = {under:.2}", under.cosine);
        // (−6 + 16 + 16 − 4) / (−6 − 16 − 2) = 22 / −24
        assert!((under.cosine - (-22.0 / 24.0)).abs() < 1e-3);
        assert!((under.cosine + 0.917).abs() < 1e-3);
        assert_eq!(under.clamp, Clamp::None);
    }

    #[test]
    fn weighted_coefficient_is_density_product() {
        assert_eq!(weighted_coefficient(-2.0, 1000.0, 1200.0), -2.4e6);
    }

    #[test]
    fn errors_not_panics() {
        for relation in WettingRelation::ALL {
            let e = contact_angle(relation, -1.0, 0.0).unwrap_err();
            println!("{e}");
            assert_eq!(e, WettingError::NoFluidCohesion);
            assert_eq!(solid_fluid_coefficient_for_angle(relation, 90.0, 0.0), Err(WettingError::NoFluidCohesion));

            // −6 − 16 − 2·(−11) = 0 exactly.
            let flat = ThreePhase { alpha_beta: -11.0, ..FIXED };
            let e = contact_angle_three_phase(relation, &flat).unwrap_err();
            println!("{e}");
            assert_eq!(e, WettingError::NoInterfaceTension);
            assert_eq!(solid_beta_coefficient_for_angle(relation, 90.0, &flat), Err(WettingError::NoInterfaceTension));

            for theta in [-1.0, 181.0, f64::NAN, f64::INFINITY] {
                let e = solid_fluid_coefficient_for_angle(relation, theta, -1.0).unwrap_err();
                assert!(matches!(e, WettingError::TargetAngleOutOfRange(t) if t.to_bits() == theta.to_bits()));
                let e = solid_beta_coefficient_for_angle(relation, theta, &FIXED).unwrap_err();
                assert!(matches!(e, WettingError::TargetAngleOutOfRange(_)));
                println!("{e}");
            }

            let e = contact_angle(relation, f64::NAN, -1.0).unwrap_err();
            println!("{e}");
            assert!(matches!(e, WettingError::NonFiniteCoefficient { name: "c̄_σβ", .. }));
            assert!(matches!(
                contact_angle(relation, -1.0, f64::INFINITY),
                Err(WettingError::NonFiniteCoefficient { name: "c̄_ββ", .. })
            ));
            let huge = ThreePhase { alpha_alpha: 1e308, beta_beta: 1e308, alpha_beta: -1e308, ..FIXED };
            assert!(matches!(
                contact_angle_three_phase(relation, &huge),
                Err(WettingError::InterfaceTensionNotFinite(_))
            ));
            assert!(matches!(contact_angle(relation, 1.0, 1e-320), Err(WettingError::CosineNotFinite(_))));
        }
    }

    #[test]
    fn display() {
        let plain = ContactAngle::from_cosine(-0.3811).unwrap();
        assert_eq!(plain.to_string(), "112.4°");
        assert_eq!(format!("{plain:.2}"), "112.40°");

        let spreads = angle(WettingRelation::Vacuum, -8e3, -6e3);
        let text = spreads.to_string();
        println!("{text}");
        assert_eq!(text, "0° (cos θ = 1.67 > 1: spreads completely)");

        let beads = angle(WettingRelation::Vacuum, 0.4, -1.0);
        let text = beads.to_string();
        println!("{text}");
        assert_eq!(beads.clamp, Clamp::NonWetting);
        assert_eq!(beads.degrees, 180.0);
        assert_eq!(text, "180° (cos θ = \u{2212}1.80 < \u{2212}1: does not wet)");

        // Just past 1, the cosine gets enough digits not to read "1.00 > 1".
        let barely = ContactAngle::from_cosine(1.0001).unwrap();
        assert_eq!(barely.to_string(), "0° (cos θ = 1.0001 > 1: spreads completely)");
    }

    #[test]
    fn relation_names_match_serde() {
        for relation in WettingRelation::ALL {
            let json = serde_json::to_string(&relation).unwrap();
            assert_eq!(json, format!("\"{}\"", relation.name()));
            assert_eq!(serde_json::from_str::<WettingRelation>(&json).unwrap(), relation);
        }
        assert_eq!(WettingRelation::default(), WettingRelation::Measured);
    }
}
