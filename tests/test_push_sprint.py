"""Sprint with the push-recovery model: trace, timing, the race against solve_ivp, search, CLI, data.

References are independent: the distance is integrated from the speed here (trapezoid), the race is
re-run with scipy's solve_ivp from the model's own force law, the measured data are checked
against the research notes' source keys, never against printed model output.
"""

import csv
import json
import math

import numpy as np
import pytest

import _push_reference
from rcmodel.apps import cli
from rcmodel.errors import InputError
from rcmodel.model.push import sprint as push_sprint
from rcmodel.studies import push_validation


@pytest.fixture(scope="module")
def race(paper):
    setup, params = paper
    return push_sprint.simulate(setup, params, 0.100, 0.050, distance_m=100.0)


def test_trace_time_monotone_and_distance_is_integral_of_speed(race):
    tr = race.trace_csv()
    t, x, v = (tr[c].to_numpy() for c in ("t_s", "distance_m", "v_m_s"))
    assert t[0] == 0.0 and x[0] == 0.0 and v[0] == 0.0           # from rest
    assert np.all(np.diff(t) > 0)
    assert np.all(np.diff(x) >= 0) and np.all(v >= 0)
    # distance = integral of speed (trapezoid on the dense trace; the error is O(dt^2 v''))
    x_int = np.r_[0.0, np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))]
    np.testing.assert_allclose(x_int, x, atol=5e-3 * x[-1])
    assert x[-1] == pytest.approx(100.0)
    assert set(tr["phase"]) == {"push", "recovery"}


def test_at_least_20_samples_per_cycle(race):
    tr = race.trace_csv()
    starts = np.flatnonzero((tr["phase"].to_numpy()[1:] == "push")
                            & (tr["phase"].to_numpy()[:-1] == "recovery")) + 1
    counts = np.diff(np.r_[0, starts])                 # samples of each complete cycle
    assert counts.size >= 5
    assert counts.min() >= 20


@pytest.mark.slow
def test_times_at_100_200_400_and_speed_rises_from_rest(paper):
    setup, params = paper
    r = push_sprint.simulate(setup, params, 0.100, 0.050, distance_m=400.0)
    s = r.summary
    assert 0 < s["t_100m_s"] < s["t_200m_s"] < s["t_400m_s"] == s["t_s"]
    # the mean speed of the second and third 100 m exceed that of the first (start from rest)
    assert 100 / (s["t_200m_s"] - s["t_100m_s"]) > 100 / s["t_100m_s"]


@pytest.mark.slow
def test_race_against_solve_ivp(paper):
    """30 m from rest, push by push, re-integrated with solve_ivp from kinematics at every alpha."""
    setup, params = paper
    r = push_sprint.simulate(setup, params, 0.100, 0.050, distance_m=30.0)
    ref = _push_reference.reference_race(setup, params, 0.100, 0.050, distance_m=30.0)
    assert ref["pushes"] == r.summary["pushes"]
    # the model's first push from rest is timed with a constant force per 0.5 deg (~1e-4 s)
    assert r.summary["t_30m_s"] == pytest.approx(ref["t_30m_s"], abs=5e-4)
    assert r.summary["v_finish_m_s"] == pytest.approx(ref["v_finish_m_s"], rel=1e-4)


def test_torso_rules_keep_beta_where_they_should(paper):
    """cycle: one beta per push inside limits.torso_deg; fixed: seat.torso_deg at every push."""
    setup, params = paper
    free = push_sprint.simulate(setup, params, 0.100, 0.050, distance_m=10.0)
    fixed = push_sprint.simulate(setup, params, 0.100, 0.050, distance_m=10.0, torso_rule="fixed")
    lo, hi = setup.limits.torso_deg
    assert free.pushes["beta_deg"].between(lo, hi).all()
    assert (free.pushes["beta_deg"] % 1 == 0).all()                  # the 1 deg grid
    assert (fixed.pushes["beta_deg"] == setup.seat.torso_deg).all()


