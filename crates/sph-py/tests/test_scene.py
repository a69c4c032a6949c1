"""Scenes: loading, dict and text round trips, overrides, and the engine's error messages."""

from __future__ import annotations

import json
import math
import pickle
from pathlib import Path

import numpy as np
import pytest
import sphrs
from conftest import SCENES, TANK


def test_every_shipped_scene_round_trips_through_dict_json_and_pickle() -> None:
    for path in sorted(SCENES.glob("*.toml")):
        scene = sphrs.Scene.load(path)
        assert scene.origin == str(path)
        assert scene.name == path.stem
        d = scene.to_dict()
        assert d["format"] == "sphrs-scene/1"
        # Every default is filled in, so the dict is the whole scene.
        assert "solver" in d["simulation"] and "surface" in d["simulation"]
        again = sphrs.Scene.from_dict(d)
        assert again == scene, path
        assert again.to_dict() == d
        assert sphrs.Scene.from_text(scene.to_json(), format="json") == scene
        assert sphrs.Scene.from_text(scene.to_json(indent=None), format="json") == scene
        assert pickle.loads(pickle.dumps(scene)) == scene
        # The dict is plain JSON data.
        assert json.loads(json.dumps(d)) == d


def test_f32_values_come_out_as_written() -> None:
    d = sphrs.Scene.load(TANK).to_dict()
    assert d["simulation"]["particle_spacing"] == 0.025
    assert d["simulation"]["gravity"] == [0.0, -9.81, 0.0]


def test_mapping_and_string_overrides_agree() -> None:
    by_map = sphrs.Scene.load(TANK, set={"simulation.particle_spacing": 0.05, "simulation.kernel": "cubic"})
    by_list = sphrs.Scene.load(TANK, set=["simulation.particle_spacing=0.05", "simulation.kernel=cubic"])
    assert by_map == by_list
    assert by_map.particle_spacing == pytest.approx(0.05)
    assert by_map.to_dict()["simulation"]["kernel"] == "cubic"
    assert by_map.overrides == ["simulation.particle_spacing=0.05", 'simulation.kernel="cubic"']
    base = sphrs.Scene.load(TANK)
    assert base.with_overrides({"simulation.particle_spacing": 0.05, "simulation.kernel": "cubic"}) == by_map
    assert base != by_map


def test_with_overrides_replaces_a_key_and_names_the_value_in_effect(tank_scene: sphrs.Scene) -> None:
    with pytest.raises(sphrs.SceneError) as e:
        tank_scene.with_overrides({"simulation.particle_spacing": -1})
    message = str(e.value)
    assert "`simulation.particle_spacing`: must be a positive length" in message
    assert "got -1" in message and "set by --set simulation.particle_spacing=-1" in message
    assert e.value.problems[0]["key"] == "simulation.particle_spacing"


def test_overrides_reach_into_arrays_and_accept_numpy_values() -> None:
    scene = sphrs.Scene.load(
        TANK,
        set={"phase[0].rest_density": np.float32(998.0), "simulation.gravity": np.array([0.0, -1.0, 0.0])},
    )
    d = scene.to_dict()
    assert d["phase"][0]["rest_density"] == 998.0
    assert d["simulation"]["gravity"] == [0.0, -1.0, 0.0]


def test_an_unknown_key_in_a_dict_names_the_key_without_a_line() -> None:
    d = sphrs.Scene.load(TANK).to_dict()
    d["phase"][0]["viscosty"] = 0.01
    with pytest.raises(sphrs.SceneError) as e:
        sphrs.Scene.from_dict(d)
    assert isinstance(e.value, sphrs.SphError)
    assert e.value.origin == "<dict>"
    [problem] = e.value.problems
    assert problem["key"] == "phase[0].viscosty"
    assert problem["line"] is None
    assert "unknown field `viscosty`, expected one of" in problem["message"]
    assert str(e.value).startswith("<dict>: `phase[0].viscosty`: unknown field")


