"""Push-recovery model: energy balance, coasting, integrator vs solve_ivp, paper limit, CLI."""

import json

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rcmodel.apps import cli
from rcmodel.errors import InputError
from rcmodel.model.body import handforce, kinematics
from rcmodel.model.paper import longdist
from rcmodel.model.push import cruise, stroke
from rcmodel.model.push import seat as push_seat


def test_steady_cycle_work_equals_resistive_energy(paper):
    """Periodic cycle: n W per push = integral of F_res dx over the cycle (from the trace, 0.5 %)."""
    setup, params = paper
    r = cruise.cruise(setup, params, 0.08, 0.332, trace=True)
    tr = r.trace
    f0, f2 = stroke.resistance_coefficients(setup)
    v, x = tr["v_m_s"].to_numpy(), tr["distance_m"].to_numpy()
    f = f0 + f2 * v * v
    e_res = np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(x))
    assert float(r.work_per_push_J) == pytest.approx(e_res, rel=5e-3)
    assert v[-1] == pytest.approx(v[0], rel=1e-8)           # periodic
    assert (tr["phase"] == "push").sum() >= 20 and (tr["phase"] == "recovery").sum() >= 20


def test_no_resistance_recovery_keeps_the_speed_and_push_work_is_kinetic_energy(paper):
    setup, params = paper
    still = setup.replace(**{"environment.rolling_coefficient": 0.0,
                             "environment.drag_area_m2": 0.0})
    t = stroke.terms(still, params, 0.08, 0.332)
    assert t.c.f0_N == 0 and t.c.f2_N_s2_m2 == 0
    tr = stroke.push(t, np.array([0]), np.array([100]), np.array([80]), np.array([5.0]))
    v_r = float(tr.release_speed_m_s[0])
    work = t.c.arms * t.c.rim_radius_m * stroke.simpson(tr.hand.f_t_N, tr.n_steps)[0]
    assert 0.5 * t.c.mass_kg * (v_r ** 2 - 25.0) == pytest.approx(work, rel=1e-8)
    v_end, dist = stroke.coast(v_r, np.linspace(0, 0.5, 11), mass_kg=t.c.mass_kg, f0_N=0.0,
                                  f2_N_s2_m2=0.0)
    np.testing.assert_allclose(v_end, v_r, rtol=0, atol=0)
    assert dist[-1] == pytest.approx(0.5 * v_r)


def test_coast_closed_form_against_solve_ivp():
    m, f0, f2 = 70.0, 5.4, 0.13
    sol = solve_ivp(lambda t, y: [-(f0 + f2 * y[0] ** 2) / m, y[0]], (0, 0.3), [8.0, 0.0],
                    rtol=1e-12, atol=1e-12, dense_output=True)
    ts = np.linspace(0, 0.3, 7)
    v, x = stroke.coast(8.0, ts, mass_kg=m, f0_N=f0, f2_N_s2_m2=f2)
    np.testing.assert_allclose(v, sol.sol(ts)[0], rtol=1e-9)
    np.testing.assert_allclose(x, sol.sol(ts)[1], rtol=1e-9, atol=1e-12)
    t_back = stroke.coast_time(8.0, x[-1], mass_kg=m, f0_N=f0, f2_N_s2_m2=f2)
    assert t_back == pytest.approx(0.3, rel=1e-9)


def test_push_integrator_against_solve_ivp(paper):
    """Fixed-step collocation vs solve_ivp in time with the exact kinematics at every alpha."""
    setup, params = paper
    t = stroke.terms(setup, params, 0.08, 0.332)
    c = t.c
    catch, steps, v0 = 120, 60, 6.0
    tr = stroke.push(t, np.array([0]), np.array([catch]), np.array([steps]), np.array([v0]))
    alpha0 = np.deg2rad(t.alpha_deg[0, 2 * catch])
    beta = np.deg2rad(setup.seat.torso_deg)
    model = stroke.arm_torque_model(setup, params)

    def rhs(_, y):
        theta, v = y
        k = kinematics.for_setup(setup, 0.08, 0.332, alpha_rad=np.array([alpha0 - theta]))
        g = handforce.geometry(k, arm_length_m=0.25, forearm_length_m=0.30, beta_rad=beta)
        qd = g.a[0] * v * c.rim_radius_m / c.wheel_radius_m
        q = np.array([k.delta[0], np.pi - k.gamma[0]])
        iso = np.array([[model.torque(2 * j + d, q[j], 0.0) for d in (0, 1)] for j in (0, 1)])
        conc = np.array([[model.torque(2 * j + d, q[j], abs(qd[j])) for d in (0, 1)]
                         for j in (0, 1)])
        lo, hi = handforce.torque_bounds(iso, conc, qd)
        f_t = handforce.best_torques(g.a[0], g.b[0], lo, hi, grip_coefficient=1.5).f_t_N
        acc = (c.arms * f_t * c.rim_radius_m / c.wheel_radius_m
               - (c.f0_N + c.f2_N_s2_m2 * v * v)) / c.mass_kg
        return [v / c.wheel_radius_m, acc]

    end = np.deg2rad(steps)
    ev = lambda _, y: y[0] - end  # noqa: E731
    ev.terminal = True
    sol = solve_ivp(rhs, (0, 1.0), [0.0, v0], method="DOP853", rtol=1e-11, atol=1e-12, events=ev)
    assert sol.t_events[0].size == 1
    # F_t(alpha, v) has kinks (the best pair switches vertex, a joint passes omega_max), where
    # the 4th-order scheme is locally 2nd order: 1e-6 of the speed is ~1e-4 of its change
    assert float(tr.release_speed_m_s[0]) == pytest.approx(sol.y_events[0][0][1], rel=2e-6)
    assert float(tr.push_time_s[0]) == pytest.approx(sol.t_events[0][0], rel=2e-6)


