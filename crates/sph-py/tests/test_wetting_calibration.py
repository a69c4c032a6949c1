"""sphrs.wetting and sphrs.calibration: the engine's relations, checked against closed forms
and against what a scene resolves its `contact_angle_deg` and `surface_tension` entries to."""

from __future__ import annotations

import math

import pytest
import sphrs
from conftest import SCENES
from sphrs import calibration, wetting


@pytest.mark.parametrize(
    ("ratio", "vacuum", "paper"),
    [(0.0, 180.0, 90.0), (0.25, 120.0, 75.5225), (0.5, 90.0, 60.0), (0.75, 60.0, 41.4096), (1.0, 0.0, 0.0)],
)
def test_two_phase_angles(ratio: float, vacuum: float, paper: float) -> None:
    for cbb in (1e6, -3.0):  # the sign convention cancels
        a = wetting.contact_angle(ratio * cbb, cbb, relation="vacuum")
        assert a.degrees == pytest.approx(vacuum, abs=1e-3) and a.clamp == "none"
        assert float(wetting.contact_angle(ratio * cbb, cbb, relation="paper")) == pytest.approx(paper, abs=1e-3)
        for relation in wetting.RELATIONS:
            angle = wetting.contact_angle(ratio * cbb, cbb, relation).degrees
            back = wetting.solid_fluid_coefficient_for_angle(angle, cbb, relation)
            assert back == pytest.approx(ratio * cbb, rel=1e-9, abs=1e-9 * abs(cbb))


def test_clamped_angles_say_which_way() -> None:
    spread = wetting.contact_angle(1.5, 1.0, relation="vacuum")
    assert (spread.degrees, spread.clamp, spread.cosine) == (0.0, "full_wetting", 2.0)
    assert str(spread) == "0° (cos θ = 2.00 > 1: spreads completely)"
    ball = wetting.contact_angle(-1.0, 1.0, relation="vacuum")
    assert (ball.degrees, ball.clamp) == (180.0, "non_wetting")
    assert wetting.contact_angle(0.5, 1.0) == wetting.contact_angle(1.0, 2.0)
    assert repr(wetting.contact_angle(0.5, 1.0, "vacuum")) == 'ContactAngle(degrees=90, cosine=0, clamp="none")'
    # The measured drops still bead at c_σβ/c_ββ = 1.2 (25°); the curve continued reaches full
    # wetting near 1.35.
    assert wetting.contact_angle(1.2, 1.0).clamp == "none"
    assert wetting.contact_angle(1.5, 1.0).clamp == "full_wetting"
    assert wetting.contact_angle(-0.2, 1.0).clamp == "non_wetting"


def test_the_measured_relation_is_the_default_and_less_wetting_than_vacuum() -> None:
    assert wetting.RELATIONS[0] == "measured"
    for ratio in (0.25, 0.5, 0.75):
        measured = wetting.contact_angle(ratio, 1.0).degrees
        vacuum = wetting.contact_angle(ratio, 1.0, relation="vacuum").degrees
        assert vacuum + 5.0 < measured < vacuum + 30.0, (ratio, measured, vacuum)


def test_three_phase_reduces_to_two_phase_without_the_surrounding_fluid() -> None:
    for sb in (0.1, 0.4, 0.9):
        three = wetting.contact_angle_three_phase(
            alpha_alpha=0.0, beta_beta=1.0, alpha_beta=0.0, solid_alpha=0.0, solid_beta=sb
        )
        assert three.degrees == pytest.approx(wetting.contact_angle(sb, 1.0, relation="vacuum").degrees)
    coefficients = {"alpha_alpha": 2.0, "beta_beta": 1.0, "alpha_beta": 0.3, "solid_alpha": 0.7}
    with pytest.raises(ValueError, match="covers a fluid alone on a solid"):
        wetting.contact_angle_three_phase(**coefficients, solid_beta=0.5, relation="measured")
    for relation in ("vacuum", "paper"):
        sb = wetting.solid_beta_coefficient_for_angle(50.0, **coefficients, relation=relation)
        angle = wetting.contact_angle_three_phase(**coefficients, solid_beta=sb, relation=relation)
        assert angle.degrees == pytest.approx(50.0)


def test_wetting_errors_carry_the_engine_message() -> None:
    with pytest.raises(ValueError, match="c̄_ββ is 0: fluid β has no cohesion"):
        wetting.contact_angle(1.0, 0.0)
    with pytest.raises(ValueError, match="target contact angle 200° is outside"):
        wetting.solid_fluid_coefficient_for_angle(200.0, 1.0)
    with pytest.raises(ValueError, match="c̄_σβ is NaN: weighted coefficients must be finite"):
        wetting.contact_angle(math.nan, 1.0)
    with pytest.raises(ValueError, match=r'relation must be one of \["measured", "vacuum", "paper", "measured_smooth"\], got "young"'):
        wetting.contact_angle(0.5, 1.0, relation="young")
    with pytest.raises(ValueError, match="α–β interface has no tension"):
        wetting.contact_angle_three_phase(alpha_alpha=1, beta_beta=1, alpha_beta=1, solid_alpha=0, solid_beta=0)
    assert wetting.weighted_coefficient(-2.0, 1000.0, 500.0) == -1e6


