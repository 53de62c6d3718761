"""Arm inertia (de Leva 1996) and the two-link equations of motion, against hand calculations."""

from types import SimpleNamespace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rcmodel.model.body import armdynamics, inertia


def test_upper_arm_from_de_levas_table_by_hand():
    """de Leva Table 4, male: 2.71 % of body mass, CoM at 57.72 %, r_transverse 26.9 % of length."""
    a = inertia.de_leva(60.0, 0.25, 0.30, "male")
    assert a.m1_kg == pytest.approx(0.0271 * 60)
    assert a.c1_m == pytest.approx(0.5772 * 0.25)
    assert a.i1_kg_m2 == pytest.approx(0.0271 * 60 * (0.269 * 0.25) ** 2)


def test_forearm_hand_link_by_point_sums():
    """Forearm (EJC-WJC) + hand (WJC-MET3) scaled so that elbow to mid-hand is the model's 0.30 m;
    the link's inertia about its CoM from the elbow's inertia minus m c^2 (parallel axes)."""
    a = inertia.de_leva(60.0, 0.25, 0.30, "male")
    s = 0.30 / (0.2689 + 0.0862 / 2)
    l_fa, l_h = s * 0.2689, s * 0.0862
    m_fa, m_h = 0.0162 * 60, 0.0061 * 60
    x_fa, x_h = 0.4574 * l_fa, l_fa + 0.79 * l_h
    m = m_fa + m_h
    c = (m_fa * x_fa + m_h * x_h) / m
    i_elbow = m_fa * ((0.265 * l_fa) ** 2 + x_fa ** 2) + m_h * ((0.513 * l_h) ** 2 + x_h ** 2)
    assert a.m2_kg == pytest.approx(m)
    assert a.c2_m == pytest.approx(c)
    assert a.i2_kg_m2 == pytest.approx(i_elbow - m * c * c)


def test_female_table_and_overrides():
    male, female = (inertia.de_leva(60.0, 0.25, 0.30, s) for s in ("male", "female"))
    assert female.m1_kg == pytest.approx(0.0255 * 60) and female.m1_kg < male.m1_kg
    ath = SimpleNamespace(body_mass_kg=60.0, arm_length_m=0.25, forearm_length_m=0.30, sex="male",
                          upper_arm_mass_kg=2.0, forearm_hand_inertia_kg_m2=0.02)
    got = inertia.for_setup(SimpleNamespace(athlete=ath))
    assert got.m1_kg == 2.0 and got.i2_kg_m2 == 0.02
    assert got.i1_kg_m2 == pytest.approx(male.i1_kg_m2 * 2.0 / male.m1_kg)   # same radius
    assert "upper_arm_mass_kg" in got.source
    with pytest.raises(ValueError, match="sex"):
        inertia.de_leva(60.0, 0.25, 0.30, "x")


ARM = inertia.de_leva(60.0, 0.25, 0.30, "male")
BETA = np.deg2rad(20.0)


def _com_positions(q):
    """Link CoM positions and absolute angles from the geometry (shoulder at the origin)."""
    p1 = BETA + np.pi + q[0]
    p2 = p1 + q[1]
    e = ARM.l1_m * np.array([np.cos(p1), np.sin(p1)])
    return (ARM.c1_m * np.array([np.cos(p1), np.sin(p1)]),
            e + ARM.c2_m * np.array([np.cos(p2), np.sin(p2)]), p1, p2)


def _lagrangian(q, qd, g=9.81, h=1e-6):
    """L = T - V from the CoM velocities (finite differences of the positions), independently of
    the module's mass matrix."""
    a1, a2, p1, p2 = _com_positions(q)
    b1, b2, r1, r2 = _com_positions(q + h * qd)
    v1, v2, w1, w2 = (b1 - a1) / h, (b2 - a2) / h, (r1 - p1) / h, (r2 - p2) / h
    kin = 0.5 * (ARM.m1_kg * v1 @ v1 + ARM.m2_kg * v2 @ v2 + ARM.i1_kg_m2 * w1 ** 2
                 + ARM.i2_kg_m2 * w2 ** 2)
    return kin - g * (ARM.m1_kg * a1[1] + ARM.m2_kg * a2[1])


def test_equations_of_motion_against_a_numerical_lagrangian():
    """tau = d/dt dL/d(qd) - dL/dq by finite differences along a motion equals M qdd + h + G."""
    q, qd, qdd = np.array([0.7, 1.1]), np.array([3.0, -5.0]), np.array([40.0, -25.0])
    e = 1e-4

    def dl_dqd(qq, vv):
        return np.array([(_lagrangian(qq, vv + e * d) - _lagrangian(qq, vv - e * d)) / (2 * e)
                         for d in np.eye(2)])

    dt = 1e-5
    ddt = (dl_dqd(q + dt * qd + 0.5 * dt * dt * qdd, qd + dt * qdd)
           - dl_dqd(q - dt * qd + 0.5 * dt * dt * qdd, qd - dt * qdd)) / (2 * dt)
    dl_dq = np.array([(_lagrangian(q + e * d, qd) - _lagrangian(q - e * d, qd)) / (2 * e)
                      for d in np.eye(2)])
    tau_num = ddt - dl_dq
    tau = (armdynamics.mass_matrix(q, ARM) @ qdd + armdynamics.velocity_terms(q, qd, ARM)
           + armdynamics.gravity(q, ARM, BETA))
    np.testing.assert_allclose(tau, tau_num, rtol=2e-3, atol=2e-3)


def test_energy_is_conserved_without_torque():
    def rhs(_t, y):
        return np.r_[y[2:], armdynamics.acceleration(y[:2], y[2:], np.zeros(2), ARM, BETA)]

    y0 = np.array([0.3, 1.2, 6.0, -4.0])
    sol = solve_ivp(rhs, (0, 0.5), y0, rtol=1e-11, atol=1e-12)
    e = armdynamics.energy(sol.y[:2].T, sol.y[2:].T, ARM, BETA)
    assert np.ptp(e) < 1e-7 * np.abs(e).max()
    assert np.ptp(sol.y[1]) > 0.5            # the elbow really swings (a non-trivial test)


def test_athlete_file_fields_override_and_are_checked(paper):
    from rcmodel.errors import InputError

    setup, _ = paper
    got = inertia.for_setup(setup.replace(**{"athlete.upper_arm_mass_kg": 2.0,
                                             "athlete.sex": "female"}))
    female = inertia.de_leva(setup.athlete.body_mass_kg, setup.athlete.arm_length_m,
                             setup.athlete.forearm_length_m, "female")
    assert got.m1_kg == 2.0 and got.m2_kg == pytest.approx(female.m2_kg)
    with pytest.raises(InputError, match="upper_arm_mass_kg.*0.3 to 10 kg"):
        setup.replace(**{"athlete.upper_arm_mass_kg": 50.0})
