"""Sprint with the push-recovery model: from rest, push after push, with the continuous dynamics.

The race model of :mod:`rcmodel.model.paper.sprint` (the paper's: one constant speed per wheel
revolution) redone with the dynamics of :mod:`rcmodel.model.push.stroke`: while the hands are on
the rims

.. math:: M \\frac{dv}{dt} = n_{arms} F_t(\\alpha, v) \\frac{R_{rim}}{R_{wheel}} - F_{res}(v),

(:func:`rcmodel.model.push.stroke.push`), then the hands travel back off the rim for the recovery
time of :func:`rcmodel.model.push.recovery.recovery_time_s` while the chair coasts,
M dv/dt = -F_res(v) (:func:`rcmodel.model.push.stroke.coast`, closed form). The trunk follows the
paper model's torso rules: the shoulder follows the pelvis and the torso angle beta (Annex,
:func:`rcmodel.model.body.kinematics.shoulder_from_pelvis`), and

``cycle`` (default)
    one beta per push, from the 1 deg grid of ``limits.torso_deg``, re-set between pushes (the
    paper's T53 athlete has his back bound to the chair, sec. 2.2);
``fixed``
    beta = ``seat.torso_deg`` throughout.

(The paper model's ``step`` rule, a new beta at every degree of the rim, has no meaning for a push
whose shoulder must stay put while the hand is on the rim: a parameter set's ``step`` is read as
``cycle``, with a note, :mod:`rcmodel.model.push.settings`; an explicit ``torso_rule="step"`` is
refused with one line.)

Each push's decision (the torso angle, the catch and the release) is greedy: at the speed v the
chair has at the catch, the choice that maximises the rate of kinetic-energy gain over the coming
cycle, estimated at constant speed v,

.. math:: \\max_{\\beta, c, r} \\frac{n W(c, r; v) - F_{res}(v) (R_{wheel} \\theta_{cr} + v T_{rec})}
          {R_{wheel} \\theta_{cr} / v + T_{rec}},

with W the work of the best admissible hand force from the catch node c to the release node r,
theta_cr the rim's turn between them and T_rec the recovery time from the release pose back to the
catch pose (catch and release on a 4 deg grid of the reach window, then +-3 deg at 1 deg). From
rest (v = 0) the rate has no meaning and the first push is the one with the largest net work
n W - F_res(0) R_wheel theta_cr. A pair is admissible only if the arm can match its catch at the
release speed the push will reach (constant-speed estimate; the recovery then waits, coasting,
in the rare push where the estimate falls short), so that every catch is matched. The search is
local between full searches (the torso rows and the grid pairs around the previous push's choice;
all of them at the first push, every
:data:`rcmodel.model.push.decisions.FULL_EVERY` pushes and whenever the best lies on the local
window's edge, :class:`rcmodel.model.push.decisions.Decisions`), so it can miss a distant better
choice between two full searches. The push itself is then integrated with the
true dynamics from v (the choice is an estimate, the race is not). This rule is ours (the paper
has no catch or release; an ASSUMPTION); the cruising model's ``contact_rule`` is a periodic
optimum and does not apply to a race from rest.

The trace has every fine point of the push (0.5 deg of rim) and at least
:data:`RECOVERY_SAMPLES` points of each recovery, at least :data:`MIN_CYCLE_SAMPLES` per cycle; the
finish is found inside the push (v^2 linear in distance between fine points) or the coast (closed
form, :func:`rcmodel.model.push.stroke.coast_time`). The race loop is bounded by
:data:`MAX_PUSHES`.

A pelvis where the hand cannot hold the rim at any torso angle, where the first push cannot beat
rolling resistance or where the chair stops, gives the reason codes of :mod:`rcmodel.errors`
(``no_reach``, ``too_weak``, ``stalled``) and an infinite time, never an exception.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from rcmodel.errors import REASONS, InputError
from rcmodel.model import race, search
from rcmodel.model.body import kinematics
from rcmodel.model.push import decisions, recovery, settings, stroke
from rcmodel.model.push.recovery import CATCH_RULES

#: At least this many samples per recovery in the trace (each push adds its fine points), and
#: at least :data:`MIN_CYCLE_SAMPLES` per cycle (push and recovery).
RECOVERY_SAMPLES = 12
MIN_CYCLE_SAMPLES = 20
#: Upper bound on the pushes of one race (a 10 km race at 1 Hz would need ~2000).
MAX_PUSHES = 20000
#: The race distances reported when the race is long enough [m].
REPORTED_M = (100.0, 200.0, 400.0)
#: Relative tolerance of each push's fixed-point iteration (:func:`rcmodel.model.push.stroke.push`).
PUSH_TOL = 1e-7
TORSO_RULES = ("cycle", "fixed")
#: Default grid steps of :func:`optimise` [mm] (coarse, fine).
STEPS_MM = (50.0, 10.0)


def _betas_deg(setup, torso_rule):
    if torso_rule == "fixed":
        return np.array([float(setup.seat.torso_deg)])
    return race.torso_grid_deg(setup)


def _torso_rule(params, torso_rule):
    """An explicit rule (``cycle`` or ``fixed``), else the set's, its ``step`` read as ``cycle``
    (:mod:`rcmodel.model.push.settings`)."""
    rule = torso_rule or settings.torso_rule(params)
    if rule not in TORSO_RULES:
        raise InputError(f"torso_rule = {rule!r}: the push-recovery sprint allows "
                         f"{', '.join(TORSO_RULES)} (a new beta at every degree would move the "
                         "shoulder while the hand holds the rim)")
    return rule


@dataclass(frozen=True)
class PushSprintResult:
    """One race of the push-recovery model.

    ``trace_table``: t_s, distance_m, v_m_s, phase (``push``/``recovery``), one row per
    sample, the finish last. ``pushes``: one row per push (catch time and speed, release speed,
    mean speed of the cycle, catch and release angles, push and recovery times, cycle frequency,
    torso angle, work of the push). ``summary``: the JSON result. ``reason`` is '' or a code of
    :data:`rcmodel.errors.REASONS`.
    """

    pelvis_mm: tuple
    distance_m: float
    torso_rule: str
    start_rule: str
    trace_table: object
    pushes: object
    summary: dict
    reason: str = ""

    @property
    def ok(self) -> bool:
        return self.reason == ""

    @property
    def message(self) -> str:
        x, y = self.pelvis_mm
        return f"pelvis ({x:g}, {y:g}) mm: {REASONS[self.reason]} (push-recovery model)"

    def trace(self):
        """The trace, with the paper model's column names (t_s, distance_m, v_m_s, phase)."""
        return self.trace_table

    def trace_csv(self):
        """The trace as the CLI writes it: t_s, distance_m, v_m_s, phase."""
        return self.trace_table[["t_s", "distance_m", "v_m_s", "phase"]].round(9)

    def to_dict(self) -> dict:
        return dict(self.summary)


