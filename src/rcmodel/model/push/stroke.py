"""Push-recovery model: the chair's speed within a cycle of one push and one recovery.

A second model family beside the paper's (:mod:`rcmodel.model.paper.longdist`, which stays the
reproduction). The paper lets the hand push over the whole reach window once per wheel revolution at
a constant speed; here the speed varies, the hands leave the rim, and catch and release are chosen.

Both arms push (``params.push_arms = 2``), in phase, each with the joint torques of
:mod:`rcmodel.model.body.strength` (one arm's shoulder and elbow). Our paper model's W is one arm's joint
work set against the whole chair's resistance (:mod:`rcmodel.model.paper.cycle`); ``push_arms = 1`` is
that reading.

Push (hands on the rims; the hands follow the rim, so the joint speeds follow from dq/ds and the
wheel's speed):

.. math:: M \\frac{dv}{dt} = n_{arms} F_t(\\alpha, v) \\frac{R_{rim}}{R_{wheel}} - F_{res}(v),
          \\qquad F_{res} = f_0 + f_2 v^2,

with F_t the best admissible tangential hand force (:mod:`rcmodel.model.body.handforce`). In the rim's
turning angle theta (d theta / dt = v / R_wheel) this is d(M v^2 / 2)/d theta =
n F_t R_rim - F_res R_wheel, integrated on the 1 deg grid of the hand on the rim with the 3-stage
Lobatto IIIA (Hermite-Simpson) collocation, 4th order, whose implicit equations for the whole push
are solved at once by fixed-point iteration (vectorised over positions and steps; held against
``solve_ivp`` in the tests).

Recovery (hands off): M dv/dt = -F_res(v), solved in closed form (:func:`coast`). Its duration
(``recovery_rule: dynamics``, the default) is the arm's own minimum-time return from the release
state (the hand moving with the rim) to the catch state (hand matched to the rim), driven by the
push's maximal joint torques (:mod:`rcmodel.model.push.recovery`); it depends on the speed.
``joints``: T = max(T_min, k max_j |q_j(catch) - q_j(release)| / omega_j), a minimum-jerk profile
(k = 15/8, Flash & Hogan 1985) at the measured peak recovery speeds (506.3, 465.6 deg/s, CN);
``revolution``: the rest of the wheel revolution (the paper's cycle). ``recovery_min_s`` is an
optional user floor (0: off; no measured minimum recovery time was found).

Mass: M = m_athlete + m_chair + 2 I_wheel / R_wheel^2 (two rear wheels). No racing-wheel inertia
was found: I = 0.065 kg m^2 per wheel is an ASSUMPTION (a light racing wheel, inside the 0.06-0.07
kg m^2 that ``data/sources/literature.md`` proposes unverified; an everyday wheel there is
0.1395 kg m^2); the front wheel and the arms' own inertia are neglected.

Cruising: the periodic cycle (speed at the end = speed at the catch) with the highest mean speed.
The catch and release (``contact_rule: optimal``) are chosen on the 1 deg grid inside the reach
window by the constant-speed energy balance n W(c, r; v) = F_res(v) (R_wheel theta + v T_rec) (a
coarse 5 deg scan, then +-3 deg at 1 deg), then the periodic cycle is solved with the dynamics
above (secant on the catch speed). ``contact_rule: window`` pushes from the start of the window
until the push stops paying (the first step where no positive tangential force is left, e.g. a
joint that cannot keep up).
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass

import numpy as np

from rcmodel.model.body import handforce, kinematics, strength
from rcmodel.model.body.resistance import cycle_distance_m, energy_needed_coefficients
from rcmodel.model.push import recovery
from rcmodel.model.push.coasting import coast, coast_time  # noqa: F401 (part of this API)

H_RAD = np.deg2rad(1.0)                                    #: node spacing of the push grid
FINE_ALPHA_RAD = np.deg2rad(0.5 * np.arange(720))          #: nodes and midpoints
JOINTS = ("shoulder", "elbow")
COARSE_STEP = 5     #: catch/release scan step [nodes = deg], then +-3 deg at 1 deg


@dataclass(frozen=True)
class Constants:
    """What the dynamics need from an athlete file and a parameter set (SI)."""

    rim_radius_m: float
    wheel_radius_m: float
    mass_kg: float            # effective: with the rear wheels' rotational inertia
    f0_N: float
    f2_N_s2_m2: float
    arms: int
    hand_contact: str
    grip_coefficient: float
    out_of_plane_factor: float
    sign_rule: str
    velocity_scale: float
    recovery_speed_rad_s: tuple
    recovery_profile_factor: float
    recovery_min_s: float
    recovery_rule: str
    contact_rule: str
    #: The arm of the ``dynamics`` recovery (:class:`rcmodel.model.push.recovery.Arm`).
    arm: object = None


def effective_mass_kg(setup, params) -> float:
    """M = athlete + chair + 2 I / R_wheel^2 [kg] (module docstring)."""
    r = setup.chair.wheel_radius_m
    return setup.total_mass_kg + 2.0 * params.wheel_inertia_kg_m2 / (r * r)


def resistance_coefficients(setup) -> tuple[float, float]:
    """(f0 [N], f2 [N s^2/m^2]) with F_res = f0 + f2 v^2 (:mod:`rcmodel.model.body.resistance`)."""
    e0, e2 = energy_needed_coefficients(setup)
    d = cycle_distance_m(setup)
    return e0 / d, e2 / d


def constants(setup, params, model=None) -> Constants:
    """The constants of an athlete file and parameter set (``model``: the arm's torque model,
    default :func:`arm_torque_model`)."""
    model = arm_torque_model(setup, params) if model is None else model
    return Constants(
        rim_radius_m=setup.chair.rim_radius_m, wheel_radius_m=setup.chair.wheel_radius_m,
        mass_kg=effective_mass_kg(setup, params), f0_N=resistance_coefficients(setup)[0],
        f2_N_s2_m2=resistance_coefficients(setup)[1], arms=int(params.push_arms),
        hand_contact=params.hand_contact, grip_coefficient=params.grip_coefficient,
        out_of_plane_factor=params.out_of_plane_factor, sign_rule=params.sign_rule,
        velocity_scale=params.velocity_scale,
        recovery_speed_rad_s=(np.deg2rad(params.recovery_shoulder_speed_deg_s),
                              np.deg2rad(params.recovery_elbow_speed_deg_s)),
        recovery_profile_factor=params.recovery_profile_factor,
        recovery_min_s=params.recovery_min_s, recovery_rule=params.recovery_rule,
        contact_rule=params.contact_rule, arm=recovery.arm_for(setup, params, model))


@dataclass(frozen=True)
class PushTerms:
    """Speed-independent terms over the reach window, in the order the hand travels.

    Flattened positions ``P``; fine points ``K = 2 L_max - 1`` every 0.5 deg of rim travel from the
    window's start (even j: the 1 deg nodes). ``n_nodes`` is each window's length in nodes (0: no
    reach); ``alpha_deg`` the hand's alpha; ``a``, ``b`` (P, K, 2) the hand geometry; ``q`` the
    joint angles; ``iso`` (P, K, 2, 2) the isometric torques [joint, flexion|extension].
    """

    shape: tuple
    n_nodes: np.ndarray
    alpha_deg: np.ndarray
    a: np.ndarray
    b: np.ndarray
    q: np.ndarray
    iso: np.ndarray
    model: strength.TorqueModel
    c: Constants
    #: Torso angle of each position [rad] (P,) (the recovery's gravity).
    beta_rad: np.ndarray = None

    def rows(self, pos) -> PushTerms:
        """The positions ``pos`` (flat indices) only."""
        pos = np.asarray(pos)
        _drive_terms(self)   # computed once for all rows, then sliced (the sprint asks often)
        return _derive(self, dataclasses.replace(
            self, shape=(len(pos),), n_nodes=self.n_nodes[pos], alpha_deg=self.alpha_deg[pos],
            beta_rad=self.beta_rad[pos],
            a=self.a[pos], b=self.b[pos], q=self.q[pos], iso=self.iso[pos]), (pos,))


def arm_torque_model(setup, params):
    """One arm's torque model (a parameter set's ``arms: both`` doubling is the paper model's)."""
    if getattr(params, "arms", "one") != "one":
        params = dataclasses.replace(params, arms="one")
    return strength.for_setup(setup, params)


