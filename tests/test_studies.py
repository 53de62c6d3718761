"""Variant study, sensitivity and validation: the bookkeeping around the model."""

import math

import numpy as np
import pytest

from rcmodel.inputs import reference
from rcmodel.inputs.config import Params, Setup
from rcmodel.studies import sensitivity, validation, variants


def test_reproduced_uses_the_stated_tolerances():
    # paper 8.88 m/s: 3 % either side
    assert variants.reproduced("long_fine_v_max_m_s", 8.88 * 1.029)
    assert not variants.reproduced("long_fine_v_max_m_s", 8.88 * 1.031)
    # positions: 20 mm; contact: 5 deg
    assert variants.reproduced("long_fine_x_mm", 80 + 19.9)
    assert not variants.reproduced("long_fine_y_mm", 332 - 20.1)
    assert variants.reproduced("contact_end_deg", 255.0)
    assert not variants.reproduced("contact_start_deg", float("nan"))


def test_variant_params_change_one_choice():
    base = Params.load()
    push = variants.variant_params(base, "push sign rule")
    assert push.sign_rule == "push" and push.torso_rule == base.torso_rule
    cut = variants.variant_params(base, "elbow cut 84 deg")
    assert cut.apply(Setup.from_yaml()).limits.elbow_deg == (84.0, 175.0)
    assert base.overrides == {}


def test_one_at_a_time_moves_each_parameter_by_20_percent():
    df = sensitivity.one_at_a_time(names=("athlete.strength_scale", "chair.wheel_diameter_mm",
                                          "environment.drag_area_m2"), sprint_model=False)
    row = df.set_index("parameter")
    assert row.loc["athlete.strength_scale", "low_value"] == pytest.approx(0.8)
    assert row.loc["athlete.strength_scale", "high_value"] == pytest.approx(1.2)
    assert row.loc["environment.drag_area_m2", "high_value"] == pytest.approx(0.264)
    # 700 mm + 20 % = 840 mm is beyond the 720 mm the athlete file allows: clipped and flagged
    assert row.loc["chair.wheel_diameter_mm", "high_value"] == 720
    assert row.loc["chair.wheel_diameter_mm", "high_clipped"]
    assert not row.loc["chair.wheel_diameter_mm", "low_clipped"]
    # stronger is faster, more drag is slower
    assert row.loc["athlete.strength_scale", "v_max_m_s_high"] > row.loc[
        "athlete.strength_scale", "v_max_m_s_low"]
    assert row.loc["environment.drag_area_m2", "v_max_m_s_high"] < row.loc[
        "environment.drag_area_m2", "v_max_m_s_low"]


def test_push_frequency_is_one_push_per_wheel_revolution():
    setup, params = Setup.from_yaml(), Params.load()
    c = validation.model_cruising(setup, params)
    assert c["push_frequency_hz"] == pytest.approx(c["v_max_m_s"] / (math.pi * 0.700))
    assert 0 < c["relative_push_time"] <= 1
    assert c["contact_arc_deg"] == pytest.approx(360 * c["relative_push_time"])


def test_reference_files_carry_sources():
    for df in (validation.push_kinematics(), reference.race_data()):
        assert df["source"].notna().all() and (df["source"].str.len() > 10).all()
    pk = validation.push_kinematics()
    assert set(pk["quantity"]) == {"contact_arc_deg", "push_frequency_hz", "relative_push_time"}


def test_monte_carlo_band_is_reproducible():
    t1, c1 = sensitivity.monte_carlo_speed_curves(n=4, seed=3)
    t2, c2 = sensitivity.monte_carlo_speed_curves(n=4, seed=3)
    np.testing.assert_array_equal(c1, c2)
    assert c1.shape == (4, t1.size)
    assert np.nanmax(c1) > 0
