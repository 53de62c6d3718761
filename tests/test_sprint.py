"""Sprint model: energy bookkeeping, timing and finish, monotonicity, failures, search, CLI, data.

Reference values come from the paper, from the race-data sources, or from calculations written
out here (the cycle count, E_n by hand, a brute-force best-beta race), never from printed output.
"""

import json
import math
import time

import numpy as np
import pytest

from _athlete import athlete_yaml
from rcmodel.apps import cli
from rcmodel.errors import InputError
from rcmodel.inputs import reference
from rcmodel.model.body import kinematics
from rcmodel.model.paper import cycle, sprint

D_WHEEL_M = 0.700  # paper sec. 2.3


def hand_energy_needed(setup, v):
    """E_n(v) = (mu m g + 1/2 rho CdA v^2) pi D, written out from the athlete file's values."""
    env = setup.environment
    m = setup.athlete.body_mass_kg + setup.chair.mass_kg
    f = env.rolling_coefficient * m * env.gravity_m_s2 + 0.5 * env.air_density_kg_m3 * (
        env.drag_area_m2) * np.asarray(v) ** 2
    return f * math.pi * setup.chair.wheel_diameter_mm / 1000


@pytest.fixture(scope="module")
def race(paper):
    setup, params = paper
    return sprint.simulate(setup, params, 0.100, 0.050)


def test_energy_bookkeeping_sums_to_kinetic_energy(paper, race):
    setup, _ = paper
    t = race.table
    m = 60.0 + 9.0                                    # athlete + chair of data/athletes/paper.yaml
    supplied = t["energy_J"].sum()
    needed = hand_energy_needed(setup, t["v_m_s"].to_numpy()).sum()
    assert supplied - needed == pytest.approx(0.5 * m * t["v_end_m_s"].iloc[-1] ** 2, rel=1e-10)
    # cycle by cycle as well
    gain = 0.5 * m * (t["v_end_m_s"] ** 2 - t["v_m_s"] ** 2)
    np.testing.assert_allclose(gain, t["energy_J"] - hand_energy_needed(setup, t["v_m_s"]),
                               rtol=1e-9, atol=1e-9)
    assert t["v_m_s"].iloc[0] == 0.0                  # from rest


@pytest.mark.parametrize("distance", [100.0, 200.0, 400.0])
def test_cycles_and_finish_interpolation(paper, distance):
    setup, params = paper
    r = sprint.simulate(setup, params, 0.100, 0.050, distance_m=distance)
    t = r.table
    d = math.pi * D_WHEEL_M
    n = math.ceil(distance / d)                       # 46, 91, 182
    assert r.summary["cycles"] == n == len(t)
    assert t["distance_m"].iloc[-1] == distance       # the finish is reached exactly
    assert t["distance_m"].iloc[-2] == pytest.approx((n - 1) * d)
    v = t["v_m_s"].to_numpy()
    dt = np.diff(np.r_[0.0, t["t_s"].to_numpy()])
    # static start: the first cycle at uniform acceleration 0 -> v_1, then d / v_k
    assert dt[0] == pytest.approx(2 * d / t["v_end_m_s"].iloc[0], rel=1e-12)
    np.testing.assert_allclose(dt[1:-1], d / v[1:-1], rtol=1e-12)
    assert dt[-1] == pytest.approx((distance - (n - 1) * d) / v[-1], rel=1e-12)
    assert r.summary["t_s"] == t["t_s"].iloc[-1]
    assert r.summary["v_max_m_s"] == pytest.approx(v[-1])   # the speed still rises at the end


def test_trapezoid_timing_and_finish(paper):
    setup, params = paper
    r = sprint.simulate(setup, params, 0.100, 0.050, start_rule="trapezoid")
    t = r.table
    d = math.pi * D_WHEEL_M
    u, w = t["v_m_s"].to_numpy(), t["v_end_m_s"].to_numpy()
    dt = np.diff(np.r_[0.0, t["t_s"].to_numpy()])
    np.testing.assert_allclose(dt[:-1], 2 * d / (u[:-1] + w[:-1]), rtol=1e-12)
    # last cycle: uniform acceleration a from u, distance s: s = u tau + a tau^2 / 2
    s = 100.0 - (len(t) - 1) * d
    a = (w[-1] ** 2 - u[-1] ** 2) / (2 * d)
    tau = (-u[-1] + math.sqrt(u[-1] ** 2 + 2 * a * s)) / a
    assert dt[-1] == pytest.approx(tau, rel=1e-9)
    static = sprint.simulate(setup, params, 0.100, 0.050, start_rule="static")
    assert r.summary["t_s"] < static.summary["t_s"]   # credited with the speed gained in a cycle


