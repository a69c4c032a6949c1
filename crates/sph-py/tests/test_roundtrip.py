"""Exported frames read back by independent third-party readers.

PLY (crates/sph-core/src/io/ply.rs) goes through ``meshio.read`` and ``plyfile.PlyData.read``,
VTP (crates/sph-core/src/io/vtk.rs) through VTK's own ``vtkXMLPolyDataReader``, and the ``.pvd``
series that ``sphrs run`` writes through ``xml.etree``. Every position and every per-vertex
attribute the writers document (velocity, density, pressure, id, phase, kind, surface, film)
must come back bit for bit, in the same (id) order, as the Python API reports it for the same
state: fluid rows in ascending id, then the boundary rows with kind 1.

The readers are imported at the top on purpose: without them this module fails to collect,
which fails the run, rather than skipping (scripts/test.sh installs them).
"""

from __future__ import annotations

import importlib.metadata
import os
import shutil
import subprocess
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import meshio
import numpy as np
import plyfile
import pytest
import sphrs
from conftest import ROOT, SCENES, TANK
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkLogger, vtkOutputWindow, vtkStringOutputWindow
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

# VTK reports errors through its output window, never as exceptions: each read installs a
# string window and fails on anything written to it. Its own logger would also print them to
# stderr; the window already carries them into the assertion message.
vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)

# The PLY vertex properties in file order, as the writer documents them (ply.rs, PROPERTIES).
PLY_PROPERTIES = [
    ("x", "float"),
    ("y", "float"),
    ("z", "float"),
    ("vx", "float"),
    ("vy", "float"),
    ("vz", "float"),
    ("density", "float"),
    ("pressure", "float"),
    ("id", "uint"),
    ("phase", "uint"),
    ("kind", "uchar"),
    ("surface", "uchar"),
    ("film", "float"),
]
# The VTP point-data arrays in file order (vtk.rs, arrays()): name, VTK type, components.
VTP_ARRAYS = [
    ("velocity", "Float32", 3),
    ("density", "Float32", 1),
    ("pressure", "Float32", 1),
    ("id", "UInt32", 1),
    ("phase", "UInt32", 1),
    ("kind", "UInt8", 1),
    ("surface", "UInt8", 1),
    ("film", "Float32", 1),
]
VTK_DTYPES = {"Float32": np.float32, "UInt32": np.uint32, "UInt8": np.uint8}


def expected_columns(state: dict[str, Any]) -> dict[str, np.ndarray]:
    """The API's arrays (``Simulation.particles()`` keys) under the exported names and dtypes."""
    pos, vel = state["positions"], state["velocities"]
    return {
        "x": pos[:, 0],
        "y": pos[:, 1],
        "z": pos[:, 2],
        "vx": vel[:, 0],
        "vy": vel[:, 1],
        "vz": vel[:, 2],
        "velocity": vel,
        "density": state["densities"],
        "pressure": state["pressures"],
        "id": state["ids"],
        "phase": state["phases"],
        "kind": state["kinds"],
        # A bool in the API, the 0/1 byte the writers document in the files.
        "surface": state["surface"].astype(np.uint8),
        "film": state["film"],
    }


def api_state(sim: sphrs.Simulation) -> dict[str, Any]:
    """The fluid state through the per-array properties (not ``particles()``), kinds included."""
    return {
        "positions": sim.positions,
        "velocities": sim.velocities,
        "densities": sim.densities,
        "pressures": sim.pressures,
        "ids": sim.ids,
        "phases": sim.phases,
        "kinds": sim.kinds,
        "surface": sim.surface,
        "film": sim.film,
    }