def test_unreachable_pelvis_is_a_reason_not_an_exception(paper):
    setup, params = paper
    r = push_sprint.simulate(setup, params, 1.4, 1.4)
    assert not r.ok and r.reason == "no_reach" and "pelvis" in r.message
    assert np.isinf(push_sprint.race_time(setup, params, 1.4, 1.4))


def test_step_torso_rule_refused(paper):
    setup, params = paper
    with pytest.raises(InputError, match="torso_rule"):
        push_sprint.simulate(setup, params, 0.1, 0.05, torso_rule="step")


@pytest.mark.slow
def test_race_time_many_matches_single(paper):
    setup, params = paper
    xs, ys = np.array([0.1, 0.3]), np.array([0.05, 0.3])
    many = push_sprint.race_time(setup, params, xs, ys, distance_m=20.0)
    one = [push_sprint.simulate(setup, params, x, y, distance_m=20.0).summary["t_s"]
           for x, y in zip(xs, ys, strict=True)]
    np.testing.assert_allclose(many, one, rtol=1e-9)     # each push converged to PUSH_TOL


@pytest.mark.slow
def test_cli_optimise_json(capsys):
    assert cli.main(["sprint", "--model", "push", "--optimise", "--step-mm", "200", "200",
                     "--distance-m", "20", "--json"]) == 0
    js = json.loads(capsys.readouterr().out)
    x, y = js["pelvis_mm"]
    assert 0 <= x <= 500 and 0 <= y <= 500
    assert js["t_20m_s"] > 0 and isinstance(js["at_edge"], bool)
    # the lockstep races and the single race agree to the push integrator's tolerance (PUSH_TOL)
    assert js["t_20m_s"] <= js["coarse"]["t_20m_s"] * (1 + push_sprint.PUSH_TOL)