def brute_force_time(setup, params, px, py, distance):
    """The cycle torso rule written plainly: every beta of the grid at every cycle."""
    betas = np.deg2rad(np.arange(20, 46))
    sx, sy = kinematics.shoulder_from_pelvis(px, py, betas, 0.550)
    t = cycle.terms(setup, params, sx, sy, beta_rad=betas)
    m, d = 69.0, math.pi * D_WHEEL_M
    v, elapsed = 0.0, 0.0
    n = math.ceil(distance / d)
    for k in range(n):
        w = float(np.max(cycle.work(t, v)))
        v_next = math.sqrt(v * v + 2 * (w - hand_energy_needed(setup, v)) / m)
        if k == n - 1:
            elapsed += (distance - k * d) / v
        else:
            elapsed += 2 * d / v_next if k == 0 else d / v
        v = v_next
    return elapsed


@pytest.mark.parametrize("pelvis", [(0.100, 0.050), (0.386, 0.386), (0.300, 0.200)])
def test_cycle_rule_matches_brute_force(paper, pelvis):
    setup, params = paper
    ref = brute_force_time(setup, params, *pelvis, 100.0)
    assert sprint.simulate(setup, params, *pelvis).summary["t_s"] == pytest.approx(ref, rel=1e-10)
    many = sprint.simulate_many(setup, params, *pelvis, dtype=np.float64)
    assert float(many.t_s) == pytest.approx(ref, rel=1e-10)


def brute_force_step_race(setup, params, px, py, distance):
    """The step torso rule written plainly: each cycle W = sum_alpha max_beta Delta W(alpha, beta, v)
    over all 26 betas and 360 steps, beta the energy-weighted mean; returns (v_k, W, beta, time)."""
    betas = np.arange(20.0, 46.0)
    sx, sy = kinematics.shoulder_from_pelvis(px, py, np.deg2rad(betas), 0.550)
    t = cycle.terms(setup, params, sx, sy, beta_rad=np.deg2rad(betas))
    m, d = setup.athlete.body_mass_kg + setup.chair.mass_kg, math.pi * D_WHEEL_M
    n = math.ceil(distance / d)
    v, elapsed, vs, ws, bs = 0.0, 0.0, [], [], []
    for k in range(n):
        steps = cycle.step_energy(t, v)                  # (beta, alpha step)
        best = steps.max(axis=0)
        w = float(best.sum())
        vs.append(v), ws.append(w), bs.append(float((best * betas[steps.argmax(axis=0)]).sum() / w))
        v_next = math.sqrt(v * v + 2 * (w - hand_energy_needed(setup, v)) / m)
        if k == n - 1:
            elapsed += (distance - k * d) / v
        else:
            elapsed += 2 * d / v_next if k == 0 else d / v
        v = v_next
    return np.array(vs), np.array(ws), np.array(bs), elapsed