def longest_window(reach):
    """(alpha_end_deg, length) of each row's longest circular run of reachable 1 deg nodes."""
    m = np.concatenate([reach, reach], axis=-1)
    c = np.cumsum(m, axis=-1)
    reset = np.maximum.accumulate(np.where(~m, c, 0), axis=-1)
    run = np.minimum(c - reset, reach.shape[-1])
    end = np.argmax(run, axis=-1)
    return end % reach.shape[-1], run[np.arange(run.shape[0]), end]


def terms(setup, params, shoulder_x_m, shoulder_y_m, *, beta_rad=None,
          torque_model=None) -> PushTerms:
    """:class:`PushTerms` at shoulder position(s) [m] (broadcast, any shape).

    ``beta_rad`` is the torso angle, scalar or one per position (default: the seat's).
    """
    xs, ys = np.broadcast_arrays(np.asarray(shoulder_x_m, float), np.asarray(shoulder_y_m, float))
    shape = xs.shape
    beta = np.deg2rad(setup.seat.torso_deg) if beta_rad is None else beta_rad
    beta = np.broadcast_to(np.asarray(beta, float), shape).reshape(-1)
    kin = kinematics.for_setup(setup, xs.reshape(-1), ys.reshape(-1), beta_rad=beta,
                               inc_form=params.inc_form, alpha_rad=FINE_ALPHA_RAD,
                               shoulder_x=getattr(params, "shoulder_x", "forward"))
    a_len, f_len = setup.athlete.arm_length_m, setup.athlete.forearm_length_m
    geo = handforce.geometry(kin, arm_length_m=a_len, forearm_length_m=f_len, beta_rad=beta)
    end, length = longest_window(kin.reachable[:, ::2])
    k = max(2 * int(length.max(initial=1)) - 1, 1)
    idx = (2 * end[:, None] - np.arange(k)[None, :]) % FINE_ALPHA_RAD.size
    rows = np.arange(idx.shape[0])[:, None]
    q = np.stack([kin.delta, np.pi - kin.gamma], -1)[rows, idx]
    model = torque_model if torque_model is not None else arm_torque_model(setup, params)
    iso = np.stack([np.stack([model.torque(2 * j + d, q[..., j], 0.0) for d in (0, 1)], -1)
                    for j in (0, 1)], -2)
    return PushTerms(shape=shape, n_nodes=length.astype(int), alpha_deg=0.5 * idx,
        a=geo.a[rows, idx], b=geo.b[rows, idx], q=q, iso=iso,
        model=model, c=constants(setup, params, model), beta_rad=beta)


