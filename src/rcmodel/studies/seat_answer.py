"""Where should this athlete sit? The posture seat search for one event and one model family.

:func:`answer` runs :func:`rcmodel.model.seat.search` with the family's objective: for a trunk angle
beta and many hips, the setup takes that trunk (``seat.torso_deg``, ``limits.torso_deg`` = [beta, beta])
and the posture's drag area (:func:`rcmodel.model.body.resistance.posture_drag_area`, rule
``params.drag_posture``), and the shoulder follows the hip (:func:`rcmodel.model.body.posture.shoulder_m`):

========  ===================================================  =====================================
event     paper family                                         push family
========  ===================================================  =====================================
long      v_max of the fixed shoulder (longdist.max_speed)     cruising mean speed (push.seat)
sprint    100 m time, trunk held at beta (torso_rule fixed)    100 m time, trunk held at beta
========  ===================================================  =====================================

The sprint holds one trunk angle through the race (``fixed``) so that the drag area and the trunk
agree (the families' ``cycle`` rule re-sets beta each cycle for the arm's work alone, with one drag
area); the trunk moves 7.8 deg in racing (Ridgway et al. 1988, posture-recovery.md sec. 1), so a held
trunk is the nearer reading of a race.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from rcmodel.errors import InputError
from rcmodel.model import seat as seat_search
from rcmodel.model.body import posture, resistance
from rcmodel.model.paper import longdist
from rcmodel.model.paper import sprint as paper_sprint
from rcmodel.model.push import seat as push_seat
from rcmodel.model.push import sprint as push_sprint

EVENTS = ("long", "sprint")
MODELS = ("paper", "push")
#: Hip grid steps [mm] (map, fine) per (event, model): the push family's sprint integrates every push,
#: so its map is coarser (run times in the book's seat page and the closing note of issue 24).
STEPS_MM = {("long", "paper"): (5.0, 1.0), ("long", "push"): (10.0, 2.0),
            ("sprint", "paper"): (10.0, 2.0), ("sprint", "push"): (25.0, 5.0)}
QUICK_STEPS_MM = {("long", "paper"): (10.0, 2.0), ("long", "push"): (20.0, 5.0),
                  ("sprint", "paper"): (20.0, 5.0), ("sprint", "push"): (50.0, 10.0)}
#: Fewer trunk offsets for the push family's sprint (each one is a set of integrated races).
SPRINT_PUSH_OFFSETS_DEG = (0.0, 5.0, 15.0, 30.0, 60.0)


def trunk_setup(setup, params, body, beta_deg: float):
    """The setup with the trunk held at ``beta_deg`` and the posture's drag area there."""
    cda = resistance.posture_drag_area(setup, params.drag_posture, np.deg2rad(beta_deg),
                                       body.torso_m, body.trunk_depth_m)
    return dataclasses.replace(
        setup, seat=dataclasses.replace(setup.seat, torso_deg=float(beta_deg)),
        limits=dataclasses.replace(setup.limits, torso_deg=(float(beta_deg), float(beta_deg))),
        environment=dataclasses.replace(setup.environment, drag_area_m2=float(cda)))


def objective(setup, params, event: str, model: str):
    """``f(beta_deg, hip_x_mm, hip_y_mm)``: the family's speed (long) or 100 m time (sprint)."""
    body = posture.body(setup)

    def f(beta_deg, hx_mm, hy_mm):
        s = trunk_setup(setup, params, body, beta_deg)
        hx, hy = np.asarray(hx_mm, float) / 1000, np.asarray(hy_mm, float) / 1000
        if event == "long":
            sx, sy = posture.shoulder_m(body, hx, hy, beta_deg)
            if model == "paper":
                return longdist.max_speed(s, params, sx, sy).v_max_m_s
            return push_seat.cruise_positions(s, params, sx, sy)["v_mean_m_s"]
        if model == "paper":   # the sprint's pelvis X counts backwards from the axle
            return paper_sprint.simulate_many(s, params, -hx, hy, torso_rule="fixed",
                                              dtype=np.float64).t_s
        return push_sprint.race_time(s, params, -hx, hy, torso_rule="fixed")

    return f