@dataclass
class _Race:
    """Per-position outcome of :func:`_race`: finish time, finish speed, pushes, reason."""

    t_s: np.ndarray
    v_finish_m_s: np.ndarray
    pushes: np.ndarray
    reason: np.ndarray
    trace: list | None = None
    rows: list | None = None


def _time_from_rest(theta, v, wheel_radius_m):
    """Times of the fine points of a push from rest: dt = 2 ds / (v_a + v_b) per interval.

    Exact for a constant force over each 0.5 deg interval (v^2 linear in distance), and finite at
    v = 0, where the push's own 1/v quadrature is singular.
    """
    ds = np.diff(theta) * wheel_radius_m
    with np.errstate(divide="ignore"):
        return np.r_[0.0, np.cumsum(2 * ds / (v[1:] + v[:-1]))]


def _finish_in_push(ts, xs, vs, L):
    """(time, speed) where the push's fine points cross distance L (v^2 linear in distance)."""
    i = max(int(np.searchsorted(xs, L)), 1)
    xa, xb, va, vb, ta = xs[i - 1], xs[i], vs[i - 1], vs[i], ts[i - 1]
    w = (L - xa) / (xb - xa) if xb > xa else 1.0
    vf = math.sqrt(max(va * va + w * (vb * vb - va * va), 0.0))
    return ta + 2 * (L - xa) / (va + vf), vf, i


