"""Shared fixtures: paths into the repository and small scenes that step in milliseconds."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import sphrs

ROOT = Path(__file__).resolve().parents[3]
SCENES = ROOT / "scenes"
TANK = SCENES / "hydrostatic_tank.toml"


@pytest.fixture
def tank_scene() -> sphrs.Scene:
    """The hydrostatic tank at Δx = 0.05 m: 800 fluid and 1936 boundary particles."""
    return sphrs.Scene.load(TANK, set={"simulation.particle_spacing": 0.05})


@pytest.fixture
def tank(tank_scene: sphrs.Scene) -> sphrs.Simulation:
    """A simulation of :func:`tank_scene`."""
    return sphrs.Simulation(tank_scene)


def lattice_block(n: int, dx: float) -> np.ndarray:
    """An n×n×n simple-cubic block of spacing dx, float64 (n³, 3)."""
    axis = np.arange(n) * dx
    grid = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), axis=-1)
    return grid.reshape(-1, 3)
