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
    t, vs = recovery.bang_bang(d, np.zeros(1), np.zeros(1), a, a, a, a)
    assert t[0] == pytest.approx(2 * np.sqrt(0.8 / 50.0)) and vs[0] == pytest.approx(np.sqrt(40.0))
    v = 3.0
    t, vs = recovery.bang_bang(-d, np.full(1, v), np.full(1, v), a, a, a, a)
    assert t[0] == pytest.approx(2 * (v + np.sqrt(v * v + 50.0 * 0.8)) / 50.0)
    # braking (eccentric) and speeding up (concentric) at different rates, rest to rest over d:
    # d = v_s^2 / (2 c) + v_s^2 / (2 e), T = v_s / c + v_s / e
    e, c = np.array([80.0]), np.array([20.0])
    t, vs = recovery.bang_bang(d, np.zeros(1), np.zeros(1), e, e, c, c)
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
    for joint in ("shoulder", "elbow"):       # the peak joint speeds, approximate / full
        np.testing.assert_allclose(solved[f"peak_ratio_{joint}"],
                                   solved[f"approx_peak_{joint}_deg_s"]
                                   / solved[f"full_peak_{joint}_deg_s"], rtol=1e-4)
        assert e[f"peak_{joint}_ratio_min"] > 0.3 and e[f"peak_{joint}_ratio_max"] < 2.0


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
        assert a["approx_peak_elbow_deg_s"] == pytest.approx(b["approx_peak_elbow_deg_s"], rel=1e-5)
        if a["converged"] and b["converged"]:
            assert a["full_s"] == pytest.approx(b["full_s"], rel=1e-3)
            assert a["full_peak_elbow_deg_s"] == pytest.approx(b["full_peak_elbow_deg_s"], rel=1e-2)


def test_peak_joint_speed_of_one_joint_by_hand():
    """One joint from rest to rest over d, speeding up at a_c and braking at a_e (constant): the
    speed rises to v_s then falls, d = v_s^2 / (2 a_c) + v_s^2 / (2 a_e), so the peak is
    v_s = sqrt(2 d a_e a_c / (a_e + a_c)) in T = v_s / a_c + v_s / a_e. Given twice that time,
    the triangle profile d = v_s T / 2 peaks at 2 d / T whatever the accelerations, and its
    accelerations scale as T^-2: lambda = 1/4."""
    from rcmodel.model.push import recovery_speeds

    d, a_c, a_e = np.array([0.8]), np.array([20.0]), np.array([80.0])
    zero = np.zeros(1)
    v_s = np.sqrt(2 * 0.8 * 80.0 * 20.0 / (80.0 + 20.0))
    t_min = v_s / 20.0 + v_s / 80.0
    bounds = (a_e, a_e, a_c, a_c)               # (e_+, e_-, c_+, c_-)
    peak, lam, _ = recovery_speeds.stretched_profile(d, zero, zero, bounds, np.array([t_min]))
    assert peak[0] == pytest.approx(v_s) and lam[0] == 1.0
    peak, lam, _ = recovery_speeds.stretched_profile(d, zero, zero, bounds, np.array([2 * t_min]))
    assert peak[0] == pytest.approx(2 * 0.8 / (2 * t_min), rel=1e-9)
    assert lam[0] == pytest.approx(0.25, rel=1e-9)


def test_the_non_limiting_joint_arrives_with_the_limiting_one(case):
    """The recovery's peak joint speeds on a real case: the limiting joint's own bang-bang time is
    the approximation's T (the bounds are prepared_time's, recovery.joint_profiles); the other
    joint's profile, its accelerations scaled by lambda < 1, takes T too; each peak is at least
    the joint's speed at release and catch."""
    from rcmodel.model.push import recovery_speeds

    arm, beta, q0, w0, q1, w1 = case
    p = recovery.prepare(arm, beta, q0, q1, w0, w1)
    T = float(recovery.prepared_time(arm, p, 1.0, 1.0))
    bounds = recovery.joint_profiles(arm, p, w0, w1)[0]
    t_own = recovery.bang_bang(p.d, w0, w1, *bounds)[0]
    assert t_own.max() == pytest.approx(T, rel=1e-12)
    peak, lam, _ = recovery_speeds.stretched_profile(p.d, w0, w1, bounds, T)
    k = int(np.argmax(t_own))
    assert lam[k] == 1.0 and lam[1 - k] < 1.0
    t_lam = recovery.bang_bang(p.d, w0, w1, *(lam * b for b in bounds))[0]
    np.testing.assert_allclose(t_lam, T, rtol=1e-9)
    np.testing.assert_allclose(recovery_speeds.peak_joint_speeds(arm, p, 1.0, 1.0), peak)
    assert np.all(peak >= np.maximum(np.abs(w0), np.abs(w1)))
    # a longer recovery (a floor or a waiting catch) stretches both joints: slower peaks
    slow = recovery_speeds.peak_joint_speeds(arm, p, 1.0, 1.0, time_s=2 * T)
    assert np.all(slow <= peak + 1e-12)


def test_cruise_reports_the_recovery_profiles_peak_joint_speeds(paper):
    """Under ``dynamics`` the cruise's recovery joint speeds are the approximation's peaks: at
    least the joint's speed at the release (the hand moving with the rim, |a_r| u_r) and at
    least the mean speed |q_c - q_r| / T; under ``joints`` still the 15/8 x mean estimate."""
    setup, params = paper
    r = cruise.cruise(setup, params, 0.08, 0.332)
    t = stroke.terms(setup, params, 0.08, 0.332)
    ci = int(round((t.alpha_deg[0, 0] - float(r.catch_deg)) % 360))
    ri = ci + int(r.contact_arc_deg)
    rec = np.deg2rad([float(r.recovery_shoulder_speed_deg_s), float(r.recovery_elbow_speed_deg_s)])
    dq = np.abs(t.q[0, 2 * ri] - t.q[0, 2 * ci])
    assert np.all(rec >= dq / float(r.recovery_time_s))
    tr = stroke.push(t, np.array([0]), np.array([ci]), np.array([ri - ci]),
                     np.array([float(r.speed_catch_m_s)]))
    u_r = float(recovery.hand_speed_m_s(t.c, tr.release_speed_m_s[0]))
    assert np.all(rec >= np.abs(t.a[0, 2 * ri]) * u_r * (1 - 1e-9))
    j = cruise.cruise(setup, params.replace(recovery_rule="joints"), 0.08, 0.332)
    tj = stroke.terms(setup, params.replace(recovery_rule="joints"), 0.08, 0.332)
    cj = int(round((tj.alpha_deg[0, 0] - float(j.catch_deg)) % 360))
    rj = cj + int(j.contact_arc_deg)
    mean = np.abs(tj.q[0, 2 * rj] - tj.q[0, 2 * cj]) / float(j.recovery_time_s)
    np.testing.assert_allclose(np.deg2rad([float(j.recovery_shoulder_speed_deg_s),
                                           float(j.recovery_elbow_speed_deg_s)]), 15 / 8 * mean)