@pytest.mark.slow
@pytest.mark.parametrize("case", ["paper", "falling_speed"])
def test_step_rule_matches_brute_force(paper, case):
    setup, params = paper
    step = params.replace(torso_rule="step")
    if case == "falling_speed":      # light chair, large drag: the speed falls after cycle 1
        setup = setup.replace(**{"chair.mass_kg": 3.0, "environment.drag_area_m2": 1.0})
    pelvis = [(0.100, 0.050), (0.386, 0.386), (0.300, 0.200), (0.494, 0.174)]
    refs = [brute_force_step_race(setup, step, *p, 100.0) for p in pelvis]
    if case == "falling_speed":
        assert all(np.any(np.diff(r[0][1:]) < 0) for r in refs)
    for p, (v, w, beta, t_ref) in zip(pelvis, refs, strict=True):
        tab = sprint.simulate(setup, step, *p).table
        np.testing.assert_allclose(tab["energy_J"], w, rtol=1e-12)
        np.testing.assert_allclose(tab["v_m_s"], v, rtol=1e-12)
        np.testing.assert_allclose(tab["beta_deg"], beta, rtol=1e-12)
        assert tab["t_s"].iloc[-1] == pytest.approx(t_ref, rel=1e-12)
    # several positions in one block, with a seat out of reach among them
    px, py = [p[0] for p in pelvis] + [1.5], [p[1] for p in pelvis] + [1.5]
    many = sprint.simulate_many(setup, step, px, py, dtype=np.float64)
    np.testing.assert_allclose(many.t_s[:-1], [r[3] for r in refs], rtol=1e-12)
    assert list(many.reason) == [""] * 4 + ["no_reach"]
    assert many.evaluations < 0.5 * 26 * 360 * 4 * many.cycles      # the bounds prune
    many32 = sprint.simulate_many(setup, step, px, py)
    np.testing.assert_allclose(many32.t_s[:-1], many.t_s[:-1], atol=1e-3)


def test_many_positions_agree_with_single_runs(paper):
    setup, params = paper
    rng = np.random.default_rng(3)
    px, py = rng.uniform(0.0, 0.5, 24), rng.uniform(0.0, 0.5, 24)
    many64 = sprint.simulate_many(setup, params, px, py, dtype=np.float64, chunk=5)
    many32 = sprint.simulate_many(setup, params, px, py, dtype=np.float32)
    for i in range(0, 24, 6):
        if many64.reason[i] == "":
            one = sprint.simulate(setup, params, px[i], py[i])
            assert many64.t_s[i] == pytest.approx(one.summary["t_s"], rel=1e-10)
            assert many64.v_max_m_s[i] == pytest.approx(one.summary["v_max_m_s"], rel=1e-10)
    ok = many64.reason == ""
    assert np.array_equal(many32.reason, many64.reason)
    np.testing.assert_allclose(many32.t_s[ok], many64.t_s[ok], atol=1e-3)
    assert np.all(np.isinf(many64.t_s[~ok]))


def test_time_rises_with_mass(paper):
    setup, params = paper
    t = [sprint.simulate(setup.replace(**{"chair.mass_kg": m}), params, 0.1, 0.05).summary["t_s"]
         for m in (9.0, 15.0)]
    assert t[1] > t[0]


def test_time_falls_with_strength(paper):
    setup, params = paper
    t = [sprint.simulate(setup.replace(**{"athlete.strength_scale": s}), params, 0.1, 0.05)
         .summary["t_s"] for s in (1.0, 1.3)]
    assert t[1] < t[0]


def test_no_propulsion_fails_clearly_and_quickly(paper):
    setup, params = paper
    t0 = time.perf_counter()
    far = sprint.simulate(setup, params, 1.5, 1.5)         # a model outcome, not an input error
    assert far.reason == "no_reach" and "cannot hold the rim" in far.message
    assert "\n" not in far.message and far.to_dict() == {"pelvis_mm": [1500.0, 1500.0],
                                                           "error": far.message}
    assert math.isinf(far.t_s) and math.isnan(far.v_max_m_s) and far.table.empty
    weak = setup.replace(**{"athlete.strength_scale": 0.01})
    zero = setup.replace(**{"athlete.strength_scale": 0.0})
    for s in (weak, zero):
        r = sprint.simulate(s, params, 0.1, 0.05)
        assert r.reason == "too_weak" and "cannot start" in r.message and not r.ok
    many = sprint.simulate_many(weak, params, [0.1, 1.5], [0.05, 1.5])
    assert list(many.reason) == ["too_weak", "no_reach"]
    assert np.all(np.isinf(many.t_s))
    assert time.perf_counter() - t0 < 10


def test_bad_distance_is_an_input_error(paper):
    setup, params = paper
    for bad in (0.0, -5.0, float("nan"), 1e9):
        with pytest.raises(InputError, match="distance_m"):
            sprint.simulate(setup, params, 0.1, 0.05, distance_m=bad)


