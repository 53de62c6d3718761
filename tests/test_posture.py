"""Posture geometry (rcmodel.model.body.posture), the anthropometric estimates and the posture drag,
checked against hand calculations written out here."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from rcmodel.errors import InputError
from rcmodel.inputs import anthropometry, config
from rcmodel.model.body import posture, resistance


def _body(**kw):
    base = dict(posture="kneeling", height_m=1.75, torso_m=0.55, thigh_m=0.43, shank_m=0.44,
                trunk_depth_m=0.21, thigh_depth_m=0.15, shank_depth_m=0.10, estimated=())
    base.update(kw)
    return posture.Body(**base)


def test_estimate_is_de_leva_fraction_of_stature():
    est = anthropometry.estimate(1.80, 70.0, "male")
    # de Leva 1996 Table 1, male: upper arm 281.7 mm of 1741 mm; forearm 268.9 + hand 86.2 / 2
    assert est["arm_length_mm"].value == pytest.approx(281.7 / 1741 * 1800, abs=0.06)
    assert est["forearm_length_mm"].value == pytest.approx((268.9 + 43.1) / 1741 * 1800, abs=0.06)
    assert est["thigh_length_mm"].unit == "mm" and "de Leva" in est["thigh_length_mm"].source
    assert "ASSUMPTION" in est["trunk_depth_mm"].source
    assert est["thigh_length_mm"].how_to_measure
    # heavier at the same stature: deeper segments, same lengths
    heavy = anthropometry.estimate(1.80, 90.0, "male")
    assert heavy["thigh_depth_mm"].value > est["thigh_depth_mm"].value
    assert heavy["thigh_length_mm"].value == est["thigh_length_mm"].value


@pytest.mark.parametrize("args", [(1.75, 60, "x"), (3.5, 60, "male"), (1.75, float("nan"), "male")])
def test_estimate_bad_input_is_one_input_error(args):
    with pytest.raises(InputError):
        anthropometry.estimate(*args)


def test_contact_angle_puts_the_surfaces_crossing_at_the_knee():
    """At psi_min the trunk's front and the thigh's top (offset lines) cross at the knee: solve the
    two lines independently (a 2x2 system) and measure the crossing's distance along the thigh."""
    b = _body()
    psi = posture.contact_angle_rad(b)
    a, c = b.trunk_depth_m / 2, b.thigh_depth_m / 2
    # thigh along +X from the hip, trunk at angle psi; inward normals point into the angle
    u_th, n_th = np.array([1.0, 0.0]), np.array([0.0, 1.0])
    u_t, n_t = np.array([math.cos(psi), math.sin(psi)]), np.array([math.sin(psi), -math.cos(psi)])
    # points p with n_th . p = c and n_t . p = a
    p = np.linalg.solve(np.array([n_th, n_t]), np.array([c, a]))
    along_thigh, along_trunk = p @ u_th, p @ u_t
    assert max(along_thigh - b.thigh_m, along_trunk - b.torso_m) == pytest.approx(0.0, abs=1e-9)
    assert along_thigh <= b.thigh_m + 1e-9 and along_trunk <= b.torso_m + 1e-9


def test_thigh_angle_and_trunk_bound():
    s, _ = config.load(None, "literature")
    b = _body()
    ky = posture.knee_y_m(s, b)
    # kneeling: knee on the floor, R = 350 mm, clearance 60 mm, half the shank depth 50 mm
    assert ky == pytest.approx(-0.35 + 0.06 + 0.05)
    assert float(posture.thigh_angle_rad(s, b, ky + b.thigh_m)) == pytest.approx(-math.pi / 2)
    hip = ky + b.thigh_m * math.sin(math.radians(30))
    assert float(np.rad2deg(posture.thigh_angle_rad(s, b, hip))) == pytest.approx(-30.0)
    on = float(posture.trunk_on_thighs_deg(s, b, hip))
    assert on == pytest.approx(-30.0 + math.degrees(posture.contact_angle_rad(b)))
    assert np.isnan(posture.thigh_angle_rad(s, b, ky + b.thigh_m + 0.01))


