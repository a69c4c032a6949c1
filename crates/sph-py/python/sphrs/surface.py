"""Surface particle detection on any point set (Yang et al. 2016 §4.3; docs/surface.md).

``detector`` picks the method:

- ``"cover_vector"`` (default), the paper's: the cover vector b_i (sum of unit vectors from the
  neighbours within R1) points to the open side; particle i is interior if a neighbour within
  R2 lies in the cone of full angle φ around b_i. Options ``r1``, ``r2`` (multiples of h,
  defaults 0.95 and 1.1), ``cone_angle_deg`` (φ, default 90), ``min_neighbours`` (fewer
  neighbours within R1 make a particle surface, default 9) and ``b_tolerance`` (|b| at or
  below it means fully surrounded, default 0.01).
- ``"colour_gradient"``, baseline: |∇c| above ``face_fraction`` (default 0.5) of a flat lattice
  face's value.
- ``"neighbour_count"``, baseline: fewer neighbours within h than ``count_fraction`` (default
  0.8) of the full lattice's count.

h = ``support_ratio``·``spacing`` (default ratio 2, as in scenes). An option of another
detector raises ``ValueError``. ``bodies`` (one non-negative int per point) restricts
neighbours to the same body, so two touching bodies each keep their surface. Non-finite
positions have no neighbours. The GIL is released while the detector runs.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from . import _sphrs

__all__ = ["DETECTORS", "NOT_PEELED", "detect", "layers"]

#: Detector names, default first.
DETECTORS: tuple[str, ...] = tuple(_sphrs.DETECTORS)

#: The layer of a point :func:`layers` did not peel within ``max_layers``.
NOT_PEELED: int = _sphrs.NOT_PEELED


def detect(
    positions: npt.ArrayLike,
    spacing: float,
    detector: str = "cover_vector",
    *,
    support_ratio: float = 2.0,
    r1: float | None = None,
    r2: float | None = None,
    cone_angle_deg: float | None = None,
    min_neighbours: int | None = None,
    b_tolerance: float | None = None,
    face_fraction: float | None = None,
    count_fraction: float | None = None,
    bodies: npt.ArrayLike | None = None,
) -> npt.NDArray[np.bool_]:
    """Surface flags (bool, one per point) of an (n, 3) point set of particle spacing
    ``spacing`` (m). Options as in the module documentation."""
    return _sphrs._surface_detect(
        positions,
        spacing,
        detector,
        support_ratio,
        r1,
        r2,
        cone_angle_deg,
        min_neighbours,
        b_tolerance,
        face_fraction,
        count_fraction,
        bodies,
    )


def layers(
    positions: npt.ArrayLike,
    spacing: float,
    max_layers: int = 8,
    detector: str = "cover_vector",
    *,
    support_ratio: float = 2.0,
    r1: float | None = None,
    r2: float | None = None,
    cone_angle_deg: float | None = None,
    min_neighbours: int | None = None,
    b_tolerance: float | None = None,
    face_fraction: float | None = None,
    count_fraction: float | None = None,
    bodies: npt.ArrayLike | None = None,
) -> npt.NDArray[np.uint32]:
    """Layer peeling (the paper's Fig. 6): uint32 per point, 0 for the surface, 1 for the
    surface of the rest, …, :data:`NOT_PEELED` for points left after ``max_layers`` layers."""
    if max_layers < 0:
        raise ValueError(f"max_layers must be >= 0, got {max_layers}")
    return _sphrs._surface_layers(
        positions,
        spacing,
        max_layers,
        detector,
        support_ratio,
        r1,
        r2,
        cone_angle_deg,
        min_neighbours,
        b_tolerance,
        face_fraction,
        count_fraction,
        bodies,
    )