def test_torso_rules(paper):
    setup, params = paper
    runs = {rule: sprint.simulate(setup, params, 0.1, 0.05, torso_rule=rule)
            for rule in ("cycle", "step", "fixed")}
    # first cycle, all at v = 0: the step rule's sum of maxima >= the best single beta >= beta 20
    w0 = {k: r.table["energy_J"].iloc[0] for k, r in runs.items()}
    assert w0["step"] >= w0["cycle"] >= w0["fixed"]
    assert set(runs["fixed"].table["beta_deg"]) == {setup.seat.torso_deg}
    b = runs["cycle"].table["beta_deg"]
    assert b.between(20, 45).all() and np.allclose(b, np.round(b))
    with pytest.raises(InputError, match="torso_rule"):
        sprint.simulate(setup, params, 0.1, 0.05, torso_rule="wobbly")


def test_long_race_is_bounded(paper):
    setup, params = paper
    r = sprint.simulate(setup, params, 0.1, 0.05, distance_m=1500.0)
    assert r.summary["cycles"] == math.ceil(1500 / (math.pi * D_WHEEL_M))
    assert r.table["distance_m"].iloc[-1] == 1500.0


def test_trace_is_continuous_in_distance_and_ends_at_the_finish(race):
    tr = race.trace()
    assert tr["t_s"].iloc[0] == 0 and tr["v_m_s"].iloc[0] == 0
    assert np.all(np.diff(tr["t_s"]) >= 0) and np.all(np.diff(tr["distance_m"]) >= 0)
    assert tr["distance_m"].iloc[-1] == 100.0
    assert tr["t_s"].iloc[-1] == race.summary["t_s"]


def test_search_box_holds_the_papers_positions_and_optimise_runs(paper):
    box = sprint.SEARCH_BOX_MM
    for x, y in ((100, 50), (386, 386)):                   # paper sec. 3.2
        assert box["x"][0] <= x <= box["x"][1] and box["y"][0] <= y <= box["y"][1]
    setup, params = paper
    opt = sprint.optimise(setup, params, x_mm=(300.0, 500.0), y_mm=(100.0, 300.0),
                          steps_mm=(50.0, 10.0), refine=False)
    for stage in (opt.coarse, opt.fine):
        assert set(stage) >= {"pelvis_mm", "t_100m_s"}
        assert 300 <= stage["pelvis_mm"][0] <= 500 and 100 <= stage["pelvis_mm"][1] <= 300
    assert opt.fine["t_100m_s"] <= opt.coarse["t_100m_s"] + 1e-9
    one = sprint.simulate(setup, params, *(v / 1000 for v in opt.fine["pelvis_mm"]))
    assert one.summary["t_100m_s"] == pytest.approx(opt.fine["t_100m_s"], rel=1e-12)


