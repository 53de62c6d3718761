"""The recovery from the arm's dynamics: closed form, full minimum-time solution, the default rule."""

import json

import numpy as np
import pytest

from rcmodel.apps import cli
from rcmodel.model.push import cruise, recovery, stroke


def test_bang_bang_rest_to_rest_and_through_speed():
    """Double integrator, |a| <= A in every segment: rest to rest over d takes 2 sqrt(d / A); from
    v0 = v1 = v backwards over d: v_s^2 = v^2 + A d, T = 2 (v + v_s) / A (by hand)."""
    d, a = np.array([0.8]), np.array([50.0])
    t, vs = recovery._bang_bang(d, np.zeros(1), np.zeros(1), a, a, a, a)
    assert t[0] == pytest.approx(2 * np.sqrt(0.8 / 50.0)) and vs[0] == pytest.approx(np.sqrt(40.0))
    v = 3.0
    t, vs = recovery._bang_bang(-d, np.full(1, v), np.full(1, v), a, a, a, a)
    assert t[0] == pytest.approx(2 * (v + np.sqrt(v * v + 50.0 * 0.8)) / 50.0)
    # braking (eccentric) and speeding up (concentric) at different rates, rest to rest over d:
    # d = v_s^2 / (2 c) + v_s^2 / (2 e), T = v_s / c + v_s / e
    e, c = np.array([80.0]), np.array([20.0])
    t, vs = recovery._bang_bang(d, np.zeros(1), np.zeros(1), e, e, c, c)
    v_s = np.sqrt(2 * 0.8 / (1 / 20.0 + 1 / 80.0))
    assert t[0] == pytest.approx(v_s / 20.0 + v_s / 80.0)


def test_unreachable_catch_speed_is_infeasible(paper):
    setup, params = paper
    t = stroke.terms(setup, params, 0.08, 0.332)
    arm = t.c.arm
    cap = arm.speed_caps[0]                      # shoulder flexion
    q0, q1 = np.array([0.2, 1.0]), np.array([0.6, 1.2])
    fast = recovery.approx_time(arm, 0.3, q0, np.zeros(2), q1, np.array([cap * 1.1, 0.0]))
    slow = recovery.approx_time(arm, 0.3, q0, np.zeros(2), q1, np.array([cap * 0.5, 0.0]))
    assert np.isinf(fast) and np.isfinite(slow)


@pytest.fixture(scope="module")
def case(paper):
    setup, params = paper
    t = stroke.terms(setup, params, 0.08, 0.332)
    arm = recovery.arm_for(setup, params, t.model)
    u = float(recovery.hand_speed_m_s(t.c, 4.0))
    ci, ri = 111, 166
    return (arm, np.deg2rad(setup.seat.torso_deg), t.q[0, 2 * ri], t.a[0, 2 * ri] * u,
            t.q[0, 2 * ci], t.a[0, 2 * ci] * u)


@pytest.mark.slow
def test_full_solution_reaches_the_catch_and_the_approximation_is_within_its_bound(case):
    arm, beta, q0, w0, q1, w1 = case
    sol = recovery.solve(arm, beta, q0, w0, q1, w1)
    assert sol.success
    np.testing.assert_allclose(sol.q_rad[0], q0, atol=1e-8)
    np.testing.assert_allclose(sol.w_rad_s[-1], w1, atol=1e-6)      # matched catch
    lo, hi = np.array(arm.q_lo), np.array(arm.q_hi)
    assert np.all(sol.q_rad >= lo - 1e-9) and np.all(sol.q_rad <= hi + 1e-9)
    lo_t, hi_t = recovery.torque_limits(arm, sol.q_rad, sol.w_rad_s)
    assert np.all(sol.tau_Nm >= lo_t - 1e-9) and np.all(sol.tau_Nm <= hi_t + 1e-9)
    assert sol.end_error < 0.2      # re-integrated controls land near the catch state
    approx = float(recovery.approx_time(arm, beta, q0, w0, q1, w1))
    assert abs(approx / sol.time_s - 1) <= recovery.APPROX_ERROR_BOUND


