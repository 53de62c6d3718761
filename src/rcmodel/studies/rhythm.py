"""The push model's rhythm against measurement, and the recovery approximation's measured error.

:func:`rhythm_table` sets the push-recovery model's rhythm (push frequency, push and recovery
times, relative push time, arc, catch and release, the hand's speed at the catch, joint speeds)
at cruising (the seat's shoulder) and through the 100 m (the seat's pelvis, the last complete
push) beside the measured values of ``data/reference/propulsion_cycle.csv``
(as :mod:`rcmodel.studies.push_validation` does). The recovery comes from the arm's dynamics
(:mod:`rcmodel.model.push.recovery`); whatever it gives is shown, in or out of the measured band.

:func:`approximation_error` solves the minimum-time recovery in full (collocation) and by the closed
form on a set of cases (catch and release across the reach window, two chair speeds, three
shoulders) and returns both with their ratio.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from rcmodel import paper
from rcmodel.inputs.reference import REFERENCE_DIR
from rcmodel.model.body.kinematics import travel_angle_deg

#: (label, model key, measured quantity in propulsion_cycle.csv or None, unit)
ROWS = (
    ("push frequency", "push_frequency_hz", "push_frequency_hz", "Hz"),
    ("push time", "push_time_s", "push_time_s", "s"),
    ("recovery time", "recovery_time_s", "recovery_time_s", "s"),
    ("relative push time", "relative_push_time", "relative_push_time", "-"),
    ("contact arc", "contact_arc_deg", "contact_arc_deg", "deg"),
    ("catch, from the top along the hand's travel", "catch_travel_deg", "catch_deg", "deg"),
    ("release, from the top along the hand's travel", "release_travel_deg", "release_deg", "deg"),
    ("hand speed at the catch, chair frame", "hand_speed_catch_m_s", None, "m/s"),
    ("peak shoulder speed, push", "peak_shoulder_speed_push_deg_s",
     "peak_shoulder_speed_push_deg_s", "deg/s"),
    ("peak elbow speed, push", "peak_elbow_speed_push_deg_s", "peak_elbow_speed_push_deg_s",
     "deg/s"),
    ("peak shoulder speed, recovery", "recovery_shoulder_speed_deg_s",
     "peak_shoulder_speed_recovery_deg_s", "deg/s"),
    ("peak elbow speed, recovery", "recovery_elbow_speed_deg_s",
     "peak_elbow_speed_recovery_deg_s", "deg/s"),
)
#: Appended to the recovery speeds' labels under the ``joints`` and ``revolution`` recovery rules,
#: whose recovery speeds are the minimum-jerk estimate (``dynamics``: the approximation's own
#: per-joint profiles, :mod:`rcmodel.model.push.recovery_speeds`).
ESTIMATE_LABEL = " (15/8 x mean)"
#: The joints of the recovery's peak speeds (the push model's order).
JOINTS = ("shoulder", "elbow")
#: Hand speed at contact measured by Lewis et al. 2018 (posture-recovery.md sec. 3; frame and
#: chair speed not stated): 7.2-9.3 m/s.
HAND_SPEED_CONTACT_M_S = (7.2, 9.3)


#: The rhythm keys a cruising stroke and a sprint push both give (the same names).
STROKE_KEYS = ("push_frequency_hz", "push_time_s", "recovery_time_s", "relative_push_time",
               "contact_arc_deg", "hand_speed_catch_m_s")


def _stroke_row(r) -> dict:
    """The rhythm keys of one stroke (a cruise's ``at()`` or a sprint push), catch and release
    along the hand's travel as measured (``*_travel_deg``, the one converter), and its peak joint
    speeds in the push and the recovery (a cruise's per-joint maps or a push row's columns)."""
    speeds = {}
    for joint in JOINTS:
        push = (r["peak_joint_speed_deg_s"][joint] if "peak_joint_speed_deg_s" in r
                else r[f"peak_{joint}_speed_deg_s"])
        rec = (r["recovery_joint_speed_deg_s"][joint] if "recovery_joint_speed_deg_s" in r
               else r[f"recovery_{joint}_speed_deg_s"])
        speeds.update({f"peak_{joint}_speed_push_deg_s": float(push),
                       f"recovery_{joint}_speed_deg_s": float(rec)})
    return {**{k: r[k] for k in STROKE_KEYS}, **speeds,
            "catch_travel_deg": float(travel_angle_deg(r["catch_deg"])),
            "release_travel_deg": float(travel_angle_deg(r["release_deg"]))}


def _cruising(setup, params):
    from rcmodel.model.push import cruise

    x, y = setup.seat.shoulder_mm
    r = cruise.cruise(setup, params, x / 1000, y / 1000).at()
    return {**_stroke_row(r), "v_mean_m_s": r["v_mean_m_s"]}


def _sprint(setup, params):
    from rcmodel.model.push import sprint as push_sprint

    x, y = setup.seat.pelvis_mm
    res = push_sprint.simulate(setup, params, x / 1000, y / 1000)
    if not res.ok:
        return {}
    p = res.pushes.iloc[-2] if len(res.pushes) > 1 else res.pushes.iloc[-1]
    return {**_stroke_row(p), "t_100m_s": res.summary["t_100m_s"],
            "v_max_m_s": res.summary["v_max_m_s"]}


def display(df: pd.DataFrame | None = None) -> pd.DataFrame:
    """:func:`rhythm_table` as the book shows it (model values to 3 significant digits)."""
    df = rhythm_table() if df is None else df

    def fmt(v):
        return "—" if not np.isfinite(v) else (f"{v:.3g}" if abs(v) < 100 else f"{v:.0f}")

    out = df.copy()
    for col in ("model, cruising", "model, 100 m (last push)"):
        out[col] = out[col].map(fmt)
    return out


def _measured_text(r) -> str:
    """value ± SD, value (low–high) or the single value of one measured row."""
    if np.isfinite(r["sd"]):
        return f"{r['value']:g} ± {r['sd']:g}"
    if np.isfinite(r["low"]):
        return f"{r['value']:g} ({r['low']:.3g}–{r['high']:.3g})"
    return f"{r['value']:g}"


def rhythm_table(setup=None, params=None) -> pd.DataFrame:
    """One row per quantity: the model at cruising and in the 100 m, and the measured value(s)."""
    from rcmodel.inputs.config import load

    if setup is None or params is None:
        setup, params = load()
    cr, sp = _cruising(setup, params), _sprint(setup, params)
    df = pd.read_csv(PROPULSION_CYCLE)
    rows = []
    for label, key, meas, unit in ROWS:
        if meas is None:
            lo, hi = HAND_SPEED_CONTACT_M_S
            text, src = f"{lo:g}–{hi:g} (frame not stated)", "Lewis et al. 2018 (A)"
        else:
            m = df[df["quantity"] == meas]
            text = "; ".join(_measured_text(r) for _, r in m.iterrows()) or "not found"
            src = ", ".join(sorted(set(m["source_key"] + " (" + m["certainty"] + ")")))
        if key.startswith("recovery_") and params.recovery_rule != "dynamics":
            label += ESTIMATE_LABEL
        rows.append({"quantity": label, "unit": unit, "model, cruising": cr.get(key, np.nan),
                     "model, 100 m (last push)": sp.get(key, np.nan), "measured": text,
                     "source": src})
    return pd.DataFrame(rows)


def approximation_error(setup=None, params=None, *, shoulders_mm=None,
                        speeds_m_s=(4.0, 7.0), fractions=((0.2, 0.5), (0.3, 0.7), (0.4, 0.6),
                                                          (0.5, 0.9))) -> pd.DataFrame:
    """Full (collocation) and approximate recovery times on a set of cases: catch and release at
    fractions of each shoulder's reach window, at each chair speed, matched catch, and the peak
    joint speeds [deg/s] of both (full: max |w| over the collocation's nodes; approximate:
    :func:`rcmodel.model.push.recovery_speeds.peak_joint_speeds`) with their ratios. Cases the
    approximation finds infeasible (a catch speed no joint can reach) are kept with NaN."""
    from rcmodel.inputs.config import load
    from rcmodel.model.push import recovery, recovery_speeds, stroke

    if setup is None or params is None:
        setup, params = load()
    if shoulders_mm is None:      # the paper's optimum and two shoulders around it
        shoulders_mm = (tuple(paper.LONG_FINE_SHOULDER_MM), (0.0, 360.0), (120.0, 300.0))
    beta = np.deg2rad(setup.seat.torso_deg)
    rows = []
    for x, y in shoulders_mm:
        t = stroke.terms(setup, params, x / 1000, y / 1000)
        arm = recovery.arm_for(setup, params, t.model)
        n = int(t.n_nodes[0])
        for v in speeds_m_s:
            u = float(recovery.hand_speed_m_s(t.c, v))
            for fc, fr in fractions:
                ci, ri = int(fc * (n - 1)), int(fr * (n - 1))
                q0, q1 = t.q[0, 2 * ri], t.q[0, 2 * ci]
                w0, w1 = t.a[0, 2 * ri] * u, t.a[0, 2 * ci] * u
                ta = float(recovery.approx_time(arm, beta, q0, w0, q1, w1))
                pa = np.rad2deg(recovery_speeds.peak_joint_speeds(
                    arm, recovery.prepare(arm, beta, q0, q1, w0, w1), 1.0, 1.0))
                tf, ok, pf = np.nan, False, np.full(2, np.nan)
                if np.isfinite(ta):
                    sol = recovery.solve(arm, beta, q0, w0, q1, w1, check=False)
                    tf, ok = sol.time_s, sol.success
                    pf = np.rad2deg(np.abs(sol.w_rad_s).max(0))
                row = {"shoulder_mm": (x, y), "speed_m_s": v, "catch_node": ci,
                       "release_node": ri, "approx_s": ta, "full_s": tf, "converged": ok,
                       "ratio": ta / tf if ok else np.nan}
                for j, joint in enumerate(JOINTS):
                    row[f"approx_peak_{joint}_deg_s"] = pa[j]
                    row[f"full_peak_{joint}_deg_s"] = pf[j]
                    row[f"peak_ratio_{joint}"] = pa[j] / pf[j] if ok else np.nan
                rows.append(row)
    return pd.DataFrame(rows)


#: The measured error of the approximation (written by ``python -m rcmodel.studies.rhythm --write``).
ERROR_TABLE = REFERENCE_DIR / "recovery_approximation.csv"
#: The measured push-cycle numbers (:mod:`rcmodel.studies.push_validation` reads the same file).
PROPULSION_CYCLE = REFERENCE_DIR / "propulsion_cycle.csv"


def error_summary(df: pd.DataFrame | None = None) -> dict:
    """Cases, solved cases and the approximation's ratio to the full solution (min, median, max)
    and its largest and RMS relative error, the ratio of its peak joint speeds to the full
    solution's (``peak_<joint>_ratio_*``), from :func:`approximation_error`'s table (default: the
    written file)."""
    df = pd.read_csv(ERROR_TABLE) if df is None else df
    r = df["ratio"].dropna().to_numpy()
    out = {"cases": int(len(df)), "solved": int(r.size), "ratio_min": float(r.min()),
           "ratio_median": float(np.median(r)), "ratio_max": float(r.max()),
           "max_error": float(np.abs(r - 1).max()),
           "rms_error": float(np.sqrt(np.mean((r - 1) ** 2)))}
    for joint in JOINTS:          # the peak joint speeds, approximate / full
        k = df[f"peak_ratio_{joint}"].dropna().to_numpy()
        out.update({f"peak_{joint}_ratio_min": float(k.min()),
                    f"peak_{joint}_ratio_median": float(np.median(k)),
                    f"peak_{joint}_ratio_max": float(k.max())})
    return out


def texts() -> dict:
    """The approximation's measured error as text for the book (``rec_*`` keys)."""
    e = error_summary()
    return {f"rec_{k}": (f"{v:.2f}" if isinstance(v, float) else str(v)) for k, v in e.items()}


def _write(path=ERROR_TABLE) -> None:
    from rcmodel import io

    df = approximation_error()
    df["shoulder_mm"] = df["shoulder_mm"].map(lambda p: f"{p[0]:g} {p[1]:g}")
    io.write_atomic(path, df.round(6).to_csv(index=False))
    print(f"wrote {path}: {error_summary(df)}")


if __name__ == "__main__":
    import sys

    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: python -m rcmodel.studies.rhythm --write")
    _write()
