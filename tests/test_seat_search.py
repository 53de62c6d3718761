"""The posture seat search (rcmodel.model.seat, rcmodel.studies.seat_answer): synthetic objectives
with known optima, then every athlete file, both events and both model families."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from rcmodel.apps import cli
from rcmodel.inputs import config
from rcmodel.model import seat as seat_search
from rcmodel.model.body import posture
from rcmodel.studies import seat_answer

ATHLETES = sorted(Path(config.ATHLETES_DIR).glob("*.yaml"))
PHYSICAL = set(seat_search.CONSTRAINTS) - {"box"}


def test_interior_optimum_is_found_and_called_interior():
    s, _ = config.load(None, "literature")
    sb = posture.seat_bounds(s)
    x0 = 1000 * (sb.x_m[0] + 0.4 * (sb.x_m[1] - sb.x_m[0]))
    y0 = 1000 * (sb.y_m[0] + 0.6 * (sb.y_m[1] - sb.y_m[0]))
    b0 = float(posture.trunk_min_deg(s, posture.body(s), y0 / 1000)) + 20.0

    def f(beta, x, y):   # a bowl: best at (x0, y0, b0), no constraint holds it
        return 10.0 - ((x - x0) / 50) ** 2 - ((y - y0) / 50) ** 2 - ((beta - b0) / 10) ** 2

    opt = seat_search.search(s, f, maximise=True, steps_mm=(10.0, 1.0))
    assert opt.seat_mm == pytest.approx((x0, y0), abs=1.0)
    assert opt.held_by == {"x": "interior", "y": "interior", "trunk": "interior"}
    assert opt.active_constraints == ()
    # 1 % of 10 is 0.1: ((x - x0) / 50)^2 <= 0.1 -> x0 +- 15.8 mm (clipped by the axle range)
    lo, hi = opt.within_mm["within_1pct_mm"]["y"]
    assert lo == pytest.approx(y0 - 50 * np.sqrt(0.1), abs=2.0)
    assert hi == pytest.approx(y0 + 50 * np.sqrt(0.1), abs=2.0)


def test_monotone_objective_is_held_by_the_named_bounds():
    s, _ = config.load(None, "literature")

    def f(beta, x, y):   # higher, further back and a lower trunk are always better
        return 5.0 + 0.001 * y - 0.001 * x - 0.01 * beta + 0 * x

    opt = seat_search.search(s, f, maximise=True, steps_mm=(20.0, 5.0))
    sb = posture.seat_bounds(s)
    assert opt.seat_mm == pytest.approx((1000 * sb.x_m[0], 1000 * sb.y_m[1]))
    assert opt.held_by["x"] == "axle_range" and opt.held_by["y"] == sb.y_names[1]
    assert opt.held_by["trunk"] in ("trunk_on_thighs", "trunk_clearance", "head_up")
    assert "box" not in opt.active_constraints


def _check(out, setup):
    b = posture.body(setup)
    sb = posture.seat_bounds(setup, b)
    x, y = out["seat_mm"]
    assert 1000 * sb.x_m[0] - 0.1 <= x <= 1000 * sb.x_m[1] + 0.1
    assert 1000 * sb.y_m[0] - 0.1 <= y <= 1000 * sb.y_m[1] + 0.1
    assert out["seat_surface_above_ground_mm"] <= 1000 * posture.SEAT_MAX_HEIGHT_M + 0.1
    assert out["trunk_deg"] >= float(posture.trunk_min_deg(setup, b, y / 1000)) - 0.1
    assert out["active_constraints"], "an answer names what holds it"
    assert "box" not in out["active_constraints"]
    assert set(out["active_constraints"]) <= PHYSICAL
    for level in ("within_1pct_mm", "within_0p5pct_mm"):
        for axis, v in (("x", x), ("y", y)):
            lo, hi = out[level][axis]
            assert lo - 0.1 <= v <= hi + 0.1
    sx, sy = posture.shoulder_m(b, x / 1000, y / 1000, out["trunk_deg"])
    assert out["shoulder_mm"] == pytest.approx([1000 * sx, 1000 * sy], abs=0.2)


FAMILIES = [pytest.param("paper", id="paper"), pytest.param("push", id="push", marks=pytest.mark.slow)]


@pytest.mark.parametrize("model", FAMILIES)
@pytest.mark.parametrize("event", seat_answer.EVENTS)
@pytest.mark.parametrize("path", ATHLETES, ids=lambda p: p.stem)
def test_every_athlete_inside_the_rules_and_held(path, event, model):
    """Done-when of issue 24: inside the rule bounds, held by named physical constraints, not box."""
    setup, params = config.load(path, "literature")
    out = seat_answer.answer(setup, params, event, model, quick=True)
    _check(out, setup)
    key = "v_mean_m_s" if event == "long" else "t_100m_s"
    assert np.isfinite(out[key]) and out[key] > 0


def test_different_builds_get_different_seats():
    outs = {}
    for path in ATHLETES:
        setup, params = config.load(path, "literature")
        outs[path.stem] = tuple(seat_answer.answer(setup, params, "long", "paper", quick=True)["seat_mm"])
    assert len(set(outs.values())) > 1, outs


def test_cli_seat_json(capsys):
    assert cli.main(["seat", "--event", "long", "--model", "paper", "--quick", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("seat_mm", "trunk_deg", "shoulder_mm", "v_mean_m_s", "active_constraints",
                "within_1pct_mm", "within_0p5pct_mm"):
        assert key in out
    assert set(out["within_1pct_mm"]) == {"x", "y"}


def test_cli_seat_bad_event_exits_2(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["seat", "--event", "marathon"])
    assert exc.value.code == 2


def test_sitting_posture_is_searched_inside_its_own_region():
    """A seated racer (knees up, feet on the cage floor): its own region, a different seat."""
    import dataclasses

    setup, params = config.load(None, "literature")
    sitting = dataclasses.replace(setup, athlete=dataclasses.replace(setup.athlete, posture="sitting"))
    out = seat_answer.answer(sitting, params, "long", "paper", quick=True)
    _check(out, sitting)
    assert out["posture"] == "sitting"
    kneel = seat_answer.answer(setup, params, "long", "paper", quick=True)
    assert out["seat_mm"] != kneel["seat_mm"]
    # knees up: the thigh rises from the hip to the knee
    assert out["thigh_deg"] > 0 > kneel["thigh_deg"]


def test_cli_seat_wheel_over_the_rule_is_one_line_error(tmp_path, capsys):
    text = (Path(config.ATHLETES_DIR) / "paper.yaml").read_text()
    bad = tmp_path / "big-wheel.yaml"
    bad.write_text(text.replace("wheel_diameter_mm: 700", "wheel_diameter_mm: 710"))
    assert cli.main(["seat", "--athlete", str(bad), "--quick"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "chair.wheel_diameter_mm" in err[0] and "700" in err[0]