def test_default_recovery_comes_from_the_dynamics(paper, capsys):
    setup, params = paper
    assert params.recovery_rule == "dynamics" and params.recovery_min_s == 0.0
    r = cruise.cruise(setup, params, np.array([0.08, 0.0, 0.12]), np.array([0.332, 0.35, 0.30]))
    ok = r.reason == ""
    assert ok.all()
    rec = r.recovery_time_s[ok]
    assert np.all(rec > 0) and np.ptp(rec) > 1e-3          # differs between shoulder positions
    # the matched catch: the hand moves with the rim, u = v_catch R_rim / R_wheel
    c = stroke.constants(setup, params)
    np.testing.assert_allclose(r.hand_speed_catch_m_s,
                               r.speed_catch_m_s * c.rim_radius_m / c.wheel_radius_m)
    # the recovery time is the dynamics' for the chosen catch and release at the catch speed
    t = stroke.terms(setup, params, 0.08, 0.332)
    ci = int(round((t.alpha_deg[0, 0] - float(r.catch_deg[0])) % 360))
    ri = ci + int(r.contact_arc_deg[0])
    v_c = float(r.speed_catch_m_s[0])
    # release speed: the push from the catch
    tr = stroke.push(t, np.array([0]), np.array([ci]), np.array([ri - ci]), np.array([v_c]))
    again = recovery.state_recovery(t, np.array([0]), np.array([ci]), np.array([ri]),
                                  tr.release_speed_m_s, np.array([v_c]))
    assert float(again[0]) == pytest.approx(float(r.recovery_time_s[0]), rel=1e-6)
    # a user floor still applies
    floor = cruise.cruise(setup, params.replace(recovery_min_s=0.3), 0.08, 0.332)
    assert float(floor.recovery_time_s) == pytest.approx(0.3)


def test_cli_long_json_has_the_rhythm_keys(capsys):
    assert cli.main(["long", "--model", "push", "--shoulder-mm", "80", "332", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"recovery_time_s", "push_time_s", "hand_speed_catch_m_s", "catch_rule"} <= set(out)
    assert out["catch_rule"] == "matched"
    assert out["push_frequency_hz"] == pytest.approx(1 / (out["push_time_s"] + out["recovery_time_s"]))


def test_the_measured_error_table_is_within_the_stated_bound():
    """The file written by ``python -m rcmodel.studies.rhythm --write`` (the approximation against
    the full solution) stays within APPROX_ERROR_BOUND, and most cases were solved."""
    import pandas as pd

    from rcmodel.studies import rhythm

    df = pd.read_csv(rhythm.ERROR_TABLE)
    e = rhythm.error_summary(df)
    assert e["solved"] >= 0.75 * e["cases"] and e["cases"] >= 20
    assert e["max_error"] <= recovery.APPROX_ERROR_BOUND
    solved = df[df["converged"]]
    np.testing.assert_allclose(solved["ratio"], solved["approx_s"] / solved["full_s"], rtol=1e-4)


@pytest.mark.slow
def test_the_error_table_is_reproduced(paper):
    """Two rows of the written table recomputed (the approximation exactly, the full solution to
    the optimiser's tolerance)."""
    import pandas as pd

    from rcmodel.studies import rhythm

    setup, params = paper
    new = rhythm.approximation_error(setup, params, speeds_m_s=(4.0,), fractions=((0.4, 0.6),))
    old = pd.read_csv(rhythm.ERROR_TABLE)
    old = old[(old["speed_m_s"] == 4.0)]
    for (_, a), (_, b) in zip(new.iterrows(), old.iloc[[2, 6, 10]].iterrows(), strict=True):
        assert (a["catch_node"], a["release_node"]) == (b["catch_node"], b["release_node"])
        assert a["approx_s"] == pytest.approx(b["approx_s"], rel=1e-5)
        if a["converged"] and b["converged"]:
            assert a["full_s"] == pytest.approx(b["full_s"], rel=1e-3)