def _race(setup, params, px, py, L, rule, *, keep_trace=False) -> _Race:
    """All positions (flat arrays ``px``, ``py`` [m]) race in lockstep, one push per pass."""
    betas = _betas_deg(setup, rule)
    B, P = betas.size, px.size
    b_rad = np.deg2rad(betas)
    sx, sy = kinematics.shoulder_from_pelvis(px[:, None], py[:, None], b_rad[None, :],
                                             setup.athlete.torso_length_m)
    t = stroke.terms(setup, params, sx.reshape(-1), sy.reshape(-1),
                        beta_rad=np.broadcast_to(b_rad, sx.shape).reshape(-1))
    c = t.c
    kw = {"mass_kg": c.mass_kg, "f0_N": c.f0_N, "f2_N_s2_m2": c.f2_N_s2_m2}
    reason = np.full(P, "", dtype="<U8")
    reach = (t.n_nodes > 1).reshape(P, B).any(1)
    reason[~reach] = "no_reach"
    t_fin, v_fin = np.full(P, np.inf), np.full(P, np.nan)
    n_push = np.zeros(P, dtype=int)
    time_s, x_m, v = np.zeros(P), np.zeros(P), np.zeros(P)
    alive = reach.copy()
    decide = decisions.Decisions(t, P, B)
    trace = [(np.zeros(1), np.zeros(1), np.zeros(1), np.array(["push"]))] if keep_trace else None
    rows = [] if keep_trace else None
    prev = [None] * P                                     # last push: speed minus catch speed
    for k in range(MAX_PUSHES):
        pos = np.flatnonzero(alive)
        if pos.size == 0:
            break
        beta, ci, n, good = decide(pos, v[pos])
        bad = pos[~good]
        reason[bad] = np.where(n_push[bad] == 0, "too_weak", "stalled")
        alive[bad] = False
        keep = good
        pos, beta, ci, n = pos[keep], beta[keep], ci[keep], n[keep]
        if pos.size == 0:
            break
        J = 2 * int(n.max()) + 1
        guess = np.repeat(v[pos][:, None], J, 1)          # the previous push's shape, shifted
        for i, p in enumerate(pos):
            if prev[p] is not None:
                d = prev[p][:J]
                guess[i, :d.size] += d
                guess[i, d.size:] += d[-1]
        tr = stroke.push(t, pos * B + beta, ci, n, v[pos], v_guess=guess, tol_m_s=PUSH_TOL)
        m = np.arange(pos.size)
        last = 2 * n
        v_rel = tr.speed_m_s[m, last]
        t_push = tr.push_time_s.copy()
        rest = v[pos] <= 0
        for i in np.flatnonzero(rest):                         # pushes from rest: finite time
            j = last[i] + 1
            tt = _time_from_rest(tr.theta_rad[:j], tr.speed_m_s[i, :j], c.wheel_radius_m)
            tr.time_s[i, :j] = tt
            tr.time_s[i, j:] = tt[-1]
            t_push[i] = tt[-1]
        weak = rest & ~(v_rel > 0)
        reason[pos[weak]] = "too_weak"
        alive[pos[weak]] = False
        theta = n * stroke.H_RAD
        q_rel = t.q[pos * B + beta, 2 * (ci + n)]
        q_cat = t.q[pos * B + beta, 2 * ci]
        if c.recovery_rule == "revolution":
            t_rec = stroke.coast_time(v_rel, c.wheel_radius_m * (2 * np.pi - theta), **kw)
        else:
            t_rec = recovery.recovery_time_s(q_rel, q_cat, c) if c.recovery_rule != "dynamics" else \
                _dynamic_recovery(t.c, decide.chosen.take(keep), v_rel, kw,
                                  decide.recovery_estimate(v_rel, keep))
        v_end, d_rec = stroke.coast(v_rel, np.where(np.isfinite(t_rec), t_rec, 0.0), **kw)
        d_push = c.wheel_radius_m * theta
        n_push[pos] += 1
        if keep_trace:
            rows.append(_push_row(k, t, pos[0] * B + beta[0], betas[beta[0]], ci[0], n[0],
                                  time_s[0], x_m[0], v[0], v_rel[0], t_push[0], t_rec[0],
                                  d_push[0] + d_rec[0], tr))
        for i in range(pos.size):
            p = pos[i]
            if not alive[p]:
                continue
            j = last[i] + 1
            prev[p] = tr.speed_m_s[i, :j] - tr.speed_m_s[i, 0] if v[p] > 0 else None
            xs = x_m[p] + c.wheel_radius_m * tr.theta_rad[:j]
            ts = time_s[p] + tr.time_s[i, :j]
            vs = tr.speed_m_s[i, :j]
            if xs[-1] >= L:                                    # the line inside the push
                tf, vf, cut = _finish_in_push(ts, xs, vs, L)
                t_fin[p], v_fin[p], alive[p] = tf, vf, False
                if keep_trace:
                    trace.append((np.append(ts[1:cut], tf), np.append(xs[1:cut], L),
                                  np.append(vs[1:cut], vf),
                                  np.full(cut, "push")))
                continue
            if not np.isfinite(t_rec[i]):
                reason[p], alive[p] = "stalled", False
                continue
            if xs[-1] + d_rec[i] >= L:                         # the line inside the recovery
                tau = float(stroke.coast_time(v_rel[i], L - xs[-1], **kw))
                vf = float(stroke.coast(v_rel[i], tau, **kw)[0])
                t_fin[p], v_fin[p], alive[p] = ts[-1] + tau, vf, False
                t_rec_i = tau
            else:
                t_rec_i = float(t_rec[i])
            if keep_trace:
                n_rec = max(RECOVERY_SAMPLES, MIN_CYCLE_SAMPLES - (j - 1))
                tau = np.linspace(0.0, t_rec_i, n_rec + 1)[1:]
                vr, xr = stroke.coast(v_rel[i], tau, **kw)
                xr = np.minimum(xs[-1] + xr, L) if not alive[p] else xs[-1] + xr
                trace.append((np.concatenate([ts[1:], ts[-1] + tau]), np.concatenate([xs[1:], xr]),
                              np.concatenate([vs[1:], vr]),
                              np.concatenate([np.full(j - 1, "push"),
                                              np.full(tau.size, "recovery")])))
            if alive[p]:
                time_s[p] = ts[-1] + t_rec[i]
                x_m[p] = xs[-1] + d_rec[i]
                v[p] = v_end[i]
                if not v[p] > 0:
                    reason[p], alive[p] = "stalled", False
    return _Race(t_s=np.where(reason == "", t_fin, np.inf), v_finish_m_s=v_fin, pushes=n_push,
                 reason=reason, trace=trace, rows=_add_recovery_speeds(t, rows) if rows else rows)