def assert_bits(actual: Any, expected: np.ndarray, what: str) -> None:
    """Same dtype, shape and bytes: floats compared as their bit patterns (-0.0 ≠ 0.0)."""
    actual = np.asarray(actual)
    assert actual.dtype == expected.dtype, f"{what}: dtype {actual.dtype}, expected {expected.dtype}"
    assert actual.shape == expected.shape, f"{what}: shape {actual.shape}, expected {expected.shape}"
    if expected.dtype.kind == "f":
        view = np.dtype(f"u{expected.dtype.itemsize}")
        mismatch = np.flatnonzero(np.ascontiguousarray(actual).view(view) != np.ascontiguousarray(expected).view(view))
    else:
        mismatch = np.flatnonzero(actual != expected)
    assert mismatch.size == 0, (
        f"{what}: {mismatch.size} of {expected.size} values differ, first at flat index {mismatch[0]}: "
        f"{actual.reshape(-1)[mismatch[0]]!r} != {expected.reshape(-1)[mismatch[0]]!r}"
    )


def assert_non_trivial(state: dict[str, Any], boundary: bool) -> None:
    """The state exercises every attribute: moving fluid, pressure, both surface flags, …"""
    fluid = state["kinds"] == 0
    assert np.any(state["velocities"][fluid] != 0) and np.any(state["pressures"] > 0)
    assert np.unique(state["densities"]).size > 10 and set(np.unique(state["surface"])) == {False, True}
    assert np.all(np.diff(state["ids"].astype(np.int64)) > 0), "rows are in ascending id order"
    if boundary:
        assert set(np.unique(state["kinds"])) == {0, 1} and np.unique(state["phases"]).size >= 2


@dataclass
class Frame:
    """One exported state and the API's view of it."""

    name: str
    state: dict[str, Any]  # Simulation.particles(include_boundary=...) at export time
    time: float
    n_fluid: int
    n_boundary: int  # boundary rows in the files
    ply: Path
    vtp: Path

    @property
    def n(self) -> int:
        return self.n_fluid + self.n_boundary


def export_frame(sim: sphrs.Simulation, out: Path, name: str, include_boundary: bool) -> Frame:
    ply, vtp = out / f"{name}.ply", out / f"{name}.vtp"
    sim.export_ply(ply, include_boundary=include_boundary)
    sim.export_vtk(vtp, include_boundary=include_boundary)
    state = sim.particles(include_boundary=include_boundary)
    n_boundary = sim.n_boundary if include_boundary else 0
    assert len(state["ids"]) == sim.n_particles + n_boundary
    return Frame(name, state, sim.time, sim.n_particles, n_boundary, ply, vtp)