@pytest.mark.parametrize("xy", [(0.08, 0.332), (0.12, 0.30), (0.05, 0.40)])  # last: wraps 0
def test_paper_limit_gives_the_paper_v_max(paper, xy):
    """One arm, no contact rule, the whole window, recovery = rest of the revolution, constant
    speed: the paper model's v_max."""
    setup, params = paper
    p = params.replace(push_arms=1, hand_contact="free", contact_rule="window",
                       recovery_rule="revolution")
    ref = float(longdist.max_speed(setup, params, *xy).v_max_m_s)
    nodes = cruise.cruise(setup, p, *xy, hold_speed=True, quadrature="nodes")
    assert float(nodes.v_mean_m_s) == pytest.approx(ref, rel=2e-6)
    # Simpson's integral over the same window differs from the 1-deg sum by a few 1e-4
    simpson = cruise.cruise(setup, p, *xy, hold_speed=True)
    assert float(simpson.v_mean_m_s) == pytest.approx(ref, rel=5e-3)
    # the dynamics with a very heavy chair (speed held by inertia) tend to the same balance
    heavy = cruise.cruise(setup, p.replace(wheel_inertia_kg_m2=1.0), *xy)
    assert float(heavy.v_mean_m_s) == pytest.approx(float(simpson.v_mean_m_s), rel=2e-3)


def test_outputs_are_physical_over_a_grid(paper):
    setup, params = paper
    r = cruise.cruise(setup, params, np.array([-0.05, 0.05, 0.15]), np.array([0.25, 0.35, 0.45]))
    ok = r.reason == ""
    assert ok.any()
    assert np.all(r.force_effectiveness[ok] <= 1) and np.all(r.force_effectiveness[ok] > 0)
    assert np.all(r.speed_min_m_s[ok] <= r.v_mean_m_s[ok])
    assert np.all(r.v_mean_m_s[ok] <= r.speed_max_m_s[ok])
    assert np.all((r.relative_push_time[ok] > 0) & (r.relative_push_time[ok] < 1))
    assert np.all(r.recovery_time_s[ok] >= params.recovery_min_s - 1e-12)
    np.testing.assert_allclose(r.work_per_push_J[ok], r.resistive_energy_J[ok], rtol=1e-6)


def test_grip_never_beats_free_contact(paper):
    setup, params = paper
    free = cruise.cruise(setup, params.replace(hand_contact="free"), 0.08, 0.332)
    grip = cruise.cruise(setup, params, 0.08, 0.332)
    assert float(grip.v_mean_m_s) <= float(free.v_mean_m_s) + 1e-9


def test_forced_catch_outside_the_window_is_an_input_error(paper):
    setup, params = paper
    with pytest.raises(InputError, match="catch_deg = 10"):
        cruise.cruise(setup, params, 0.08, 0.332, catch_deg=10, release_deg=100)


CYCLE_KEYS = {"v_mean_m_s", "push_frequency_hz", "relative_push_time", "catch_deg",
              "release_deg", "contact_arc_deg", "speed_min_m_s", "speed_max_m_s",
              "peak_joint_speed_deg_s", "force_effectiveness", "work_per_push_J"}


