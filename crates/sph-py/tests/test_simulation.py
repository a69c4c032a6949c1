"""Simulations: construction, stepping, the particle arrays (shapes, dtypes, id order),
setting state, bubbles, exports and the errors for bad input."""

from __future__ import annotations

import os
import re
import threading
import warnings
from pathlib import Path

import numpy as np
import pytest
import sphrs
from conftest import SCENES, TANK


def test_unknown_backend_names_the_valid_ones(tank_scene: sphrs.Scene) -> None:
    with pytest.raises(sphrs.BackendError) as e:
        sphrs.Simulation(tank_scene, backend="vulkan")
    assert isinstance(e.value, sphrs.SphError)
    assert 'unknown backend "vulkan"' in str(e.value) and '["cpu", "gpu", "auto"]' in str(e.value)
    assert sphrs.BACKENDS == ["cpu", "gpu", "auto"]
    assert sphrs.Simulation(tank_scene, backend="cpu").backend == "cpu"


def gpu_or_skip(scene: sphrs.Scene) -> sphrs.Simulation:
    """The scene on the GPU backend; skipped without an adapter unless SPHRS_REQUIRE_GPU=1."""
    try:
        return sphrs.Simulation(scene, backend="gpu")
    except sphrs.BackendError as e:
        if os.environ.get("SPHRS_REQUIRE_GPU") == "1" or "adapter" not in str(e):
            raise
        pytest.skip(str(e))


def test_the_gpu_backend_steps_as_the_cpu_does(tank_scene: sphrs.Scene) -> None:
    gpu = gpu_or_skip(tank_scene)
    cpu = sphrs.Simulation(tank_scene)
    assert gpu.backend == "gpu" and "gpu" in repr(gpu)
    gpu.step(5)
    cpu.step(5)
    np.testing.assert_array_equal(gpu.ids, cpu.ids)
    np.testing.assert_allclose(gpu.positions, cpu.positions, rtol=0, atol=1e-6)
    np.testing.assert_allclose(gpu.densities, cpu.densities, rtol=1e-4)
    assert gpu.stats()["iterations"] == cpu.stats()["iterations"]


def test_auto_picks_a_backend_and_says_so(tank_scene: sphrs.Scene) -> None:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sim = sphrs.Simulation(tank_scene, backend="auto")
    assert sim.backend in ("cpu", "gpu")
    if sim.backend == "cpu":
        assert any("auto: running on the CPU" in str(w.message) for w in caught)


def test_a_gpu_scene_without_a_feature_names_it() -> None:
    scene = sphrs.Scene.load(SCENES / "dripping_tap.toml")
    try:
        sphrs.Simulation(scene, backend="gpu")
    except sphrs.BackendError as e:
        if "adapter" in str(e) and os.environ.get("SPHRS_REQUIRE_GPU") != "1":
            pytest.skip(str(e))
        assert "emitters" in str(e) and "--backend cpu" in str(e)
    else:
        pytest.fail("the GPU backend took a scene with an emitter")


def test_a_simulation_takes_a_scene_a_path_or_a_dict(tank_scene: sphrs.Scene) -> None:
    from_scene = sphrs.Simulation(tank_scene)
    from_dict = sphrs.Simulation(tank_scene.to_dict())
    from_path = sphrs.Simulation(TANK)
    assert from_scene.n_particles == from_dict.n_particles == 800
    assert from_path.n_particles == 6400
    assert from_scene.scene == tank_scene
    with pytest.raises(TypeError, match="scene must be"):
        sphrs.Simulation(42)  # type: ignore[arg-type]
    with pytest.raises(sphrs.SceneError, match="cannot read the file"):
        sphrs.Simulation(SCENES / "missing.toml")


