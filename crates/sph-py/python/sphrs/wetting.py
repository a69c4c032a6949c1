"""The wetting algebra: contact angle <-> pair-interaction coefficients.

Every function takes *weighted* coefficients c̄_ab = ρ_a·ρ_b·c_ab (see
:func:`weighted_coefficient`; a solid's boundary particles carry the fluid's rest density, so
for fluid β on solid σ, c̄_σβ = ρ_β²·c_σβ). Angles are θ of fluid β on solid σ, measured
through β: 0° full wetting, 180° none. ``relation`` picks the relation (the scene key
``simulation.wetting_relation``):

- ``"measured"`` (default for a fluid alone on a solid): the curve measured from this
  simulator's contact-angle sweep (cosine force, k = 1.4, h = 2Δx; docs/validation.md), the
  one scenes use: ask for θ, get θ. Not defined inside another fluid.
- ``"vacuum"`` (default inside another fluid): Young's law with pairwise-additive energies and
  no air, the analytic relation the simulator follows some 15° too wetting:
  cos θ = 2·c̄_σβ/c̄_ββ − 1.
- ``"paper"``: Yang et al. 2016, Eq. 9, air as ghost particles: cos θ = c̄_σβ/c̄_ββ.

Outside |cos θ| ≤ 1 the angle is clamped and :class:`ContactAngle` says which way.
Degenerate input (c̄_ββ = 0, non-finite values, a target angle outside [0°, 180°]) raises
``ValueError`` with the engine's message.
"""

from __future__ import annotations

from . import _sphrs
from ._sphrs import ContactAngle

__all__ = [
    "RELATIONS",
    "ContactAngle",
    "contact_angle",
    "contact_angle_three_phase",
    "solid_beta_coefficient_for_angle",
    "solid_fluid_coefficient_for_angle",
    "weighted_coefficient",
]

#: The relation names, default first.
RELATIONS: tuple[str, ...] = tuple(_sphrs.WETTING_RELATIONS)


def weighted_coefficient(c: float, density_a: float, density_b: float) -> float:
    """c̄_ab = ρ_a·ρ_b·c_ab. For a solid phase pass the fluid's rest density."""
    return _sphrs._wetting_weighted_coefficient(c, density_a, density_b)


def contact_angle(c_bar_solid_fluid: float, c_bar_fluid_fluid: float, relation: str = "measured") -> ContactAngle:
    """θ of fluid β on solid σ with nothing around, from c̄_σβ and c̄_ββ."""
    return _sphrs._wetting_contact_angle(relation, c_bar_solid_fluid, c_bar_fluid_fluid)


def solid_fluid_coefficient_for_angle(theta_deg: float, c_bar_fluid_fluid: float, relation: str = "measured") -> float:
    """The c̄_σβ that gives angle ``theta_deg`` (inverse of :func:`contact_angle`)."""
    return _sphrs._wetting_solid_fluid_coefficient_for_angle(relation, theta_deg, c_bar_fluid_fluid)


def contact_angle_three_phase(
    *,
    alpha_alpha: float,
    beta_beta: float,
    alpha_beta: float,
    solid_alpha: float,
    solid_beta: float,
    relation: str = "vacuum",
) -> ContactAngle:
    """θ_β of fluid β on solid σ surrounded by fluid α (all weighted coefficients c̄).

    ``"vacuum"``: cos θ_β = (c̄_αα − c̄_ββ − 2c̄_σα + 2c̄_σβ)/(c̄_αα + c̄_ββ − 2c̄_αβ);
    ``"paper"``: the paper's Eq. 6 turned to measure through β. ``"measured"`` raises
    ``ValueError``: its sweep covers a fluid alone on a solid.
    """
    return _sphrs._wetting_contact_angle_three_phase(
        relation, alpha_alpha, beta_beta, alpha_beta, solid_alpha, solid_beta
    )


def solid_beta_coefficient_for_angle(
    theta_deg: float,
    *,
    alpha_alpha: float,
    beta_beta: float,
    alpha_beta: float,
    solid_alpha: float,
    relation: str = "vacuum",
) -> float:
    """The c̄_σβ that gives θ_β = ``theta_deg`` (inverse of :func:`contact_angle_three_phase`)."""
    return _sphrs._wetting_solid_beta_coefficient_for_angle(
        relation, theta_deg, alpha_alpha, beta_beta, alpha_beta, solid_alpha
    )