@pytest.fixture(scope="module", params=["tank", "bubbles"])
def frame(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Frame:
    """Two small stepped states, exported with every row the writers can hold.

    ``tank``: the hydrostatic tank at Δx = 0.05 m, 800 fluid and 1936 boundary particles (two
    phases, both kinds), two frames in: the water is moving and under pressure.
    ``bubbles``: the four popping bubbles at Δx = 0.02 m, 428 particles in four gas phases, two
    frames in: the per-body surface detector has given the film fractions non-zero values.
    """
    out = tmp_path_factory.mktemp(f"roundtrip-{request.param}")
    if request.param == "tank":
        sim = sphrs.Simulation(sphrs.Scene.load(TANK, set={"simulation.particle_spacing": 0.05}))
        sim.advance_frames(2)
        f = export_frame(sim, out, "tank", include_boundary=True)
        assert (f.n_fluid, f.n_boundary) == (800, 1936)
        assert_non_trivial(f.state, boundary=True)
    else:
        scene = sphrs.Scene.load(SCENES / "popping_bubbles.toml", set={"simulation.particle_spacing": 0.02})
        sim = sphrs.Simulation(scene)
        sim.advance_frames(2)
        f = export_frame(sim, out, "bubbles", include_boundary=True)
        assert f.n_boundary == 0 and 200 <= f.n_fluid <= 2000
        assert_non_trivial(f.state, boundary=False)
        assert np.any(f.state["film"] > 0) and np.unique(f.state["phases"]).size == 4
    assert f.time == f.state["time"] > 0
    return f


# --- PLY ---------------------------------------------------------------------------------------


def ply_header(path: Path) -> tuple[list[str], int]:
    """The header lines and the offset of the first data byte."""
    data = path.read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    return data[:end].decode("ascii").splitlines(), end


def test_ply_through_plyfile(frame: Frame) -> None:
    ply = plyfile.PlyData.read(str(frame.ply))
    assert not ply.text and ply.byte_order == "<", "binary little-endian"
    assert [e.name for e in ply.elements] == ["vertex"]
    vertex = ply["vertex"]
    assert vertex.count == frame.n
    props = [(p.name, p.val_dtype) for p in vertex.properties]
    # plyfile normalises type names to its sized codes: float → f4, uint → u4, uchar → u1.
    codes = {"float": "f4", "uint": "u4", "uchar": "u1"}
    assert props == [(name, codes[ty]) for name, ty in PLY_PROPERTIES]
    assert all(not isinstance(p, plyfile.PlyListProperty) for p in vertex.properties)
    # The frame time in the header comment, printed so it parses back to the same f64.
    [time_comment] = [c for c in ply.comments if c.startswith("sphrs time ")]
    assert float(time_comment.split()[-1]) == frame.time
    # No bytes after the last record: the file is exactly header + n records.
    _, body = ply_header(frame.ply)
    assert frame.ply.stat().st_size == body + frame.n * vertex.data.dtype.itemsize

    expected = expected_columns(frame.state)
    for name, _ in PLY_PROPERTIES:
        column = vertex[name]
        # Little-endian in the file; compared in the host's order (the same dtype on x86/ARM).
        assert column.dtype.byteorder in "<=|", f"{name}: {column.dtype}"
        assert_bits(column.astype(column.dtype.newbyteorder("=")), expected[name], f"plyfile {name}")
    positions = np.stack([vertex["x"], vertex["y"], vertex["z"]], axis=1)
    assert_bits(positions, frame.state["positions"], "plyfile positions")
    print(
        f"\nplyfile {importlib.metadata.version('plyfile')} {frame.name}: "
        f"{frame.n} vertices ({frame.n_boundary} boundary), 13 properties bit-equal, t = {frame.time}"
    )


def test_ply_through_meshio(frame: Frame) -> None:
    mesh = meshio.read(frame.ply)
    # A point cloud: vertices only, no faces.
    assert sum(len(c.data) for c in mesh.cells) == 0
    assert_bits(mesh.points, frame.state["positions"], "meshio points")
    attributes = [name for name, _ in PLY_PROPERTIES if name not in ("x", "y", "z")]
    assert list(mesh.point_data) == attributes
    expected = expected_columns(frame.state)
    for name in attributes:
        got = np.asarray(mesh.point_data[name])
        want = expected[name]
        if want.dtype == np.uint8:
            # meshio 5.3.5 maps the binary PLY type `uchar` to int8 (meshio/ply/_ply.py; it
            # reads `uint8` as uint8): the same byte, reinterpreted. kind and surface are 0/1.
            assert got.dtype in (np.uint8, np.int8), f"meshio {name}: {got.dtype}"
            got = got.view(np.uint8)
        assert_bits(got, want, f"meshio {name}")
    print(
        f"\nmeshio {importlib.metadata.version('meshio')} {frame.name}: {frame.n} points and 10 point-data arrays bit-equal"
    )


# --- VTP ---------------------------------------------------------------------------------------


def read_vtp(path: Path) -> vtkPolyData:
    """Reads `path` with vtkXMLPolyDataReader and fails on any error or warning VTK reports."""
    window = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(window)
    reader = vtkXMLPolyDataReader()
    assert reader.CanReadFile(str(path)), f"vtkXMLPolyDataReader does not recognise {path}"
    reader.SetFileName(str(path))
    reader.Update()
    messages = window.GetOutput()
    assert not messages, f"VTK reported, reading {path}:\n{messages}"
    output = reader.GetOutput()
    # A copy, so the data outlives the reader.
    poly = vtkPolyData()
    poly.DeepCopy(output)
    return poly


def vtp_columns(poly: vtkPolyData) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Points and point-data arrays as numpy, with their VTK types checked against the writer's."""
    points = poly.GetPoints()
    assert points is not None, "no points"
    assert points.GetData().GetDataTypeAsString() == "float", points.GetData().GetClassName()
    pd = poly.GetPointData()
    names = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]
    assert names == [name for name, _, _ in VTP_ARRAYS]
    arrays = {}
    for name, vtk_type, components in VTP_ARRAYS:
        array = pd.GetArray(name)
        assert array.GetNumberOfComponents() == components, name
        values = vtk_to_numpy(array)
        assert values.dtype == VTK_DTYPES[vtk_type], f"{name}: {array.GetClassName()}"
        arrays[name] = values
    # The writer marks the arrays ParaView colours and glyphs by.
    assert pd.GetScalars().GetName() == "density" and pd.GetVectors().GetName() == "velocity"
    return vtk_to_numpy(points.GetData()), arrays