def _drive_terms(t: PushTerms) -> handforce.DriveTerms:
    """:class:`rcmodel.model.body.handforce.DriveTerms` of ``t`` (computed once, cached on ``t``)."""
    pre = t.__dict__.get("_drive")
    if pre is None:
        c = t.c
        pre = handforce.drive_terms(
            t.a, t.b, t.iso, t.q, t.model, sign_rule=c.sign_rule, hand_contact=c.hand_contact,
            grip_coefficient=c.grip_coefficient,
            joint_speed_per_v=c.rim_radius_m / c.wheel_radius_m * c.velocity_scale)
        object.__setattr__(t, "_drive", pre)
    return pre


def _derive(parent: PushTerms, child: PushTerms, index) -> PushTerms:
    """``child`` (points ``index`` of ``parent``) with the parent's cached drive terms, sliced."""
    pre = parent.__dict__.get("_drive")
    if pre is not None:
        object.__setattr__(child, "_drive", pre.take(index))
    return child


def force(t: PushTerms, v_m_s) -> handforce.HandForce:
    """Best admissible hand force at every fine point at chair speed ``v_m_s`` (P, 1) or (P, K).

    The bounds of :func:`rcmodel.model.body.handforce.torque_bounds` and the pair of
    :func:`rcmodel.model.body.handforce.best_torques`, with the speed-independent parts computed once
    per terms (:func:`rcmodel.model.body.handforce.drive_terms`).
    """
    pre = _drive_terms(t)
    return handforce.best_drive(pre.cut, handforce.drive_bounds(pre, t.model, v_m_s),
                                out_of_plane_factor=t.c.out_of_plane_factor)


