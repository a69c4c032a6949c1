"""Physical calibration: the surface tension γ (N/m) a pair coefficient c means.

For a pair force c·m_i·m_j·S(r) of support R at rest density ρ0 the continuum estimate is
γ = (π/8)·ρ0²·c·I_S with I_S = ∫₀^R r⁴ S(r) dr (cohesive shapes have I_S < 0, so γ > 0 needs
c < 0). The simulated γ differs from it by a factor measured per model at several k
(:func:`measured_ratios`; at k = 1.4: 1.05 for the cosine shape, 2.57 for ``akinci2013``)
and interpolated in k between them (:func:`discrete_ratio`), which
:func:`coefficient_for_surface_tension` and :func:`surface_tension_for_coefficient` include.
This is what a scene's ``surface_tension = …`` entry goes through.

The shape comes from :class:`InteractionShape`: give h and the model as in a scene's
``[simulation]`` table, or take it from a scene with ``InteractionShape.from_scene(scene)``.
"""

from __future__ import annotations

from . import _sphrs
from ._sphrs import InteractionShape

__all__ = [
    "COSINE_DISCRETE_RATIO",
    "MODELS",
    "InteractionShape",
    "coefficient_for_surface_tension",
    "continuum_coefficient",
    "continuum_surface_tension",
    "discrete_ratio",
    "measured_ratios",
    "surface_tension_for_coefficient",
]

#: Interaction model names (``simulation.interaction_model``).
MODELS: tuple[str, ...] = tuple(_sphrs.INTERACTION_MODELS)

#: Simulated over continuum γ of the cosine shape (docs/validation.md).
COSINE_DISCRETE_RATIO: float = _sphrs.COSINE_DISCRETE_RATIO


def continuum_surface_tension(shape: InteractionShape, c: float, rest_density: float) -> float:
    """The continuum estimate of γ (N/m) for coefficient ``c`` at rest density ρ0 (kg/m³)."""
    return _sphrs._calibration_continuum_surface_tension(shape, c, rest_density)


def continuum_coefficient(shape: InteractionShape, gamma: float, rest_density: float) -> float:
    """The coefficient c whose continuum γ is ``gamma`` (N/m)."""
    return _sphrs._calibration_continuum_coefficient(shape, gamma, rest_density)


def discrete_ratio(model: str, interaction_ratio: float = 1.4) -> float:
    """Simulated γ over the continuum estimate for ``model`` at R = ``interaction_ratio``·h: linear
    in k between the :func:`measured_ratios`, the nearest measured value beyond them."""
    return _sphrs._calibration_discrete_ratio(model, interaction_ratio)


def measured_ratios(model: str) -> list[tuple[float, float]]:
    """The (k, ratio) points ``model``'s discrete ratio was measured at (Young–Laplace drops,
    cubic spline at h = 2Δx; docs/validation.md), in increasing k."""
    return _sphrs._calibration_measured_ratios(model)


def coefficient_for_surface_tension(shape: InteractionShape, gamma: float, rest_density: float) -> float:
    """The c that gives γ = ``gamma`` (N/m) in the simulation: the continuum coefficient over the
    shape's model's :func:`discrete_ratio` at its ``interaction_ratio`` (what a scene's
    ``surface_tension`` entry becomes)."""
    return _sphrs._calibration_coefficient_for_surface_tension(shape, gamma, rest_density)


def surface_tension_for_coefficient(shape: InteractionShape, c: float, rest_density: float) -> float:
    """The γ (N/m) coefficient ``c`` gives in the simulation (inverse of
    :func:`coefficient_for_surface_tension`)."""
    return _sphrs._calibration_surface_tension_for_coefficient(shape, c, rest_density)