def test_cli_long_cycle_json(capsys):
    assert cli.main(["long", "--model", "push", "--shoulder-mm", "80", "332", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert CYCLE_KEYS <= set(out)
    assert set(out["peak_joint_speed_deg_s"]) == {"shoulder", "elbow"}
    assert out["contact_arc_deg"] == pytest.approx((out["catch_deg"] - out["release_deg"]) % 360)


@pytest.mark.slow
def test_cli_long_cycle_optimise_json(capsys):
    assert cli.main(["long", "--model", "push", "--optimise", "--step-mm", "50", "25",
                     "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"shoulder_mm", "v_mean_m_s", "at_edge"} <= set(out)
    box = longdist.SEARCH_BOX_MM
    x, y = out["shoulder_mm"]
    assert box["x"][0] <= x <= box["x"][1] and box["y"][0] <= y <= box["y"][1]
    edge = min(abs(x - box["x"][0]), abs(x - box["x"][1]), abs(y - box["y"][0]),
               abs(y - box["y"][1])) < 1e-6
    assert out["at_edge"] is edge


def test_cli_paper_keys_unchanged_and_map_cycle(capsys):
    assert cli.main(["long", "--shoulder-mm", "80", "332", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert "v_max_m_s" in out and "v_mean_m_s" not in out
    assert cli.main(["map", "--model", "push", "--x-mm", "0", "100", "--y-mm", "300", "350",
                     "--step-mm", "50"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("x_mm,y_mm,v_mean_m_s") and len(lines) == 7


def test_cli_rejects_unknown_model():
    with pytest.raises(SystemExit) as e:
        cli.main(["long", "--model", "nope", "--shoulder-mm", "80", "332"])
    assert e.value.code == 2


def test_unreachable_shoulder_gives_zero_and_a_reason(paper, capsys):
    setup, params = paper
    r = cruise.cruise(setup, params, 1.0, 1.0)
    assert str(r.reason) == "no_reach" and float(r.v_mean_m_s) == 0.0
    assert cli.main(["long", "--model", "push", "--shoulder-mm", "1000", "1000", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["reason"] == "no_reach" and out["v_mean_m_s"] == 0.0


def test_window_rule_pushes_until_the_force_stops(paper):
    setup, params = paper
    p = params.replace(contact_rule="window")
    t = stroke.terms(setup, p, 0.08, 0.332)
    v, c_i, r_i, ok = stroke.choose_contact(t)
    f = stroke.force(t, v[:, None]).f_t_N[0, ::2]
    assert ok[0] and c_i[0] == np.argmax(f > 0)
    assert (f[c_i[0]:r_i[0] + 1] > 0).all()
    assert r_i[0] == t.n_nodes[0] - 1 or f[r_i[0] + 1] == 0


def test_seat_constraint_switch(paper):
    from rcmodel.model.push import seat as push_seat

    setup, params = paper
    on = params.replace(seat_constraint="wheel_top")
    assert push_seat.allowed(setup, params, 0.2).all()
    assert not push_seat.allowed(setup, on, 0.2).any() and push_seat.allowed(setup, on, 0.35).all()
    got = push_seat.cruise_positions(setup, on, np.array([0.0, 0.0]), np.array([0.3, 0.4]))
    assert got["reason"].tolist()[0] == "seat" and got["v_mean_m_s"][0] == 0
    assert got["v_mean_m_s"][1] > 0
    best = push_seat.optimise(setup, on, steps_mm=(50.0, 25.0), refine=False).to_dict()
    assert best["shoulder_mm"][1] >= setup.chair.wheel_radius_m * 1000 - 1e-9


def test_seat_study_reports_edges_and_evidence(paper):
    from rcmodel.inputs.config import DEFAULT_ATHLETE
    from rcmodel.studies import seat

    (row,) = seat.answer([DEFAULT_ATHLETE], steps_mm=(50.0, 25.0), refine=False)
    assert isinstance(row["push_at_edge"], bool) and isinstance(row["paper_at_box_edge"], bool)
    lt, beta = 550.0, np.deg2rad(20.0)
    x, y = row["push_shoulder_mm"]
    assert row["pelvis_mm"] == pytest.approx([x - lt * np.cos(beta), y - lt * np.sin(beta)])
    if row["push_at_edge"]:
        assert "at" in row["beyond_edge"] and len(row["beyond_edge"]) >= 2


def test_cli_cycle_refuses_huge_grids(capsys):
    assert cli.main(["long", "--model", "push", "--optimise", "--step-mm", "0.5", "0.5"]) == 2
    assert "--step-mm = 0.5 0.5" in capsys.readouterr().err
    assert cli.main(["map", "--model", "push", "--x-mm", "-100", "200", "--y-mm", "200", "500",
                     "--step-mm", "1"]) == 2
    err = capsys.readouterr().err
    assert "--step-mm = 1" in err and err.count("\n") == 1


def test_a_map_gives_each_position_its_own_answer(paper):
    """A position's cruising cycle does not depend on the positions computed beside it: the map
    (one batch, windows of many lengths) equals cruise() at each position alone. Around
    (130..190, 210..230) mm several catch/release pairs nearly tie."""
    setup, params = paper
    xs = np.array([130, 140, 140, 150, 170, 170, 180, 190, -100, -100, 0, 200], float) / 1000
    ys = np.array([210, 210, 220, 220, 220, 230, 230, 230, 350, 400, 300, 500], float) / 1000
    batch = push_seat.cruise_positions(setup, params, xs, ys)
    assert np.ptp(stroke.terms(setup, params, xs, ys).n_nodes) > 100   # mixed windows
    for i, (x, y) in enumerate(zip(xs, ys, strict=True)):
        alone = cruise.cruise(setup, params, x, y)
        assert batch["v_mean_m_s"][i] == pytest.approx(float(alone.v_mean_m_s), rel=1e-9, abs=0)
        assert batch["catch_deg"][i] == float(alone.catch_deg)
        assert batch["release_deg"][i] == float(alone.release_deg)
