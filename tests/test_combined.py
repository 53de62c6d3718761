"""Combined study (issue 14): scoring against the paper, the paper-like set, the reproduce JSON,
and the model switches the study added (defaults unchanged)."""

import json
import math

import numpy as np
import pytest

from rcmodel import paper as the_paper
from rcmodel.apps import cli
from rcmodel.inputs.config import Params, Setup
from rcmodel.model.body import kinematics, strength
from rcmodel.model.body.resistance import energy_needed
from rcmodel.model.paper import cycle, longdist
from rcmodel.studies import combined, variants

# --------------------------------------------------------------------------------------------
# Scoring: the paper's numbers (rcmodel.paper) with offsets just inside and just outside the
# tolerances the study states (3 % for speeds and times, 20 mm, 5 deg)
# --------------------------------------------------------------------------------------------

KINDS = {"long_fine_v_max_m_s": "rel", "long_fine_x_mm": "mm", "long_fine_y_mm": "mm",
         "long_v_max_at_paper_optimum_m_s": "rel", "contact_start_deg": "deg",
         "contact_end_deg": "deg", "sprint_start_t_100m_s": "rel", "sprint_start_v_max_m_s": "rel",
         "sprint_opt_t_100m_s": "rel", "sprint_opt_x_mm": "mm", "sprint_opt_y_mm": "mm"}
PAPER = {"long_fine_v_max_m_s": the_paper.LONG_FINE_V_MAX_M_S,
         "long_fine_x_mm": the_paper.LONG_FINE_SHOULDER_MM[0],
         "long_fine_y_mm": the_paper.LONG_FINE_SHOULDER_MM[1],
         "long_v_max_at_paper_optimum_m_s": the_paper.LONG_FINE_V_MAX_M_S,
         "contact_start_deg": the_paper.CONTACT_DEG[0], "contact_end_deg": the_paper.CONTACT_DEG[1],
         "sprint_start_t_100m_s": the_paper.SPRINT_START_T_100M_S,
         "sprint_start_v_max_m_s": the_paper.SPRINT_START_V_MAX_M_S,
         "sprint_opt_t_100m_s": the_paper.SPRINT_OPT_T_100M_S,
         "sprint_opt_x_mm": the_paper.SPRINT_OPT_PELVIS_MM[0],
         "sprint_opt_y_mm": the_paper.SPRINT_OPT_PELVIS_MM[1]}


def _offset(key, inside):
    kind, v = KINDS[key], PAPER[key]
    if kind == "rel":
        return v * (1.029 if inside else 1.031)
    step = {"mm": 20.0, "deg": 5.0}[kind]
    return v - (step - 0.1 if inside else step + 0.1)


def test_the_study_compares_the_eleven_numbers_of_the_paper():
    assert set(variants.COMPARED) == set(KINDS)
    assert len(KINDS) == 11


def test_score_counts_what_lies_within_the_tolerances():
    inside = {k: _offset(k, True) for k in KINDS}
    assert all(combined.score(inside).values())
    outside = {k: _offset(k, False) for k in KINDS}
    assert not any(combined.score(outside).values())
    # a missing or non-finite number is never reproduced
    mixed = dict(inside, contact_end_deg=float("nan"))
    del mixed["sprint_opt_y_mm"]
    hits = combined.score(mixed)
    assert sum(hits.values()) == 9 and not hits["contact_end_deg"]


def test_rows_give_error_and_tolerance_in_the_same_terms():
    nums = {k: _offset(k, True) for k in KINDS}
    rows = {r["key"]: r for r in combined.rows(nums)}
    r = rows["sprint_start_t_100m_s"]
    assert r["paper"] == the_paper.SPRINT_START_T_100M_S and r["unit"] == "s"
    assert r["error"] == pytest.approx(0.029) and r["tolerance"] == 0.03 and r["within"]
    r = rows["long_fine_x_mm"]
    assert r["error"] == pytest.approx(-19.9) and r["tolerance"] == 20.0 and r["unit"] == "mm"
    assert rows["contact_end_deg"]["error"] == pytest.approx(-4.9)