def test_stepping_advances_time_steps_and_frames(tank: sphrs.Simulation) -> None:
    assert (tank.time, tank.steps, tank.frame) == (0.0, 0, 0)
    dt = tank.info()["dt"]
    last = tank.step()
    assert last["step"] == 0 and last["iterations"] >= 3
    last = tank.step(4)
    assert last["step"] == 4 and tank.steps == 5
    # Fixed step: time counts steps exactly.
    assert tank.time == pytest.approx(5 * dt, rel=1e-6)
    # A frame of a fixed-step scene is `substeps` steps, wherever it starts.
    frames = tank.advance_frames(2)
    assert [f["frame"] for f in frames] == [1, 2] and tank.frame == 2
    assert all(f["steps"] == 10 for f in frames) and tank.steps == 25
    assert frames[-1]["time"] == tank.time == pytest.approx(25 * dt, rel=1e-6)
    stats = tank.stats()
    assert set(stats) >= {"dt", "iterations", "max_density_error", "mean_density_error", "max_speed", "times"}
    assert stats["step"] == tank.steps - 1
    [body] = stats["bodies"]
    assert body["name"] == "fluid[0] (water)" and body["particles"] == 800
    assert 0 < body["surface"] < 800
    assert tank.frame_count == 150


def test_adaptive_steps_go_on_past_frame_times() -> None:
    """`step` never counts frames; an adaptive run stepped with it still goes on past each frame
    time at the step its bounds allow (it once stalled there at 1e-9 s)."""
    scene = sphrs.Scene.load(
        TANK, set={"simulation.particle_spacing": 0.05, "simulation.time_step": "adaptive"}
    )
    sim = sphrs.Simulation(scene)
    frame_dt = 1.0 / scene.to_dict()["simulation"]["fps"]
    sim.step(3 * sim.info()["substeps"] + 1)
    assert sim.time > 3 * frame_dt
    assert sim.stats()["dt"] > 1e-6
    assert sim.frame == 0


def test_counts_must_be_positive(tank: sphrs.Simulation) -> None:
    for n in (0, -3):
        with pytest.raises(ValueError, match="n must be at least 1"):
            tank.step(n)
        with pytest.raises(ValueError, match="n must be at least 1"):
            tank.advance_frames(n)
    assert tank.steps == 0


def test_arrays_have_their_shapes_dtypes_and_id_order(tank: sphrs.Simulation) -> None:
    tank.step(3)
    n = tank.n_particles
    expected = {
        "positions": (np.float32, (n, 3)),
        "velocities": (np.float32, (n, 3)),
        "ids": (np.uint32, (n,)),
        "phases": (np.uint32, (n,)),
        "densities": (np.float32, (n,)),
        "pressures": (np.float32, (n,)),
        "surface": (np.bool_, (n,)),
        "film": (np.float32, (n,)),
        "bodies": (np.uint32, (n,)),
    }
    for name, (dtype, shape) in expected.items():
        a = getattr(tank, name)
        assert a.dtype == dtype and a.shape == shape, name
        assert a.flags["C_CONTIGUOUS"] and a.flags["WRITEABLE"], name
    np.testing.assert_array_equal(tank.ids, np.arange(n))
    assert tank.phase_names == ["water", "tank"]
    assert set(np.unique(tank.phases)) == {0}
    assert tank.kinds.dtype == np.uint8 and tank.kinds.shape == (n,) and not tank.kinds.any()
    # The engine's own id-order snapshot (a sort) agrees with the arrays (a counting pass),
    # although the engine keeps its particles in grid order.
    snap = tank.particles()
    for name in ("positions", "velocities", "ids", "densities", "pressures", "surface", "film"):
        np.testing.assert_array_equal(getattr(tank, name), snap[name], err_msg=name)
    np.testing.assert_array_equal(snap["kinds"], np.zeros(n, np.uint8))
    assert snap["time"] == tank.time and snap["phase_names"] == tank.phase_names


def test_arrays_are_snapshots_not_views(tank: sphrs.Simulation) -> None:
    x = tank.positions
    before = x.copy()
    x[:] = 123.0
    np.testing.assert_array_equal(tank.positions, before)
    tank.step()
    np.testing.assert_array_equal(x, 123.0)


def test_particles_with_boundary_follow_the_fluid(tank: sphrs.Simulation) -> None:
    p = tank.particles(include_boundary=True)
    n, nb = tank.n_particles, tank.n_boundary
    assert p["positions"].shape == (n + nb, 3)
    np.testing.assert_array_equal(p["kinds"], np.r_[np.zeros(n), np.ones(nb)].astype(np.uint8))
    np.testing.assert_array_equal(p["ids"], np.arange(n + nb))
    assert set(p["phases"][n:]) == {1}
    np.testing.assert_array_equal(p["velocities"][n:], 0.0)


