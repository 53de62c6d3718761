"""The recovery from the arm's own dynamics: the minimum-time return of the hand to the rim.

Between release and catch the hands are off the rims; the arm is the two-link chain of
:mod:`rcmodel.model.body.armdynamics` (masses, centres of mass and inertias of
:mod:`rcmodel.model.body.inertia`, de Leva 1996), shoulder fixed, driven by the same maximal joint
torques as the push (:func:`rcmodel.model.push.stroke.arm_torque_model`, one arm), in both
directions: a joint turning the way its torque acts gives at most its concentric torque at that
speed, against its motion at most its eccentric bound (:func:`rcmodel.model.body.handforce.torque_bounds`,
the push's own rule). The recovery time is the solution of

.. math:: \\min T \\quad\\text{s.t.}\\quad M(q)\\ddot q + h(q, \\dot q) + G(q) = \\tau,\\quad
          \\tau_{lo}(q, \\dot q) \\le \\tau \\le \\tau_{hi}(q, \\dot q),\\quad q_{lo} \\le q \\le q_{hi},

.. math:: (q, \\dot q)(0) = (q_r, a_r u_r),\\qquad (q, \\dot q)(T) = (q_c, a_c u_c),

from the release state (the hand moving with the rim: the joint speeds are a = dq/ds at the release,
times the rim's speed at the hand u_r = v_r R_rim / R_wheel) to the catch state.

**Catch rule (``catch_rule: matched``, our choice).** The hand arrives on the rim at the catch
angle moving with the rim, u_c = v_c R_rim / R_wheel with v_c the chair's speed at the catch: no
impact and no braking force at contact. Measured: hand speeds at contact of 7.2-9.3 m/s (Lewis et al.
2018, frame and chair speed not stated), a braking tangential force down to -78 N early in the push
at speed (Chenier et al. 2020) and the peak hand speed at the end of the recovery (Wang et al. 1995):
racers arrive somewhat faster or slower than the rim. A mismatch would need a contact (impact)
model the data do not give; the matched catch is the mismatch-free limit and is stated with every
result (``catch_rule`` in the JSON), and the hand's speed at the catch is reported in both the
chair's and the ground's frame.

Solved two ways:

:func:`solve` (full)
    direct collocation (Hermite-Simpson, compressed form, ``n`` intervals on a free final time;
    Betts 2010, Practical Methods for Optimal Control, ch. 4) with scipy's SLSQP. The torques are
    written tau = tau_lo + s (tau_hi - tau_lo) with activations 0 <= s <= 1 at the nodes and
    midpoints, so that the torque limits and the joint limits are simple bounds; the constraint
    Jacobian is a forward difference evaluated in one vectorised batch. The answer is checked by
    re-integrating its controls with ``solve_ivp`` (``end_error``).
:func:`approx_time` (fast, for maps and races)
    each joint on its own, time-optimal between its two boundary states with one switch of its
    torque (bang-bang, closed form, :func:`bang_bang`): the inertia M_jj it meets when the
    other joint is held, gravity and the isometric torques at the mean pose, braking segments at
    the eccentric bound, speeding-up segments with the velocity factor at half their top speed;
    T = max over the joints. Its error against :func:`solve` is measured by
    :func:`rcmodel.studies.rhythm.approximation_error` and stated in the book and in
    :data:`APPROX_ERROR_BOUND` (tested): on 24 cases (21 solved) it is 0.80-1.43 times the full
    solution, median 1.14, RMS error 20 %, mostly longer (it neglects the joints' coupling, which
    the full solution exploits); it is not a bound either way.

Not modelled: the trunk's motion, the arm's abduction and the shoulder's 3-D motion (the recovery
arc of real racers leaves the wheel's plane), the hand's clearance from the wheel, the wrist.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from rcmodel.model.body import armdynamics, handforce, inertia
from rcmodel.model.push.coasting import coast_down_time

CATCH_RULES = ("matched",)
#: Collocation intervals of :func:`solve`.
N_INTERVALS = 16
#: Joint speeds are scaled by this in the collocation's unknowns [rad/s].
W_SCALE = 10.0
#: Largest relative error of :func:`approx_time` against :func:`solve` over the measured cases
#: (:func:`rcmodel.studies.rhythm.approximation_error`, ``data/reference/recovery_approximation.csv``:
#: 21 of 24 cases solved, approx / full 0.80-1.43, median 1.14, RMS error 20 %); tests hold the
#: approximation to it.
APPROX_ERROR_BOUND = 0.45


@dataclass(frozen=True)
class Arm:
    """Everything the recovery needs about one arm: link inertia, torque model, velocity scale
    (as in the push), joint limits (q_lo, q_hi) [rad] in (shoulder, elbow flexion) and g."""

    inertia: inertia.ArmInertia
    model: object
    velocity_scale: float
    q_lo: tuple
    q_hi: tuple
    g_m_s2: float = 9.81

    @functools.cached_property
    def speed_caps(self):
        """Per actuator, the joint speed [rad/s] where its velocity factor
        T(q_ref, k omega) / T(q_ref, 0) falls to 0.02 (k the velocity scale): the fastest speed the
        approximation lets a joint reach."""
        u = np.linspace(0.0, 60.0, 6001)
        out = []
        for act in range(4):
            q_ref = _reference_angle(self.model, act)
            f = (np.asarray(self.model.torque(act, q_ref, self.velocity_scale * u), float)
                 / float(self.model.torque(act, q_ref, 0.0)))
            out.append(float(u[np.argmax(f < 0.02)] if (f < 0.02).any() else u[-1]))
        return tuple(out)

    @functools.cached_property
    def speed_caps_by_direction(self):
        """(flexion caps, extension caps) [rad/s], each (shoulder, elbow): :attr:`speed_caps`
        as the per-joint arrays the approximation compares against."""
        caps = self.speed_caps
        return np.array([caps[0], caps[2]]), np.array([caps[1], caps[3]])

    @functools.cached_property
    def velocity_factor_terms(self):
        """Per direction k (0 flexion, 1 extension) the velocity factor's (b, c), each
        (shoulder, elbow), of a separable torque model (None otherwise)."""
        m = self.model
        if not m.separable:
            return None
        return tuple((m.vf_b[np.array([k, 2 + k])], m.vf_c[np.array([k, 2 + k])]) for k in (0, 1))


def _reference_angle(model, actuator):
    """An angle at which the torque model is strong (the velocity factor's reference)."""
    if getattr(model, "angle_params", None) is not None:
        p = model.angle_params[actuator]
        return float(p[1] if model.angle_kind == "cosine" else p[0])
    angles = model.table[actuator][0]
    return float(0.5 * (angles[0] + angles[-1]))


def arm_for(setup, params, model) -> Arm:
    """The :class:`Arm` of an athlete file and parameter set, with the push's torque ``model``."""
    lim = setup.limits
    s_lo, s_hi = np.deg2rad(lim.shoulder_deg)
    g_lo, g_hi = np.deg2rad(lim.elbow_deg)
    return Arm(inertia=inertia.for_setup(setup), model=model,
               velocity_scale=float(params.velocity_scale),
               q_lo=(float(s_lo), float(np.pi - g_hi)), q_hi=(float(s_hi), float(np.pi - g_lo)),
               g_m_s2=float(setup.environment.gravity_m_s2))


def torque_limits(arm: Arm, q, w):
    """(tau_lo, tau_hi) [N m], ``S + (2,)``, at joint angles q and speeds w (flexion positive)."""
    q, w = np.asarray(q, float), np.asarray(w, float)
    m = arm.model
    sp = arm.velocity_scale * np.abs(w)
    iso = np.stack([np.stack([m.torque(2 * j + d, q[..., j], 0.0) for d in (0, 1)], -1)
                    for j in (0, 1)], -2)
    conc = np.stack([np.stack([m.torque(2 * j + d, q[..., j], sp[..., j]) for d in (0, 1)], -1)
                     for j in (0, 1)], -2)
    return handforce.torque_bounds(iso, conc, w)


# ------------------------------------------------------------------------------------------
# full solution: Hermite-Simpson collocation, SLSQP
# ------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Solution:
    """One minimum-time recovery: ``time_s``; node times ``t_s`` (n+1,), ``q_rad``, ``w_rad_s``
    (n+1, 2), activations ``s`` (2n+1, 2: nodes and midpoints), torques ``tau_Nm`` at the nodes,
    ``success`` (SLSQP converged), ``end_error`` (max |state error| at T when the controls are
    re-integrated with solve_ivp [rad, rad/s])."""

    time_s: float
    t_s: np.ndarray
    q_rad: np.ndarray
    w_rad_s: np.ndarray
    s: np.ndarray
    tau_Nm: np.ndarray
    success: bool
    message: str
    end_error: float


def _rhs(arm, beta, x, s):
    """d/dt of the scaled state (q, w / W_SCALE) for activations s (any leading shape)."""
    q, w = x[..., :2], x[..., 2:] * W_SCALE
    lo, hi = torque_limits(arm, q, w)
    tau = lo + s * (hi - lo)
    acc = armdynamics.acceleration(q, w, tau, arm.inertia, beta, arm.g_m_s2)
    return np.concatenate([w, acc / W_SCALE], -1)


def _split(z, n):
    nx = 4 * (n + 1)
    x = z[..., :nx].reshape(z.shape[:-1] + (n + 1, 4))
    s = z[..., nx:nx + 2 * (2 * n + 1)].reshape(z.shape[:-1] + (2 * n + 1, 2))
    return x, s, z[..., -1]


def _constraints(arm, beta, z, n, x0, x1):
    x, s, T = _split(z, n)
    h = (T / n)[..., None, None]
    f = _rhs(arm, beta, x, s[..., ::2, :])
    xa, xb, fa, fb = x[..., :-1, :], x[..., 1:, :], f[..., :-1, :], f[..., 1:, :]
    xm = 0.5 * (xa + xb) + h / 8 * (fa - fb)
    fm = _rhs(arm, beta, xm, s[..., 1::2, :])
    d = xb - xa - h / 6 * (fa + 4 * fm + fb)
    lead = z.shape[:-1]
    return np.concatenate([d.reshape(lead + (-1,)), x[..., 0, :] - x0, x[..., -1, :] - x1], -1)


def _hermite(q0, w0, q1, w1, T, t):
    """Cubic Hermite q(t), w(t) between two states (the collocation's first guess)."""
    r = (t / T)[:, None]
    h00, h10, h01, h11 = 2 * r**3 - 3 * r**2 + 1, r**3 - 2 * r**2 + r, -2 * r**3 + 3 * r**2, r**3 - r**2
    q = h00 * q0 + h10 * T * w0 + h01 * q1 + h11 * T * w1
    d00, d10, d01, d11 = 6 * r**2 - 6 * r, 3 * r**2 - 4 * r + 1, -6 * r**2 + 6 * r, 3 * r**2 - 2 * r
    w = (d00 * q0 + d10 * T * w0 + d01 * q1 + d11 * T * w1) / T
    return q, w


def solve(arm: Arm, beta_rad, q0, w0, q1, w1, *, n=N_INTERVALS, guess_s=None, maxiter=300,
          check=True) -> Solution:
    """The minimum-time recovery of one case (module docstring); angles [rad], speeds [rad/s]."""
    from scipy.optimize import minimize

    q0, w0, q1, w1 = (np.asarray(v, float).reshape(2) for v in (q0, w0, q1, w1))
    beta = float(beta_rad)
    T0 = float(guess_s) if guess_s is not None else float(
        approx_time(arm, beta, q0[None], w0[None], q1[None], w1[None])[0])
    T0 = min(max(T0, 0.05), 2.0)
    tn = np.linspace(0.0, T0, n + 1)
    qg, wg = _hermite(q0, w0, q1, w1, T0, tn)
    lo_q, hi_q = np.array(arm.q_lo), np.array(arm.q_hi)
    qg = np.clip(qg, lo_q, hi_q)
    x_guess = np.concatenate([qg, wg / W_SCALE], 1)
    z0 = np.concatenate([x_guess.ravel(), np.full(2 * (2 * n + 1), 0.5), [T0]])
    x0 = np.concatenate([q0, w0 / W_SCALE])
    x1 = np.concatenate([q1, w1 / W_SCALE])
    w_cap = 40.0 / W_SCALE
    bx = np.tile(np.r_[lo_q, -w_cap, -w_cap], n + 1), np.tile(np.r_[hi_q, w_cap, w_cap], n + 1)
    # the boundary states themselves may sit a hair outside the limits (the push's grid)
    bx[0][:4], bx[1][:4] = np.minimum(bx[0][:4], x0), np.maximum(bx[1][:4], x0)
    bx[0][-4:], bx[1][-4:] = np.minimum(bx[0][-4:], x1), np.maximum(bx[1][-4:], x1)
    ns = 2 * (2 * n + 1)
    lb = np.r_[bx[0], np.zeros(ns), 0.01]
    ub = np.r_[bx[1], np.ones(ns), 3.0]
    z0 = np.clip(z0, lb, ub)
    nz = z0.size
    eps = 1e-7

    def cons(z):
        return _constraints(arm, beta, z, n, x0, x1)

    def jac(z):
        zz = z[None, :] + eps * np.eye(nz)
        return ((_constraints(arm, beta, zz, n, x0, x1) - cons(z)[None, :]) / eps).T

    e_t = np.zeros(nz)
    e_t[-1] = 1.0
    res = minimize(lambda z: z[-1], z0, jac=lambda z: e_t, method="SLSQP",
                   bounds=list(zip(lb, ub, strict=True)),
                   constraints=[{"type": "eq", "fun": cons, "jac": jac}],
                   options={"maxiter": maxiter, "ftol": 1e-10})
    x, s, T = _split(res.x, n)
    T = float(T)
    tn = np.linspace(0.0, T, n + 1)
    q, w = x[:, :2], x[:, 2:] * W_SCALE
    lo, hi = torque_limits(arm, q, w)
    tau = lo + s[::2] * (hi - lo)
    feasible = float(np.max(np.abs(cons(res.x)))) < 1e-6
    err = _reintegrate(arm, beta, x0, x1, s, T, n) if check else np.nan
    return Solution(time_s=T, t_s=tn, q_rad=q, w_rad_s=w, s=s, tau_Nm=tau,
                    success=bool(res.success and feasible), message=str(res.message),
                    end_error=err)


def _reintegrate(arm, beta, x0, x1, s, T, n):
    """Max |end state - catch state| [rad, rad/s] with the activations interpolated (piecewise
    quadratic through node, midpoint, node) and the dynamics integrated by solve_ivp."""
    from scipy.integrate import solve_ivp

    ts = np.linspace(0.0, T, 2 * n + 1)

    def act(t):
        k = min(int(t / T * n), n - 1)
        r = t / (T / n) - k
        a, m, b = s[2 * k], s[2 * k + 1], s[2 * k + 2]
        return a * (1 - r) * (1 - 2 * r) + 4 * m * r * (1 - r) + b * r * (2 * r - 1)

    sol = solve_ivp(lambda t, x: _rhs(arm, beta, x, np.clip(act(t), 0, 1)), (0.0, T), x0,
                    rtol=1e-9, atol=1e-10, t_eval=ts[-1:])
    d = sol.y[:, -1] - x1
    return float(np.max(np.abs(np.r_[d[:2], d[2:] * W_SCALE])))


# ------------------------------------------------------------------------------------------
# fast approximation: each joint alone, bang-bang, eccentric and concentric segments, closed form
# ------------------------------------------------------------------------------------------

def bang_bang(d, v0, v1, e_pos, e_neg, c_pos, c_neg):
    """Minimum time [s] of one joint from speed v0 to v1 over the displacement d, one switch of the
    torque between its two bounds, with constant accelerations per segment: braking a motion in +
    (eccentric extensors) at e_pos, braking a motion in - (eccentric flexors) at e_neg, speeding up
    in + (concentric flexors) at c_pos, in - (concentric extensors) at c_neg (all > 0).

    Down first (the switch speed v_s below both ends): with P = max(v, 0), N = min(v, 0) at each end,
    for v_s <= 0,

    .. math:: d = \\frac{P_0^2}{2e_+} + \\frac{N_0^2}{2c_-} + \\frac{N_1^2}{2e_-} + \\frac{P_1^2}{2c_+}
              - v_s^2 \\Big(\\frac{1}{2c_-} + \\frac{1}{2e_-}\\Big),

    for v_s >= 0: d = (v0^2 - v_s^2)/(2 e_+) + (v1^2 - v_s^2)/(2 c_+); up first the mirror image.
    The smallest time over the admissible branches (one is admissible for any (d, v0, v1)).
    Returns ``(time, switch speed)``.
    """
    ep, en, cp, cn = 1.0 / e_pos, 1.0 / e_neg, 1.0 / c_pos, 1.0 / c_neg
    p0, n0, p1, n1 = np.maximum(v0, 0), np.minimum(v0, 0), np.maximum(v1, 0), np.minimum(v1, 0)
    p0s, n0s, p1s, n1s = p0 * p0, n0 * n0, p1 * p1, n1 * n1
    lo, hi = np.minimum(v0, v1), np.maximum(v0, v1)
    dd = 2.0 * d
    with np.errstate(invalid="ignore", divide="ignore"):
        # down first, v_s <= 0
        vs = -np.sqrt((p0s * ep + n0s * cn + n1s * en + p1s * cp - dd) / (cn + en))
        t = p0 * ep + (n0 - vs) * cn + (n1 - vs) * en + p1 * cp
        ok = vs <= np.minimum(lo, 0)
        best, best_vs = np.where(ok, t, np.inf), np.where(ok, vs, 0.0)
        # down first, 0 <= v_s <= both ends
        vs = np.sqrt((v0 * v0 * ep + v1 * v1 * cp - dd) / (ep + cp))
        t = (v0 - vs) * ep + (v1 - vs) * cp
        use = (vs <= lo) & (t < best)
        best, best_vs = np.where(use, t, best), np.where(use, vs, best_vs)
        # up first, v_s >= 0
        vs = np.sqrt((dd + n0s * en + p0s * cp + p1s * ep + n1s * cn) / (cp + ep))
        t = (vs - p0) * cp + (vs - p1) * ep - n0 * en - n1 * cn
        use = (vs >= np.maximum(hi, 0)) & (t < best)
        best, best_vs = np.where(use, t, best), np.where(use, vs, best_vs)
        # up first, both ends <= v_s <= 0
        vs = -np.sqrt((dd + v0 * v0 * en + v1 * v1 * cn) / (en + cn))
        t = (vs - v0) * en + (vs - v1) * cn
        use = (vs >= hi) & (t < best)
        best, best_vs = np.where(use, t, best), np.where(use, vs, best_vs)
    return best, best_vs


_ACTUATORS = np.array([[0, 1], [2, 3]])      # [joint, flexion|extension]


@dataclass(frozen=True)
class Prepared:
    """The speed-independent part of :func:`approx_time` for many cases (arrays ``S + (2,)`` per
    joint, ``iso`` ``S + (2, 2)``): displacement ``d``, joint rotation per unit of hand speed at
    release ``a0`` and catch ``a1`` (w = a u), the joint's inertia with the other joint held, gravity
    and the angle torques at the mean pose ``qm``."""

    d: np.ndarray
    a0: np.ndarray
    a1: np.ndarray
    inertia: np.ndarray
    grav: np.ndarray
    iso: np.ndarray
    qm: np.ndarray

    def take(self, index) -> Prepared:
        return Prepared(*(getattr(self, f)[index] for f in
                          ("d", "a0", "a1", "inertia", "grav", "iso", "qm")))


def prepare(arm: Arm, beta_rad, q0, q1, a0, a1) -> Prepared:
    """:class:`Prepared` terms of cases from release pose q0 to catch pose q1 (``S + (2,)``); torso
    ``beta_rad`` broadcast against ``S``."""
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    qm = 0.5 * (q0 + q1)
    m = armdynamics.mass_matrix(qm, arm.inertia)
    inertia_j = np.stack([m[..., 0, 0], m[..., 1, 1]], -1)      # the other joint held
    grav = armdynamics.gravity(qm, arm.inertia, np.asarray(beta_rad, float), arm.g_m_s2)
    model = arm.model
    if model.separable:       # the angle torques in one call: actuators [[0, 1], [2, 3]]
        iso = model.angle_torque(_ACTUATORS, qm[..., None])
    else:
        iso = np.stack([np.stack([model.torque(2 * j + k, qm[..., j], 0.0) for k in (0, 1)], -1)
                        for j in (0, 1)], -2)
    return Prepared(d=q1 - q0, a0=np.asarray(a0, float), a1=np.asarray(a1, float),
                    inertia=inertia_j, grav=grav, iso=iso, qm=qm)


def _concentric(arm, p: Prepared, k, speed):
    """Concentric torque of both joints in direction k (0 flexion, 1 extension) at the joint
    speeds ``speed`` (``S + (2,)``)."""
    model = arm.model
    w = arm.velocity_scale * speed
    terms = arm.velocity_factor_terms
    if terms is not None:
        b, c = terms[k]
        f = np.maximum(0.0, (1 + b * w) / (1 + c * w))
        return p.iso[..., k] * f
    return np.stack([model.torque(2 * j + k, p.qm[..., j], w[..., j]) for j in (0, 1)], -1)


def prepared_time(arm: Arm, p: Prepared, u0, u1, passes=2):
    """:func:`approx_time` from :func:`prepare`'d cases at hand speeds ``u0`` (release) and ``u1``
    (catch) [m/s] (broadcast against the cases' shape ``S``); both joints at once (last axis)."""
    u0, u1 = np.asarray(u0, float)[..., None], np.asarray(u1, float)[..., None]
    v1 = p.a1 * u1
    _, t, _ = joint_profiles(arm, p, p.a0 * u0, v1, passes)
    cap_p, cap_n = arm.speed_caps_by_direction
    t = np.where((v1 > cap_p) | (v1 < -cap_n), np.inf, t)
    return t.max(-1)


def joint_profiles(arm: Arm, p: Prepared, v0, v1, passes=2):
    """Each joint's one-switch profile of :func:`approx_time` between joint speeds ``v0``
    (release) and ``v1`` (catch) [rad/s] (``S + (2,)``): ``(bounds, T_j, v_s)``, the bounds
    (e_+, e_-, c_+, c_-) [rad/s^2] (braking a flexion, braking an extension, speeding up either
    way; :func:`bang_bang`), the joint's minimum time and its switch speed."""
    d, inert, g = p.d, p.inertia, p.grav
    floor = 1e-3
    ecc = handforce.ECCENTRIC_FACTOR
    e_pos = np.maximum((ecc * p.iso[..., 1] + g) / inert, floor)     # braking a flexion
    e_neg = np.maximum((ecc * p.iso[..., 0] - g) / inert, floor)     # braking an extension
    cap_p, cap_n = arm.speed_caps_by_direction
    hi, lo = np.maximum(v0, v1), np.minimum(v0, v1)
    # concentric segments: the velocity factor at half the segment's top speed (fixed point)
    top_pos, top_neg = np.maximum(hi, 0.0), np.maximum(-lo, 0.0)
    for k in range(passes):
        top_pos, top_neg = np.minimum(top_pos, cap_p), np.minimum(top_neg, cap_n)
        c_pos = np.maximum((_concentric(arm, p, 0, 0.5 * top_pos) - g) / inert, floor)
        c_neg = np.maximum((_concentric(arm, p, 1, 0.5 * top_neg) + g) / inert, floor)
        t, vs = bang_bang(d, v0, v1, e_pos, e_neg, c_pos, c_neg)
        if k == passes - 1:
            break
        # the next pass: halfway to this pass's top speeds (damped fixed point)
        top_pos = 0.5 * (top_pos + np.maximum(np.maximum(hi, vs), 0.0))
        top_neg = 0.5 * (top_neg + np.maximum(-np.minimum(lo, vs), 0.0))
    return (e_pos, e_neg, c_pos, c_neg), t, vs


def catch_limit_m_s(arm: Arm, p: Prepared):
    """The fastest hand speed [m/s] at which the catch of :func:`prepare`'d cases can be matched:
    every joint's catch speed a_1 u within its cap (:attr:`Arm.speed_caps`, flexion for a_1 > 0,
    extension for a_1 < 0)."""
    return rate_limit_m_s(arm, p.a1)


def rate_limit_m_s(arm: Arm, a1):
    """:func:`catch_limit_m_s` from the catch's joint rates ``a1`` = dq/ds (``S + (2,)``) [rad/m]."""
    cap_p, cap_n = arm.speed_caps_by_direction
    cap = np.where(a1 >= 0, cap_p, cap_n)
    with np.errstate(divide="ignore"):
        return (cap / np.abs(a1)).min(-1)


def approx_time(arm: Arm, beta_rad, q0, w0, q1, w1):
    """The fast recovery time [s] of many cases (``q*``, ``w*`` shape ``S + (2,)``, beta
    broadcast against ``S``; module docstring); inf where the catch asks a joint for a speed its
    muscles cannot reach (velocity factor below 0.02, :attr:`Arm.speed_caps`).

    Per joint (:func:`bang_bang`): the inertia it meets when the other joint is held,
    I_j = M_jj, gravity G_j and the isometric torques at the mean pose
    q_m; braking segments (the joint slowing down) at the eccentric bound, (E T_iso -+ G_j) / I_j;
    speeding-up segments at the concentric torque with the velocity factor at half the segment's
    top speed (a damped fixed point, ``passes`` evaluations, the top speeds held below the caps);
    T = max over the joints.
    """
    p = prepare(arm, beta_rad, q0, q1, w0, w1)
    return prepared_time(arm, p, 1.0, 1.0)


# ------------------------------------------------------------------------------------------
# the push model's release and catch (rows and nodes of rcmodel.model.push.stroke.PushTerms)
# ------------------------------------------------------------------------------------------

def recovery_time_s(q_release_rad, q_catch_rad, c, *, w_release_rad_s=None,
                    w_catch_rad_s=None, beta_rad=None):
    """The recovery's duration [s] by ``c.recovery_rule`` (the push model's
    :class:`rcmodel.model.push.stroke.Constants`), never below the user's floor ``recovery_min_s``
    (0 by default).

    ``dynamics``: the arm's minimum-time return from the release state (q_r, w_r) to the catch
    state (q_c, w_c) (:func:`rcmodel.model.push.approx_time`; torso ``beta_rad``);
    ``joints``: k max_j |q_j(catch) - q_j(release)| / omega_j. ``q_*``, ``w_*``: ``S + (2,)``
    (shoulder, elbow).
    """
    if c.recovery_rule == "dynamics":
        t = approx_time(c.arm, beta_rad, q_release_rad, w_release_rad_s, q_catch_rad,
                                 w_catch_rad_s)
        return np.maximum(c.recovery_min_s, t)
    dq = np.abs(np.asarray(q_catch_rad) - np.asarray(q_release_rad))
    per_joint = c.recovery_profile_factor * dq / np.asarray(c.recovery_speed_rad_s)
    return np.maximum(c.recovery_min_s, per_joint.max(-1))


def hand_speed_m_s(c, v_m_s):
    """The rim's speed at the hand, u = v R_rim / R_wheel [m/s] (chair frame)."""
    return np.asarray(v_m_s, float) * (c.rim_radius_m / c.wheel_radius_m)


def state_recovery(t, pos, c_i, r_i, v_release_m_s, v_catch_m_s=None):
    """Recovery time [s] of rows ``pos`` (flat positions of ``t``), from release node ``r_i`` at
    chair speed ``v_release_m_s`` to catch node ``c_i`` at ``v_catch_m_s`` (default: the release
    speed), the hand moving with the rim at both ends (catch rule ``matched``,
    module docstring). Broadcasts ``pos`` against the node arrays."""
    c = t.c
    pos = np.asarray(pos)
    if c.recovery_rule != "dynamics":
        return recovery_time_s(t.q[pos, 2 * np.asarray(r_i)], t.q[pos, 2 * np.asarray(c_i)], c)
    return prepared_recovery(c, state_prepared(t, pos, c_i, r_i), v_release_m_s, v_catch_m_s)


def state_prepared(t, pos, c_i, r_i) -> Prepared:
    """The speed-free part of the ``dynamics`` recovery from release node ``r_i`` to catch node
    ``c_i`` of rows ``pos`` (:func:`prepare`; broadcast)."""
    pos, c_i, r_i = np.asarray(pos), 2 * np.asarray(c_i), 2 * np.asarray(r_i)
    return prepare(t.c.arm, t.beta_rad[pos], t.q[pos, r_i], t.q[pos, c_i], t.a[pos, r_i],
                            t.a[pos, c_i])


def prepared_recovery(c, prep: Prepared, v_release_m_s, v_catch_m_s=None):
    """The ``dynamics`` recovery time [s] of :func:`state_prepared` cases at chair speeds ``v``
    at release and catch (default: the release speed), with the user's floor.

    The catch is matched (``catch_rule`` matched), so the hand cannot catch before the coasting
    chair has slowed to the fastest speed the arm can match there (:func:`catch_limit_m_s`,
    v_lim): T = max(T_arm(v_r, min(v_c, v_lim)), the coasting time from v_r down to v_lim (0 when
    v_r <= v_lim)). (A caller iterating on v_c, as the sprint does, may pass a v_c below v_lim
    while v_r is above it: the wait still holds.)
    """
    v_r = np.asarray(v_release_m_s, float)
    v_c = v_r if v_catch_m_s is None else np.asarray(v_catch_m_s, float)
    k = c.rim_radius_m / c.wheel_radius_m
    v_lim = catch_limit_m_s(c.arm, prep) / k
    v_c = np.minimum(v_c, v_lim)
    t = prepared_time(c.arm, prep, hand_speed_m_s(c, v_r), hand_speed_m_s(c, v_c))
    t_wait = coast_down_time(v_r, v_lim, mass_kg=c.mass_kg, f0_N=c.f0_N, f2_N_s2_m2=c.f2_N_s2_m2)
    return np.maximum(c.recovery_min_s, np.maximum(t, t_wait))




def pair_prepared(t, c_i, r_i, rows=None) -> Prepared:
    """The speed-free part of the ``dynamics`` recovery of candidate pairs (P, Q) of rows
    ``rows`` (default all) (:func:`prepare`)."""
    rows = np.arange(t.q.shape[0])[:, None] if rows is None else np.asarray(rows)[:, None]
    return prepare(t.c.arm, t.beta_rad[rows], t.q[rows, 2 * r_i], t.q[rows, 2 * c_i],
                            t.a[rows, 2 * r_i], t.a[rows, 2 * c_i])


#: Chair speeds [m/s] at which the decisions' recovery times are evaluated, then drawn as a line
#: in the speed by :func:`speed_line`.
FIT_SPEEDS_M_S = (3.0, 7.0)
#: Pairs per block of :func:`speed_line` (its temporaries stay in the CPU cache).
LINE_CHUNK = 4096


def speed_line(t, c_i, r_i, ok):
    """(T_0, T_1, v_lim) per grid pair: the ``dynamics`` recovery at constant chair speed v as
    T_0 + T_1 v through its values at :data:`FIT_SPEEDS_M_S` (below the pair's fastest matchable
    catch speed v_lim: there at 95 % of v_lim and half of that; inf above v_lim), for the searches
    over many candidate pairs (the sprint's decisions, the cruise's coarse scan; the chosen pair's
    own recovery is then computed in full). ``t``: push terms, pairs (P, Q), ``ok`` their mask;
    :func:`pair_lines` for a flat list of pairs."""
    i, j = np.nonzero(ok)                                  # the real pairs only
    t0, t1, lim = np.full(ok.shape, np.inf), np.zeros(ok.shape), np.full(ok.shape, -np.inf)
    t0[i, j], t1[i, j], lim[i, j] = pair_lines(t, i, c_i[i, j], r_i[i, j])
    return t0, t1, lim


def pair_lines(t, rows, c_i, r_i):
    """:func:`speed_line`'s (T_0, T_1, v_lim) of flat pairs: rows ``rows`` of ``t``, catch nodes
    ``c_i``, release nodes ``r_i`` (1-D), in blocks of :data:`LINE_CHUNK` (the same values in any
    grouping: every operation is element by element)."""
    n = np.size(rows)
    t0, t1, lim = np.empty(n), np.empty(n), np.empty(n)
    for a in range(0, n, LINE_CHUNK):           # in blocks that stay in the cache
        s = slice(a, a + LINE_CHUNK)
        t0[s], t1[s], lim[s] = prepared_lines(t.c, state_prepared(t, rows[s], c_i[s], r_i[s]))
    return t0, t1, lim


def prepared_lines(c, prep: Prepared):
    """:func:`speed_line`'s (T_0, T_1, v_lim) of :func:`prepare`'d pairs (push constants ``c``)."""
    v_lim = catch_limit_m_s(c.arm, prep) * (c.wheel_radius_m / c.rim_radius_m)
    v_b = np.minimum(FIT_SPEEDS_M_S[1], 0.95 * v_lim)
    v_a = np.minimum(FIT_SPEEDS_M_S[0], 0.5 * v_b)
    u = hand_speed_m_s(c, np.stack([v_a, v_b]))             # both speeds in one call
    t_a, t_b = prepared_time(c.arm, prep, u, u)
    with np.errstate(invalid="ignore", divide="ignore"):
        slope = np.where(v_b > v_a, (t_b - t_a) / (v_b - v_a), 0.0)
    return t_a - slope * v_a, slope, v_lim


def pair_limits_m_s(t, rows, c_i):
    """The fastest matchable chair speed [m/s] at catch nodes ``c_i`` of rows ``rows`` (flat):
    :func:`catch_limit_m_s` from the push terms' joint rates alone (no other recovery term)."""
    c = t.c
    return rate_limit_m_s(c.arm, t.a[rows, 2 * np.asarray(c_i)]) * (
        c.wheel_radius_m / c.rim_radius_m)


def pair_recovery(t, c_i, r_i, v_m_s=None, *, prep=None):
    """Recovery time of candidate pairs (P, Q) at chair speed ``v_m_s`` (P,) (needed by the
    ``dynamics`` rule; the constant-speed balance: the same speed at release and catch);
    ``prep``: the pairs' :func:`pair_prepared` terms, when the caller has them."""
    rows = np.arange(t.q.shape[0])[:, None]
    if t.c.recovery_rule != "dynamics":
        return state_recovery(t, rows, c_i, r_i, None)
    u = hand_speed_m_s(t.c, np.asarray(v_m_s, float))[:, None]
    prep = pair_prepared(t, c_i, r_i) if prep is None else prep
    return np.maximum(t.c.recovery_min_s, prepared_time(t.c.arm, prep, u, u))