def tangential_force(t: PushTerms, v_m_s):
    """``force(t, v_m_s).f_t_N`` alone (the part the integrator and the scans need) [N]."""
    pre = _drive_terms(t)
    return handforce.tangential(pre.cut, handforce.drive_bounds(pre, t.model, v_m_s),
                                out_of_plane_factor=t.c.out_of_plane_factor)


def drive(t: PushTerms, v_m_s):
    """d(M v^2/2)/d theta = n F_t R_rim - F_res R_wheel [J/rad] at the fine points."""
    c = t.c
    v = np.asarray(v_m_s, float)
    return (c.arms * c.rim_radius_m * tangential_force(t, v)
            - (c.f0_N + c.f2_N_s2_m2 * v * v) * c.wheel_radius_m)


# ------------------------------------------------------------------------------------------
# push: Lobatto IIIA collocation, fixed-point iteration over the whole push
# ------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class PushTrace:
    """One push per row: fine points j (0.5 deg apart) from the catch; ``n_steps`` 1 deg steps.

    ``speed_m_s``, ``time_s`` (R, J); beyond each row's release the values are held. ``hand`` is
    the :class:`rcmodel.model.body.handforce.HandForce` at the fine points (computed when first
    asked), ``sub`` the row terms.
    """

    theta_rad: np.ndarray
    n_steps: np.ndarray
    speed_m_s: np.ndarray
    time_s: np.ndarray
    sub: PushTerms
    iterations: int

    @functools.cached_property
    def hand(self) -> handforce.HandForce:
        return force(self.sub, self.speed_m_s)

    @property
    def release_speed_m_s(self):
        return self.speed_m_s[np.arange(len(self.n_steps)), 2 * self.n_steps]

    @property
    def push_time_s(self):
        return self.time_s[np.arange(len(self.n_steps)), 2 * self.n_steps]


def segment(t: PushTerms, pos, catch_i, n_steps):
    """Row terms for pushes of ``n_steps`` 1 deg steps from node ``catch_i`` of position ``pos``
    (the last one asked is kept on ``t``: the periodic solve pushes the same rows again)."""
    key = tuple((a.dtype.str, a.shape, a.tobytes())
                for a in map(np.asarray, (pos, catch_i, n_steps)))
    last = t.__dict__.get("_segment")
    if last is not None and last[0] == key:
        return last[1]
    j = 2 * int(np.max(n_steps, initial=0)) + 1
    idx = 2 * np.asarray(catch_i)[:, None] + np.arange(j)[None, :]
    idx = np.minimum(idx, t.a.shape[1] - 1)
    pos = np.asarray(pos)[:, None]
    sub = _derive(t, dataclasses.replace(
        t, shape=(len(catch_i),), n_nodes=np.asarray(n_steps) + 1, alpha_deg=t.alpha_deg[pos, idx],
        beta_rad=t.beta_rad[pos[:, 0]],
        a=t.a[pos, idx], b=t.b[pos, idx], q=t.q[pos, idx], iso=t.iso[pos, idx]), (pos, idx))
    object.__setattr__(t, "_segment", (key, sub))
    return sub