# --------------------------------------------------------------------------------------------
# New readings: each default is today's behaviour, each switch does what it says
# --------------------------------------------------------------------------------------------

def test_alpha_along_the_push_turns_our_100_290_into_the_papers_70_260():
    mask = (kinematics.ALPHA_DEG >= 100) & (kinematics.ALPHA_DEG <= 290)
    assert kinematics.contact_window_deg(mask) == (100.0, 290.0)
    assert kinematics.contact_window_deg(mask, "along_push") == (70.0, 260.0)
    assert all(math.isnan(v) for v in kinematics.contact_window_deg(np.zeros(360, bool)))


def test_shoulder_x_backward_mirrors_the_shoulder(paper):
    setup, _ = paper
    a = kinematics.for_setup(setup, 0.080, 0.332, shoulder_x="backward")
    b = kinematics.for_setup(setup, -0.080, 0.332)
    np.testing.assert_array_equal(a.reachable, b.reachable)
    np.testing.assert_allclose(a.delta, b.delta)


def test_both_arms_is_twice_one_arms_work(paper):
    setup, params = paper
    one = cycle.work(cycle.terms(setup, params, 0.08, 0.332), [0.0, 6.0])
    both = cycle.work(cycle.terms(setup, params.replace(arms="both"), 0.08, 0.332), [0.0, 6.0])
    np.testing.assert_allclose(both, 2 * one, rtol=1e-12)


def test_held_velocity_factor_stops_falling_at_the_hold_speed(paper):
    setup, params = paper
    free = strength.for_setup(setup, params)
    held = strength.for_setup(setup, params.replace(velocity_hold_deg_s=300.0))
    hold = np.deg2rad(300.0)
    q = np.full(3, 1.0)
    act = np.array([0, 1, 3])
    below = free.torque(act, q, np.full(3, 0.5 * hold))
    np.testing.assert_allclose(held.torque(act, q, np.full(3, 0.5 * hold)), below)
    at = free.torque(act, q, np.full(3, hold))
    np.testing.assert_allclose(held.torque(act, q, np.full(3, 3 * hold)), at)
    assert np.all(free.torque(act, q, np.full(3, 3 * hold)) < at)


def test_energy_per_push_arc_balances_the_arcs_share_of_the_resistance(paper):
    setup, params = paper
    p = params.replace(energy_per="push_arc")
    v = float(longdist.max_speed(setup, p, 0.08, 0.332).v_max_m_s)
    t = cycle.terms(setup, p, 0.08, 0.332)
    share = t.reach.sum() / 360
    assert 0 < share < 1
    # at v_max one cycle's work equals the resistance over the push arc only
    assert float(cycle.work(t, v)) == pytest.approx(share * energy_needed(setup, v), rel=1e-6)
    assert v > float(longdist.max_speed(setup, params, 0.08, 0.332).v_max_m_s)


def test_reversed_rim_swaps_the_pushing_muscles_under_the_push_rule(paper):
    setup, params = paper
    p = params.replace(sign_rule="push")
    a = cycle.terms(setup, p, 0.08, 0.332)
    b = cycle.terms(setup, p.replace(push_direction="increasing"), 0.08, 0.332)
    # each step where one reading lets the shoulder work, the other does not (it extends there)
    moving = a.reach & (np.abs(a.kin.d_delta) > 1e-9)
    sa, sb = a.actuator[..., 0] >= 0, b.actuator[..., 0] >= 0
    assert np.all(sa[moving] != sb[moving])


# --------------------------------------------------------------------------------------------
# The committed search and the paper-like set
# --------------------------------------------------------------------------------------------