def test_a_file_error_names_the_line(tmp_path: Path) -> None:
    text = TANK.read_text().replace("viscosity = 0.01", "viscosty = 0.01")
    bad = tmp_path / "typo.toml"
    bad.write_text(text)
    line = next(i for i, l in enumerate(text.splitlines(), 1) if l.startswith("viscosty"))
    with pytest.raises(sphrs.SceneError) as e:
        sphrs.Scene.load(bad)
    assert e.value.problems[0]["line"] == line
    assert str(e.value).startswith(f"{bad}, line {line}: `phase[0].viscosty`: unknown field")


def test_validation_problems_are_all_reported() -> None:
    d = sphrs.Scene.load(TANK).to_dict()
    d["simulation"]["xsph"] = 2.0
    d["phase"][0]["rest_density"] = -5.0
    with pytest.raises(sphrs.SceneError) as e:
        sphrs.Scene.from_dict(d)
    keys = {p["key"] for p in e.value.problems}
    assert {"simulation.xsph", "phase[0].rest_density"} <= keys
    assert len(str(e.value).splitlines()) == len(e.value.problems)


@pytest.mark.parametrize(
    ("make", "expected"),
    [
        (lambda: sphrs.Scene.load(SCENES / "missing.toml"), "cannot read the file"),
        (lambda: sphrs.Scene.load(TANK.with_suffix(".yaml")), "unknown scene file extension"),
        (lambda: sphrs.Scene.from_text("format = \n"), "<text>, line 1: not valid TOML"),
        (lambda: sphrs.Scene.from_text("{", format="json"), "not valid JSON"),
        (lambda: sphrs.Scene.load(TANK, set=["name.x=1"]), "--set name.x=1: `name.x`: `name` is not a table"),
        (lambda: sphrs.Scene.load(TANK, set=["fluid[3].jitter=0.1"]), "index 3 is out of range"),
        (lambda: sphrs.Scene.load(TANK, set=["simulation.substeps=2"]), "exceeds the CFL bound"),
        (
            lambda: sphrs.Scene.from_dict({"format": "sphrs-scene/1", "simulation": {"particle_spacing": math.nan}}),
            "`simulation.particle_spacing`: NaN is not a finite number",
        ),
        (
            lambda: sphrs.Scene.from_dict({"format": "sphrs-scene/1", "simulation": {"particle_spacing": object()}}),
            "`simulation.particle_spacing`: a value of type object has no place in a scene",
        ),
        (
            lambda: sphrs.Scene.from_dict({"format": "sphrs-scene/1", "simulation": {"particle_spacing": 0.1}}),
            "<dict>: `fluid`: the scene has no [[fluid]]",
        ),
    ],
)
def test_scene_errors_carry_the_engine_message(make, expected: str) -> None:
    with pytest.raises(sphrs.SceneError) as e:
        make()
    assert expected in str(e.value)


def test_bad_arguments_raise_python_errors() -> None:
    with pytest.raises(TypeError, match="takes a dict"):
        sphrs.Scene.from_dict([1, 2])  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="not one string"):
        sphrs.Scene.load(TANK, set="simulation.xsph=0.1")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="expected key.path=value"):
        sphrs.Scene.load(TANK, set=["simulation.xsph"])
    with pytest.raises(ValueError, match="format must be"):
        sphrs.Scene.from_text("", format="yaml")


def test_text_and_dict_scenes_without_a_name_stay_unnamed() -> None:
    d = sphrs.Scene.load(TANK).to_dict()
    del d["name"]
    assert sphrs.Scene.from_dict(d).name is None
    text = TANK.read_text().replace('name = "hydrostatic_tank"', "")
    assert sphrs.Scene.from_text(text).name is None
    assert sphrs.Scene.from_text(TANK.read_text()).name == "hydrostatic_tank"
    assert sphrs.Scene.load(TANK).phase_names == ["water", "tank"]