def _steps(g, off):
    """Per 1 deg step of fine-point values ``g`` (R, J): the Lobatto IIIA integrals over the step
    and over its first half, h/6 (g0 + 4 gm + g1) and h/24 (5 g0 + 8 gm - g1); 0 on ``off``."""
    g0, gm, g1 = g[:, 0:-1:2], g[:, 1::2], g[:, 2::2]
    full = 4 * gm           # in place: the same sums, fewer temporaries
    full += g0
    full += g1
    full *= H_RAD / 6
    half = 5 * g0
    half += 8 * gm
    half -= g1
    half *= H_RAD / 24
    if off is not None:
        full[off] = 0.0
        half[off] = 0.0
    return full, half


def _accumulate(out, start, full, half):
    """``out`` (R, J) = ``start`` (R,) plus the integrals of :func:`_steps` up to each point."""
    out[:, 0] = start
    np.cumsum(full, 1, out=out[:, 2::2])
    out[:, 2::2] += start[:, None]
    np.add(out[:, 0:-1:2], half, out=out[:, 1::2])


def push(t: PushTerms, pos, catch_i, n_steps, v_catch_m_s, *, v_guess=None, tol_m_s=1e-11,
         max_iter=60) -> PushTrace:
    """Integrate pushes (one per row) from node ``catch_i`` over ``n_steps`` 1 deg steps.

    Parameters
    ----------
    t : PushTerms
    pos, catch_i, n_steps : int arrays (R,)
        Position (flat index), catch node (travel index) and push length of each row.
    v_catch_m_s : array (R,)
        Chair speed at the catch [m/s] (> 0; the fixed point contracts for v above ~0.2 m/s).
    v_guess : array (R, J), optional
        A starting speed trace (a previous solution).
    """
    sub = segment(t, pos, catch_i, n_steps)
    c = t.c
    n_steps = np.asarray(n_steps)
    nj = sub.a.shape[1]
    ns = (nj - 1) // 2
    active = np.arange(ns)[None, :] < n_steps[:, None]
    m = c.mass_kg
    e_c = 0.5 * m * np.asarray(v_catch_m_s, float) ** 2
    v = (np.repeat(np.asarray(v_catch_m_s, float)[:, None], nj, 1) if v_guess is None
         else np.array(v_guess, float))
    e_floor = 0.5 * m * 1e-6
    off = None if active.all() else ~active
    e = np.empty((len(e_c), nj))
    # each row converges on its own and is then held: its answer never depends on its batch
    moving = np.ones(len(e_c), bool)
    for it in range(1, max_iter + 1):  # noqa: B007 (returned)
        _accumulate(e, e_c, *_steps(drive(sub, v), off))
        v_new = np.sqrt(2 * np.maximum(e, e_floor) / m)
        row_done = (np.max(np.abs(v_new - v), axis=1, initial=0.0)
                    <= tol_m_s * np.maximum(1.0, np.max(v_new, axis=1, initial=0.0)))
        v[moving] = v_new[moving]
        moving &= ~row_done
        if not moving.any():
            break
    time = np.empty_like(v)
    _accumulate(time, np.zeros(len(e_c)), *_steps(c.wheel_radius_m / v, off))
    h = H_RAD
    return PushTrace(theta_rad=h / 2 * np.arange(nj), n_steps=n_steps, speed_m_s=v, time_s=time,
                     sub=sub, iterations=it)


def simpson(values, n_steps):
    """Integral over theta of fine-point values (R, J) over each row's ``n_steps`` [x rad]."""
    ns = (values.shape[1] - 1) // 2
    active = np.arange(ns)[None, :] < np.asarray(n_steps)[:, None]
    s = H_RAD / 6 * (values[:, 0:-1:2] + 4 * values[:, 1::2] + values[:, 2::2])
    return np.where(active, s, 0.0).sum(1)


# ------------------------------------------------------------------------------------------
# catch and release: the constant-speed energy balance over candidate pairs
# ------------------------------------------------------------------------------------------