def _dynamic_recovery(c, prep, v_rel, kw, guess_s):
    """The ``dynamics`` recovery time after a push (``prep``: the pushes' speed-free recovery
    terms, :func:`rcmodel.model.push.recovery.state_prepared`).

    The hand is matched at the catch to the chair's speed then, which the recovery's own coasting
    sets: a fixed point T = T_arm(v_r, v_c(T)), taken in one pass from ``guess_s``, the chosen
    pair's recovery line at the release speed (:meth:`rcmodel.model.push.decisions.Decisions.
    recovery_estimate`): v_c = coast(v_r, guess), T = T_arm(v_r, v_c), never before the chair has
    slowed to a speed the arm can match (:func:`rcmodel.model.push.recovery.prepared_recovery`).
    On three races (pelvis (100, 50), (500, 30), (300, 300) mm) that is within 7e-4 of the
    converged fixed point; the speed falls by ~1 % over a recovery. The decision makes a wait rare
    (:mod:`rcmodel.model.push.decisions`).
    """
    v_end = stroke.coast(v_rel, np.where(np.isfinite(guess_s), guess_s, 0.0), **kw)[0]
    return recovery.prepared_recovery(c, prep, v_rel, v_end)


def _push_row(k, t, row, beta_deg, ci, n, t0, x0, v0, v_rel, t_push, t_rec, dist, tr):
    """One push's row (the first row of ``tr``), with its peak joint speeds [deg/s] in the push
    (|dq/ds| x the hand's speed over the fine points, as the cruise) and in the recovery after
    it (added for all pushes at once by :func:`_add_recovery_speeds`)."""
    c = t.c
    a_c, a_r = t.alpha_deg[row, 2 * ci], t.alpha_deg[row, 2 * (ci + n)]
    # the hands' work from the push's own energy equation, W = dE_kin + R_wheel int F_res dtheta
    # (the integrator's: n F_t R_rim = dE/dtheta + F_res R_wheel)
    vv = tr.speed_m_s[:1]
    resist = c.wheel_radius_m * stroke.simpson(c.f0_N + c.f2_N_s2_m2 * vv * vv, tr.n_steps[:1])[0]
    work = 0.5 * c.mass_kg * (v_rel * v_rel - v0 * v0) + resist
    j = 2 * int(n) + 1
    hand = recovery.hand_speed_m_s(c, tr.speed_m_s[0, :j])[:, None]
    push = np.rad2deg((np.abs(tr.sub.a[0, :j]) * hand).max(0))
    return {"push": k + 1, "t_catch_s": t0, "distance_catch_m": x0, "v_catch_m_s": v0,
            "v_release_m_s": float(v_rel), "v_mean_m_s": float(dist / (t_push + t_rec)),
            "catch_deg": float(a_c), "release_deg": float(a_r),
            "contact_arc_deg": float(n), "push_time_s": float(t_push),
            "recovery_time_s": float(t_rec), "push_frequency_hz": float(1 / (t_push + t_rec)),
            "relative_push_time": float(t_push / (t_push + t_rec)), "beta_deg": float(beta_deg),
            "hand_speed_catch_m_s": float(recovery.hand_speed_m_s(c, v0)),
            "work_J": float(work),
            **{f"peak_{name}_speed_deg_s": float(push[i]) for i, name in enumerate(stroke.JOINTS)},
            "_recovery": (row, ci, ci + n, float(v_rel), float(t_rec))}