def test_paper_like_is_found_by_name_with_its_provenance():
    p = Params.load("paper-like")
    assert p.name == "paper-like"
    prov = p.provenance
    assert prov["command"].startswith("rcmodel calibrate --search")
    record = combined.load_record()
    best = record["final"][0]
    # the stated score is the committed numbers re-scored here
    hits = combined.score(best["numbers"])
    assert sorted(k for k, v in hits.items() if v) == sorted(best["hits"]) == sorted(prov["reproduced"])
    assert prov["score"].startswith(f"{sum(hits.values())} of 11")
    assert all(r["score"] <= best["score"] for r in record["final"])


def _run(capsys, *argv):
    code = cli.main(list(argv))
    out = capsys.readouterr().out
    assert code == 0
    return json.loads(out)


def test_paper_like_runs_long_and_sprint(capsys):
    x, y = the_paper.LONG_FINE_SHOULDER_MM
    out = _run(capsys, "long", "--params", "paper-like", "--shoulder-mm", str(x), str(y), "--json")
    assert out["params"] == "paper-like" and 0 < out["v_max_m_s"] < 30
    px, py = the_paper.SPRINT_START_PELVIS_MM
    out = _run(capsys, "sprint", "--params", "paper-like", "--pelvis-mm", str(px), str(py),
               "--json")
    assert out["params"] == "paper-like" and 5 < out["t_100m_s"] < 100


@pytest.mark.slow
def test_reproduce_json_contract(capsys):
    out = _run(capsys, "reproduce", "--params", "literature", "--quick", "--json")
    assert set(out) == {"params", "rows", "reproduced", "of"}
    assert out["params"] == "literature" and out["of"] == 11 == len(out["rows"])
    keys = {"key", "quantity", "paper", "model", "unit", "error", "tolerance", "within"}
    for r in out["rows"]:
        assert set(r) == keys
        assert r["paper"] == PAPER[r["key"]]
        if r["model"] is not None and KINDS[r["key"]] == "rel":
            assert r["error"] == pytest.approx(r["model"] / r["paper"] - 1)
        elif r["model"] is not None:
            assert r["error"] == pytest.approx(r["model"] - r["paper"])
        assert r["within"] == (r["error"] is not None and abs(r["error"]) <= r["tolerance"])
    assert out["reproduced"] == sum(r["within"] for r in out["rows"])
    by = {r["key"]: r for r in out["rows"]}
    # literature set at the paper's shoulder: the Annex and the stated limits (Annex check:
    # the reach starts at 65 deg, cut by the shoulder limit, and runs far past 260 deg)
    assert by["contact_start_deg"]["model"] == 65.0 and by["contact_end_deg"]["model"] > 300


#: A small grid of the long-distance screen: the literature reading and two one-change readings.
SMALL_SCREEN = ({}, {"arctan": "literal"}, {"shoulder X": "backward"})


def _key(row):
    return combined.label(row["choices"])


