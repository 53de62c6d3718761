"""The recovery's peak joint speeds from the closed-form approximation of the arm's dynamics.

:func:`rcmodel.model.push.recovery.prepared_time` gives each joint of the recovery the one-switch,
time-optimal profile v_0 -> v_s -> v_1 (:func:`rcmodel.model.push.recovery.bang_bang`: constant
accelerations per segment, braking at the eccentric bound, speeding up at the concentric torque),
and the recovery time T = max_j T_j. The same profiles give the joints' peak speeds
(:func:`peak_joint_speeds`): the speed is piecewise linear in time, so

.. math:: \\max_t |\\dot q_j| = \\max(|v_0|, |v_1|, |v_s|).

The limiting joint (T_j = T) runs at its bounds. A joint with T_j < T must still arrive at T; our
rule (an ASSUMPTION: the per-joint approximation has no coupling that would set it) is the gentlest
profile of the same family: its four accelerations (eccentric and concentric, both directions)
scaled by one fraction lambda_j, the smallest in (0, 1] whose one-switch minimum time is
T_j(lambda_j) <= T (bisection; T_j does not grow with lambda, whose admissible set does, so the
profile arrives at T). Rest to rest, d = v_s T / 2 whatever the accelerations: the peak is 2 d / T.
Where even lambda -> 0 arrives in time (a joint already moving the right way at both ends) the peak
tends to max(|v_0|, |v_1|). The concentric accelerations keep the velocity factor of the joint's
own minimum-time profile (a slower profile would have a little more torque).

These are ESTIMATES of the full minimum-time solution's peaks
(:func:`rcmodel.model.push.recovery.solve`, max |w| over its nodes), which couples the joints and
need not follow bang-bang profiles; measured against it by
:func:`rcmodel.studies.rhythm.approximation_error` (``data/reference/recovery_approximation.csv``).
"""

from __future__ import annotations

import numpy as np

from rcmodel.model.push import recovery

#: Bisection steps on lambda (2^-40: the arrival time to ~1e-12 relative).
ITERATIONS = 40


def stretched_profile(d, v0, v1, bounds, time_s, iterations=ITERATIONS):
    """(peak |speed|, lambda, switch speed) of the one-switch profile of each joint (displacement
    ``d``, end speeds ``v0``, ``v1``, accelerations lambda ``bounds`` = lambda (e_+, e_-, c_+, c_-))
    that arrives at ``time_s`` (module docstring): lambda = 1 where the joint's own minimum time is
    ``time_s`` or more, else the smallest lambda in (0, 1] with a minimum time <= ``time_s``."""
    bang = recovery.bang_bang
    t1, vs1 = bang(d, v0, v1, *bounds)
    own = t1 >= time_s
    lo, hi = np.zeros_like(t1), np.ones_like(t1)
    for _ in range(iterations):
        lam = 0.5 * (lo + hi)
        late = ~(bang(d, v0, v1, *(lam * b for b in bounds))[0] <= time_s)
        lo, hi = np.where(late, lam, lo), np.where(late, hi, lam)
    lam = np.where(own, 1.0, hi)
    vs = np.where(own, vs1, bang(d, v0, v1, *(lam * b for b in bounds))[1])
    return np.maximum(np.maximum(np.abs(v0), np.abs(v1)), np.abs(vs)), lam, vs


def peak_joint_speeds(arm, p, u0, u1, time_s=None):
    """Peak joint speeds [rad/s] (``S + (2,)``: shoulder, elbow) of the approximated recovery of
    :func:`rcmodel.model.push.recovery.prepare`'d cases at hand speeds ``u0`` (release) and ``u1``
    (catch) [m/s], lasting ``time_s`` (default, and at least, the approximation's own
    T = max_j T_j); NaN where T is infinite (a catch speed the muscles cannot reach). Module
    docstring: max(|v_0|, |v_1|, |v_s|) of each joint's one-switch profile arriving at T."""
    u0, u1 = np.asarray(u0, float), np.asarray(u1, float)
    v0, v1 = p.a0 * u0[..., None], p.a1 * u1[..., None]
    bounds = recovery.joint_profiles(arm, p, v0, v1)[0]
    t_min = recovery.prepared_time(arm, p, u0, u1)
    T = t_min if time_s is None else np.maximum(np.asarray(time_s, float), t_min)
    with np.errstate(invalid="ignore"):
        peak = stretched_profile(p.d, v0, v1, bounds, T[..., None])[0]
    return np.where(np.isfinite(T)[..., None], peak, np.nan)


def recovery_peak_speeds(c, prep, v_release_m_s, v_catch_m_s, time_s):
    """:func:`peak_joint_speeds` [rad/s] of :func:`rcmodel.model.push.recovery.prepared_recovery`'s
    cases (push constants ``c``) at chair speeds ``v`` at release and catch [m/s], lasting
    ``time_s`` [s]: the catch speed held to the fastest matchable
    (:func:`rcmodel.model.push.recovery.catch_limit_m_s`) as there; a recovery longer than the
    arm's minimum (a waiting catch, the user's floor) stretches both joints' profiles."""
    v_lim = recovery.catch_limit_m_s(c.arm, prep) * (c.wheel_radius_m / c.rim_radius_m)
    v_c = np.minimum(np.asarray(v_catch_m_s, float), v_lim)
    return peak_joint_speeds(c.arm, prep, recovery.hand_speed_m_s(c, v_release_m_s),
                             recovery.hand_speed_m_s(c, v_c), time_s)


def recovery_joint_speeds(t, pos, c_i, r_i, v_release_m_s, v_catch_m_s, time_s):
    """The recovery's peak joint speeds [rad/s] (R, 2) after pushes of rows ``pos`` of the push
    terms ``t`` from catch node ``c_i`` to release node ``r_i``, at chair speeds ``v`` at release
    and at the next catch, lasting ``time_s``, by ``t.c.recovery_rule``: ``dynamics``
    :func:`recovery_peak_speeds`; ``joints`` and ``revolution`` the minimum-jerk ESTIMATE
    ``recovery_profile_factor`` (15/8) x |q_c - q_r| / T. NaN where T is not finite."""
    c = t.c
    pos, c_i, r_i = (np.asarray(a, int) for a in (pos, c_i, r_i))
    T = np.asarray(time_s, float)
    ok = np.isfinite(T)[:, None]
    if c.recovery_rule == "dynamics":
        prep = recovery.state_prepared(t, pos, c_i, r_i)
        out = recovery_peak_speeds(c, prep, v_release_m_s, v_catch_m_s, np.where(ok[:, 0], T, 1.0))
    else:
        out = c.recovery_profile_factor * np.abs(t.q[pos, 2 * r_i] - t.q[pos, 2 * c_i]) / T[:, None]
    return np.where(ok, out, np.nan)
