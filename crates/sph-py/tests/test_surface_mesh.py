"""Liquid surfaces from Python: `sim.export_surface` writes a mesh a third-party reader (meshio)
opens, closed around a resting drop, enclosing the particles' volume N·Δx³ within 5 %."""

from __future__ import annotations

from pathlib import Path

import meshio
import numpy as np
import pytest
import sphrs

from conftest import SCENES


def edges_used_twice(triangles: np.ndarray) -> bool:
    """Every undirected edge of the triangles belongs to exactly two of them (a closed surface)."""
    edges = np.sort(np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    return bool(np.all(counts == 2))


def enclosed_volume(points: np.ndarray, triangles: np.ndarray) -> float:
    """Σ a·(b×c)/6 over the triangles (divergence theorem), in float64."""
    a, b, c = (points[triangles[:, k]].astype(np.float64) for k in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


@pytest.mark.parametrize("extension", ["ply", "obj"])
def test_a_resting_drop_has_a_closed_surface_of_its_volume(tmp_path: Path, extension: str) -> None:
    # The cube → sphere drop (zero gravity, surface tension) at Δx = 2 cm, left to round off.
    scene = sphrs.Scene.load(
        SCENES / "cube_to_sphere.toml", set={"simulation.particle_spacing": 0.02, "simulation.duration": 1.0}
    )
    sim = sphrs.Simulation(scene)
    sim.advance_frames(sim.frame_count)
    path = tmp_path / f"drop.{extension}"
    written = sim.export_surface(path)
    mesh = meshio.read(path)
    triangles = mesh.cells_dict["triangle"]
    assert len(triangles) == written["triangles"] and len(mesh.points) == written["vertices"]
    assert edges_used_twice(triangles), "the surface is closed"
    volume = enclosed_volume(mesh.points, triangles)
    particles = sim.n_particles * 0.02**3
    print(f"{sim.n_particles} particles: {len(triangles)} triangles, volume {volume:.4e} m³ = {volume / particles:.4f} × N·Δx³")
    assert volume == pytest.approx(written["volume"], rel=1e-4)
    assert abs(volume / particles - 1.0) < 0.05


def test_export_surface_refuses_what_it_cannot_write(tank: sphrs.Simulation, tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"\.ply or \.obj"):
        tank.export_surface(tmp_path / "x.stl")
    with pytest.raises(ValueError, match='no phase "lava"'):
        tank.export_surface(tmp_path / "x.ply", phase="lava")
    written = tank.export_surface(tmp_path / "water.ply", phase="water")
    assert written["particles"] == tank.n_particles and written["triangles"] > 0