def answer(setup, params, event: str = "long", model: str = "paper", *, quick: bool = False,
           with_map: bool = False, timed: bool = True) -> dict:
    """The seat for one athlete, event and model family, JSON-ready (the ``rcmodel seat`` contract);
    ``with_map`` adds the search's map (per hip, the best over the trunk) for the figures; ``timed``
    adds the search's wall time ``run_s`` (off in result files, which must not change run to run)."""
    if event not in EVENTS:
        raise InputError(f"--event {event!r}: allowed {', '.join(EVENTS)}")
    if model not in MODELS:
        raise InputError(f"--model {model!r}: allowed {', '.join(MODELS)}")
    steps = (QUICK_STEPS_MM if quick else STEPS_MM)[(event, model)]
    offsets = SPRINT_PUSH_OFFSETS_DEG if (event, model) == ("sprint", "push") else \
        seat_search.MAP_OFFSETS_DEG
    t0 = time.perf_counter()
    opt = seat_search.search(setup, objective(setup, params, event, model), maximise=event == "long",
                             steps_mm=steps, offsets_deg=offsets)
    run_s = time.perf_counter() - t0
    body = posture.body(setup)
    hy_m = opt.seat_mm[1] / 1000
    thigh = float(np.rad2deg(posture.thigh_angle_rad(setup, body, hy_m)))
    key = "v_mean_m_s" if event == "long" else "t_100m_s"
    cda = trunk_setup(setup, params, body, opt.trunk_deg).environment.drag_area_m2
    return {
        "event": event, "model": model, "athlete": setup.name, "params": params.name,
        "posture": body.posture,
        "seat_mm": [round(v, 1) for v in opt.seat_mm],
        "trunk_deg": round(opt.trunk_deg, 2),
        "shoulder_mm": [round(v, 1) for v in opt.shoulder_mm],
        key: round(opt.value, 4),
        "active_constraints": list(opt.active_constraints),
        "held_by": opt.held_by,
        "within_1pct_mm": _rounded(opt.within_mm["within_1pct_mm"]),
        "within_0p5pct_mm": _rounded(opt.within_mm["within_0p5pct_mm"]),
        "seat_surface_above_ground_mm": round(posture.seat_surface_mm(body, hy_m,
                                                                      setup.chair.wheel_radius_m), 1),
        "axle_ahead_of_seat_back_mm": round(1000 * body.hip_ahead_of_back_m - opt.seat_mm[0], 1),
        "thigh_deg": round(thigh, 2),
        "drag_area_m2": round(float(cda), 4), "drag_posture": params.drag_posture,
        "seat_region": opt.bounds, "estimated_fields": list(body.estimated),
        "steps_mm": list(steps), "evaluations": opt.evaluations,
        **({"run_s": round(run_s, 2)} if timed else {}),
        **({"map": {"x_mm": opt.map_x_mm.tolist(), "y_mm": opt.map_y_mm.tolist(),
                    "value": np.where(np.isfinite(opt.map_values), opt.map_values, np.nan).tolist(),
                    "trunk_deg": opt.map_trunk_deg.tolist()}} if with_map else {}),
    }


#: Measured trunk angles to compare with (posture-recovery.md sec. 1): Vanlandewijck et al. 2011,
#: 20-s ergometer sprints, seated with the thighs horizontal, 48.2 deg (42.1-56.4) to the horizontal
#: (certainty A); Ridgway et al. 1988, 800 m racing, trunk motion 7.8 deg during the push (A).
MEASURED_TRUNK_DEG = {"mean": 48.2, "range": (42.1, 56.4)}
MEASURED_TRUNK_MOTION_DEG = 7.8


def checks(out: dict) -> dict:
    """What can be checked of one answer: its trunk angle against the measured sprint trunk, and
    how much of the trunk range inside the 1 % region a 7.8 deg trunk motion would use."""
    lo, hi = MEASURED_TRUNK_DEG["range"]
    t = out["trunk_deg"]
    return {"trunk_deg": t, "measured_trunk_deg": MEASURED_TRUNK_DEG["mean"],
            "inside_measured_range": bool(lo <= t <= hi),
            "trunk_minus_measured_deg": round(t - MEASURED_TRUNK_DEG["mean"], 1),
            "note": "ergometer, thighs horizontal: a seated posture, not a kneeling racer's"}


def squad(paths, params, *, quick: bool = True, events=EVENTS, models=MODELS) -> list[dict]:
    """One row per athlete file, event and family: the answer's headline numbers and its checks."""
    from rcmodel.inputs import config

    rows = []
    for path in paths:
        setup, p = config.load(path, params)
        for event in events:
            for model in models:
                out = answer(setup, p, event, model, quick=quick)
                key = "v_mean_m_s" if event == "long" else "t_100m_s"
                rows.append({"athlete": out["athlete"], "event": event, "model": model,
                             "posture": out["posture"], "hip_x_mm": out["seat_mm"][0],
                             "hip_y_mm": out["seat_mm"][1], "trunk_deg": out["trunk_deg"],
                             "shoulder_x_mm": out["shoulder_mm"][0],
                             "shoulder_y_mm": out["shoulder_mm"][1], "value": out[key],
                             "unit": key, "active_constraints": ", ".join(out["active_constraints"]),
                             "x_1pct_mm": out["within_1pct_mm"]["x"],
                             "y_1pct_mm": out["within_1pct_mm"]["y"],
                             "seat_surface_mm": out["seat_surface_above_ground_mm"],
                             "trunk_vs_48deg": checks(out)["trunk_minus_measured_deg"],
                             "run_s": out["run_s"]})
    return rows


def _rounded(region: dict) -> dict:
    return {k: [None if v is None else round(v, 1) for v in pair] for k, pair in region.items()}


def table(rows: list[dict]):
    """The squad rows of :func:`squad` as the seat page's table (a DataFrame, units in the headers)."""
    import pandas as pd

    def span(pair):
        return "–" if pair[0] is None else f"{pair[0]:.0f} to {pair[1]:.0f}"

    return pd.DataFrame([{
        "athlete": r["athlete"], "posture": r["posture"], "event": r["event"], "model": r["model"],
        "hip X, Y [mm]": f"{r['hip_x_mm']:.0f}, {r['hip_y_mm']:.0f}",
        "trunk [deg]": round(r["trunk_deg"], 1),
        "shoulder X, Y [mm]": f"{r['shoulder_x_mm']:.0f}, {r['shoulder_y_mm']:.0f}",
        "v_mean [m/s] or 100 m [s]": round(r["value"], 3 if r["unit"] == "v_mean_m_s" else 2),
        "held by": r["active_constraints"], "hip X within 1 % [mm]": span(r["x_1pct_mm"]),
        "hip Y within 1 % [mm]": span(r["y_1pct_mm"]), "seat above ground [mm]": round(r["seat_surface_mm"]),
        "trunk - 48.2 deg": r["trunk_vs_48deg"]} for r in rows])
