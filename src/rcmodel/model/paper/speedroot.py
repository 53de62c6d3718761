"""The long-distance root W(v) = E_n(v) over many shoulder positions: lean terms, one solver.

Every caller of :func:`rcmodel.model.paper.longdist.max_speed` (command line, book, widgets, sweep,
studies) comes here for separable torque models. The root needs, per position and per joint step
i (shoulder and elbow, 360 alpha steps each), only the four coefficients of

.. math:: W(v) = \\sum_i A_i \\max\\Big(0, \\frac{1 + B_i v}{1 + C_i v}\\Big),\\qquad
          \\frac{dW}{dv} = \\sum_{i:\\,1 + B_i v > 0} \\frac{K_i}{(1 + C_i v)^2},

with A = T_iso g(q) |dq/d alpha| Delta alpha, B = b s, C = c s, K = A s (b - c), s the joint speed
per unit chair speed [rad/s per m/s] and (b, c) the velocity factor of the actuator in use (see
:mod:`rcmodel.model.paper.cycle` for the sign rules; paper sec. 2.1). :func:`rows` builds them straight
from the Annex kinematics into one ``(P, 2, n)`` block per chunk of positions, without the traces
that :class:`rcmodel.model.paper.cycle.CycleTerms` keeps for figures; they equal ``CycleTerms``' to
rounding (tested).

:func:`solve` is a safeguarded Newton iteration on g(v) = W(v) - E_n(v), E_n = e0 + e2 v^2, inside
the bracket [0, v_hi], v_hi = sqrt((W(0) - e0) / e2) (E_n(v_hi) = W(0) >= W(v_hi)): a first guess
from every 6th alpha step (weights x 6), then all steps; a step that leaves the bracket is
replaced by bisection, and converged positions drop out. Maps are solved in float32 (v within
1e-5 m/s of float64, tested); :data:`FLOAT32_FROM` says from how many positions.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rcmodel.model.body import kinematics, strength
from rcmodel.model.body.kinematics import STEP_RAD
from rcmodel.model.paper import cycle

#: Inputs with at least this many positions are solved with float32 terms (maps); smaller ones
#: (single positions, lines, searches' fine steps) in float64.
FLOAT32_FROM = 4096


@dataclass(frozen=True)
class Rows:
    """Solver coefficients of P positions: ``amp`` (A), ``b`` (B), ``c`` (C), ``k`` (K), each
    ``(P, 2, n)`` (joint, then alpha step); ``reach_any`` (P,), the hand holds the rim at some
    alpha; ``balance`` (P,) or None, the factor on W in the energy balance (``energy_per``)."""

    amp: np.ndarray
    b: np.ndarray
    c: np.ndarray
    k: np.ndarray
    reach_any: np.ndarray
    balance: np.ndarray | None = None

    def take(self, index) -> Rows:
        return Rows(self.amp[index], self.b[index], self.c[index], self.k[index],
                    self.reach_any[index], None if self.balance is None else self.balance[index])

    def every(self, step: int) -> Rows:
        """Every ``step``-th alpha step, weighted by ``step`` (the first guess of :func:`solve`)."""
        def sub(a):
            return np.ascontiguousarray(a[:, :, ::step])
        return Rows(sub(self.amp) * step, sub(self.b), sub(self.c), sub(self.k) * step,
                    self.reach_any, self.balance)


def rows(setup, params, shoulder_x_m, shoulder_y_m, *, model, dtype=np.float32,
         beta_rad=None) -> Rows:
    """:class:`Rows` of the shoulder positions (1-D arrays [m]) of an athlete and parameter set.

    ``model`` is the (separable) torque model, :func:`rcmodel.model.body.strength.for_setup`;
    ``beta_rad`` the torso angle, scalar or one per position (default: the seat's), as in
    :func:`lean_kinematics`. The sprint's torso search packs these rows too
    (:class:`rcmodel.model.paper.torso_search.CycleRows`).
    """
    kin = lean_kinematics(setup, params, shoulder_x_m, shoulder_y_m, dtype=dtype,
                          beta_rad=beta_rad)
    return rows_from_kinematics(kin, model, params, wheel_radius_m=setup.chair.wheel_radius_m)


@dataclass(frozen=True)
class LeanKinematics:
    """The part of :class:`rcmodel.model.body.kinematics.ArmKinematics` the solver uses, ``(P, n)``."""

    delta: np.ndarray
    gamma: np.ndarray
    d_delta: np.ndarray
    d_gamma: np.ndarray
    reachable: np.ndarray


def lean_kinematics(setup, params, shoulder_x_m, shoulder_y_m, *, dtype=np.float32,
                    beta_rad=None):
    """The Annex angles delta, gamma, their alpha derivatives and the reach mask (1-D inputs [m]).

    ``beta_rad``: the torso angle [rad], a scalar or one per position (the sprint's rows); the
    seat's ``torso_deg`` by default. A position whose torso angle is outside ``limits.torso_deg``
    reaches nothing, as in :func:`rcmodel.model.body.kinematics.arm`.

    The formulas of :func:`rcmodel.model.body.kinematics.arm` (same names), evaluated in place and
    only for what :func:`rows_from_kinematics` reads (equal to ``arm`` to rounding, tested):
    with D, inc the shoulder's distance and direction and nu = alpha + pi/2 - inc,

    .. math:: L^2 = R^2 + D^2 - 2 D R \\cos\\nu,\\quad \\gamma = \\arccos c_\\gamma,\\quad
              \\delta = inc - \\arccos c_\\epsilon - \\arctan\\frac{R \\sin\\nu}{D - R \\cos\\nu} - \\beta

    and the derivatives d gamma/d alpha = D R sin(nu) / (L_a L_f sin gamma),
    d delta/d alpha = (d c_eps/d alpha) / sin(eps) - (D R cos(nu) - R^2) / L^2.
    """
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return _lean_kinematics(setup, params, shoulder_x_m, shoulder_y_m, np.dtype(dtype),
                                beta_rad)


def _lean_kinematics(setup, params, shoulder_x_m, shoulder_y_m, dt, beta_rad=None):
    a, ch, lim = setup.athlete, setup.chair, setup.limits
    la, lf, r = a.arm_length_m, a.forearm_length_m, ch.rim_radius_m
    if beta_rad is None:
        beta = np.float64(np.deg2rad(setup.seat.torso_deg))
    else:   # one per position: a column against the alpha steps
        beta = np.asarray(beta_rad, float)
        beta = beta if beta.ndim == 0 else beta.reshape(-1, 1)
    x = np.asarray(shoulder_x_m, dtype=float)
    if params.shoulder_x == "backward":   # as kinematics.for_setup
        x = -x
    y = np.asarray(shoulder_y_m, dtype=float)
    inc = kinematics.inclination(x, y, inc_form=params.inc_form).astype(dt)[:, None]
    dist = np.hypot(x, y).astype(dt)[:, None]
    a90 = kinematics.ALPHA_RAD + np.pi / 2
    ca, sa = np.cos(a90).astype(dt), np.sin(a90).astype(dt)
    ci, si = np.cos(inc), np.sin(inc)
    cos_nu = ca * ci
    cos_nu += sa * si
    sin_nu = sa * ci
    sin_nu -= ca * si
    tiny = np.finfo(dt).tiny
    L2 = cos_nu * (-2 * r * dist)
    L2 += r * r + dist * dist
    L = np.maximum(L2, tiny)
    np.sqrt(L, out=L)
    c_gamma = L2 * dt.type(-1 / (2 * la * lf))
    c_gamma += dt.type((la * la + lf * lf) / (2 * la * lf))
    c_eps = L2 + dt.type(la * la - lf * lf)
    c_eps /= L
    c_eps *= dt.type(1 / (2 * la))
    triangle = np.abs(c_gamma) <= 1
    triangle &= np.abs(c_eps) <= 1
    np.clip(c_gamma, -1, 1, out=c_gamma)
    np.clip(c_eps, -1, 1, out=c_eps)
    gamma = np.arccos(c_gamma)
    delta = np.arccos(c_eps)
    np.subtract(inc - np.asarray(beta, dt), delta, out=delta)
    delta -= np.arctan2(sin_nu * dt.type(r), dist - cos_nu * dt.type(r))
    # derivatives with respect to alpha (d nu / d alpha = 1); 0 where the triangle does not close
    dr_sin = sin_nu
    dr_sin *= dist * dt.type(r)
    s = c_gamma
    s *= s
    np.subtract(1, s, out=s)
    np.maximum(s, tiny, out=s)
    np.sqrt(s, out=s)
    d_gamma = np.divide(dr_sin, s)
    d_gamma *= dt.type(1 / (la * lf))
    outside = ~triangle
    np.copyto(d_gamma, 0, where=outside)
    s = c_eps
    s *= s
    np.subtract(1, s, out=s)
    np.maximum(s, tiny, out=s)
    np.sqrt(s, out=s)
    d_delta = L2 - dt.type(la * la - lf * lf)
    d_delta *= dr_sin
    d_delta /= s
    s = L
    s *= L2
    s *= dt.type(2 * la)
    d_delta /= s
    np.copyto(d_delta, 0, where=outside)
    d_psi = cos_nu
    d_psi *= dist * dt.type(r)
    d_psi -= dt.type(r * r)
    np.maximum(L2, tiny, out=L2)
    d_psi /= L2
    d_delta -= d_psi
    tol = 1e-9
    reach = triangle
    for v, (lo, hi) in ((gamma, lim.elbow_deg), (delta, lim.shoulder_deg)):
        reach &= v >= np.deg2rad(np.float64(lo)) - tol   # compared in float64, as arm() does
        reach &= v <= np.deg2rad(np.float64(hi)) + tol
    lo_t, hi_t = np.deg2rad(lim.torso_deg)
    torso_ok = (beta >= lo_t - tol) & (beta <= hi_t + tol)
    if np.ndim(torso_ok) or not torso_ok:   # one torso angle for all: no pass when it is allowed
        reach &= torso_ok
    if params.inc_form == "literal":
        reach &= np.isfinite(inc)
    return LeanKinematics(delta=delta, gamma=gamma, d_delta=d_delta, d_gamma=d_gamma,
                          reachable=reach)


def rows_from_kinematics(kin, model, params, *, wheel_radius_m) -> Rows:
    """:class:`Rows` from the kinematics of P positions (arrays ``(P, n)``) and a torque model.

    ``params`` supplies ``sign_rule``, ``push_direction``, ``velocity_scale`` and ``energy_per``
    (the meanings of :mod:`rcmodel.model.paper.cycle` and :mod:`rcmodel.model.paper.longdist`).
    """
    if not model.separable:
        raise ValueError(f"torque model {model.name!r} is not separable: use cycle.terms")
    dt = kin.delta.dtype
    n = kin.delta.shape[-1]
    reach = kin.reachable.reshape(-1, n)
    flip = params.push_direction == "increasing"
    if params.sign_rule not in ("concentric", "push"):
        raise ValueError(f"sign_rule = {params.sign_rule!r}: allowed 'concentric' or 'push'")
    per_v = params.velocity_scale / wheel_radius_m / STEP_RAD
    parts = {"amp": [], "b": [], "c": [], "k": []}   # per joint, contiguous (P, n)
    # joint angle in the strength convention and dq/d alpha (the hand moves to decreasing alpha:
    # a joint flexes where dq/d alpha < 0; "increasing" flips every joint's direction)
    joints = ((kin.delta, kin.d_delta), (dt.type(np.pi) - kin.gamma, -kin.d_gamma))
    for j, (q, dq) in enumerate(joints):
        q, dq = q.reshape(reach.shape), dq.reshape(reach.shape)
        # signed step dq/d alpha Delta alpha: < 0 where the joint flexes, > 0 where it extends
        step = dq * dt.type(-STEP_RAD if flip else STEP_RAD)
        allowed = reach
        if params.sign_rule == "push":    # shoulder flexion and elbow extension only
            allowed = reach & ((step < 0) if j == strength.SHOULDER else ~(step < 0))
        step *= allowed
        # a step of exactly 0 counts as extension in cycle.terms; its weight s is 0 either way
        sign = np.sign(step)
        s = np.abs(step)                  # |dq/d alpha| Delta alpha (0 where not allowed)
        flex, ext = 2 * j + strength.FLEXION, 2 * j + strength.EXTENSION
        amp = model.angle_torque_by_sign(flex, ext, q, sign)
        amp *= s
        # B = b s_v, C = c s_v with s_v = |dq/d alpha| per_v = s per_v / Delta alpha, (b, c)
        # those of the actuator in use
        for name, coef in (("b", model.vf_b), ("c", model.vf_c)):
            out = strength.by_sign(sign, coef[flex] * per_v, coef[ext] * per_v, dt)
            out *= s
            parts[name].append(out)
        k = parts["b"][-1] - parts["c"][-1]
        k *= amp
        parts["amp"].append(amp)
        parts["k"].append(k)
    # computed joint by joint in contiguous arrays, then laid out (P, 2, n): cheaper than
    # computing in strided views of the result
    amp, b, c, k = (np.stack(parts[name], axis=1) for name in ("amp", "b", "c", "k"))
    balance = None
    if params.energy_per == "push_arc":
        # E_n per push arc: W = E_n m/n <=> (n/m) W = E_n, m the contact steps (longdist)
        m = reach.sum(axis=-1)
        balance = np.where(m > 0, n / np.maximum(m, 1), 0.0)
    return Rows(amp, b, c, k, reach.any(axis=-1), balance)


def work(r: Rows, v_m_s):
    """W(v), the energy of one push cycle [J], per row; ``v_m_s`` scalar or (P,)."""
    return work_and_slope(r, v_m_s, slope=False)[0]


def work_and_slope(r: Rows, v_m_s, *, slope=True, balanced=False):
    """(W(v), dW/dv) per row in one pass (:func:`rcmodel.model.paper.cycle.rational_work_and_slope`).

    ``balanced`` multiplies both by ``r.balance`` (the side of the energy balance the solver uses).
    """
    P = r.amp.shape[0]
    w, dw = cycle.rational_work_and_slope(*(a.reshape(P, -1) for a in (r.amp, r.b, r.c, r.k)),
                                          np.asarray(v_m_s, float).reshape(-1), slope=slope)
    if balanced and r.balance is not None:
        w = w * r.balance
        dw = None if dw is None else dw * r.balance
    return w, dw


def reasons(r: Rows, e0: float):
    """(W(0) per row, reason codes: '' ok, 'no_reach', 'too_weak' (rcmodel.errors.REASONS))."""
    w0 = r.amp.reshape(r.amp.shape[0], -1).sum(axis=-1, dtype=float)
    if r.balance is not None:
        w0 = w0 * r.balance
    reason = np.full(w0.shape, "", dtype="<U8")
    reason[~(w0 > e0)] = "too_weak"
    reason[~r.reach_any] = "no_reach"
    return w0, reason


def solve(r: Rows, e0: float, e2: float, *, tol_m_s=1e-9, max_iter=100):
    """v_max [m/s] and reason code per row (0 m/s where the reason is not '')."""
    w0, reason = reasons(r, e0)
    v = np.zeros(w0.shape)
    pos = np.flatnonzero(reason == "")
    if pos.size == 0:
        return v, reason
    sub = r if pos.size == w0.size else r.take(pos)
    if e2 <= 0:
        # no speed-dependent loss: W alone decides; W = e0 below the fastest zero of the factors
        with np.errstate(divide="ignore", invalid="ignore"):
            zero = np.where(sub.amp > 0, np.where(sub.b < 0, -1 / sub.b, np.inf), 0)
        hi = zero.reshape(pos.size, -1).max(axis=-1).astype(float)
    else:
        hi = np.sqrt(np.maximum(w0[pos] - e0, 0) / e2)
    # float32 terms cannot resolve W below ~1e-6 relative: do not ask for more than that
    top = float(np.max(hi, initial=1, where=np.isfinite(hi)))
    tol_m_s = max(tol_m_s, 50 * float(np.finfo(r.amp.dtype).eps) * top)
    lo = np.zeros(pos.size)
    guess = _newton(sub.every(6), lo, hi, 0.5 * hi, e0, e2, tol_m_s=1e-3, max_iter=max_iter)
    v[pos] = _newton(sub, lo, hi, guess, e0, e2, tol_m_s=tol_m_s, max_iter=max_iter)
    return v, reason


def _newton(r: Rows, lo, hi, x, e0, e2, *, tol_m_s, max_iter):
    """Safeguarded Newton on W(v) - E_n(v) = 0 for each row, inside the brackets [lo, hi].

    A step that leaves the bracket is replaced by bisection; the bracket shrinks with every
    evaluation; rows that have converged are dropped once they are the majority.
    """
    out = np.array(x, dtype=float)
    pos = np.arange(out.size)
    x = out.copy()
    lo, hi = lo.astype(float), hi.astype(float)
    live = np.ones(pos.size, bool)
    for _ in range(max_iter):
        if not live.any():
            break
        w, dw = work_and_slope(r, x, balanced=True)
        g = w - (e0 + e2 * x * x)
        dg = dw - 2 * e2 * x
        lo = np.where(live & (g > 0), x, lo)
        hi = np.where(live & (g <= 0), x, hi)
        with np.errstate(divide="ignore", invalid="ignore"):
            x_new = x - g / dg
        bad = ~((x_new > lo) & (x_new < hi))
        x_new = np.where(bad, 0.5 * (lo + hi), x_new)
        done = live & ((np.abs(x_new - x) <= tol_m_s) | (hi - lo <= tol_m_s))
        out[pos[done]] = x_new[done]
        live &= ~done
        x = np.where(live, x_new, x)
        if 0 < live.sum() < 0.5 * live.size:   # drop converged rows once they are the majority
            r, pos, lo, hi, x = r.take(live), pos[live], lo[live], hi[live], x[live]
            live = np.ones(pos.size, bool)
    out[pos[live]] = x[live]
    return out