def test_long_screen_runs_on_a_small_grid(monkeypatch):
    """Stage 1 of ``rcmodel calibrate --search`` (it crashed on its first call: the module
    ``search`` was shadowed by the function ``search()``), on three combinations."""
    picked = [c for c in combined.long_combinations(1) if combined.changes(c) in SMALL_SCREEN]
    assert len(picked) == len(SMALL_SCREEN)
    monkeypatch.setattr(combined, "long_combinations", lambda max_changes: picked)
    rows = combined.long_screen(Setup.from_yaml())
    assert len(rows) == 2 * len(picked)                      # one row per alpha label
    order = [(-r["long_hits"], r["distance_mm"]) for r in rows]
    assert order == sorted(order)                            # best first
    px, py = the_paper.LONG_FINE_SHOULDER_MM
    c0_paper, c1_paper = the_paper.CONTACT_DEG
    by = {_key(r): r for r in rows}
    for r in rows:
        x, y = r["optimum_mm"]
        assert r["distance_mm"] == pytest.approx(math.hypot(x - px, y - py), abs=0.05)
        c0, c1 = r["contact_deg"]
        assert ("contact_start_deg" in r["hits"]) == (abs(c0 - c0_paper) <= 5.0)
        assert ("contact_end_deg" in r["hits"]) == (abs(c1 - c1_paper) <= 5.0)
        assert ("long_fine_x_mm" in r["hits"]) == (abs(x - px) <= 20.0)
        assert r["long_hits"] == len(r["hits"])
        if r["choices"]["alpha label"] == "along_push":
            # the same model read in the frame alpha' = 360 - alpha: same optimum, mirrored window
            ours = by[_key({"choices": {**r["choices"], "alpha label": "ours"}})]
            assert r["optimum_mm"] == ours["optimum_mm"]
            assert r["contact_deg"] == [(360.0 - ours["contact_deg"][1]) % 360,
                                        (360.0 - ours["contact_deg"][0]) % 360]
    # a committed result: the screen today gives the rows of data/reference/combined_search.json
    committed = {_key(r): r for r in combined.load_record()["long_screen"]}
    for key, r in by.items():
        c = committed[key]
        assert (r["choices"], r["hits"], r["contact_deg"]) == (c["choices"], c["hits"], c["contact_deg"])
        assert r["optimum_mm"] == pytest.approx(c["optimum_mm"], abs=0.5), key
        assert (r["distance_mm"], r["v_ratio"]) == pytest.approx((c["distance_mm"], c["v_ratio"]),
                                                                 abs=1e-3), key


@pytest.mark.slow
def test_calibrate_search_runs_every_stage(monkeypatch, tmp_path, capsys):
    """``rcmodel calibrate --search --search-top 1`` end to end on the literature reading only
    (every stage used the shadowed module), written to a tmp folder, not the repo's files."""
    literature = combined.long_combinations(0)
    monkeypatch.setattr(combined, "long_combinations", lambda max_changes: literature)
    # the fit stops at its first point (each target, the quick sprint optimum too, computed once)
    monkeypatch.setattr(combined, "STOP_WITHIN", 1e9)
    write = combined.write
    paths = (tmp_path / "combined_search.json", tmp_path / "paper-like.yaml")
    monkeypatch.setattr(combined, "write", lambda record: write(record, *paths))
    out = _run(capsys, "calibrate", "--search", "--search-top", "1", "--json")
    assert out["written"] == [p.name for p in paths]
    record = json.loads(paths[0].read_text(encoding="utf-8"))
    assert len(record["long_screen"]) == 2                   # one combination, two alpha labels
    # each long-distance row (both alpha labels) with every sprint torso and start rule
    assert len(record["sprint_screen"]) == 2 * len(list(combined.sprint_combinations({})))
    best = record["final"][0]
    assert out["best"] == best["label"] and out["score"] == best["score"] == len(best["hits"])
    assert sorted(best["hits"]) == sorted(k for k, v in combined.score(best["numbers"]).items() if v)
    written = Params.load(paths[1])
    assert written.name == "paper-like"
    assert written.provenance["score"].startswith(f"{best['score']} of 11")


def test_search_rejects_options_it_does_not_use(capsys):
    assert cli.main(["calibrate", "--search", "--variant", "push sign rule"]) == 2
    assert "--variant" in capsys.readouterr().err


def test_committed_paper_like_score_is_what_the_model_gives_today():
    # the record is a committed result: if the model changes, rerun `rcmodel calibrate --search`
    record = combined.load_record()
    out = combined.reproduce(Setup.from_yaml(), Params.load("paper-like"), quick=True)
    assert out["reproduced"] == record["final"][0]["score"]
    got = {r["key"]: r["model"] for r in out["rows"]}
    for key, value in record["final"][0]["numbers"].items():
        assert got[key] == pytest.approx(value, rel=1e-3, abs=0.5), key