def _add_recovery_speeds(t, rows):
    """Each push row's recovery peak joint speeds [deg/s]
    (:func:`rcmodel.model.push.recovery_speeds.recovery_joint_speeds`, the hand matched at the
    next catch to the chair's speed at the recovery's end), all pushes in one call."""
    from rcmodel.model.push import recovery_speeds

    if not rows:
        return rows
    c = t.c
    row, c_i, r_i, v_rel, t_rec = (np.array(a) for a in zip(*(r.pop("_recovery") for r in rows),
                                                            strict=True))
    v_c = stroke.coast(v_rel, np.where(np.isfinite(t_rec), t_rec, 0.0), mass_kg=c.mass_kg,
                       f0_N=c.f0_N, f2_N_s2_m2=c.f2_N_s2_m2)[0]
    rec = np.rad2deg(recovery_speeds.recovery_joint_speeds(t, row, c_i, r_i, v_rel, v_c, t_rec))
    for r, speeds in zip(rows, rec, strict=True):
        r.update({f"recovery_{name}_speed_deg_s": float(speeds[i])
                  for i, name in enumerate(stroke.JOINTS)})
    return rows


def simulate(setup, params, pelvis_x_m=None, pelvis_y_m=None, distance_m=100.0, *,
             torso_rule=None) -> PushSprintResult:
    """The race from rest at one pelvis position [m] (default: ``seat.pelvis_mm``).

    Returns a :class:`PushSprintResult`; its summary holds ``t_100m_s`` (and ``t_200m_s``,
    ``t_400m_s`` when the race is that long; ``t_s`` for ``distance_m``), ``v_finish_m_s`` (speed at
    the line), ``v_max_m_s``, ``pushes`` (pushes started), ``push_frequency_hz`` (pushes per second
    of race), ``pelvis_mm``, ``beta_deg_range``; a seat with no race gives a ``reason``.
    """
    import pandas as pd

    L = race.check_distance(distance_m)
    rule = _torso_rule(params, torso_rule)
    if pelvis_x_m is None or pelvis_y_m is None:
        pelvis_x_m, pelvis_y_m = (v / 1000.0 for v in setup.seat.pelvis_mm)
    px, py = float(pelvis_x_m), float(pelvis_y_m)
    pelvis_mm = (px * 1000, py * 1000)
    r = _race(setup, params, np.array([px]), np.array([py]), L, rule, keep_trace=True)
    reason = str(r.reason[0])
    cols = ["t_s", "distance_m", "v_m_s", "phase"]
    if reason:
        return PushSprintResult(pelvis_mm=pelvis_mm, distance_m=L, torso_rule=rule,
                                start_rule="rest", trace_table=pd.DataFrame(columns=cols),
                                pushes=pd.DataFrame(), reason=reason,
                                summary={"pelvis_mm": [round(v, 6) for v in pelvis_mm],
                                         "error": f"{REASONS[reason]} (push-recovery model)"})
    trace = pd.DataFrame({name: np.concatenate([seg[i] for seg in r.trace])
                          for i, name in enumerate(cols)})
    pushes = pd.DataFrame(r.rows)
    return PushSprintResult(pelvis_mm=pelvis_mm, distance_m=L, torso_rule=rule,
                            start_rule="rest", trace_table=trace, pushes=pushes,
                            summary=_summary(trace, pushes, L, pelvis_mm, rule))