def test_cli_sprint_json_keys(capsys):
    assert cli.main(["sprint", "--pelvis-mm", "100", "50", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"pelvis_mm", "t_100m_s", "v_max_m_s", "cycles"} <= set(out)   # the CLI contract (ARCHITECTURE.md)
    assert out["pelvis_mm"] == [100, 50]
    assert out["cycles"] == math.ceil(100 / (math.pi * D_WHEEL_M)) == 46
    assert out["t_100m_s"] > 0 and out["v_max_m_s"] > 0
    assert set(out["wheelie"]) >= {"lifts", "margin_m_s2", "d_min_mm"}


def test_cli_sprint_csv_and_errors(tmp_path, capsys):
    dest = tmp_path / "race.csv"
    assert cli.main(["sprint", "--pelvis-mm", "100", "50", "--distance-m", "200",
                     "--csv", str(dest)]) == 0
    import pandas as pd

    df = pd.read_csv(dest)
    assert {"cycle", "t_s", "distance_m", "v_m_s", "energy_J", "beta_deg"} <= set(df.columns)
    assert df["distance_m"].iloc[-1] == 200.0
    capsys.readouterr()
    assert cli.main(["sprint", "--pelvis-mm", "1500", "1500"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "cannot hold the rim" in err


def test_reference_data_has_sources_and_the_papers_numbers():
    df = reference.race_data()
    assert df["source"].str.strip().str.len().gt(0).all()
    assert set(df["kind"]) <= {"race_time", "max_speed", "max_speed_location",
                               "split_mean_speed", "mean_speed", "distance_in_time"}
    sauret = df[df["source"].str.startswith("Sauret")]
    # paper sec. 4: 100 m in 15.38 s, v_max 8.86 m/s at the end; second athlete 8.09 m/s
    assert 15.38 in set(sauret.loc[sauret.kind == "race_time", "value"])
    assert {8.86, 8.09} <= set(sauret.loc[sauret.kind == "max_speed", "value"])
    wr = df[(df.kind == "race_time") & (df.event_m == 100) & (df["class"].isin(["T53", "T54"]))]
    assert {13.63, 14.10} <= set(wr["value"])                   # literature.md 5d
    # summary values only: at most two numbers of one kind per source, race and class
    counts = df.groupby(["source", "kind", "event_m", "class", "sex"], dropna=False).size()
    assert counts.max() <= 2


@pytest.mark.slow
def test_other_torque_models_race_the_same_way(paper, tmp_path):
    setup, params = paper
    sep = params.replace(strength_model="separable")
    ref = brute_force_time(setup, sep, 0.30, 0.20, 100.0)
    assert sprint.simulate(setup, sep, 0.30, 0.20).summary["t_s"] == pytest.approx(ref, rel=1e-10)
    # a dynamometer table (not separable): every beta evaluated each cycle, same answer
    rows = ["joint,direction,angle_deg,velocity_deg_s,torque_Nm"]
    for joint in ("shoulder", "elbow"):
        for direction in ("flexion", "extension"):
            for ang in (-60, 0, 60, 120, 180):
                for vel in (0, 300, 600, 900):
                    rows.append(f"{joint},{direction},{ang},{vel},{max(0, 60 - 0.06 * vel)}")
    (tmp_path / "torque.csv").write_text("\n".join(rows) + "\n", encoding="utf-8")
    (tmp_path / "me.yaml").write_text(
        athlete_yaml("Table athlete", "strength_table: torque.csv"), encoding="utf-8")
    from rcmodel.inputs.config import Setup

    table = Setup.from_yaml(tmp_path / "me.yaml")
    ref = brute_force_time(table, params, 0.30, 0.20, 100.0)
    one = sprint.simulate(table, params, 0.30, 0.20)
    assert one.summary["t_s"] == pytest.approx(ref, rel=1e-10)
    many = sprint.simulate_many(table, params, [0.30, 0.10], [0.20, 0.05], dtype=np.float64)
    assert many.t_s[0] == pytest.approx(ref, rel=1e-10)


def test_empty_input_gives_empty_arrays(paper):
    setup, params = paper
    res = sprint.simulate_many(setup, params, np.zeros((0, 3)), np.zeros((0, 3)))
    assert res.t_s.shape == (0, 3) and res.reason.shape == (0, 3)


@pytest.mark.parametrize("distance", [100.0, 400.0])
def test_speed_curve_figure(paper, distance):
    from rcmodel.figures.sprint import speed_curve
    from rcmodel.model.body import wheelie

    setup, params = paper
    r = sprint.simulate(setup, params, 0.1, 0.05, distance_m=distance)
    w = wheelie.check_race(setup, r)
    fig = speed_curve(r, reference.race_data(), w)
    layout = fig.layout
    # speed on the first row (time, distance), each push's acceleration on its own row below
    assert layout.xaxis3.title.text == "time [s]" and layout.xaxis4.title.text == "distance [m]"
    assert layout.yaxis.title.text == "speed [m/s]"
    assert layout.yaxis3.title.text == "acceleration [m/s²]"
    names = " ".join(t.name or "" for t in fig.data)
    assert "model" in names and "wheelie threshold" in names
    assert f"g·d/h = {w.a_critical_m_s2:.1f} m/s²" in names
    # the race data: one legend entry for all of it, each mark's source in its name and hover
    legend = [t.name for t in fig.data if t.showlegend is not False]
    assert len(legend) <= 8 and sum("published race data" in n for n in legend) == 1
    if distance == 100.0:
        assert "Sauret 2021" in names
        assert any("8.86 m/s" in (t.hovertemplate or "") for t in fig.data)
    # no annotation over the plot, no line across it, the pelvis in whole millimetres
    assert {a.text for a in layout.annotations} == {
        "Speed against time", "Speed against distance", "Mean acceleration of each push"}
    assert not layout.shapes
    assert "pelvis (100, 50) mm" in names