def cumulative_work(t: PushTerms, v_m_s, quadrature="simpson"):
    """One arm's work from the window's first node to each node [J], (P, L_max) ("simpson", or
    "trapezoid" on the nodes only), or,
    for ``quadrature="nodes"`` (the paper's one point per degree), up to and including each node
    with a leading 0, (P, L_max + 1)."""
    v = np.asarray(v_m_s, float)[:, None]
    zero = np.zeros((v.shape[0], 1))
    if quadrature in ("nodes", "trapezoid"):   # the 1 deg nodes only
        f = tangential_force(_node_view(t), v) * t.c.rim_radius_m
        f = np.where(np.arange(f.shape[1])[None, :] < t.n_nodes[:, None], f, 0.0)
        if quadrature == "trapezoid":
            return np.concatenate([zero, np.cumsum(0.5 * H_RAD * (f[:, :-1] + f[:, 1:]), 1)], 1)
        return np.concatenate([zero, np.cumsum(f * H_RAD, 1)], 1)
    f = tangential_force(t, v) * t.c.rim_radius_m
    inside = np.arange(f.shape[1])[None, :] <= 2 * (t.n_nodes[:, None] - 1)
    f = np.where(inside, f, 0.0)
    s = H_RAD / 6 * (f[:, 0:-1:2] + 4 * f[:, 1::2] + f[:, 2::2])
    return np.concatenate([zero, np.cumsum(s, 1)], 1)


def _node_view(t: PushTerms) -> PushTerms:
    """The terms at the 1 deg nodes only (cached on ``t``)."""
    view = t.__dict__.get("_nodes")
    if view is None:
        view = _derive(t, dataclasses.replace(
            t, alpha_deg=t.alpha_deg[:, ::2], a=t.a[:, ::2], b=t.b[:, ::2], q=t.q[:, ::2],
            iso=t.iso[:, ::2]), (slice(None), slice(None, None, 2)))
        object.__setattr__(t, "_nodes", view)
    return view


class _Balance:
    """n W(c, r; v) - F_res(v) x (distance of one cycle) of candidate pairs (P, Q), -inf where
    not a pair, at any speed. The pairs' speed-independent parts are computed once: only the
    columns that are a pair somewhere are kept, and the work is integrated over the nodes the
    pairs span only (the terms' segment from the first catch to the last release of each row).
    """

    def __init__(self, t: PushTerms, c_i, r_i, ok, quadrature, line=False):
        keep = ok.any(0)
        if not keep.any():
            keep[:1] = True
        self.c_i, self.r_i, self.ok = c_i[:, keep], r_i[:, keep], ok[:, keep]
        self.prep = self.line = None
        if t.c.recovery_rule == "dynamics":     # speed-dependent (``line``: a line in the speed)
            self.t_rec = None
            if line:
                self.line = recovery.speed_line(t, self.c_i, self.r_i, self.ok)
            else:
                self.prep = recovery.pair_prepared(t, self.c_i, self.r_i)
        else:
            self.t_rec = recovery.pair_recovery(t, self.c_i, self.r_i)
        self.dist0 = t.c.wheel_radius_m * (self.r_i - self.c_i) * H_RAD
        first = self.c_i.min(1)              # there is at least one column
        span = self.r_i.max(1) - first
        if 2 * int(span.max(initial=0)) + 1 < 0.75 * t.a.shape[1]:
            self.sub = segment(t, np.arange(len(first)), first, span)
            c_s, r_s = self.c_i - first[:, None], self.r_i - first[:, None]
        else:
            self.sub, c_s, r_s = t, self.c_i, self.r_i
        self.c, self.quadrature = t.c, quadrature
        self.rc = (r_s + (quadrature == "nodes"), c_s)
        self.flat = None

    def rows(self, idx) -> _Balance:
        """The balance of rows ``idx`` only."""
        new = object.__new__(_Balance)
        new.__dict__.update(self.__dict__, sub=self.sub.rows(idx), flat=None,
                            rc=(self.rc[0][idx], self.rc[1][idx]),
                            **{k: self.__dict__[k][idx] for k in _Balance._ROWS
                               if self.__dict__.get(k) is not None})
        if self.prep is not None:
            new.prep = self.prep.take(idx)
        if self.line is not None:
            new.line = tuple(a[idx] for a in self.line)
        return new

    _ROWS = ("c_i", "r_i", "ok", "t_rec", "dist0")

    def recovery(self, v):
        """Recovery time of every pair at chair speed v (P,) [s]."""
        if self.t_rec is not None:
            return self.t_rec
        if self.line is not None:
            t0, t1, v_lim = self.line
            vv = v[:, None]
            return np.where(vv <= v_lim, np.maximum(self.c.recovery_min_s, t0 + t1 * vv), np.inf)
        u = recovery.hand_speed_m_s(self.c, v)[:, None]
        return np.maximum(self.c.recovery_min_s, recovery.prepared_time(self.c.arm, self.prep, u, u))

    def __call__(self, v):
        c = self.c
        cum = cumulative_work(self.sub, v, self.quadrature)
        if self.flat is None:   # flat indices into cum: np.take is the fastest gather
            rows = cum.shape[1] * np.arange(cum.shape[0])[:, None]
            self.flat = (rows + self.rc[0], rows + self.rc[1])
        w = np.take(cum, self.flat[0])
        w -= np.take(cum, self.flat[1])
        w *= c.arms
        f = (c.f0_N + c.f2_N_s2_m2 * v * v)[:, None]
        if c.recovery_rule == "revolution":
            w -= f * (2 * np.pi * c.wheel_radius_m)
        else:
            t_rec = self.recovery(v)
            with np.errstate(invalid="ignore"):
                w -= f * (self.dist0 + v[:, None] * t_rec)
            w[~np.isfinite(t_rec)] = -np.inf
        w[~self.ok] = -np.inf
        return w