def assert_vtp_matches(poly: vtkPolyData, state: dict[str, Any], what: str) -> None:
    n = len(state["ids"])
    assert poly.GetNumberOfPoints() == n
    # One single-point vertex cell per particle, nothing else.
    cells = [poly.GetNumberOfVerts(), poly.GetNumberOfLines(), poly.GetNumberOfPolys(), poly.GetNumberOfStrips()]
    assert cells == [n, 0, 0, 0], f"{what}: verts, lines, polys, strips = {cells}"
    verts = poly.GetVerts()
    np.testing.assert_array_equal(vtk_to_numpy(verts.GetConnectivityArray()), np.arange(n))
    np.testing.assert_array_equal(vtk_to_numpy(verts.GetOffsetsArray()), np.arange(n + 1))
    points, arrays = vtp_columns(poly)
    assert_bits(points, state["positions"], f"{what} points")
    expected = expected_columns(state)
    for name, _, _ in VTP_ARRAYS:
        assert_bits(arrays[name], expected[name], f"{what} {name}")


def test_vtp_through_vtk(frame: Frame) -> None:
    poly = read_vtp(frame.vtp)
    assert_vtp_matches(poly, frame.state, f"vtk {frame.name}")
    print(
        f"\nvtk {importlib.metadata.version('vtk')} vtkXMLPolyDataReader {frame.name}: {frame.n} points, "
        f"{poly.GetNumberOfVerts()} vertex cells, 8 point-data arrays bit-equal"
    )


