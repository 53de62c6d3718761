"""Wheelie check: the moment balance about the rear-wheel contact against hand calculations."""

import math

import numpy as np
import pytest

from rcmodel.model.body import wheelie
from rcmodel.model.paper import sprint

G = 9.81


def test_front_load_and_threshold_by_hand(paper):
    setup, _ = paper
    # data/athletes/paper.yaml: m = 60 + 9 kg, d = 250 mm, h = 300 mm, L = 1500 mm
    m, d, h, L = 69.0, 0.250, 0.300, 1.500
    a = 3.0
    # moments about the rear contact: L N_f - m g d = -m a h
    n_f = (m * G * d - m * a * h) / L
    assert n_f == pytest.approx(71.415, abs=1e-9)
    assert wheelie.front_wheel_load(setup, a) == pytest.approx(n_f, rel=1e-12)
    assert wheelie.front_wheel_load(setup, 0.0) == pytest.approx(m * G * d / L, rel=1e-12)
    assert wheelie.critical_acceleration(setup) == pytest.approx(G * d / h, rel=1e-12)  # 8.175
    assert wheelie.minimum_ahead_mm(setup, a) == pytest.approx(a * h / G * 1000, rel=1e-12)
    # at the threshold the front wheel carries nothing
    assert wheelie.front_wheel_load(setup, G * d / h) == pytest.approx(0.0, abs=1e-9)


def test_check_verdict_margin_and_d_min(paper):
    setup, _ = paper
    c = wheelie.check(setup, [1.0, 9.0, 2.0])
    assert c.lifts and c.cycle_of_max == 2
    assert c.margin_m_s2 == pytest.approx(G * 0.25 / 0.30 - 9.0)
    assert c.d_min_mm == pytest.approx(9.0 * 0.30 / G * 1000)
    assert c.front_load_min_N < 0
    safe = wheelie.check(setup, [1.0, 2.0])
    assert not safe.lifts and safe.margin_m_s2 > 0
    # a centre of mass further back and higher: a_c = g 0.10 / 0.40
    back = setup.replace(**{"chair.centre_of_mass_ahead_mm": 100,
                            "chair.centre_of_mass_height_mm": 400})
    assert wheelie.critical_acceleration(back) == pytest.approx(G * 0.10 / 0.40)
    assert wheelie.check(back, [2.0, 2.6]).lifts
    assert set(safe.to_dict()) >= {"lifts", "a_max_m_s2", "a_critical_m_s2", "margin_m_s2",
                                   "d_min_mm"}


def test_race_start_acceleration_by_hand(paper):
    setup, params = paper
    r = sprint.simulate(setup, params, 0.100, 0.050)
    c = wheelie.check_race(setup, r)
    t = r.table
    m, dist = 69.0, math.pi * 0.700
    e0 = 0.008 * m * G * dist                     # E_n(0): rolling resistance only
    a0 = (t["energy_J"].iloc[0] - e0) / (m * dist)
    # the first cycle from rest has the largest mean acceleration: v_1^2 / (2 pi D)
    assert c.a_max_m_s2 == pytest.approx(a0, rel=1e-9)
    assert c.a_max_m_s2 == pytest.approx(t["v_end_m_s"].iloc[0] ** 2 / (2 * dist), rel=1e-9)
    assert c.cycle_of_max == 1
    assert c.lifts == (a0 > G * 0.25 / 0.30)
    accel = t["acceleration_m_s2"].to_numpy()
    np.testing.assert_allclose(accel, (t["v_end_m_s"] ** 2 - t["v_m_s"] ** 2) / (2 * dist))