def _steady_speed(t, c_i, r_i, ok, quadrature, *, v_hi=30.0, tol_m_s=1e-6, max_iter=80, line=False,
                  near=None):
    """Highest v with max_pairs balance >= 0 (Illinois on the decreasing envelope), and the pair.

    ``near`` (P,): a speed close to the answer, to start from a bracket of +-0.3 m/s around it.
    """
    balance = _Balance(t, c_i, r_i, ok, quadrature, line)
    c_i, r_i = balance.c_i, balance.r_i
    p = c_i.shape[0]

    def env(v):
        return balance(v).max(1, initial=-np.inf)

    g0 = env(np.zeros(p))
    strong = g0 > 0
    lo, hi, g_lo = np.zeros(p), np.full(p, v_hi), g0
    g_hi = env(hi)
    if near is not None:
        a, b = np.maximum(near - 0.3, 0.0), near + 0.3
        ga, gb = env(a), env(b)
        use_a, use_b = ga > 0, gb <= 0
        lo, g_lo = np.where(use_a, a, lo), np.where(use_a, ga, g_lo)
        hi, g_hi = np.where(use_b, b, hi), np.where(use_b, gb, g_hi)
    live = strong.copy()
    g_hi = np.where(np.isfinite(g_hi), g_hi, -1.0)
    side = np.zeros(p)
    # each row iterates on its own until its bracket is closed (a row's answer does not depend
    # on the other rows); the balance is cut down to the live rows as they thin out
    cur, cur_balance = np.arange(p), balance
    for _ in range(max_iter):
        if not live.any():
            break
        if live.sum() < 0.75 * cur.size:
            cur = np.flatnonzero(live)
            cur_balance = balance.rows(cur)
        m = live[cur]
        lo_, hi_, gl, gh, sd = lo[cur], hi[cur], g_lo[cur], g_hi[cur], side[cur]
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            x = hi_ - gh * (hi_ - lo_) / (gh - gl)
        x = np.where((x > lo_) & (x < hi_), x, 0.5 * (lo_ + hi_))
        g = cur_balance(x).max(1, initial=-np.inf)
        pos = g > 0
        # Illinois: halve the retained end's value when the same end is kept twice
        gh = np.where(pos & (sd > 0), 0.5 * gh, gh)
        gl = np.where(~pos & (sd < 0), 0.5 * gl, gl)
        lo_, gl = np.where(pos, x, lo_), np.where(pos, g, gl)
        hi_, gh = np.where(pos, hi_, x), np.where(pos, gh, g)
        sd = np.where(pos, 1.0, -1.0)
        rows = cur[m]
        lo[rows], hi[rows], g_lo[rows], g_hi[rows], side[rows] = lo_[m], hi_[m], gl[m], gh[m], sd[m]
        live[rows] = (hi[rows] - lo[rows]) > tol_m_s
    v = np.where(strong, lo, 0.0)
    best = np.argmax(balance(v), 1)
    rows = np.arange(p)
    return v, c_i[rows, best], r_i[rows, best], strong