def test_vtk_errors_are_not_missed(tmp_path: Path) -> None:
    """The check above is not vacuous: a truncated file makes read_vtp fail."""
    sim = sphrs.Simulation(sphrs.Scene.load(TANK, set={"simulation.particle_spacing": 0.05}))
    good = tmp_path / "good.vtp"
    sim.export_vtk(good)
    data = good.read_bytes()
    bad = tmp_path / "truncated.vtp"
    bad.write_bytes(data[: len(data) // 2])
    with pytest.raises(AssertionError, match="VTK reported"):
        read_vtp(bad)
    assert read_vtp(good).GetNumberOfPoints() == sim.n_particles


# --- the default export, against the per-array properties -------------------------------------


def test_default_export_matches_the_array_properties(tmp_path: Path) -> None:
    """`export_*` without include_boundary follows the scene (the tank says false): the files
    hold exactly the fluid rows that `sim.positions`, `sim.velocities`, … return."""
    sim = sphrs.Simulation(sphrs.Scene.load(TANK, set={"simulation.particle_spacing": 0.05}))
    sim.advance_frames(1)
    sim.export_ply(tmp_path / "f.ply")
    sim.export_vtk(tmp_path / "f.vtp")
    state = api_state(sim)
    assert_non_trivial(state, boundary=False)
    expected = expected_columns(state)

    vertex = plyfile.PlyData.read(str(tmp_path / "f.ply"))["vertex"]
    assert vertex.count == sim.n_particles == 800
    for name, _ in PLY_PROPERTIES:
        assert_bits(vertex[name], expected[name], f"plyfile {name}")
    mesh = meshio.read(tmp_path / "f.ply")
    assert_bits(mesh.points, state["positions"], "meshio points")
    for name in ("vx", "vy", "vz", "density", "pressure", "id", "phase", "film"):
        assert_bits(mesh.point_data[name], expected[name], f"meshio {name}")
    assert_vtp_matches(read_vtp(tmp_path / "f.vtp"), state, "vtk")


# --- `sphrs run`: frames and the .pvd series ---------------------------------------------------


def cargo() -> str:
    found = shutil.which("cargo") or str(Path.home() / ".cargo" / "bin" / "cargo")
    assert Path(found).exists(), "cargo not found: the `sphrs run` test runs the CLI with cargo"
    return found


def test_cli_frames_and_pvd_series(tmp_path: Path) -> None:
    """`sphrs run` writes frames/frame_NNNNN.{ply,vtp} and frames.pvd: the series parses,
    lists exactly the .vtp files there are with increasing times, and each frame reads back
    through vtk and plyfile with the same values as the Python API's run of the same scene."""
    frames, spacing = 3, 0.05
    out = tmp_path / "run"
    overrides = {"simulation.particle_spacing": spacing, "output.include_boundary": True}
    cmd = [cargo(), "run", "--release", "--quiet", "--bin", "sphrs", "--", "run", str(TANK)]
    cmd += ["--out", str(out), "--frames", str(frames), "--quiet"]
    for key, value in overrides.items():
        cmd += ["--set", f"{key}={str(value).lower()}"]
    run = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env=dict(os.environ), check=False)
    assert run.returncode == 0, f"{' '.join(cmd)} failed:\n{run.stdout}\n{run.stderr}"

    pvd = out / "frames.pvd"
    root = ET.parse(pvd).getroot()
    assert root.tag == "VTKFile" and root.get("type") == "Collection"
    [collection] = list(root)
    assert collection.tag == "Collection"
    datasets = list(collection)
    assert all(d.tag == "DataSet" for d in datasets)
    times = [float(d.get("timestep", "nan")) for d in datasets]
    files = [d.get("file", "") for d in datasets]
    assert len(datasets) == frames + 1, "frame 0 (the initial state) and one per frame"
    assert np.all(np.diff(times) > 0), f"times not increasing: {times}"
    # Relative to the .pvd's folder, as ParaView resolves them, and every .vtp is listed.
    assert all((out / f).is_file() for f in files), files
    assert sorted(files) == sorted(str(p.relative_to(out)) for p in (out / "frames").glob("*.vtp"))
    assert files == [f"frames/frame_{i:05}.vtp" for i in range(frames + 1)]
    fps = sphrs.Scene.load(TANK).to_dict()["simulation"]["fps"]
    np.testing.assert_allclose(times, np.arange(frames + 1) / fps, rtol=1e-9, atol=1e-12)

    # The same scene in the Python API, frame by frame: the engine is deterministic, so the
    # CLI's files hold the very bits the API reports (frame 0: the initial sampling).
    sim = sphrs.Simulation(sphrs.Scene.load(TANK, set=overrides))
    for i, (t, f) in enumerate(zip(times, files)):
        if i > 0:
            sim.advance_frames(1)
        state = sim.particles(include_boundary=True)
        assert state["time"] == t, f"frame {i}: the .pvd says t = {t}, the API {state['time']}"
        if i > 0:
            assert_non_trivial(state, boundary=True)
        assert_vtp_matches(read_vtp(out / f), state, f"vtk {f}")
        ply_path = (out / f).with_suffix(".ply")
        ply = plyfile.PlyData.read(str(ply_path))
        [time_comment] = [c for c in ply.comments if c.startswith("sphrs time ")]
        assert float(time_comment.split()[-1]) == t, f"{ply_path.name}: {time_comment!r}, .pvd t = {t}"
        expected = expected_columns(state)
        for name, _ in PLY_PROPERTIES:
            assert_bits(ply["vertex"][name], expected[name], f"plyfile {ply_path.name} {name}")
        mesh = meshio.read(ply_path)
        assert_bits(mesh.points, state["positions"], f"meshio {ply_path.name} points")
    print(
        f"\nsphrs run: {len(files)} frames of {sim.n_particles} + {sim.n_boundary} particles, "
        f".pvd times {times}, every frame bit-equal to the API through vtk, plyfile and meshio"
    )
