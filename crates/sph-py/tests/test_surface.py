"""sphrs.surface on user point sets: a perfect block's shell, layer peeling, body
restriction, the baselines, and the errors for bad parameters."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import lattice_block
from sphrs import surface


@pytest.mark.parametrize("detector", surface.DETECTORS)
def test_a_perfect_block_has_its_outer_shell_as_surface(detector: str) -> None:
    n, dx = 12, 0.01
    points = lattice_block(n, dx)
    flags = surface.detect(points, dx, detector)
    assert flags.dtype == np.bool_ and flags.shape == (n**3,)
    assert flags.sum() == n**3 - (n - 2) ** 3
    on_shell = ((points < 0.5 * dx) | (points > (n - 1.5) * dx)).any(axis=1)
    np.testing.assert_array_equal(flags, on_shell)


def test_layers_peel_one_shell_at_a_time() -> None:
    n, dx = 10, 0.02
    layers = surface.layers(lattice_block(n, dx), dx, max_layers=3)
    counts = [int((layers == k).sum()) for k in range(3)]
    assert counts == [(n - 2 * k) ** 3 - (n - 2 * k - 2) ** 3 for k in range(3)]
    assert (layers == surface.NOT_PEELED).sum() == (n - 6) ** 3


def test_bodies_keep_their_own_surface_where_they_touch() -> None:
    n, dx = 10, 0.01
    points = lattice_block(n, dx)
    bodies = (points[:, 0] > 4.5 * dx).astype(np.int64)
    flags = surface.detect(points, dx, bodies=bodies)
    # Two 5 × 10 × 10 blocks, each with its full shell.
    assert flags.sum() == 2 * (5 * 10 * 10 - 3 * 8 * 8)
    assert surface.detect(points, dx, bodies=bodies.tolist()).sum() == flags.sum()


def test_parameters_change_the_result() -> None:
    n, dx = 10, 0.01
    points = lattice_block(n, dx)
    # A cover radius below the lattice spacing finds no neighbour: every point is surface.
    assert surface.detect(points, dx, r1=0.4, r2=0.45).all()
    # More neighbours required than the bulk has: every point is surface.
    assert surface.detect(points, dx, min_neighbours=27).all()
    # A colour-gradient threshold above a face's value flags only edges and corners.
    edges = surface.detect(points, dx, "colour_gradient", face_fraction=1.2).sum()
    assert 0 < edges < n**3 - (n - 2) ** 3


def test_non_finite_points_are_surface_and_lists_work() -> None:
    points = lattice_block(6, 0.01).tolist()
    points.append([np.nan, 0.0, 0.0])
    flags = surface.detect(points, 0.01)
    assert flags[-1] and flags[:-1].sum() == 6**3 - 4**3


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (
            {"detector": "cover"},
            r"detector must be one of \[\"cover_vector\", \"colour_gradient\", \"neighbour_count\"\]",
        ),
        ({"spacing": 0.0}, "spacing must be a finite length > 0"),
        ({"spacing": float("nan")}, "spacing must be a finite length > 0"),
        ({"r2": 0.5}, r"r2 must be finite and ≥ r1 = 0.95"),
        ({"r1": -1.0}, "r1 must be finite and > 0"),
        ({"cone_angle_deg": 360.0}, r"cone_angle_deg must be in \(0, 360\)"),
        ({"min_neighbours": -1}, "min_neighbours must be ≥ 0"),
        ({"detector": "neighbour_count", "r1": 1.0}, 'r1 applies to detector="cover_vector" only'),
        ({"face_fraction": 0.5}, 'face_fraction applies to detector="colour_gradient" only'),
        ({"detector": "colour_gradient", "support_ratio": 1.0}, r"h/dx = 1 must lie in \(1, 16\]"),
        ({"detector": "neighbour_count", "count_fraction": 0.0}, "fraction must be a finite fraction > 0"),
        ({"bodies": [0, 1]}, r"bodies must have shape \(27,\), one body id per position; got shape \(2,\)"),
        ({"bodies": [-1] * 27}, r"bodies\[0\] = -1: body ids must lie in"),
    ],
)
def test_bad_parameters_are_refused(kwargs: dict, message: str) -> None:
    args = {"positions": lattice_block(3, 0.01), "spacing": 0.01, **kwargs}
    with pytest.raises(ValueError, match=message):
        surface.detect(**args)


def test_bad_positions_are_refused() -> None:
    with pytest.raises(ValueError, match=r"positions must have shape \(n, 3\); got shape \(4, 2\)"):
        surface.detect(np.zeros((4, 2)), 0.01)
    far = np.array([[0.0, 0.0, 0.0], [1e6, 0.0, 0.0]])
    with pytest.raises(ValueError, match="more than 1e6 detection radii"):
        surface.detect(far, 0.01)
    assert surface.detect(np.zeros((0, 3)), 0.01).shape == (0,)
