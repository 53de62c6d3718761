"""The cruising cycle of the push-recovery model: periodic, with the highest mean speed.

The catch and release come from :func:`rcmodel.model.push.stroke.choose_contact` (the constant-speed
energy balance); the periodic cycle (speed at the end of the recovery = speed at the catch) is then
solved with the push dynamics (:func:`rcmodel.model.push.stroke.push`) and the closed-form coasting
recovery (:func:`rcmodel.model.push.stroke.coast`), by secant on the catch speed. See
:mod:`rcmodel.model.push.stroke` for the equations, the sources and the flagged assumptions.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from rcmodel.errors import InputError
from rcmodel.model.push import recovery_speeds
from rcmodel.model.push.recovery import CATCH_RULES, hand_speed_m_s, state_recovery
from rcmodel.model.push.stroke import (
    H_RAD,
    PushTerms,
    choose_contact,
    coast,
    coast_time,
    force,
    push,
    segment,
    simpson,
    terms,
)


def _recover(t: PushTerms, pos, c_i, r_i, v_release, theta_rad, v_catch=None):
    """Recovery duration, end speed and distance of each row (closed form; ``v_catch``: the chair's
    speed at the next catch, which the ``dynamics`` recovery matches the hand to; default the
    release speed)."""
    c = t.c
    kw = dict(mass_kg=c.mass_kg, f0_N=c.f0_N, f2_N_s2_m2=c.f2_N_s2_m2)
    if c.recovery_rule == "revolution":
        dist = (2 * np.pi - theta_rad) * c.wheel_radius_m
        dur = coast_time(v_release, dist, **kw)
    else:
        dur = state_recovery(t, pos, c_i, r_i, v_release, v_catch)
    v_end, dist = coast(v_release, np.where(np.isfinite(dur), dur, 0.0), **kw)
    return dur, v_end, dist


def periodic(t: PushTerms, pos, c_i, r_i, v_start_m_s, *, tol_m_s=1e-10, max_iter=40):
    """The periodic cycle (catch speed = end-of-recovery speed) of each row, by secant on the
    catch speed; returns ``(push_trace, recovery_time_s, recovery_distance_m, iterations)``."""
    m = t.c.mass_kg
    n = np.asarray(r_i) - np.asarray(c_i)

    def gap(vc, guess):
        tr = push(t, pos, c_i, n, vc, v_guess=guess)
        dur, v_end, dist = _recover(t, pos, c_i, r_i, tr.release_speed_m_s, n * H_RAD, vc)
        return 0.5 * m * (v_end ** 2 - vc ** 2), tr, dur, dist

    x0 = np.asarray(v_start_m_s, float)
    g0, tr, dur, dist = gap(x0, None)
    x1 = x0 * (1 + 1e-3) + 1e-6
    for it in range(1, max_iter + 1):  # noqa: B007 (returned)
        g1, tr, dur, dist = gap(x1, tr.speed_m_s + (x1 - x0)[:, None])
        dx, dg = x1 - x0, g1 - g0
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where((dx != 0) & (dg != 0), g1 * dx / dg, 0.0)
        x2 = x1 - step
        x2 = np.where(np.isfinite(x2) & (x2 > 0), x2, 0.5 * x1)
        conv = np.abs(x2 - x1) <= tol_m_s * np.maximum(1.0, x1)
        if conv.all():
            break
        x2 = np.where(conv, x1, x2)
        x0, g0, x1 = x1, g1, x2
    return tr, dur, dist, it


@dataclass(frozen=True)
class Cruise:
    """The cruising cycle at each position (arrays of the positions' shape; module docstring).

    Speeds [m/s], times [s], angles [deg] (catch and release as alpha of the hand, the model's
    convention: 0 = top, 90 = rear, 180 = bottom, 270 = front; the push runs to decreasing
    alpha), joint speeds [deg/s] (``peak_*``: the largest in the push, |dq/ds| times the hand's
    speed over the push's fine points; ``recovery_*``: the recovery's peak joint speeds, under
    ``recovery_rule: dynamics`` those of the closed-form approximation's per-joint profiles
    (:func:`rcmodel.model.push.recovery_speeds.recovery_peak_speeds`, an estimate of the full
    solution's peaks, its measured error in ``data/reference/recovery_approximation.csv``); under
    ``joints`` and ``revolution`` an ESTIMATE, ``recovery_profile_factor`` (15/8, the minimum-jerk
    profile, Flash & Hogan 1985) times the mean speed |q_catch - q_release| /
    ``recovery_time_s``), work and energy [J] (all arms). ``reason``: '' | no_reach |
    too_weak.
    """

    v_mean_m_s: np.ndarray
    speed_min_m_s: np.ndarray
    speed_max_m_s: np.ndarray
    speed_catch_m_s: np.ndarray
    push_frequency_hz: np.ndarray
    relative_push_time: np.ndarray
    push_time_s: np.ndarray
    recovery_time_s: np.ndarray
    catch_deg: np.ndarray
    release_deg: np.ndarray
    contact_arc_deg: np.ndarray
    peak_shoulder_speed_deg_s: np.ndarray
    peak_elbow_speed_deg_s: np.ndarray
    recovery_shoulder_speed_deg_s: np.ndarray
    recovery_elbow_speed_deg_s: np.ndarray
    force_effectiveness: np.ndarray
    work_per_push_J: np.ndarray
    resistive_energy_J: np.ndarray
    steady_speed_m_s: np.ndarray
    hand_speed_catch_m_s: np.ndarray
    reason: np.ndarray
    trace: object = None

    def at(self, index=()) -> dict:
        """One position's result as the CLI's JSON object (contract of issue 13)."""
        g = {f.name: getattr(self, f.name)[index] for f in dataclasses.fields(self)
             if f.name != "trace"}
        return {
            "v_mean_m_s": float(g["v_mean_m_s"]),
            "push_frequency_hz": float(g["push_frequency_hz"]),
            "relative_push_time": float(g["relative_push_time"]),
            "catch_deg": float(g["catch_deg"]), "release_deg": float(g["release_deg"]),
            "contact_arc_deg": float(g["contact_arc_deg"]),
            "speed_min_m_s": float(g["speed_min_m_s"]), "speed_max_m_s": float(g["speed_max_m_s"]),
            "peak_joint_speed_deg_s": {"shoulder": float(g["peak_shoulder_speed_deg_s"]),
                                       "elbow": float(g["peak_elbow_speed_deg_s"])},
            "recovery_joint_speed_deg_s": {"shoulder": float(g["recovery_shoulder_speed_deg_s"]),
                                           "elbow": float(g["recovery_elbow_speed_deg_s"])},
            "force_effectiveness": float(g["force_effectiveness"]),
            "work_per_push_J": float(g["work_per_push_J"]),
            "resistive_energy_J": float(g["resistive_energy_J"]),
            "push_time_s": float(g["push_time_s"]), "recovery_time_s": float(g["recovery_time_s"]),
            "speed_catch_m_s": float(g["speed_catch_m_s"]),
            "hand_speed_catch_m_s": float(g["hand_speed_catch_m_s"]),
            "catch_rule": CATCH_RULES[0],
            "reason": str(g["reason"]),
        }


def solve_terms(t: PushTerms, *, catch_i=None, release_i=None, hold_speed=False,
                quadrature="simpson", trace=False, samples=40) -> Cruise:
    """The cruising cycle at every position of ``t`` (see :func:`cruise`)."""
    p = int(np.prod(t.shape, dtype=int))
    c = t.c
    v_s, c_i, r_i, strong = choose_contact(t, catch_i=catch_i, release_i=release_i,
                                           quadrature=quadrature)
    reason = np.full(p, "", dtype="<U8")
    reason[~strong] = "too_weak"
    reason[t.n_nodes < 2] = "no_reach"
    ok = np.flatnonzero(reason == "")
    out = {f.name: np.zeros(p) for f in dataclasses.fields(Cruise)
           if f.name not in ("reason", "trace")}
    out["steady_speed_m_s"] = v_s
    rows = np.arange(p)
    out["catch_deg"] = np.where(reason == "", np.round(t.alpha_deg[rows, 2 * c_i], 9), np.nan)
    out["release_deg"] = np.where(reason == "", np.round(t.alpha_deg[rows, 2 * r_i], 9), np.nan)
    out["contact_arc_deg"] = np.where(reason == "", (r_i - c_i) * 1.0, 0.0)
    tr_out = None
    if ok.size:
        ci, ri, n = c_i[ok], r_i[ok], (r_i - c_i)[ok]
        theta = n * H_RAD
        if hold_speed:
            vs = v_s[ok]
            sub = segment(t, ok, ci, n)
            hand = force(sub, vs[:, None])
            v_tr = np.repeat(vs[:, None], sub.a.shape[1], 1)
            t_push = c.wheel_radius_m * theta / vs
            dur, _, _ = _recover(t, ok, ci, ri, vs, theta)
            if c.recovery_rule == "revolution":
                dur = (2 * np.pi - theta) * c.wheel_radius_m / vs
            dist = vs * dur
        else:
            tr, dur, dist, _ = periodic(t, ok, ci, ri, v_s[ok])
            sub, hand, v_tr, t_push = tr.sub, tr.hand, tr.speed_m_s, tr.push_time_s
        inside = np.arange(v_tr.shape[1])[None, :] <= 2 * n[:, None]
        cycle_t = t_push + dur
        out["v_mean_m_s"][ok] = (c.wheel_radius_m * theta + dist) / cycle_t
        out["speed_catch_m_s"][ok] = v_tr[:, 0]
        out["hand_speed_catch_m_s"][ok] = hand_speed_m_s(c, v_tr[:, 0])   # matched catch
        out["speed_min_m_s"][ok] = np.where(inside, v_tr, np.inf).min(1)
        out["speed_max_m_s"][ok] = np.where(inside, v_tr, -np.inf).max(1)
        out["push_time_s"][ok], out["recovery_time_s"][ok] = t_push, dur
        out["push_frequency_hz"][ok] = 1.0 / cycle_t
        out["relative_push_time"][ok] = t_push / cycle_t
        hand_speed = v_tr * (c.rim_radius_m / c.wheel_radius_m)
        qdot = np.abs(sub.a) * hand_speed[..., None]
        peak = np.rad2deg(np.where(inside[..., None], qdot, 0.0).max(1))
        out["peak_shoulder_speed_deg_s"][ok], out["peak_elbow_speed_deg_s"][ok] = peak.T
        rec = recovery_speeds.recovery_joint_speeds(t, ok, ci, ri, v_tr[np.arange(len(ok)), 2 * n],
                                                    v_tr[:, 0], dur)
        out["recovery_shoulder_speed_deg_s"][ok], out["recovery_elbow_speed_deg_s"][ok] = \
            np.rad2deg(rec).T
        inv_v = 1.0 / v_tr
        f_abs = hand.f_abs_N
        with np.errstate(divide="ignore", invalid="ignore"):
            fe = simpson(hand.f_t_N * inv_v, n) / simpson(f_abs * inv_v, n)
        out["force_effectiveness"][ok] = np.nan_to_num(fe)
        out["work_per_push_J"][ok] = c.arms * c.rim_radius_m * simpson(hand.f_t_N, n)
        f_res = c.f0_N + c.f2_N_s2_m2 * v_tr ** 2
        v_rel = v_tr[np.arange(len(ok)), 2 * n]
        v_end = coast(v_rel, dur, mass_kg=c.mass_kg, f0_N=c.f0_N, f2_N_s2_m2=c.f2_N_s2_m2)[0]
        out["resistive_energy_J"][ok] = (c.wheel_radius_m * simpson(f_res, n)
                                         + (0.5 * c.mass_kg * (v_rel ** 2 - v_end ** 2)
                                            if not hold_speed else f_res[:, 0] * dist))
        if trace:
            tr_out = _trace(c, sub, v_tr, t_push, dur, n, hold_speed, samples)
    shaped = {k: v.reshape(t.shape) for k, v in out.items()}
    return Cruise(**shaped, reason=reason.reshape(t.shape), trace=tr_out)


def _trace(c, sub, v_tr, t_push, dur, n, hold_speed, samples):
    """Time, distance, speed and phase over one cycle of the first row (a DataFrame)."""
    import pandas as pd

    j = 2 * int(n[0]) + 1
    v = v_tr[0, :j]
    theta = H_RAD / 2 * np.arange(j)
    if hold_speed:
        time = c.wheel_radius_m * theta / v[0]
    else:
        inv = c.wheel_radius_m / v
        time = np.concatenate([[0.0], np.cumsum(H_RAD / 4 * (inv[:-1] + inv[1:]))])
        time *= t_push[0] / time[-1]      # trapezoid shape, Simpson total
    ts = np.linspace(0.0, dur[0], samples + 1)[1:]
    if hold_speed:
        vr, xr = np.full_like(ts, v[-1]), v[-1] * ts
    else:
        vr, xr = coast(v[-1], ts, mass_kg=c.mass_kg, f0_N=c.f0_N, f2_N_s2_m2=c.f2_N_s2_m2)
    d_push = c.wheel_radius_m * theta
    return pd.DataFrame({
        "t_s": np.concatenate([time, t_push[0] + ts]),
        "distance_m": np.concatenate([d_push, d_push[-1] + xr]),
        "v_m_s": np.concatenate([v, vr]),
        "phase": ["push"] * j + ["recovery"] * samples,
        "alpha_deg": np.concatenate([sub.alpha_deg[0, :j], np.full(samples, np.nan)]),
    })


def cruise(setup, params, shoulder_x_m, shoulder_y_m, *, catch_deg=None, release_deg=None,
           hold_speed=False, trace=False, quadrature="simpson") -> Cruise:
    """The cruising cycle with the highest mean speed at shoulder position(s) [m].

    Parameters
    ----------
    setup, params : Setup, Params
    shoulder_x_m, shoulder_y_m : array_like
        Shoulder relative to the rear-wheel centre [m] (broadcast).
    catch_deg, release_deg : float, optional
        Force the catch and release (alpha [deg], inside the reach window, on the 1 deg grid).
    hold_speed : bool
        The constant-speed limit (infinite inertia): the energy balance alone.
    trace : bool
        Attach the first position's cycle as a table (t_s, distance_m, v_m_s, phase,
        alpha_deg).
    quadrature : {"simpson", "nodes"}
        ``nodes`` sums one point per degree like the paper (only with ``hold_speed``).
    """
    t = terms(setup, params, shoulder_x_m, shoulder_y_m)
    ci = ri = None
    if catch_deg is not None or release_deg is not None:
        if catch_deg is None or release_deg is None:
            raise InputError("catch_deg and release_deg: give both or neither")
        ci, ri = _node_of(t, catch_deg, "catch_deg"), _node_of(t, release_deg, "release_deg")
    return solve_terms(t, catch_i=ci, release_i=ri, hold_speed=hold_speed, trace=trace,
                       quadrature=quadrature)


def _node_of(t: PushTerms, alpha_deg, name):
    """Travel index of ``alpha_deg`` in each position's window (InputError outside it)."""
    d = (t.alpha_deg[:, 0] - float(alpha_deg)) % 360.0
    i = np.rint(d).astype(int)
    bad = (np.abs(d - i) > 1e-6) | (i > t.n_nodes - 1)
    if bad.any():
        raise InputError(f"{name} = {alpha_deg:g}: must be a whole degree inside the reach window "
                         f"(from {t.alpha_deg[0, 0]:g} down to "
                         f"{t.alpha_deg[0, 2 * max(t.n_nodes[0] - 1, 0)]:g} deg)")
    return i
