"""Test-only reference of the push-recovery sprint: the same race, push by push, with scipy's
solve_ivp and forces computed from scratch at every requested hand angle (no precomputed grid).

Used by tests/test_push_sprint.py and benchmarks/bench_push.py; not part of the package.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from rcmodel.model import race
from rcmodel.model.body import handforce, kinematics
from rcmodel.model.push import stroke
from rcmodel.model.push.sprint import simulate


def force_at(setup, params, shoulder, beta_rad, alpha_rad, v_m_s, model):
    """One arm's best admissible tangential force [N] at one hand angle, computed from scratch
    (Annex kinematics at that alpha, F = J^-T tau, the contact rule of
    :func:`rcmodel.model.push.stroke.force`): the reference's right-hand side."""
    kin = kinematics.for_setup(setup, np.array([shoulder[0]]), np.array([shoulder[1]]),
                               beta_rad=np.array([beta_rad]), inc_form=params.inc_form,
                               alpha_rad=np.array([alpha_rad]),
                               shoulder_x=getattr(params, "shoulder_x", "forward"))
    geo = handforce.geometry(kin, arm_length_m=setup.athlete.arm_length_m,
                             forearm_length_m=setup.athlete.forearm_length_m, beta_rad=[beta_rad])
    q = np.stack([kin.delta, np.pi - kin.gamma], -1)
    iso = np.stack([np.stack([model.torque(2 * j + d, q[..., j], 0.0) for d in (0, 1)], -1)
                    for j in (0, 1)], -2)
    base = stroke.terms(setup, params, shoulder[0], shoulder[1], beta_rad=beta_rad,
                           torque_model=model)
    one = dataclasses.replace(base, shape=(1,), n_nodes=np.array([1]), alpha_deg=np.zeros((1, 1)),
                              a=geo.a, b=geo.b, q=q, iso=iso)
    return float(stroke.force(one, np.array([[v_m_s]])).f_t_N[0, 0])


def reference_race(setup, params, pelvis_x_m, pelvis_y_m, distance_m=100.0, *, torso_rule=None,
                   rtol=1e-8, pushes=None) -> dict:
    """The race of :func:`simulate` re-integrated in time with ``solve_ivp`` (RK45), push by push.

    The decisions (torso angle, catch, release, recovery time of each push) are those of
    :func:`simulate` (or the table ``pushes`` of a :class:`PushSprintResult`); the dynamics are
    integrated independently: while pushing
    dv/dt = (n F_t(alpha_c - theta, v) R_rim / R_wheel - F_res(v)) / M, d theta/dt = v / R_wheel,
    with F_t computed from the kinematics at each requested alpha (no precomputed grid); the push
    ends at the release angle (an event), then dv/dt = -F_res(v) / M for the recovery time; the
    finish is an event on the distance. Returns ``{"t_<L>m_s", "v_finish_m_s", "pushes"}``.
    Slow (a Python right-hand side); a test and benchmark reference.
    """
    from scipy.integrate import solve_ivp

    if pushes is None:
        res = simulate(setup, params, pelvis_x_m, pelvis_y_m, distance_m, torso_rule=torso_rule)
        if not res.ok:
            return {"reason": res.reason}
        pushes = res.pushes
    L = race.check_distance(distance_m)
    c = stroke.constants(setup, params)
    model = stroke.arm_torque_model(setup, params)
    rw, rr, m = c.wheel_radius_m, c.rim_radius_m, c.mass_kg
    t_now = x_now = v_now = 0.0

    def resist(v):
        return c.f0_N + c.f2_N_s2_m2 * v * v

    for _, p in pushes.iterrows():
        beta = np.deg2rad(p["beta_deg"])
        sx, sy = kinematics.shoulder_from_pelvis(pelvis_x_m, pelvis_y_m, beta,
                                                 setup.athlete.torso_length_m)
        shoulder = (float(sx), float(sy))
        a0 = np.deg2rad(p["catch_deg"])
        arc = np.deg2rad(p["contact_arc_deg"])

        def push_rhs(_t, y, a0=a0, shoulder=shoulder, beta=beta):
            th, x, v = y
            f = force_at(setup, params, shoulder, beta, a0 - th, max(v, 0.0), model)
            return [v / rw, v, (c.arms * f * rr / rw - resist(v)) / m]

        def released(_t, y, arc=arc):
            return y[0] - arc
        released.terminal, released.direction = True, 1

        def line(_t, y):
            return y[1] - L
        line.terminal, line.direction = True, 1

        sol = solve_ivp(push_rhs, (t_now, t_now + 60.0), [0.0, x_now, v_now], events=(released, line),
                        rtol=rtol, atol=1e-10, max_step=0.05)
        t_now, (_, x_now, v_now) = float(sol.t[-1]), sol.y[:, -1]
        if sol.t_events[1].size:
            return {race.time_key(L): t_now, "v_finish_m_s": float(v_now), "pushes": int(p["push"])}
        def line_coast(_t, y):
            return y[0] - L
        line_coast.terminal, line_coast.direction = True, 1

        sol = solve_ivp(lambda _t, y: [y[1], -resist(y[1]) / m],
                        (t_now, t_now + p["recovery_time_s"]), [x_now, v_now],
                        events=line_coast, rtol=rtol, atol=1e-10)
        t_now, (x_now, v_now) = float(sol.t[-1]), sol.y[:, -1]
        if sol.t_events[0].size:
            return {race.time_key(L): t_now, "v_finish_m_s": float(v_now), "pushes": int(p["push"])}
    return {race.time_key(L): np.inf, "v_finish_m_s": float(v_now), "pushes": len(pushes)}