def pairs(n_nodes, step, around=None, half=3):
    """Candidate (catch, release) node pairs (P, Q) and their mask (catch < release <= L - 1).

    A row's coarse grid is its own nodes 0, step, ... inside its window (the points past its end
    masked, not clipped onto its last node): a row's candidates never depend on its batch.
    """
    last = np.maximum(n_nodes - 1, 0)[:, None]
    if around is None:
        g0 = np.arange(0, int(n_nodes.max(initial=1)), step)[None, :]
        g = np.minimum(g0, last)
        c_i, r_i = np.broadcast_arrays(g[:, :, None], g[:, None, :])
        own = (g0 == g)[:, :, None] & (g0 == g)[:, None, :]
    else:
        d = np.arange(-half, half + 1)
        c_i = np.clip(around[0][:, None, None] + d[None, :, None], 0, last[:, :, None])
        r_i = np.clip(around[1][:, None, None] + d[None, None, :], 0, last[:, :, None])
        own = np.ones(c_i.shape, bool)
    c_i, r_i, own = (np.ascontiguousarray(a.reshape(a.shape[0], -1)) for a in (c_i, r_i, own))
    return c_i, r_i, (r_i > c_i) & own


def choose_contact(t: PushTerms, *, catch_i=None, release_i=None, quadrature="simpson"):
    """Catch and release nodes (travel indices) and the constant-speed v of each position.

    Given pairs are used as they are; otherwise ``contact_rule`` decides (module docstring).
    Returns ``(v_m_s, catch_i, release_i, ok)``; ``ok`` is False where no push beats rolling
    resistance. Each position's answer is the one it gets alone (a map equals
    :func:`rcmodel.model.push.cruise.cruise` position by position).
    """
    n = t.n_nodes
    if catch_i is not None:
        c_i = np.asarray(catch_i)[:, None]
        r_i = np.asarray(release_i)[:, None]
        return _steady_speed(t, c_i, r_i, r_i > c_i, quadrature)
    if t.c.contact_rule == "window":
        c_i, r_i = np.zeros((len(n), 1), int), np.maximum(n - 1, 0)[:, None]
        v, _, _, ok = _steady_speed(t, c_i, r_i, r_i > c_i, quadrature)
        f = tangential_force(t, v[:, None])[:, ::2] > 0
        f &= np.arange(f.shape[1])[None, :] < n[:, None]
        first = np.argmax(f, 1)
        after = np.arange(f.shape[1])[None, :] >= first[:, None]
        stop = np.argmax(after & ~f, 1)          # first node without force after the catch
        stop = np.where((after & ~f).any(1), stop, n) - 1
        c_i, r_i = first[:, None], np.maximum(stop, first)[:, None]
        return _steady_speed(t, c_i, r_i, r_i > c_i, quadrature)
    c_i, r_i, ok = pairs(n, COARSE_STEP)   # coarse scan on each position's own grid, then 1 deg
    v, c0, r0, _ = _steady_speed(t, c_i, r_i, ok, "trapezoid", tol_m_s=1e-2, line=True)
    c_i, r_i, ok = pairs(n, 1, around=(c0, r0))
    return _steady_speed(t, c_i, r_i, ok, quadrature, near=v)