def test_trunk_clearance_touches_the_floor():
    s, _ = config.load(None, "literature")
    b = _body()
    hip_y = 0.15
    beta = math.radians(float(posture.trunk_clearance_deg(s, b, hip_y)))
    reach = b.torso_m + posture.HEAD_FRACTION * b.height_m
    underside = hip_y + reach * math.sin(beta) - b.trunk_depth_m / 2 * math.cos(beta)
    assert underside == pytest.approx(-0.35 + 0.06, abs=1e-12)


def test_shoulder_from_hip():
    b = _body()
    x, y = posture.shoulder_m(b, -0.1, 0.1, 90.0)
    assert (float(x), float(y)) == pytest.approx((-0.1, 0.1 + 0.55))
    x, y = posture.shoulder_m(b, -0.1, 0.1, 30.0)
    assert float(x) == pytest.approx(-0.1 + 0.55 * math.sqrt(3) / 2)


def test_seat_bounds_from_rules_and_cage():
    s, _ = config.load(None, "literature")
    b = posture.body(s)
    sb = posture.seat_bounds(s, b)
    # hip X: axle 6-8 in ahead of the seat's back (kneeling), hip half a trunk depth ahead of it
    assert sb.x_m == pytest.approx((-8 * 0.0254 + b.trunk_depth_m / 2, -6 * 0.0254 + b.trunk_depth_m / 2))
    # hip Y: the seat no higher than 0.50 m above the ground, nor the thigh longer than vertical
    top = min(-0.35 + 0.50 + b.thigh_depth_m / 2, posture.knee_y_m(s, b) + b.thigh_m)
    assert sb.y_m[1] == pytest.approx(top)
    assert posture.seat_surface_mm(b, sb.y_m[1], 0.35) <= 500.0 + 1e-9
    # a low seat rule: seat_height_rule binds
    low = dataclasses.replace(s, chair=dataclasses.replace(s.chair, ground_clearance_mm=20.0))
    assert posture.seat_bounds(low).y_names[1] in ("seat_height_rule", "cage")


def test_wheel_rule_and_estimates_marked():
    s, _ = config.load(None, "literature")
    big = dataclasses.replace(s, chair=dataclasses.replace(s.chair, wheel_diameter_mm=710.0))
    with pytest.raises(InputError, match="wheel_diameter_mm"):
        posture.seat_bounds(big)
    b = posture.body(s)
    assert "thigh_length_mm" in b.estimated   # the paper's file gives no thigh
    given = dataclasses.replace(s, athlete=dataclasses.replace(s.athlete, thigh_length_mm=450.0))
    b2 = posture.body(given)
    assert b2.thigh_m == pytest.approx(0.45) and "thigh_length_mm" not in b2.estimated


def test_posture_drag_area_endpoints():
    s, _ = config.load(None, "literature")
    L, d = 0.55, 0.21
    base = resistance.drag_area(s)
    f = resistance.posture_drag_area
    # frontal_area: the file's value at the file's trunk angle, +30 % of it from lying to upright
    assert f(s, "frontal_area", math.radians(s.seat.torso_deg), L, d) == pytest.approx(base)
    rise = f(s, "frontal_area", math.pi / 2, L, d) - f(s, "frontal_area", 0.0, L, d)
    assert rise == pytest.approx(0.30 * base)
    assert f(s, "forte_range", 0.0, L, d) == pytest.approx(0.24)
    assert f(s, "forte_range", math.pi / 2, L, d) == pytest.approx(0.41)
    assert f(s, "fixed", 1.0, L, d) == pytest.approx(base)
    # head-down shows as much frontal area as head-up
    assert f(s, "frontal_area", -0.3, L, d) == pytest.approx(f(s, "frontal_area", 0.3, L, d))