def test_bad_pelvis_is_one_line_error(capsys):
    assert cli.main(["sprint", "--model", "push", "--pelvis-mm", "1500", "1500"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "pelvis" in err


def test_cli_json_and_csv_contract(tmp_path, capsys):
    out = tmp_path / "trace.csv"
    assert cli.main(["sprint", "--model", "push", "--json", "--csv", str(out)]) == 0
    js = json.loads(capsys.readouterr().out)
    for key in ("t_100m_s", "v_finish_m_s", "pushes", "push_frequency_hz"):
        assert isinstance(js[key], (int, float)) and js[key] > 0, key
    assert isinstance(js["pushes"], int)
    with out.open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["t_s", "distance_m", "v_m_s", "phase"]
    assert {r["phase"] for r in rows} == {"push", "recovery"}
    assert float(rows[-1]["distance_m"]) == pytest.approx(100.0)
    assert float(rows[-1]["t_s"]) == pytest.approx(js["t_100m_s"], rel=1e-9)
    # push frequency: cycles over the time they take (an independent count from the trace)
    ph = [r["phase"] for r in rows]
    pushes = sum(1 for i in range(len(ph)) if ph[i] == "push" and (i == 0 or ph[i - 1] != "push"))
    assert pushes == js["pushes"]


def test_paper_json_keys_unchanged(capsys):
    assert cli.main(["sprint", "--pelvis-mm", "100", "50", "--json"]) == 0
    js = json.loads(capsys.readouterr().out)
    assert {"t_100m_s", "v_max_m_s", "cycles", "pelvis_mm", "wheelie"} <= set(js)
    assert "push_frequency_hz" not in js


def test_reference_data_rows_have_sources_and_codes():
    df = push_validation.propulsion_cycle()
    keys = set(df["source_key"])
    text = (push_validation.PROPULSION_CYCLE.parents[1] / "sources" /
            "propulsion-cycle.md").read_text(encoding="utf-8")
    listed = text.split("## Source keys", 1)[1]
    for k in keys - {"missing", "press"}:
        assert f"{k}:" in listed, k
    assert set(df["certainty"]) <= set(push_validation.CERTAINTY)
    has = df["value"].notna() | df["low"].notna()
    assert (df.loc[~has, "certainty"] == "missing").all()
    # spot checks against the research notes (sec. 1, 2 and 4)
    row = df[(df["quantity"] == "contact_arc_deg") & (df["source_key"] == "CN")].iloc[0]
    assert (row["value"], row["sd"]) == (163.6, 21.8)
    f = df[(df["quantity"] == "push_frequency_hz") & (df["source_key"] == "CN")].iloc[0]
    assert f["value"] == pytest.approx(1 / 0.347, abs=0.01)       # derived: 1 / cycle time


def test_travel_angle_convention():
    # alpha 0 = top dead centre, hand moving towards decreasing alpha: 10 deg past the top is 350
    assert push_validation.travel_angle_deg(350.0) == pytest.approx(10.0)
    assert push_validation.travel_angle_deg(0.0) == 0.0
    assert math.isclose(push_validation.travel_angle_deg(180.0), 180.0)


def test_push_table_flags_values_inside_and_outside_the_spread():
    df = push_validation.propulsion_cycle()
    cn = df[(df["quantity"] == "contact_arc_deg") & (df["source_key"] == "CN")].iloc[0]
    inside = {"contact_arc_deg": cn["value"] + 0.5 * cn["sd"]}
    outside = {"contact_arc_deg": cn["value"] + 1.5 * cn["sd"]}
    t = push_validation.push_table(inside, outside, df)
    row = t[(t["quantity"] == "contact arc") & (t["source"] == "CN")].iloc[0]
    assert row["paper_within"] is True and row["push_within"] is False
    # a single reported value counts within 15 %: Co90's 0.30 for distance strokes
    t = push_validation.push_table({"relative_push_time": 0.33}, {"relative_push_time": 0.36},
                                     df)
    row = t[t["condition"] == "5 racers, distance strokes, roller"].iloc[0]
    assert row["paper_within"] is True and row["push_within"] is False


@pytest.mark.slow
def test_a_race_does_not_depend_on_its_batch(paper):
    """Guards the defect found in issue 23: the coarse pair grid ran to the batch's longest window
    and clipped onto each row's last node, so a row's candidates depended on its batch partners
    ((200, 0) mm raced 19.98 s alone and 40.11 s beside seven other pelvis positions)."""
    setup, params = paper
    xs = np.array([0.2, 0.45, 0.1, 0.3, 0.5, 0.0, 0.25, 0.4])
    ys = np.array([0.0, 0.1, 0.05, 0.3, 0.1, 0.2, 0.45, 0.05])
    many = push_sprint.race_time(setup, params, xs, ys)
    alone = [push_sprint.race_time(setup, params, xs[i:i + 1], ys[i:i + 1])[0] for i in range(8)]
    np.testing.assert_array_equal(many, alone)


def test_races_on_processes_give_the_serial_times(paper, monkeypatch):
    """``jobs`` processes race the blocks of :func:`race_time`: the same times as one process,
    bit for bit, and the progress callback counts every position once."""
    setup, params = paper
    monkeypatch.setattr(push_sprint, "RACE_BLOCK", 3)          # 4 blocks for 2 workers
    xs = np.array([0.2, 0.45, 0.1, 0.3, 0.5, 0.0, 0.25, 0.4, 0.35, 0.15])
    ys = np.array([0.0, 0.1, 0.05, 0.3, 0.1, 0.2, 0.45, 0.05, 0.15, 0.25])
    seen = []
    serial = push_sprint.race_time(setup, params, xs, ys)
    pooled = push_sprint.race_time(setup, params, xs, ys, jobs=2,
                                   progress=lambda done, total: seen.append((done, total)))
    np.testing.assert_array_equal(pooled, serial)
    assert [t for _, t in seen] == [10] * 4 and sorted(d for d, _ in seen)[-1] == 10
    assert len({d for d, _ in seen}) == 4


@pytest.mark.parametrize("value", ["0", "two", "300"])
def test_sprint_jobs_out_of_range_is_one_line(value, capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["sprint", "--model", "push", "--optimise", "--jobs", value])
    assert e.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "--jobs" in err and value in err and ("1 to 256" in err or "whole number" in err)


def test_every_catch_is_matched(paper, monkeypatch):
    """Guards a defect found in issue 23: scored at the catch speed alone, a push could carry the
    chair past the fastest speed the arm can match at its catch, and the recovery's second pass
    dropped the wait ((0, 150) mm: the first push released at 1.53 m/s, the catch matchable up to
    about 0.6 m/s, recovery 0.23 s; 49 of 3270 pushes over a 100 mm pelvis grid). Every recovery
    now ends at a chair speed the catch can match (the chair's coasting in closed form)."""
    from rcmodel.model.push import recovery, stroke

    setup, params = paper
    seen = []
    real = push_sprint._dynamic_recovery

    def spy(c, prep, v_rel, kw, *k):
        t_rec = real(c, prep, v_rel, kw, *k)
        seen.append((c, prep, v_rel, t_rec, kw))
        return t_rec

    monkeypatch.setattr(push_sprint, "_dynamic_recovery", spy)
    t = push_sprint.race_time(setup, params, np.array([0.0, 0.4, 0.5]), np.array([0.15, 0.4, 0.1]))
    assert np.isfinite(t).all() and len(seen) > 50
    for c, prep, v_rel, t_rec, kw in seen:
        v_catch = stroke.coast(v_rel, np.where(np.isfinite(t_rec), t_rec, 0.0), **kw)[0]
        limit = recovery.catch_limit_m_s(c.arm, prep) * c.wheel_radius_m / c.rim_radius_m
        assert np.all(v_catch <= limit * (1 + 1e-9))


def test_the_full_search_bound_changes_no_answer(paper, monkeypatch):
    """A full decision search skips the pairs whose score without a recovery cannot beat the
    local search's best (:meth:`Decisions._search_all`): the races are the same, bit for bit, as
    when every pair is scored."""
    from rcmodel.model.push import decisions

    setup, params = paper
    xs, ys = np.array([0.45, 0.1, 0.3, 0.5]), np.array([0.1, 0.05, 0.3, 0.0])
    bounded = push_sprint.race_time(setup, params, xs, ys)
    real = decisions.Decisions._search_all
    monkeypatch.setattr(decisions.Decisions, "_search_all",
                        lambda self, pos, v, seed=None: real(self, pos, v, None))
    np.testing.assert_array_equal(push_sprint.race_time(setup, params, xs, ys), bounded)


def test_optimise_names_the_torso_range_when_it_binds(paper):
    """The push sprint's best race at the box's back edge takes the lowest torso angle of
    ``limits.torso_deg`` in its pushes: the optimum names ``torso_range`` beside ``box`` (checked
    against the race at the returned pelvis)."""
    setup, params = paper
    opt = push_sprint.optimise(setup, params, x_mm=(400.0, 500.0), y_mm=(0.0, 100.0),
                               steps_mm=(100.0, 100.0))
    d = opt.to_dict()
    race = push_sprint.simulate(setup, params, *(v / 1000 for v in d["pelvis_mm"]))
    lo, hi = race.summary["beta_deg_range"]
    t_lo, t_hi = setup.limits.torso_deg
    assert ("torso_range" in d["active_constraints"]) == (lo <= t_lo or hi >= t_hi)
    assert ("box" in d["active_constraints"]) == d["at_edge"]
    assert race.summary["t_100m_s"] == pytest.approx(d["t_100m_s"], rel=1e-12)


@pytest.mark.parametrize("jobs", [0, -2, 1.5, "2", True])
def test_race_time_refuses_a_bad_jobs_in_one_line(paper, jobs):
    setup, params = paper
    with pytest.raises(InputError) as e:
        push_sprint.race_time(setup, params, np.array([0.1]), np.array([0.05]), jobs=jobs)
    assert str(e.value).startswith(f"jobs = {jobs!r}") and "1 or more" in str(e.value)
