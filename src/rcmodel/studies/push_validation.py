"""Validation of both model families against measured push cycles and races (issue 13, item 7).

The measured numbers are ``data/reference/propulsion_cycle.csv`` (each row: value, spread,
condition, source key and the research notes' certainty code, ``data/sources/propulsion-cycle.md``)
and the race times of ``data/reference/race_data.csv``. The model numbers come from

* the paper's models (:mod:`rcmodel.model.paper.longdist`, :mod:`rcmodel.model.paper.sprint`): one push per
  wheel revolution at constant speed, the hand on the rim over the whole reachable arc, so the push
  frequency is v / (pi D_wheel), the relative push time is the reachable share of the revolution
  and the speed does not vary within a cycle;
* the push-recovery model (:mod:`rcmodel.model.push.cruise`, :mod:`rcmodel.model.push.sprint`).

Angles: the model's alpha is 0 at top dead centre and grows towards the rear, and the hand moves
towards decreasing alpha. The measured catch and release (CN) do not state their reference; they
are compared as "degrees from top dead centre along the hand's travel", (360 - alpha) mod 360, an
assumption stated wherever the numbers are shown (:func:`travel_angle_deg`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from rcmodel.inputs.reference import REFERENCE_DIR, race_data
from rcmodel.model.body import kinematics
from rcmodel.model.paper import cycle, longdist, sprint

PROPULSION_CYCLE = REFERENCE_DIR / "propulsion_cycle.csv"
#: Certainty codes of the research notes (``data/sources/propulsion-cycle.md``).
CERTAINTY = {"A": "read in the abstract", "I": "read in the full-text introduction",
             "Q": "quoted by another paper", "V": "vendor or press page",
             "D": "derived from cited numbers", "missing": "looked for, not found"}
#: The comparisons of the validation table: (quantity in the CSV, label, unit).
QUANTITIES = (
    ("push_frequency_hz", "push frequency", "Hz"),
    ("relative_push_time", "relative push time", "-"),
    ("push_time_s", "push (contact) time", "s"),
    ("contact_arc_deg", "contact arc", "deg"),
    ("catch_travel_deg", "catch, from top dead centre along the hand's travel", "deg"),
    ("release_travel_deg", "release, from top dead centre along the hand's travel", "deg"),
    ("peak_shoulder_speed_push_deg_s", "peak shoulder speed, push", "deg/s"),
    ("peak_elbow_speed_push_deg_s", "peak elbow speed, push", "deg/s"),
    ("speed_change_per_cycle_m_s", "speed change within one cycle (max - min)", "m/s"),
)


def propulsion_cycle(path=PROPULSION_CYCLE) -> pd.DataFrame:
    """The measured push-cycle numbers (one row per value, with source key and certainty)."""
    df = pd.read_csv(path)
    for col in ("value", "sd", "low", "high"):
        df[col] = pd.to_numeric(df[col], errors="raise").astype(float)
    return df


def travel_angle_deg(alpha_deg):
    """:func:`rcmodel.model.body.kinematics.travel_angle_deg` (the one converter). The reference
    of the measured angles (CN) is not stated: an assumption."""
    return kinematics.travel_angle_deg(alpha_deg)

def paper_cruising(setup, params, shoulder_mm=None) -> dict:
    """The paper's long-distance model at a shoulder [mm] (default: the seat's): the cycle numbers.

    Catch and release are the ends of the reachable arc (the hand holds the rim over all of it);
    the peak joint speeds are the largest |q_dot| over that arc at v_max.
    """
    x_mm, y_mm = shoulder_mm if shoulder_mm is not None else setup.seat.shoulder_mm
    x, y = x_mm / 1000, y_mm / 1000
    v = float(longdist.max_speed(setup, params, x, y).v_max_m_s)
    r = cycle.evaluate(setup, params, x, y, v)
    reach = r.reachable
    arc = float(reach.sum())
    runs = kinematics.contact_runs(kinematics.ALPHA_DEG, reach)
    longest = max(runs, key=lambda ab: (ab[1] - ab[0]) % 360) if runs else [np.nan, np.nan]
    speeds = np.rad2deg(np.where(reach[:, None], r.joint_speed_rad_s, 0.0)).max(axis=0)
    d = np.pi * setup.chair.wheel_diameter_mm / 1000
    return {"shoulder_mm": [float(x_mm), float(y_mm)], "v_mean_m_s": v,
            "push_frequency_hz": v / d, "relative_push_time": arc / 360.0,
            "push_time_s": arc / 360.0 * d / v if v > 0 else np.nan,
            "contact_arc_deg": arc,
            # the hand moves towards decreasing alpha: it catches at the run's upper end
            "catch_travel_deg": float(travel_angle_deg(longest[1])),
            "release_travel_deg": float(travel_angle_deg(longest[0])),
            "peak_shoulder_speed_push_deg_s": float(speeds[0]),
            "peak_elbow_speed_push_deg_s": float(speeds[1]),
            "speed_change_per_cycle_m_s": 0.0}


def paper_races(setup, params, pelvis_mm=None, distances_m=(100.0, 200.0, 400.0)) -> dict:
    """The paper's sprint model from rest at a pelvis [mm] (default: the seat's): race times."""
    x_mm, y_mm = pelvis_mm if pelvis_mm is not None else setup.seat.pelvis_mm
    out = {"pelvis_mm": [float(x_mm), float(y_mm)]}
    for dist in distances_m:
        s = sprint.simulate(setup, params, x_mm / 1000, y_mm / 1000, distance_m=dist).summary
        out[sprint.time_key(dist)] = s["t_s"]
    return out


def measured(quantity: str, df: pd.DataFrame | None = None) -> pd.DataFrame:
    """Rows of the measured table for one quantity."""
    df = propulsion_cycle() if df is None else df
    return df[df["quantity"] == quantity]


def _spread(r) -> str:
    if np.isfinite(r["sd"]):
        return f"{r['value']:g} ± {r['sd']:g}"
    if np.isfinite(r["low"]) and np.isfinite(r["high"]):
        mid = "" if not np.isfinite(r["value"]) else f"{r['value']:g} "
        return f"{mid}({r['low']:g}–{r['high']:g})"
    return "not found" if not np.isfinite(r["value"]) else f"{r['value']:g}"


#: Measurements of a race from rest, compared with the sprint's pushes (key suffix of the model
#: dict: ``_first``, the first push from rest; ``_sprint``, the last complete push of the 100 m).
_CASES = {("relative_push_time", "Co90", "5 racers, first stroke from rest, roller"): "_first",
          ("relative_push_time", "Co90", "5 racers, sprint strokes, roller"): "_sprint"}


def push_table(paper: dict, push_model: dict, df: pd.DataFrame | None = None) -> pd.DataFrame:
    """Both models beside every measured value of :data:`QUANTITIES` (one row per measurement).

    ``paper`` and ``push_model`` are dicts keyed like the CSV's quantities
    (:func:`paper_cruising`, :func:`push_cruising`; the first and sprint strokes of a race from
    rest under ``relative_push_time_first`` and ``relative_push_time_sprint``). ``within`` says
    whether a model value lies inside the measured mean +- SD, the low-high range, or within
    :data:`POINT_TOLERANCE` of a single reported value (NaN where nothing was measured).
    """
    df = propulsion_cycle() if df is None else df
    rows = []
    for q, label, unit in QUANTITIES:
        for _, r in measured(q, df).iterrows():
            lo, hi = spread_bounds(r)
            case = _CASES.get((q, r["source_key"], r["condition"]), "")
            where = {"_first": ": race from rest, first push",
                     "_sprint": ": race from rest, last push of the 100 m"}.get(case, "")
            row = {"quantity": label + where, "unit": unit, "measured": _spread(r),
                   "measured_value": r["value"], "measured_low": lo, "measured_high": hi,
                   "condition": r["condition"], "source": r["source_key"],
                   "certainty": r["certainty"]}
            key = q + case
            for name, res in (("paper", paper), ("push", push_model)):
                v = float(res.get(key, np.nan))
                row[f"{name}_model"] = v
                row[f"{name}_within"] = (bool(lo <= v <= hi) if np.isfinite(lo) and np.isfinite(v)
                                         else np.nan)
            rows.append(row)
    return pd.DataFrame(rows)


#: A measurement reported as one number (no SD, no range) counts as matched within this share.
POINT_TOLERANCE = 0.15


def spread_bounds(r):
    """The measured spread: mean +- SD, the reported range, or a single value +-15 %."""
    if np.isfinite(r["sd"]):
        return r["value"] - r["sd"], r["value"] + r["sd"]
    if np.isfinite(r["low"]) and np.isfinite(r["high"]):
        return r["low"], r["high"]
    if np.isfinite(r["value"]):
        return sorted((r["value"] * (1 - POINT_TOLERANCE), r["value"] * (1 + POINT_TOLERANCE)))
    return np.nan, np.nan


def race_table(paper: dict, push_model: dict, paper_best: dict | None = None,
               push_at_paper_best: dict | None = None) -> pd.DataFrame:
    """Race times of both models against records and elite times (``race_data.csv``).

    ``paper`` and ``push_model``: both models at one pelvis (:func:`paper_races`,
    :func:`push_races`); optionally both at the paper model's optimal pelvis as well.
    """
    races = race_data()
    times = races[(races["kind"] == "race_time") & races["event_m"].isin([100.0, 200.0, 400.0])]
    rows = []
    for _, r in times.iterrows():
        key = sprint.time_key(r["event_m"])
        who = r["label"] if isinstance(r.get("label"), str) else ""
        row = {"distance_m": r["event_m"], "reference": who,
               "athlete": r["athlete"] if isinstance(r["athlete"], str) else "",
               "measured_s": r["value"], "paper_model_s": paper.get(key, np.nan),
               "push_model_s": push_model.get(key, np.nan), "source": r["source"]}
        if paper_best is not None:
            row["paper_best_s"] = paper_best.get(key, np.nan)
            row["push_at_paper_best_s"] = (push_at_paper_best or {}).get(key, np.nan)
        rows.append(row)
    return pd.DataFrame(rows)


def push_cruising(setup, params, shoulder_mm=None) -> dict:
    """The push-recovery model's periodic cruising cycle at a shoulder [mm] (default: the seat's).

    Keys as :func:`paper_cruising` (catch and release along the hand's travel from the top).
    """
    from rcmodel.model.push import cruise

    x_mm, y_mm = shoulder_mm if shoulder_mm is not None else setup.seat.shoulder_mm
    r = cruise.cruise(setup, params, x_mm / 1000, y_mm / 1000).at()
    drive, rec = r["peak_joint_speed_deg_s"], r.get("recovery_joint_speed_deg_s") or {}
    return {"shoulder_mm": [float(x_mm), float(y_mm)], "v_mean_m_s": r["v_mean_m_s"],
            "push_frequency_hz": r["push_frequency_hz"],
            "relative_push_time": r["relative_push_time"], "push_time_s": r["push_time_s"],
            "contact_arc_deg": r["contact_arc_deg"],
            "catch_travel_deg": float(travel_angle_deg(r["catch_deg"])),
            "release_travel_deg": float(travel_angle_deg(r["release_deg"])),
            "peak_shoulder_speed_push_deg_s": drive["shoulder"],
            "peak_elbow_speed_push_deg_s": drive["elbow"],
            "peak_shoulder_speed_recovery_deg_s": rec.get("shoulder", np.nan),
            "peak_elbow_speed_recovery_deg_s": rec.get("elbow", np.nan),
            "speed_change_per_cycle_m_s": r["speed_max_m_s"] - r["speed_min_m_s"],
            "force_effectiveness": r["force_effectiveness"], "reason": r.get("reason", "")}


def push_races(setup, params, pelvis_mm=None, distances_m=(100.0, 200.0, 400.0)) -> dict:
    """The push-recovery sprint from rest at a pelvis [mm] (default: the seat's): race times."""
    from rcmodel.model.push import sprint as push_sprint

    x_mm, y_mm = pelvis_mm if pelvis_mm is not None else setup.seat.pelvis_mm
    r = push_sprint.simulate(setup, params, x_mm / 1000, y_mm / 1000, distance_m=max(distances_m))
    s = r.summary
    rel = r.pushes["relative_push_time"].to_numpy()
    t_end = r.pushes["t_catch_s"].to_numpy() + 1 / r.pushes["push_frequency_hz"].to_numpy()
    in_100 = np.flatnonzero(t_end <= s.get("t_100m_s", s["t_s"]))
    out = {"pelvis_mm": [float(x_mm), float(y_mm)], "push_frequency_hz": s["push_frequency_hz"],
           "relative_push_time_first": float(rel[0]),
           "relative_push_time_sprint": float(rel[in_100[-1]] if in_100.size else rel[-1])}
    for dist in distances_m:
        out[sprint.time_key(dist)] = s[sprint.time_key(dist)]
    return out


@dataclass(frozen=True)
class Validation:
    """Both models against measurement: cruising numbers, tables, race times, glue texts."""

    paper: dict
    cycle: dict
    push_table: pd.DataFrame
    race_table: pd.DataFrame
    texts: dict


def _fmt(v):
    return "—" if not np.isfinite(v) else (f"{v:.3g}" if abs(v) < 100 else f"{v:.0f}")


def display_push(table: pd.DataFrame) -> pd.DataFrame:
    """The cycle table as the book shows it (numbers rounded, one row per measurement)."""
    return pd.DataFrame({
        "quantity": table["quantity"], "unit": table["unit"],
        "paper model": table["paper_model"].map(_fmt),
        "push–recovery model": table["push_model"].map(_fmt),
        "measured": table["measured"], "condition": table["condition"],
        "source": table["source"] + " (" + table["certainty"] + ")"})


def display_races(table: pd.DataFrame) -> pd.DataFrame:
    """The race table as the book shows it."""
    out = pd.DataFrame({
        "distance [m]": table["distance_m"].map(lambda d: f"{d:.0f}"),
        "reference": table["reference"] + " " + table["athlete"],
        "measured [s]": table["measured_s"].map(_fmt),
        "paper model, seat [s]": table["paper_model_s"].map(_fmt),
        "push–recovery model, seat [s]": table["push_model_s"].map(_fmt)})
    if "paper_best_s" in table:
        out["paper model, its best pelvis [s]"] = table["paper_best_s"].map(_fmt)
        out["push–recovery model, same pelvis [s]"] = table["push_at_paper_best_s"].map(_fmt)
    return out


def _verdicts(table: pd.DataFrame, model: str) -> tuple[str, str]:
    """(inside, outside): the quantities a model's value falls inside / outside the spread."""
    inside, outside = [], []
    for _, r in table.iterrows():
        ok = r[f"{model}_within"]
        v = r[f"{model}_model"]
        if not isinstance(ok, bool) or not np.isfinite(v):
            continue
        ref = r["measured_value"] if np.isfinite(r["measured_value"]) else 0.5 * (
            r["measured_low"] + r["measured_high"])
        unit = "" if r["unit"] == "-" else f" {r['unit']}"
        item = f"{r['quantity']} ({_fmt(v)} against {r['measured']}{unit}, {r['source']})"
        if ok:
            inside.append(item)
        else:
            outside.append(item + (f", {v / ref:.1f}× the measured value" if ref else ""))
    return "; ".join(inside) or "none", "; ".join(outside) or "none"


def report(setup=None, params=None) -> Validation:
    """Both models at the seat's shoulder and pelvis against the measured cycle and the races."""
    from rcmodel.inputs.config import load

    if setup is None or params is None:
        setup, params = load()
    paper = paper_cruising(setup, params)
    cyc = push_cruising(setup, params)
    pr, cr = paper_races(setup, params), push_races(setup, params)
    cyc.update({k: cr[k] for k in ("relative_push_time_first", "relative_push_time_sprint")})
    table = push_table(paper, cyc)
    best = sprint.optimise(setup, params)
    bp = best.refined["pelvis_mm"]
    pb, cb = paper_races(setup, params, bp), push_races(setup, params, bp)
    races = race_table(pr, cr, pb, cb)
    df = propulsion_cycle()
    missing = df[df["certainty"] == "missing"]
    texts = {"seat_shoulder": f"({setup.seat.shoulder_mm[0]:g}, {setup.seat.shoulder_mm[1]:g})",
             "seat_pelvis": f"({setup.seat.pelvis_mm[0]:g}, {setup.seat.pelvis_mm[1]:g})",
             "missing": "; ".join(f"{q.replace('_', ' ')} ({c})" for q, c in
                                  zip(missing["quantity"], missing["condition"], strict=True))}
    for name in ("paper", "push"):
        texts[f"{name}_inside"], texts[f"{name}_outside"] = _verdicts(table, name)
    for name, res in (("paper", paper), ("push", cyc)):
        for key in ("v_mean_m_s", "push_frequency_hz", "contact_arc_deg",
                    "speed_change_per_cycle_m_s"):
            texts[f"{name}_{key}"] = _fmt(res[key])
        texts[f"{name}_relative_push_time"] = f"{res['relative_push_time']:.0%}"
    for name, res in (("paper", pr), ("push", cr)):
        for d in ("100", "200", "400"):
            texts[f"{name}_t_{d}m_s"] = f"{res[f't_{d}m_s']:.2f}"
    texts["push_sprint_frequency_hz"] = f"{cr['push_frequency_hz']:.1f}"
    texts["paper_best_pelvis"] = f"({bp[0]:.0f}, {bp[1]:.0f}) mm" + (
        ", on the edge of the search box" if best.at_edge else "")
    texts["paper_best_t_100m_s"] = f"{pb['t_100m_s']:.2f}"
    texts["push_at_paper_best_t_100m_s"] = f"{cb['t_100m_s']:.2f}"
    best = races[races["distance_m"] == 100.0]["measured_s"]
    texts["fastest_100m_s"] = f"{best.min():.2f}"
    from rcmodel.studies import rhythm

    texts.update(rhythm.texts())           # the recovery approximation's measured error
    texts["slowest_100m_s"] = f"{best.max():.2f}"
    return Validation(paper=paper, cycle=cyc, push_table=table, race_table=races, texts=texts)