def _summary(trace, pushes, L, pelvis_mm, rule) -> dict:
    t, x, v = (trace[c].to_numpy() for c in ("t_s", "distance_m", "v_m_s"))
    t_fin = float(t[-1])
    out = {"pelvis_mm": [round(pelvis_mm[0], 6), round(pelvis_mm[1], 6)], "distance_m": L}
    for d in REPORTED_M:
        if d < L:
            out[race.time_key(d)] = float(np.interp(d, x, t))
    last = pushes.iloc[-2] if len(pushes) > 1 else pushes.iloc[-1]   # the last complete cycle
    out.update({race.time_key(L): t_fin, "t_s": t_fin,
                "v_finish_m_s": float(v[-1]), "v_max_m_s": float(v.max()),
                "pushes": int(len(pushes)), "push_frequency_hz": len(pushes) / t_fin,
                "push_frequency_last_hz": float(last["push_frequency_hz"]),
                "relative_push_time_last": float(last["relative_push_time"]),
                "contact_arc_last_deg": float(last["contact_arc_deg"]),
                "beta_deg_range": [float(pushes["beta_deg"].min()),
                                   float(pushes["beta_deg"].max())],
                "torso_rule": rule, "model": "push",
                # the rhythm of the last complete push (issue 23)
                "push_time_s": float(last["push_time_s"]),
                "recovery_time_s": float(last["recovery_time_s"]),
                "hand_speed_catch_m_s": float(last["hand_speed_catch_m_s"]),
                **{f"{kind}_joint_speed_deg_s": {j: float(last[f"{kind}_{j}_speed_deg_s"])
                                                 for j in stroke.JOINTS}
                   for kind in ("peak", "recovery")},
                "catch_rule": CATCH_RULES[0]})
    return out


# --------------------------------------------------------------------------------------------
# Pelvis search
# --------------------------------------------------------------------------------------------

#: Pelvis positions raced in lockstep at a time by :func:`race_time` (bounds the memory: each
#: position holds its torso rows' terms and the speed-free recovery terms of their grid pairs).
RACE_BLOCK = 8


