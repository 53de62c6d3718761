"""The seat question (issue 13, item 8): is the push–recovery model's best shoulder inside the search box?

For each athlete file, the paper model's and the push-recovery model's best shoulder in the same
box (:data:`rcmodel.model.paper.longdist.SEARCH_BOX_MM`, never moved), whether it lies on the box's edge,
and evidence about what drives it there: the pelvis the fixed trunk implies (pelvis = shoulder -
L_torso (cos beta, sin beta)), whether the shoulder sits below the top of the wheel, and the cycle
model's contact arc and recovery time at the optimum.

The book page "Where should this athlete sit?" (``book/seat.ipynb``) is built from :func:`study`:
both searches with and without the wheel-top switch (:func:`answer`), the push–recovery model's speed on
a short line beyond the box edge (:func:`edge_scan`, a study outside the box: the box itself is
never moved), the minimum recovery time's effect (:func:`recovery_sensitivity`) against the
measured push frequencies, and the numbers the page quotes (:func:`texts`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from rcmodel import paper
from rcmodel.inputs.config import ATHLETES_DIR, load
from rcmodel.model.paper import longdist
from rcmodel.model.paper.longdist import SEARCH_BOX_MM
from rcmodel.model.push import cruise
from rcmodel.model.push import seat as push_seat
from rcmodel.studies import push_validation


def athlete_files() -> list[Path]:
    """The shipped athlete files (paper's dataset first)."""
    files = sorted(ATHLETES_DIR.glob("*.yaml"))
    return sorted(files, key=lambda p: p.stem != "paper")


def evidence(setup, shoulder_mm) -> dict:
    """Geometry at a shoulder [mm] (origin: rear-wheel centre, x forward, y up).

    ``pelvis_mm`` = shoulder - L_torso (cos beta, sin beta) (the fixed trunk of the long-distance
    model), ``above_wheel_top_mm`` = Y_shoulder - R_wheel, ``pelvis_behind_wheel_mm`` =
    -(X_pelvis + R_wheel) (> 0: the pelvis lies behind the rear edge of the wheel).
    """
    beta = np.deg2rad(setup.seat.torso_deg)
    lt = setup.athlete.torso_length_mm
    r_mm = setup.chair.wheel_diameter_mm / 2
    x, y = shoulder_mm
    px, py = float(x - lt * np.cos(beta)), float(y - lt * np.sin(beta))
    return {"pelvis_mm": [px, py], "above_wheel_top_mm": float(y - r_mm),
            "pelvis_behind_wheel_mm": float(-(px + r_mm)), "wheel_top_mm": float(r_mm)}


def beyond_edge(setup, params, shoulder_mm, step_mm=50.0, box_mm=SEARCH_BOX_MM) -> dict:
    """Push-model mean speed at the optimum and ``step_mm`` beyond each box edge it touches.

    Evidence only (the search box is never moved): a speed that keeps rising outside says that
    the box, not the model, stops the search.
    """
    x, y = shoulder_mm
    probes = {"at": (x, y)}
    if abs(x - box_mm["x"][0]) < 1e-6:
        probes["behind"] = (x - step_mm, y)
    if abs(x - box_mm["x"][1]) < 1e-6:
        probes["ahead"] = (x + step_mm, y)
    if abs(y - box_mm["y"][0]) < 1e-6:
        probes["below"] = (x, y - step_mm)
    if abs(y - box_mm["y"][1]) < 1e-6:
        probes["above"] = (x, y + step_mm)
    if "behind" in probes and "below" in probes:
        probes["behind_below"] = (x - step_mm, y - step_mm)
    pts = np.array(list(probes.values())) / 1000
    v = push_seat.cruise_positions(setup, params, pts[:, 0], pts[:, 1])["v_mean_m_s"]
    return {k: {"shoulder_mm": list(p), "v_mean_m_s": float(val)}
            for (k, p), val in zip(probes.items(), v, strict=True)}


def answer(paths=None, params=None, *, steps_mm=(20.0, 2.0), refine=True,
           seat_constraint="none") -> list[dict]:
    """One row per athlete: both models' best shoulder, edge flags and evidence (JSON-ready).

    ``seat_constraint`` is the push–recovery model's switch (:func:`rcmodel.model.push.seat.allowed`).
    """
    rows = []
    for path in paths or athlete_files():
        setup, p = load(path, params)
        paper_opt = longdist.optimise(setup, p, steps_mm=steps_mm, refine=refine).refined
        p = p.replace(seat_constraint=seat_constraint)
        cyc = push_seat.optimise(setup, p, steps_mm=steps_mm, refine=refine).to_dict()
        x, y = (v / 1000 for v in cyc["shoulder_mm"])
        at = cruise.cruise(setup, p, x, y).at()
        rows.append({
            "athlete": setup.name, "file": Path(path).name,
            "search_box_mm": {"x": list(SEARCH_BOX_MM["x"]), "y": list(SEARCH_BOX_MM["y"])},
            "paper_shoulder_mm": paper_opt["shoulder_mm"],
            "paper_v_max_m_s": paper_opt["v_max_m_s"],
            "paper_at_box_edge": push_seat.at_edge(paper_opt["shoulder_mm"]),
            "push_shoulder_mm": cyc["shoulder_mm"], "push_v_mean_m_s": cyc["v_mean_m_s"],
            "push_at_edge": cyc["at_edge"],
            "push_on_seat_constraint": "wheel_top" in cyc["active_constraints"],
            "push_contact_arc_deg": at["contact_arc_deg"],
            "push_frequency_hz": at["push_frequency_hz"],
            "push_recovery_time_s": at["recovery_time_s"],
            "seat_constraint": seat_constraint,
            **evidence(setup, cyc["shoulder_mm"]),
            "beyond_edge": (beyond_edge(setup, p.replace(seat_constraint="none"),
                                        cyc["shoulder_mm"]) if cyc["at_edge"] else {}),
        })
    return rows


def outward_mm(point_mm, box_mm=SEARCH_BOX_MM, tol_mm=1e-6):
    """Outward direction (per-axis -1, 0 or +1) of the box edges a point lies on; (0, 0) inside."""
    out = []
    for v, (lo, hi) in zip(point_mm, (box_mm["x"], box_mm["y"]), strict=True):
        out.append(-1.0 if abs(v - lo) <= tol_mm else 1.0 if abs(v - hi) <= tol_mm else 0.0)
    return tuple(out)


def edge_scan(setup, params, shoulder_mm, *, offsets_mm=(0.0, 25.0, 50.0, 75.0, 100.0),
              box_mm=SEARCH_BOX_MM) -> pd.DataFrame:
    """The push–recovery model's mean speed on a line from a box-edge optimum outwards.

    Each point moves ``offset_mm`` beyond every edge the optimum touches (a corner: diagonally,
    both coordinates by ``offset_mm``). Evidence only, with the seat constraint off: the search
    box is never moved. Columns: ``offset_mm, x_mm, y_mm, v_mean_m_s, push_frequency_hz,
    above_wheel_top_mm, pelvis_behind_wheel_mm``; empty when the point is inside the box.
    """
    d = np.array(outward_mm(shoulder_mm, box_mm))
    if not d.any():
        return pd.DataFrame(columns=["offset_mm", "x_mm", "y_mm", "v_mean_m_s",
                                     "push_frequency_hz", "above_wheel_top_mm",
                                     "pelvis_behind_wheel_mm"])
    off = np.asarray(offsets_mm, float)
    pts = np.asarray(shoulder_mm, float)[None, :] + off[:, None] * d[None, :]
    r = push_seat.cruise_positions(setup, params.replace(seat_constraint="none"),
                                  pts[:, 0] / 1000, pts[:, 1] / 1000)
    ev = [evidence(setup, p) for p in pts]
    return pd.DataFrame({"offset_mm": off, "x_mm": pts[:, 0], "y_mm": pts[:, 1],
                         "v_mean_m_s": r["v_mean_m_s"], "push_frequency_hz": r["push_frequency_hz"],
                         "above_wheel_top_mm": [e["above_wheel_top_mm"] for e in ev],
                         "pelvis_behind_wheel_mm": [e["pelvis_behind_wheel_mm"] for e in ev]})


def measured_band_hz(df: pd.DataFrame | None = None) -> tuple[float, float]:
    """Lowest and highest measured mean push frequency [Hz] (``data/reference/propulsion_cycle.csv``)."""
    v = push_validation.measured("push_frequency_hz", df)["value"]
    return float(v.min()), float(v.max())


def recovery_values_s(params, df: pd.DataFrame | None = None) -> tuple[float, ...]:
    """Minimum recovery times to try [s]: 0.10, 0.20, 0.30, the parameter set's value and the
    measured mean recovery time (CN in ``data/reference/propulsion_cycle.csv``)."""
    rec = float(push_validation.measured("recovery_time_s", df)["value"].iloc[0])
    return tuple(sorted({0.10, 0.20, 0.30, float(params.recovery_min_s), rec}))


def recovery_sensitivity(setup, params, shoulder_mm=paper.LONG_FINE_SHOULDER_MM, values_s=None,
                         *, optimum_steps_mm=(50.0, 10.0), df=None) -> pd.DataFrame:
    """The cruising cycle at ``shoulder_mm`` for several minimum recovery times (``recovery_min_s``).

    Columns: ``recovery_min_s, push_frequency_hz, relative_push_time, contact_arc_deg,
    v_mean_m_s, recovery_time_s`` at the shoulder, and ``best_shoulder_mm`` / ``best_at_edge``
    (the push–recovery model's best shoulder on a coarse ``optimum_steps_mm`` search without refinement,
    seat constraint off). ``values_s`` default: :func:`recovery_values_s`.
    """
    values_s = recovery_values_s(params, df) if values_s is None else values_s
    x, y = (v / 1000 for v in shoulder_mm)
    rows = []
    for t_min in values_s:
        p = params.replace(recovery_min_s=float(t_min), seat_constraint="none")
        c = cruise.cruise(setup, p, x, y).at()
        best = push_seat.optimise(setup, p, steps_mm=optimum_steps_mm, refine=False).to_dict()
        rows.append({"recovery_min_s": float(t_min),
                     **{k: c[k] for k in ("push_frequency_hz", "relative_push_time",
                                          "contact_arc_deg", "v_mean_m_s", "recovery_time_s")},
                     "best_shoulder_mm": best["shoulder_mm"],
                     "best_at_edge": best["at_edge"]})
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class SeatStudy:
    """Everything the seat page shows (see :func:`study`)."""

    free: list            # answer(), seat_constraint none
    wheel_top: list       # answer(), seat_constraint wheel_top (ASSUMPTION)
    scans: pd.DataFrame   # edge_scan per athlete, column "athlete"
    recovery: pd.DataFrame
    band_hz: tuple
    default_recovery_s: float
    measured_recovery_s: float


def study(paths=None, params=None, *, steps_mm=(20.0, 2.0), refine=False) -> SeatStudy:
    """The seat page's results: both answers, the beyond-edge scans and the recovery sensitivity
    (at the paper's dataset, :data:`rcmodel.paper.LONG_FINE_SHOULDER_MM`)."""
    paths = list(paths or athlete_files())
    free = answer(paths, params, steps_mm=steps_mm, refine=refine)
    wt = answer(paths, params, steps_mm=steps_mm, refine=refine, seat_constraint="wheel_top")
    scans = []
    for path, row in zip(paths, free, strict=True):
        setup, p = load(path, params)
        scan = edge_scan(setup, p, row["push_shoulder_mm"])
        scans.append(scan.assign(athlete=row["athlete"]))
    setup, p = load(paths[0], params)
    df = push_validation.propulsion_cycle()
    rec = float(push_validation.measured("recovery_time_s", df)["value"].iloc[0])
    return SeatStudy(free=free, wheel_top=wt, scans=pd.concat(scans, ignore_index=True),
                     recovery=recovery_sensitivity(setup, p, df=df),
                     band_hz=measured_band_hz(df), default_recovery_s=float(p.recovery_min_s),
                     measured_recovery_s=rec)


def _mm(p):
    return f"({p[0]:.0f}, {p[1]:.0f})"


def table(s: SeatStudy) -> pd.DataFrame:
    """Per athlete: both models' best shoulder [mm], speed [m/s] and at-edge flag, and the
    push–recovery model's with the wheel-top constraint (display strings)."""
    rows = []
    for f, w in zip(s.free, s.wheel_top, strict=True):
        rows.append({
            "athlete": f["athlete"],
            "paper model: shoulder [mm]": _mm(f["paper_shoulder_mm"]),
            "v_max [m/s]": f"{f['paper_v_max_m_s']:.2f}",
            "on box edge": "yes" if f["paper_at_box_edge"] else "no",
            "push–recovery model: shoulder [mm]": _mm(f["push_shoulder_mm"]),
            "v_mean [m/s]": f"{f['push_v_mean_m_s']:.2f}",
            "on box edge ": "yes" if f["push_at_edge"] else "no",
            "push-recovery + wheel_top: shoulder [mm]": _mm(w["push_shoulder_mm"]),
            "v_mean [m/s] ": f"{w['push_v_mean_m_s']:.2f}",
            "on box edge  ": "yes" if w["push_at_edge"] else "no",
            "on wheel-top line": "yes" if w["push_on_seat_constraint"] else "no"})
    return pd.DataFrame(rows).set_index("athlete")


def evidence_table(s: SeatStudy) -> pd.DataFrame:
    """Per athlete at the push–recovery model's free optimum: heights and pelvis against the wheel [mm],
    speed at the edge and 50 mm beyond it [m/s] (display strings)."""
    rows = []
    for f in s.free:
        sc = s.scans[s.scans["athlete"] == f["athlete"]].set_index("offset_mm")
        rows.append({
            "athlete": f["athlete"], "push-recovery optimum [mm]": _mm(f["push_shoulder_mm"]),
            "shoulder above wheel top [mm]": f"{f['above_wheel_top_mm']:.0f}",
            "implied pelvis [mm]": _mm(f["pelvis_mm"]),
            "pelvis behind the wheel's rear edge [mm]": f"{f['pelvis_behind_wheel_mm']:.0f}",
            "v_mean at the edge [m/s]": f"{sc['v_mean_m_s'].get(0.0, np.nan):.2f}",
            "50 mm beyond [m/s]": f"{sc['v_mean_m_s'].get(50.0, np.nan):.2f}"})
    return pd.DataFrame(rows).set_index("athlete")


def recovery_table(s: SeatStudy) -> pd.DataFrame:
    """The recovery sensitivity as display strings."""
    r = s.recovery
    note = {s.default_recovery_s: "default, ASSUMPTION", s.measured_recovery_s: "measured mean"}
    return pd.DataFrame({
        "recovery_min_s [s]": [f"{v:g}" + (f" ({note[v]})" if v in note else "")
                               for v in r["recovery_min_s"]],
        "push frequency [Hz]": r["push_frequency_hz"].map("{:.2f}".format),
        "relative push time": r["relative_push_time"].map("{:.2f}".format),
        "contact arc [deg]": r["contact_arc_deg"].map("{:.0f}".format),
        "v_mean [m/s]": r["v_mean_m_s"].map("{:.2f}".format),
        "best shoulder [mm] (coarse)": [_mm(p) for p in r["best_shoulder_mm"]]}).set_index(
            "recovery_min_s [s]")


def where(point_mm, box_mm=SEARCH_BOX_MM) -> str:
    """Where a point lies on the box, in words (x: rear/front, y: lower/upper)."""
    dx, dy = outward_mm(point_mm, box_mm)
    side = [{-1.0: "rear", 1.0: "front"}.get(dx), {-1.0: "lower", 1.0: "upper"}.get(dy)]
    side = [w for w in side if w]
    if not side:
        return "inside the box"
    return f"on the {'-'.join(side)} {'corner' if len(side) == 2 else 'edge'} of the box"


def _rises(scan, upto_mm):
    v = scan.set_index("offset_mm")["v_mean_m_s"]
    v = v[v.index <= upto_mm].to_numpy()
    return len(v) > 1 and bool(np.all(np.diff(v) > 0))


def texts(s: SeatStudy) -> dict:
    """The glue strings of the seat page."""
    f0, w0 = s.free[0], s.wheel_top[0]
    groups = [g for _, g in s.scans.groupby("athlete", sort=False)]
    wt_x = [w["push_shoulder_mm"][0] for w in s.wheel_top]
    sc = s.scans[s.scans["athlete"] == f0["athlete"]]
    r = s.recovery.set_index("recovery_min_s")
    lo, hi = s.band_hz
    inside = r[(r["push_frequency_hz"] >= lo) & (r["push_frequency_hz"] <= hi)].index
    n = len(s.free)
    return {
        "n_athletes": str(n),
        "n_cycle_edge": str(sum(f["push_at_edge"] for f in s.free)),
        "n_paper_edge": str(sum(f["paper_at_box_edge"] for f in s.free)),
        "n_wt_inside": str(sum(not w["push_at_edge"] for w in s.wheel_top)),
        "n_wt_on_line": str(sum(w["push_on_seat_constraint"] for w in s.wheel_top)),
        "cyc_best": _mm(f0["push_shoulder_mm"]) + " mm",
        "cyc_where": where(f0["push_shoulder_mm"]),
        "n_scan_rise50": str(sum(_rises(g, 50.0) for g in groups)),
        "n_scan_rise_all": str(sum(_rises(g, np.inf) for g in groups)),
        "wt_x_range": f"{min(wt_x):.0f} to {max(wt_x):.0f}",
        "cyc_v": f"{f0['push_v_mean_m_s']:.2f}",
        "cyc_above_top": f"{-f0['above_wheel_top_mm']:.0f}",
        "cyc_pelvis": _mm(f0["pelvis_mm"]) + " mm",
        "cyc_pelvis_behind": f"{f0['pelvis_behind_wheel_mm']:.0f}",
        "scan_far": _mm(sc[["x_mm", "y_mm"]].iloc[-1].to_numpy()) + " mm" if len(sc) else "—",
        "scan_v_far": f"{sc['v_mean_m_s'].iloc[-1]:.2f}" if len(sc) else "—",
        "wt_best": _mm(w0["push_shoulder_mm"]) + " mm", "wt_v": f"{w0['push_v_mean_m_s']:.2f}",
        "wt_top": f"{w0['wheel_top_mm']:.0f}",
        "paper_below_top": f"{w0['wheel_top_mm'] - paper.LONG_FINE_SHOULDER_MM[1]:.0f}",
        "wt_loss": f"{f0['push_v_mean_m_s'] - w0['push_v_mean_m_s']:.2f}",
        "rec_default": f"{s.default_recovery_s:g}", "rec_measured": f"{s.measured_recovery_s:g}",
        "rec_f_default": f"{r.loc[s.default_recovery_s, 'push_frequency_hz']:.2f}",
        "rec_f_measured": f"{r.loc[s.measured_recovery_s, 'push_frequency_hz']:.2f}",
        "rec_v_default": f"{r.loc[s.default_recovery_s, 'v_mean_m_s']:.2f}",
        "rec_v_measured": f"{r.loc[s.measured_recovery_s, 'v_mean_m_s']:.2f}",
        "rec_inside": ", ".join(f"{v:g}" for v in inside) + " s" if len(inside) else "none",
        "band": f"{lo:.1f}–{hi:.1f}",
        "rec_n_edge": str(int(s.recovery["best_at_edge"].sum())),
        "rec_n": str(len(s.recovery)),
    }