def test_cosine_shape_matches_its_closed_form() -> None:
    shape = calibration.InteractionShape(0.02)
    assert shape.model == "cosine" and shape.radius == pytest.approx(0.028)
    assert shape.fourth_moment() / shape.radius**5 == pytest.approx(-0.107862, abs=1e-5)
    s = shape.values([0.0, shape.radius / 3, shape.radius, 1.0])
    assert s[0] == 1.0 and abs(s[1]) < 1e-6 and s[2] == 0.0 and s[3] == 0.0
    gamma = calibration.continuum_surface_tension(shape, -100.0, 1000.0)
    assert gamma == pytest.approx(0.04236 * 100 * 1e6 * shape.radius**5, rel=1e-3)
    assert calibration.continuum_coefficient(shape, gamma, 1000.0) == pytest.approx(-100.0)
    assert calibration.discrete_ratio("cosine") == calibration.COSINE_DISCRETE_RATIO == 1.05
    assert calibration.discrete_ratio("akinci2013") == 2.57
    c = calibration.coefficient_for_surface_tension(shape, 0.0728, 1000.0)
    assert c == pytest.approx(calibration.continuum_coefficient(shape, 0.0728, 1000.0) / 1.05)
    assert calibration.surface_tension_for_coefficient(shape, c, 1000.0) == pytest.approx(0.0728)


def test_the_discrete_ratio_follows_the_measured_points_in_k() -> None:
    for model in calibration.MODELS:
        points = calibration.measured_ratios(model)
        if not points:
            assert calibration.discrete_ratio(model, 1.4) == 1.0
            continue
        for k, ratio in points:
            assert calibration.discrete_ratio(model, k) == pytest.approx(ratio)
        for (k0, r0), (k1, r1) in zip(points, points[1:]):
            assert calibration.discrete_ratio(model, 0.5 * (k0 + k1)) == pytest.approx(0.5 * (r0 + r1), rel=1e-5)
        assert calibration.discrete_ratio(model, points[-1][0] + 1.0) == pytest.approx(points[-1][1])
    # The shape's k decides which ratio its coefficient is divided by.
    k0 = calibration.measured_ratios("cosine")[0][0]
    wide = calibration.InteractionShape(0.02, "cosine", interaction_ratio=k0)
    assert wide.interaction_ratio == k0 and (1.4, 1.05) in calibration.measured_ratios("cosine")
    c = calibration.coefficient_for_surface_tension(wide, 0.0728, 1000.0)
    expected = calibration.continuum_coefficient(wide, 0.0728, 1000.0) / calibration.discrete_ratio("cosine", k0)
    assert c == pytest.approx(expected)
    with pytest.raises(ValueError, match="interaction_ratio"):
        calibration.discrete_ratio("cosine", -1.0)


def test_shapes_of_every_model() -> None:
    for model in calibration.MODELS:
        shape = calibration.InteractionShape(0.01, model)
        assert shape.model == model and shape.fourth_moment() != 0.0
    dpd = calibration.InteractionShape(1.0, "dpd", interaction_ratio=1.4, dpd={"k1": 1.4, "k2": 1.0})
    assert dpd.radius == pytest.approx(1.4)
    assert float(dpd.values(0.0)) == pytest.approx(1.0) and abs(float(dpd.values(1.4 / 3))) < 1e-5
    with pytest.raises(ValueError, match=r"model must be one of \[\"cosine\", \"dpd\", \"akinci\", \"akinci2013\"\]"):
        calibration.InteractionShape(0.01, "spline")
    with pytest.raises(ValueError, match="unknown field `k3`"):
        calibration.InteractionShape(0.01, "dpd", dpd={"k3": 1.0})
    with pytest.raises(ValueError, match="give both `a` and `b` or neither"):
        calibration.InteractionShape(0.01, "dpd", dpd={"a": 1.0})
    with pytest.raises(ValueError, match="support_radius must be finite and > 0"):
        calibration.InteractionShape(-0.01)


def test_the_scene_resolves_its_entries_with_these_functions() -> None:
    scene = sphrs.Scene.load(SCENES / "wetting.toml")
    table = {tuple(e["phases"]): e["c"] for e in sphrs.Simulation(scene).info()["interaction"]["coefficients"]}
    rho = 1000.0
    shape = calibration.InteractionShape.from_scene(scene)
    assert shape.radius == pytest.approx(1.4 * 2 * 0.00007)
    c_water = calibration.coefficient_for_surface_tension(shape, 0.0728, rho)
    assert table[("water", "water")] == pytest.approx(c_water, rel=1e-6)
    # The strips are smooth walls, whose `measured` curve is `measured_smooth`.
    for angle in (70, 80, 90, 100, 110, 120):
        c_bar = wetting.solid_fluid_coefficient_for_angle(
            angle, wetting.weighted_coefficient(c_water, rho, rho), "measured_smooth"
        )
        assert table[("water", f"strip_{angle}")] == pytest.approx(c_bar / rho**2, rel=1e-6)
