"""The sweep's tables: one squad-summary row per athlete result, one row per grid point, CSV text."""

from __future__ import annotations

import csv
import io

from rcmodel.io import canonical

#: The posture seat answer's columns per family and event (``seat_<model>_<event>_...``), leading
#: the squad table: hip X, Y from the rear axle, trunk angle, speed or time, the constraints that
#: hold it, and the 1 % region per axis (lowest and highest hip X and Y).
SEAT_FIELDS = ("hip_x_mm", "hip_y_mm", "trunk_deg", "value", "constraints", "x_1pct_lo_mm",
               "x_1pct_hi_mm", "y_1pct_lo_mm", "y_1pct_hi_mm")


def seat_columns(model: str, events=("long", "sprint")) -> list[str]:
    """The seat answer's summary columns of one family."""
    return [f"seat_{model}_{event}_{f}" for event in events for f in SEAT_FIELDS]


#: Columns of ``summary.csv`` (units in the names); the sprint columns follow when a result has them.
SUMMARY_COLUMNS = ["athlete", "file", "report", "status", "params", *seat_columns("paper"),
                   "seat_shoulder_x_mm", "seat_shoulder_y_mm", "seat_v_max_m_s",
                   "best_shoulder_x_mm", "best_shoulder_y_mm", "best_v_max_m_s"]
SPRINT_SUMMARY_COLUMNS = ["seat_pelvis_x_mm", "seat_pelvis_y_mm", "seat_t_100m_s",
                          "best_pelvis_x_mm", "best_pelvis_y_mm", "best_t_100m_s",
                          "best_sprint_v_max_m_s", "best_pelvis_at_edge", "wheelie_margin_m_s2",
                          "wheelie_lifts"]
#: Push-recovery model columns (``rcmodel sweep --model push|both``), after the paper's.
PUSH_SUMMARY_COLUMNS = [*seat_columns("push", ("long",)), "push_seat_v_mean_m_s", "push_seat_frequency_hz",
                         "push_best_shoulder_x_mm", "push_best_shoulder_y_mm",
                         "push_best_v_mean_m_s", "push_best_at_edge", "push_seat_t_100m_s"]


def summary_row(result: dict) -> dict:
    """One line of the squad table (units in the column names) from an athlete result.

    The paper models' columns are empty for a result of the push-recovery model alone; the
    :data:`PUSH_SUMMARY_COLUMNS` are there only when the result has that model.
    """
    row = {
        "athlete": result["athlete"]["name"],
        "file": result["athlete"]["file"],
        "params": result["params"]["name"],
    }
    if "long" in result or "push" not in result:
        long = result["long"]
        row.update({
            "seat_shoulder_x_mm": long["seat"]["shoulder_mm"][0],
            "seat_shoulder_y_mm": long["seat"]["shoulder_mm"][1],
            "seat_v_max_m_s": long["seat"]["v_max_m_s"],
            "best_shoulder_x_mm": long["best"]["shoulder_mm"][0],
            "best_shoulder_y_mm": long["best"]["shoulder_mm"][1],
            "best_v_max_m_s": long["best"]["v_max_m_s"],
        })
        row.update(_sprint_columns(result["sprint"]))
        row.update(_seat_answer_columns("paper", result.get("seat_answer") or {}))
    if "push" in result:
        row.update(_push_columns(result["push"]))
        row.update(_seat_answer_columns("push", result["push"].get("seat_answer") or {}))
    return canonical(row)


def _seat_answer_columns(model: str, answers: dict) -> dict:
    out = {}
    for event, a in answers.items():
        key = "v_mean_m_s" if event == "long" else "t_100m_s"
        p = f"seat_{model}_{event}_"
        out.update({p + "hip_x_mm": a["seat_mm"][0], p + "hip_y_mm": a["seat_mm"][1],
                    p + "trunk_deg": a["trunk_deg"], p + "value": a[key],
                    p + "constraints": " ".join(a["active_constraints"]),
                    p + "x_1pct_lo_mm": a["within_1pct_mm"]["x"][0],
                    p + "x_1pct_hi_mm": a["within_1pct_mm"]["x"][1],
                    p + "y_1pct_lo_mm": a["within_1pct_mm"]["y"][0],
                    p + "y_1pct_hi_mm": a["within_1pct_mm"]["y"][1]})
    return out


def _push_columns(cyc: dict) -> dict:
    seat, opt = cyc["at_shoulder"], cyc["optimum"]
    best = opt.get("shoulder_mm") or [None, None]
    return {
        "push_seat_v_mean_m_s": seat.get("v_mean_m_s"),
        "push_seat_frequency_hz": seat.get("push_frequency_hz"),
        "push_best_shoulder_x_mm": best[0], "push_best_shoulder_y_mm": best[1],
        "push_best_v_mean_m_s": opt.get("v_mean_m_s"),
        "push_best_at_edge": opt.get("at_edge"),
        "push_seat_t_100m_s": (cyc.get("sprint") or {}).get("t_100m_s"),
    }


def _sprint_columns(sprint: dict) -> dict:
    seat, best = sprint.get("seat") or {}, sprint.get("best") or {}
    seat_pelvis = seat.get("pelvis_mm") or [None, None]
    pelvis = best.get("pelvis_mm") or [None, None]
    wheelie = sprint.get("wheelie") or {}
    return {
        "seat_pelvis_x_mm": seat_pelvis[0], "seat_pelvis_y_mm": seat_pelvis[1],
        "seat_t_100m_s": seat.get("t_100m_s"),
        "best_pelvis_x_mm": pelvis[0], "best_pelvis_y_mm": pelvis[1],
        "best_t_100m_s": best.get("t_100m_s"), "best_sprint_v_max_m_s": best.get("v_max_m_s"),
        "best_pelvis_at_edge": (sprint.get("optimum") or {}).get("at_edge"),
        "wheelie_margin_m_s2": wheelie.get("margin_m_s2"),
        "wheelie_lifts": wheelie.get("lifts"),
    }


def grid_row(values: dict, result: dict) -> dict:
    """One row of a grid's table: the athlete, the grid values, the summary columns."""
    row = {"athlete": result["athlete"]["name"], **values}
    row.update({k: v for k, v in summary_row(result).items() if k not in ("athlete", "file")})
    return canonical(row)


def cell(v) -> str:
    """A value as a CSV cell: empty for None, ``%g`` for floats (``repr`` below 1e-4)."""
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:g}" if abs(v) >= 1e-4 or v == 0 else repr(v)
    return str(v)


def table_csv(rows: list[dict], columns: list[str]) -> str:
    """CSV text (``\\n`` line ends) of ``rows`` in ``columns`` (missing values empty)."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n", extrasaction="ignore")
    w.writeheader()
    for r in rows:
        w.writerow({k: cell(r.get(k)) for k in columns})
    return buf.getvalue()
