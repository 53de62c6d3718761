"""Energy of one push cycle: virtual work, monotonicity, sign rules, reuse of kinematics."""

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rcmodel.apps import cli
from rcmodel.model.body import kinematics
from rcmodel.model.body.kinematics import STEP_RAD
from rcmodel.model.paper import cycle


def _jacobian(beta, delta, theta, la, lf):
    """d(hand)/d(delta, theta) of H = S + la u(beta + pi + delta) + lf u(beta + delta + theta)."""
    a1, a2 = beta + math.pi + delta, beta + delta + theta
    d1 = np.array([-la * math.sin(a1) - lf * math.sin(a2), la * math.cos(a1) + lf * math.cos(a2)])
    d2 = np.array([-lf * math.sin(a2), lf * math.cos(a2)])
    return np.column_stack([d1, d2])


@pytest.mark.parametrize("v", [0.5, 5.0, 8.88])
def test_virtual_work_tangential_force_times_travel(paper, v):
    """F = J^-T tau, tangential to the rim's motion, times R * 1 deg = joint work of the step."""
    setup, params = paper
    la, lf, r = 0.25, 0.30, 0.175
    beta = math.radians(20)
    t = cycle.terms(setup, params, 0.08, 0.332)
    res = cycle.evaluate(setup, params, 0.08, 0.332, v)
    k = t.kin
    checked = 0
    for i in range(0, 360, 7):
        if not k.reachable[i]:
            continue
        # signed generalised torques on (delta, theta): along each joint's motion (concentric);
        # the hand moves to decreasing alpha, so a joint moves in the sign of -dq/dalpha
        d_theta = k.d_gamma[i] * -1.0
        tau = np.array([res.torque_Nm[i, 0] * -np.sign(k.d_delta[i]),
                        res.torque_Nm[i, 1] * -np.sign(d_theta)])
        J = _jacobian(beta, k.delta[i], k.theta[i], la, lf)
        F = np.linalg.solve(J.T, tau)
        a = math.radians(i) + math.pi / 2
        tangent = np.array([math.sin(a), -math.cos(a)])  # rim motion direction (clockwise)
        assert F @ tangent * r * STEP_RAD == pytest.approx(res.step_energy_J[i], rel=1e-9,
                                                           abs=1e-12)
        checked += 1
    assert checked > 30


@settings(max_examples=40, deadline=None)
@given(x=st.floats(-0.1, 0.2), y=st.floats(0.2, 0.5), v1=st.floats(0, 15), dv=st.floats(0, 5))
def test_work_is_non_increasing_in_speed(paper, x, y, v1, dv):
    setup, params = paper
    t = cycle.terms(setup, params, x, y)
    w = cycle.work(t, [v1, v1 + dv])
    assert w[1] <= w[0] + 1e-12


def test_work_reaches_zero_at_high_speed(paper):
    setup, params = paper
    t = cycle.terms(setup, params, 0.08, 0.332)
    # every joint beyond omega_max (< 19.1 rad/s) gives nothing; only the steps where a joint
    # turns round (|dq/dalpha| -> 0) still contribute, with vanishing weight
    w0, w50, w500 = cycle.work(t, [0.0, 50.0, 500.0])
    assert w0 > 100
    assert w50 < 0.01 * w0
    assert w500 < 1e-3 * w0 and w500 < w50


def test_zero_strength_gives_zero_energy(paper):
    setup, params = paper
    weak = setup.replace(**{"athlete.strength_scale": 0.0})
    assert cycle.work(cycle.terms(weak, params, 0.08, 0.332), [0.0, 5.0]).tolist() == [0.0, 0.0]


def test_push_rule_has_no_negative_step_and_less_work(paper):
    setup, params = paper
    push = params.replace(sign_rule="push")
    for v in (0.0, 3.0, 8.0):
        e_push = cycle.evaluate(setup, push, 0.08, 0.332, v).step_energy_J
        e_conc = cycle.evaluate(setup, params, 0.08, 0.332, v).step_energy_J
        assert (e_push >= 0).all()
        assert (e_push <= e_conc + 1e-12).all()
        assert e_push.sum() < e_conc.sum()


def test_no_energy_where_the_hand_cannot_hold_the_rim(paper):
    setup, params = paper
    r = cycle.evaluate(setup, params, 0.08, 0.332, 5.0)
    assert (r.step_energy_J[~r.reachable] == 0).all()
    assert r.contact_deg == [[65.0, 343.0]]
    # cumulative curve: flat before the first and after the last reachable alpha
    assert r.cumulative_energy_J[64] == 0 and r.cumulative_energy_J[-1] == pytest.approx(r.energy_J)


def test_speeds_reuse_the_kinematics(paper, monkeypatch):
    """W over an array of speeds equals W one by one, and never recomputes kinematics."""
    setup, params = paper
    t = cycle.terms(setup, params, 0.08, 0.332)

    def boom(*a, **k):
        raise AssertionError("kinematics recomputed")

    monkeypatch.setattr(kinematics, "arm", boom)
    speeds = np.linspace(0, 12, 25)
    w = cycle.work(t, speeds)
    assert w.shape == (25,)
    np.testing.assert_allclose(w, [cycle.work(t, v) for v in speeds], rtol=1e-12)
    w2, dw = cycle.work_and_slope(t, speeds)
    np.testing.assert_allclose(w2, w, rtol=1e-12)
    h = 1e-6
    num = (cycle.work(t, speeds[1:] + h) - cycle.work(t, speeds[1:] - h)) / (2 * h)
    np.testing.assert_allclose(dw[1:], num, rtol=1e-5, atol=1e-6)


def test_grid_of_positions_broadcasts(paper):
    setup, params = paper
    xs, ys = np.meshgrid([0.0, 0.08], [0.3, 0.332, 0.36])
    t = cycle.terms(setup, params, xs, ys)
    w = cycle.work(t, 5.0)
    assert w.shape == (3, 2)
    assert w[1, 1] == pytest.approx(cycle.work(cycle.terms(setup, params, 0.08, 0.332), 5.0))


def test_cli_cycle_json_and_csv(tmp_path, capsys):
    out = tmp_path / "c.csv"
    assert cli.main(["cycle", "--shoulder-mm", "80", "332", "--speed-m-s", "5", "--json",
                     "--csv", str(out)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert {"energy_J", "energy_needed_J", "contact_deg"} <= set(data)
    assert data["contact_deg"] == [[65.0, 343.0]]
    head = out.read_text().splitlines()[0].split(",")
    for col in ("alpha_deg", "step_energy_J", "shoulder_torque_Nm", "elbow_speed_deg_s"):
        assert col in head