def test_setting_velocities_moves_the_particle_with_that_id(tank: sphrs.Simulation) -> None:
    # Zero gravity: one step moves each particle by dt·v plus the pressure response, which is
    # tiny for a resting lattice compared with the kick given to one particle.
    sim = sphrs.Simulation(tank.scene.with_overrides({"simulation.gravity": [0.0, 0.0, 0.0]}))
    dt = sim.info()["dt"]
    x0 = sim.positions
    v = np.zeros((sim.n_particles, 3))  # float64: converted
    kicked = 417
    v[kicked] = [0.5, 0.0, 0.0]
    sim.velocities = v
    np.testing.assert_allclose(sim.velocities, v, atol=0)
    sim.step()
    moved = np.linalg.norm(sim.positions - x0, axis=1)
    assert np.argmax(moved) == kicked
    assert moved[kicked] == pytest.approx(0.5 * dt, rel=0.2)


def test_setting_positions_from_any_array_like(tank: sphrs.Simulation) -> None:
    x = tank.positions.astype(np.float64)
    x[:, 1] += 0.001
    tank.positions = x
    np.testing.assert_allclose(tank.positions, x, rtol=0, atol=1e-6)
    tank.positions = x.tolist()
    tank.positions = np.asfortranarray(x)
    tank.positions = x[::1]
    np.testing.assert_allclose(tank.positions, x, rtol=0, atol=1e-6)
    tank.step()


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (np.zeros((3, 3)), r"positions must have shape \(800, 3\) \(one row per fluid particle.*got shape \(3, 3\)"),
        (np.zeros((800, 2)), r"got shape \(800, 2\)"),
        (np.zeros(2400), r"got shape \(2400,\)"),
        (np.zeros((800, 3, 1)), r"got shape \(800, 3, 1\)"),
        (np.float32(1.0), r"got shape \(\)"),
    ],
)
def test_wrong_shapes_are_refused_with_the_shape_needed(tank: sphrs.Simulation, value, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        tank.positions = value
    with pytest.raises(ValueError, match=message.replace("positions", "velocities")):
        tank.velocities = value


def test_bad_values_are_refused(tank: sphrs.Simulation) -> None:
    x = tank.positions
    x[7, 2] = np.nan
    with pytest.raises(ValueError, match=r"invalid positions: value 7 \(in ascending id order\) is not finite"):
        tank.positions = x
    with pytest.raises(ValueError, match="could not convert"):
        tank.positions = [["a", "b", "c"]] * 800
    with pytest.raises((TypeError, AttributeError)):
        del tank.positions
    # Nothing was changed by the failed assignments.
    assert np.isfinite(tank.positions).all()


def test_an_unstable_run_raises_simulation_error(tank_scene: sphrs.Scene) -> None:
    # No walls (their guard would stop the particle) and no gravity (no warning either).
    d = tank_scene.to_dict()
    d["solid"], d["simulation"]["gravity"] = [], [0.0, 0.0, 0.0]
    sim = sphrs.Simulation(d)
    v = np.zeros((sim.n_particles, 3), np.float32)
    v[5] = [1e4, 0, 0]
    sim.velocities = v
    with pytest.raises(sphrs.SimulationError) as e:
        sim.step()
    assert isinstance(e.value, sphrs.SphError)
    # XSPH shares the kick with the neighbours; the error names the lowest offending id.
    assert re.search(
        r"step 0 \(t = 0\.00000 s\): particle id \d+ has speed [\d.]+ m/s above the bound 50\.000 m/s", str(e.value)
    )
    assert "likely cause" in str(e.value)


def test_info_reports_the_resolved_scene(tank: sphrs.Simulation) -> None:
    info = tank.info()
    assert info["n_fluid"] == 800 and info["n_boundary"] == 1936
    assert info["particle_spacing"] == pytest.approx(0.05)
    assert info["support_radius"] == pytest.approx(0.1)
    assert [p["name"] for p in info["phases"]] == ["water", "tank"]


def test_bubbles_pop_and_ids_retire() -> None:
    sim = sphrs.Simulation(SCENES / "popping_bubbles.toml")
    names = [b["name"] for b in sim.bubbles]
    assert names == ["a", "b", "c", "d"]
    assert sim.bodies.max() == 3 and sim.film.max() > 0
    n = sim.n_particles
    removed = sim.pop_bubble("b")
    assert removed > 0 and sim.n_particles == n - removed
    assert [b["popped"] for b in sim.bubbles] == [False, True, False, False]
    ids = sim.ids
    assert len(ids) == n - removed and (np.diff(ids) > 0).all() and ids[-1] == n - 1
    assert 1 not in set(sim.bodies)
    sim.step()
    # With gaps in the ids the arrays still agree with the engine's own snapshot.
    snap = sim.particles()
    for name in ("positions", "velocities", "ids", "film", "surface"):
        np.testing.assert_array_equal(getattr(sim, name), snap[name], err_msg=name)
    sim.positions = sim.positions
    with pytest.raises(ValueError, match='bubble "b" has already popped'):
        sim.pop_bubble("b")
    with pytest.raises(ValueError, match=r'no bubble "zz"; the scene\'s bubbles are \["a", "b", "c", "d"\]'):
        sim.pop_bubble("zz")


def test_surface_layers_peel_the_fluid(tank: sphrs.Simulation) -> None:
    layers = tank.surface_layers(2)
    assert layers.dtype == np.uint32 and layers.shape == (tank.n_particles,)
    np.testing.assert_array_equal(layers == 0, tank.surface)
    assert set(np.unique(layers)) == {0, 1, sphrs.surface.NOT_PEELED}


def read_ply(path: Path) -> tuple[list[str], np.ndarray]:
    """A binary little-endian PLY: header lines and the vertex records."""
    data = path.read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().splitlines()
    types = {"float": "<f4", "uint": "<u4", "uchar": "u1", "int": "<i4"}
    fields = [(line.split()[2], types[line.split()[1]]) for line in header if line.startswith("property")]
    count = next(int(line.split()[2]) for line in header if line.startswith("element vertex"))
    return header, np.frombuffer(data[end:], dtype=np.dtype(fields), count=count)


def test_export_round_trips(tank: sphrs.Simulation, tmp_path: Path) -> None:
    tank.step(2)
    ply = tmp_path / "state.ply"
    tank.export_ply(ply)  # the scene says include_boundary = false
    header, v = read_ply(ply)
    assert header[0] == "ply" and "format binary_little_endian 1.0" in header
    assert f"element vertex {tank.n_particles}" in header
    x = np.stack([v["x"], v["y"], v["z"]], axis=1)
    np.testing.assert_array_equal(x, tank.positions)
    np.testing.assert_array_equal(v["id"], tank.ids)
    np.testing.assert_array_equal(v["pressure"], tank.pressures)
    time_line = next(line for line in header if line.startswith("comment sphrs time"))
    assert float(time_line.split()[-1]) == pytest.approx(tank.time)
    tank.export_ply(ply, include_boundary=True)
    _, v = read_ply(ply)
    assert len(v) == tank.n_particles + tank.n_boundary and v["kind"].sum() == tank.n_boundary

    vtp = tmp_path / "state.vtp"
    tank.export_vtk(vtp)
    text = vtp.read_bytes()
    assert text.startswith((b"<?xml", b"<VTKFile"))
    assert f'NumberOfPoints="{tank.n_particles}"'.encode() in text
    with pytest.raises(OSError, match="cannot write"):
        tank.export_ply(tmp_path / "no" / "such" / "dir.ply")


def test_reading_while_another_thread_steps_waits_instead_of_failing(tank: sphrs.Simulation) -> None:
    errors: list[BaseException] = []

    def stepper() -> None:
        try:
            tank.step(40)
        except BaseException as e:  # noqa: BLE001 - reported below
            errors.append(e)

    t = threading.Thread(target=stepper)
    t.start()
    shapes = {tank.positions.shape for _ in range(20)}
    t.join()
    assert not errors and shapes == {(800, 3)} and tank.steps == 40


def test_repr_names_the_scene(tank: sphrs.Simulation) -> None:
    assert repr(tank).startswith('Simulation(scene="hydrostatic_tank", backend="cpu", n_particles=800')
    assert "hydrostatic_tank" in repr(tank.scene)