def race_time(setup, params, pelvis_x_m, pelvis_y_m, distance_m=100.0, *, torso_rule=None,
              progress=None, jobs=1):
    """Race times [s] at many pelvis positions [m] (broadcast, any shape; inf: no race).

    The positions race in lockstep, at most :data:`RACE_BLOCK` at a time (one batched decision and
    one batched push per pass), the blocks on ``jobs`` processes, as many blocks as a multiple of
    ``jobs`` (a race's answer is its own: the same times in any blocks and any number of
    processes); ``progress(done, total)`` is called after each block.
    """
    L = race.check_distance(distance_m)
    rule = _torso_rule(params, torso_rule)
    xs, ys = np.broadcast_arrays(np.asarray(pelvis_x_m, float), np.asarray(pelvis_y_m, float))
    fx, fy = xs.reshape(-1), ys.reshape(-1)
    out = np.empty(fx.size)
    if isinstance(jobs, bool) or not isinstance(jobs, (int, np.integer)) or jobs < 1:
        raise InputError(f"jobs = {jobs!r}: allowed a whole number of processes, 1 or more")
    jobs = int(jobs)
    # at most RACE_BLOCK positions a block, as many blocks as a multiple of the processes, of
    # near-equal sizes (no process left alone with the last, short block)
    n_blocks = jobs * -(-fx.size // (jobs * RACE_BLOCK)) if jobs > 1 else -(-fx.size // RACE_BLOCK)
    edges = np.linspace(0, fx.size, max(min(n_blocks, fx.size), 1) + 1).round().astype(int)
    blocks = [slice(a, b) for a, b in zip(edges[:-1], edges[1:], strict=True) if b > a]
    done = 0
    jobs = min(jobs, len(blocks))
    if jobs > 1:
        from concurrent.futures import ProcessPoolExecutor, as_completed

        with ProcessPoolExecutor(jobs, mp_context=_fork_context()) as pool:
            running = {pool.submit(_race_times, setup, params, fx[s], fy[s], L, rule): s
                       for s in blocks}
            for f in as_completed(running):
                s = running[f]
                out[s] = f.result()
                done += s.stop - s.start
                if progress is not None:
                    progress(done, fx.size)
        return out.reshape(xs.shape)
    for s in blocks:
        out[s] = _race_times(setup, params, fx[s], fy[s], L, rule)
        if progress is not None:
            progress(s.stop, fx.size)
    return out.reshape(xs.shape)


def _race_times(setup, params, px, py, L, rule):
    """The finish times of one block of :func:`race_time` (a process pool's task)."""
    return _race(setup, params, px, py, L, rule).t_s


def _fork_context():
    """The ``fork`` start method where the platform has it (a worker inherits the loaded
    modules: no import per worker), else the platform's default."""
    import multiprocessing

    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("fork" if "fork" in methods else None)


def optimise(setup, params, **kw) -> search.Optimum:
    """Best pelvis for the shortest race (:func:`optimise_race`'s optimum alone)."""
    return optimise_race(setup, params, **kw)[0]


def optimise_race(setup, params, *, x_mm=search.SPRINT_BOX_MM["x"],
                  y_mm=search.SPRINT_BOX_MM["y"], steps_mm=None, distance_m=100.0, refine=False,
                  torso_rule=None, progress=None, jobs=1):
    """Best pelvis for the shortest race: the paper model's box, coarse to fine; returns the
    :class:`~rcmodel.model.search.Optimum` and the race there (:func:`simulate`; None where no
    position races).

    The box is the paper sprint model's (:data:`rcmodel.model.paper.search.SPRINT_BOX_MM`); the
    grid steps default coarser than the paper model's (each race is a sequence of integrated
    pushes). Returns a :class:`~rcmodel.model.search.Optimum` (stages ``{"pelvis_mm",
    "t_100m_s" (or the distance's key), "t_s"}``). ``progress(stage, done, total)``, when given,
    is told each grid's races as they finish (stage "coarse grid" or "fine grid"); ``jobs``
    processes race the grid's blocks (:func:`race_time`). ``active_constraints``: ``box`` on
    the search box's edge, ``torso_range`` where the best race's pushes take an end of
    ``limits.torso_deg`` (torso rule ``cycle``).
    """
    race.check_distance(distance_m)
    steps_mm = STEPS_MM if steps_mm is None else tuple(steps_mm)
    key = race.time_key(distance_m)
    stages = iter(("coarse grid", "fine grid"))

    raced = {}            # a race's time is its own (batch-independent): each position once

    def objective(xx_mm, yy_mm):
        xx_mm, yy_mm = np.broadcast_arrays(np.asarray(xx_mm, float), np.asarray(yy_mm, float))
        keys = list(zip(xx_mm.reshape(-1).tolist(), yy_mm.reshape(-1).tolist(), strict=True))
        new = [i for i, k in enumerate(keys) if k not in raced]
        tell = None
        if progress is not None and len(new) > 1:
            stage = next(stages, "grid")

            def tell(done, total):
                progress(stage, done, total)
        if new:
            px, py = (np.array([keys[i][j] for i in new]) / 1000 for j in (0, 1))
            times = race_time(setup, params, px, py, distance_m, torso_rule=torso_rule,
                              progress=tell, jobs=jobs)
            raced.update(zip((keys[i] for i in new), times.tolist(), strict=True))
        return np.array([raced[k] for k in keys]).reshape(xx_mm.shape)

    r = search.coarse_to_fine(objective, x_mm, y_mm, steps_mm, maximise=False, refine=refine)

    def pack(p):
        return {"pelvis_mm": [float(p[0]), float(p[1])], key: float(p[2]), "t_s": float(p[2])}

    opt = search.optimum(r, pack, x_mm, y_mm, key="pelvis_mm")
    if not np.isfinite(r.refined[2]):
        return opt, None
    best = simulate(setup, params, r.refined[0] / 1000, r.refined[1] / 1000, distance_m,
                    torso_rule=torso_rule)
    if best.torso_rule == "cycle":
        # the torso range binds where the best race's pushes take one of its ends
        lo, hi = best.summary["beta_deg_range"]
        grid = race.torso_grid_deg(setup)
        if lo <= grid[0] or hi >= grid[-1]:
            opt = replace(opt, active_constraints=opt.active_constraints + ("torso_range",))
    return opt, best
