"""Validation: the model against real races and measured push kinematics (data/reference/).

Each row states a model number, the measured one (with its spread where published), the source,
and the gap. The model numbers come from the long-distance optimum (cruising) and the sprint
(at the seat's pelvis and at the model's optimum).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from rcmodel.inputs.config import Params, Setup
from rcmodel.inputs.reference import REFERENCE_DIR, race_data
from rcmodel.model.body import kinematics, resistance
from rcmodel.model.paper import longdist


def push_kinematics() -> pd.DataFrame:
    """Measured contact arc, push frequency and relative push time, each with its source."""
    return pd.read_csv(REFERENCE_DIR / "push_kinematics.csv")


def model_cruising(setup: Setup, params: Params) -> dict:
    """Long-distance optimum: v_max, contact arc, push frequency v / (pi D), relative push time.

    The model pushes once per wheel revolution at constant speed, so its push frequency is
    v / (pi D_wheel) and its relative push time is the reachable share of the revolution.
    """
    opt = longdist.optimise(setup, params)
    x, y = (v / 1000 for v in opt.refined["shoulder_mm"])
    k = kinematics.for_setup(setup, x, y, inc_form=params.inc_form)
    reach = float(k.reachable.sum())
    v = opt.refined["v_max_m_s"]
    return {"v_max_m_s": v, "contact_arc_deg": reach,
            "push_frequency_hz": v / resistance.cycle_distance_m(setup),
            "relative_push_time": reach / 360.0, "shoulder_mm": opt.refined["shoulder_mm"]}


def table(setup: Setup | None = None, params: Params | None = None, *, sprint_model=True):
    """Model against reality: one row per comparison, with the relative gap."""
    setup = setup if setup is not None else Setup.from_yaml()
    params = params if params is not None else Params.load()
    setup = params.apply(setup)
    cruise = model_cruising(setup, params)
    rows = []
    pk = push_kinematics()
    for _, r in pk.iterrows():
        rows.append({"comparison": f"{r['quantity']} ({r['condition']})",
                     "model": cruise[r["quantity"]], "measured": r["value"],
                     "measured_low": r["low"], "measured_high": r["high"], "unit": r["unit"],
                     "source": r["source"]})
    races = race_data()
    cruising = races[(races["kind"] == "race_time") & (races["event_m"] >= 400)]
    for _, r in cruising.iterrows():
        mean = r["event_m"] / r["value"]
        rows.append({"comparison": f"cruising speed vs {r['event_m']:.0f} m {r['class']} "
                                   f"{r['sex']} record mean speed",
                     "model": cruise["v_max_m_s"], "measured": mean, "measured_low": np.nan,
                     "measured_high": np.nan, "unit": "m/s", "source": r["source"]})
    if sprint_model:
        from rcmodel.model.paper import sprint

        px, py = (v / 1000 for v in setup.seat.pelvis_mm)
        seat = {"t_100m_s": sprint.simulate(setup, params, px, py).t_s}   # inf: no race
        best = sprint.optimise(setup, params).refined
        sprints = races[(races["kind"] == "race_time") & (races["event_m"] == 100)]
        for _, r in sprints.iterrows():
            who = r["label"] if isinstance(r.get("label"), str) else " ".join(
                str(v) for v in (r["athlete"], r["class"]) if isinstance(v, str))
            for label, t in (("optimum", best["t_100m_s"]), ("seat", seat["t_100m_s"])):
                rows.append({"comparison": f"100 m time at the model's {label} pelvis vs {who}",
                             "model": t, "measured": r["value"], "measured_low": np.nan,
                             "measured_high": np.nan, "unit": "s", "source": r["source"]})
    df = pd.DataFrame(rows)
    df["gap_rel"] = df["model"] / df["measured"] - 1
    return df


def display_table(val, *, source_chars: int = 48):
    """The validation table as printed: gap as a signed percentage, sources cut to their first
    words (the full sources are in ``data/reference/*.csv``)."""
    shown = val[["comparison", "model", "measured", "unit", "gap_rel", "source"]].copy()
    shown["gap_rel"] = shown["gap_rel"].map(lambda x: f"{x:+.0%}")
    shown["source"] = [s if len(s) <= source_chars else s[:source_chars - 2].rsplit(" ", 1)[0] + " …"
                       for s in shown["source"]]
    return shown.rename(columns={"gap_rel": "gap"})
