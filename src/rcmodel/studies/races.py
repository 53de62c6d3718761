"""The sprint page's questions: races at named pelvis positions, the wheelie check, longer sprints.

Each function runs :func:`rcmodel.model.paper.sprint.simulate` and returns a table or glue texts; a seat
that gives no race is reported with its one-line reason, never an exception.
"""

from __future__ import annotations

from rcmodel.inputs.config import Params, Setup
from rcmodel.model.paper import sprint


def race_text(setup: Setup, params: Params, pelvis_mm) -> str:
    """``"t s with v m/s at the end"`` for the race at ``pelvis_mm``, or ``"no race: why"``."""
    r = sprint.simulate(setup, params, pelvis_mm[0] / 1000, pelvis_mm[1] / 1000)
    if not r.ok:
        return f"no race: {r.message}"
    return f"{r.summary['t_100m_s']:.2f} s with {r.summary['v_max_m_s']:.2f} m/s at the end"


def wheelie_table(checks: dict):
    """One row per race (label -> :class:`rcmodel.model.body.wheelie.WheelieCheck`)."""
    import pandas as pd

    return pd.DataFrame([{"race": name, "largest cycle-mean acceleration [m/s2]": c.a_max_m_s2,
                          "in cycle": c.cycle_of_max, "critical g d / h [m/s2]": c.a_critical_m_s2,
                          "front wheel lifts": c.lifts,
                          "smallest safe centre of mass ahead of the axle [mm]": c.d_min_mm}
                         for name, c in checks.items()])


def longer_sprints(setup: Setup, params: Params, pelvis_mm, races, distances_m=(100.0, 200.0, 400.0),
                   *, sex: str = "M"):
    """Race time and final speed over each distance from one pelvis, beside the records in
    ``races`` (:func:`rcmodel.inputs.reference.race_data`) for that distance and sex."""
    import pandas as pd

    rows = []
    for dist in distances_m:
        r = sprint.simulate(setup, params, pelvis_mm[0] / 1000, pelvis_mm[1] / 1000, distance_m=dist)
        recs = races[(races["kind"] == "race_time") & (races["event_m"] == dist)
                     & (races["sex"] == sex)]
        rows.append({"distance [m]": dist, "model time [s]": r.t_s,
                     "model final speed [m/s]": r.summary.get("v_finish_m_s", float("nan")),
                     "records [s]": ", ".join(f"{v:.2f} ({c})" for v, c in
                                              zip(recs["value"], recs["class"], strict=True))})
    return pd.DataFrame(rows)
