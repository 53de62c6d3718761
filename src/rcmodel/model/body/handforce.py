"""Hand force on the pushrim: F = J^-T tau, its tangential and radial parts, and the contact rules.

The arm is the Annex's planar two-link chain (:mod:`rcmodel.model.body.kinematics`): shoulder angle
delta, elbow angle theta (= -gamma), hand

.. math:: H = S + L_a\\,u(\\beta + \\pi + \\delta) + L_f\\,u(\\beta + \\delta + \\theta),

so that J = dH/d(delta, theta) and, for joint torques tau (flexion positive, the conventions of
:mod:`rcmodel.model.body.strength`: q_s = delta, q_e = pi - gamma, so dq_e = d theta), the static hand
force on the rim is F = J^-T tau (virtual work; arm inertia and gravity are neglected). With t the
direction of the rim's motion at the hand and n the inward normal (towards the wheel centre),

.. math:: F_t = t \\cdot F = (J^{-1} t) \\cdot \\tau = a \\cdot \\tau,\\qquad
          F_n = n \\cdot F = (J^{-1} n) \\cdot \\tau = b \\cdot \\tau,

where a = dq/ds is the joint rotation per metre of hand travel along the rim [rad/m], so that
F_t ds = tau . dq (the joint work; tested against the Annex's dq/dalpha).

Contact rules (``hand_contact``):

``grip`` (default)
    the hand only pushes, and the tangential part is carried by friction: F_t <= mu F_n
    (mu = ``grip_coefficient``; it implies F_n >= 0 whenever F_t > 0). No measured value for a
    racing glove on a pushrim was found; skin on a grab rail gives 1.72 +- 0.16 dry and
    1.42 +- 0.16 wet (Ergonomics 45:717, doi:10.1080/00140130210159247). The default 1.5 is an
    ASSUMPTION inside that range.
``press``
    the hand only pushes (F_n >= 0), friction unlimited.
``free``
    no contact condition: each joint gives its bound in the direction that drives the rim, which
    is the paper model's step energy (``sign_rule: concentric``).

The best admissible torque pair maximises F_t over the box lo <= tau <= hi cut by at most one
half-plane through the origin (h . tau <= 0). A linear objective on that polygon: the box's best
corner if it is admissible, otherwise the better end of the cut line inside the box (closed form,
vectorised; no iteration).

Torque bounds (:func:`torque_bounds`): a joint turning in a direction gives at most its maximal
concentric torque at that speed in that direction; against its motion (eccentric) it gives at most
its isometric torque (ASSUMPTION: the torque model has no eccentric branch; measured eccentric
torques are higher, so this bound is conservative). ``sign_rule: push`` allows shoulder flexion and
elbow extension only.

Out-of-plane factor k (``out_of_plane_factor``, default 1 = off): the in-plane force is k times the
2-D solution, the rest of the hand's effort goes out of the wheel plane, and the force effectiveness
is k F_t / |F|. Chénier et al. (Med Eng Phys 87:30-37, 2021) measured 3-D racing pushrim forces
(peak total 186-484 N against a peak tangential 171 N), but no out-of-plane share alone; no default
value is taken from them (FLAGGED).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Eccentric torque bound as a multiple of the isometric torque (see module docstring).
ECCENTRIC_FACTOR = 1.0
CONTACT_RULES = ("grip", "press", "free")


@dataclass(frozen=True)
class HandGeometry:
    """Per hand position (shape ``S``): ``a`` = J^-1 t and ``b`` = J^-1 n, both ``S + (2,)``
    [rad/m] (shoulder, elbow), so that F_t = a . tau and F_n = b . tau for tau in N m."""

    a: np.ndarray
    b: np.ndarray


@dataclass(frozen=True)
class HandForce:
    """The best admissible torque pair and its hand force (shapes ``S + (2,)`` and ``S``)."""

    tau_Nm: np.ndarray
    f_t_N: np.ndarray
    f_n_N: np.ndarray
    f_abs_N: np.ndarray

    @property
    def effectiveness(self):
        """F_t / |F| (0 where there is no force); <= 1 by construction."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.f_abs_N > 0, self.f_t_N / self.f_abs_N, 0.0)


def jacobian(beta_rad, delta_rad, theta_rad, arm_length_m, forearm_length_m):
    """J = dH/d(delta, theta), shape ``S + (2, 2)`` (rows x, y; columns delta, theta) [m/rad]."""
    a1 = np.asarray(beta_rad) + np.pi + np.asarray(delta_rad)
    a2 = np.asarray(beta_rad) + np.asarray(delta_rad) + np.asarray(theta_rad)
    s1, c1, s2, c2 = np.sin(a1), np.cos(a1), np.sin(a2), np.cos(a2)
    j11 = -arm_length_m * s1 - forearm_length_m * s2
    j21 = arm_length_m * c1 + forearm_length_m * c2
    j12 = -forearm_length_m * s2
    j22 = forearm_length_m * c2
    return np.stack([np.stack([j11, j12], -1), np.stack([j21, j22], -1)], -2)


def rim_directions(alpha_rad):
    """(t, n): the rim's direction of motion (clockwise) and the inward normal at the hand.

    The hand sits at polar angle alpha + pi/2, so t = (cos alpha, sin alpha) and
    n = (sin alpha, -cos alpha). Shapes ``S + (2,)``.
    """
    al = np.asarray(alpha_rad, float)
    c, s = np.cos(al), np.sin(al)
    return np.stack([c, s], -1), np.stack([s, -c], -1)


def geometry(kin, *, arm_length_m, forearm_length_m, beta_rad) -> HandGeometry:
    """:class:`HandGeometry` from :class:`rcmodel.model.body.kinematics.ArmKinematics`.

    ``beta_rad`` broadcasts against the position shape (one torso angle per position).
    """
    beta = np.asarray(beta_rad, float)[..., None] if np.ndim(beta_rad) else float(beta_rad)
    J = jacobian(beta, kin.delta, kin.theta, arm_length_m, forearm_length_m)
    t, n = rim_directions(kin.alpha)
    det = J[..., 0, 0] * J[..., 1, 1] - J[..., 0, 1] * J[..., 1, 0]
    det = np.where(np.abs(det) > 1e-12, det, np.copysign(1e-12, det))

    def solve(v):  # J^-1 v by the 2x2 inverse
        x = (J[..., 1, 1] * v[..., 0] - J[..., 0, 1] * v[..., 1]) / det
        y = (-J[..., 1, 0] * v[..., 0] + J[..., 0, 0] * v[..., 1]) / det
        return np.stack([x, y], -1)

    return HandGeometry(a=solve(t), b=solve(n))


def torque_bounds(iso_Nm, conc_Nm, qdot_rad_s, sign_rule="concentric"):
    """(lo, hi) of each joint's torque [N m], shapes ``S + (2,)``.

    ``iso_Nm`` and ``conc_Nm`` are ``S + (2, 2)``: [joint, direction] (direction 0 = flexion,
    1 = extension) isometric and concentric-at-|qdot| maximal torques (>= 0); ``qdot_rad_s`` the
    joint speeds ``S + (2,)`` (flexion positive).
    """
    flexing = qdot_rad_s >= 0
    extending = qdot_rad_s <= 0
    hi = np.where(flexing, conc_Nm[..., 0], ECCENTRIC_FACTOR * iso_Nm[..., 0])
    lo = -np.where(extending, conc_Nm[..., 1], ECCENTRIC_FACTOR * iso_Nm[..., 1])
    if sign_rule == "push":   # shoulder flexion and elbow extension only
        hi = hi * np.array([1.0, 0.0])
        lo = lo * np.array([0.0, 1.0])
    elif sign_rule != "concentric":
        raise ValueError(f"sign_rule = {sign_rule!r}: allowed 'concentric' or 'push'")
    return lo, hi


def best_torques(a, b, lo, hi, *, hand_contact="grip", grip_coefficient=1.5,
                 out_of_plane_factor=1.0) -> HandForce:
    """The torque pair in [lo, hi] that maximises F_t = a . tau under the contact rule.

    Parameters
    ----------
    a, b : ndarray, shape ``S + (2,)``
        J^-1 t and J^-1 n (:class:`HandGeometry`) [rad/m].
    lo, hi : ndarray, shape ``S + (2,)``
        Torque bounds [N m], lo <= 0 <= hi.
    hand_contact : {"grip", "press", "free"}
        See the module docstring; the cut is h . tau <= 0 with h = a - mu b (grip), -b (press).
    grip_coefficient : float
        mu of the ``grip`` rule.
    out_of_plane_factor : float
        k in (0, 1]; scales F_t and F_n (module docstring).

    Returns
    -------
    HandForce
        With F_t >= 0 always (tau = 0 is admissible).

    Notes
    -----
    Computed as :func:`best_drive` of :func:`prepare`: each joint's bound in the direction that
    drives the rim (hi where a > 0, else -lo) is the only part that changes with the speed.
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    up = a > 0
    drive = np.where(up, hi, -lo)
    other = np.where(up, -lo, hi)
    cut = prepare(a, b, other, hand_contact=hand_contact, grip_coefficient=grip_coefficient)
    return best_drive(cut, np.moveaxis(drive, -1, 0), out_of_plane_factor=out_of_plane_factor)


class _Rows:
    """Named arrays that share one trailing shape ``S``, stored as the rows of one array
    ``data`` (F, *S), so that one gather takes them all (:meth:`take`); absent fields are None."""

    FIELDS: tuple = ()

    def __init__(self, data, layout):
        self.data, self.layout = data, layout
        for name in self.FIELDS:
            rows = layout.get(name)
            setattr(self, name, None if rows is None else data[rows])

    @classmethod
    def pack(cls, **fields):
        given = {k: np.asarray(v, float) for k, v in fields.items() if v is not None}
        shape = np.broadcast_shapes(*(v.shape[1:] for v in given.values()))
        layout, parts, i = {}, [], 0
        for k, v in given.items():
            parts.append(np.broadcast_to(v, v.shape[:1] + shape))
            layout[k], i = slice(i, i + v.shape[0]), i + v.shape[0]
        return cls(np.concatenate(parts), layout)

    def fields(self) -> dict:
        return {k: getattr(self, k) for k in self.FIELDS}

    def take(self, index):
        """The fields at positions ``index`` (a NumPy index into the trailing shape ``S``)."""
        d = self.data
        index = index if isinstance(index, tuple) else (index,)
        if all(isinstance(i, np.ndarray) and i.dtype.kind in "iu" for i in index):
            if len(index) == 1:        # gathers along one axis: np.take is the fast one
                return type(self)(np.take(d, index[0], axis=1), self.layout)
            if len(index) == 2 and d.ndim == 3:
                flat = index[0] * d.shape[2] + index[1]
                return type(self)(np.take(d.reshape(d.shape[0], -1), flat, axis=1), self.layout)
        return type(self)(np.ascontiguousarray(d[(slice(None), *index)]), self.layout)


class Cut(_Rows):
    """The speed-independent part of :func:`best_torques` at each hand position.

    ``sign`` (2, S): +1 where a joint drives the rim by flexing (a > 0), else -1; ``abs_a`` |a|;
    ``b`` (2, S) J^-1 n; ``g`` = h sign - 1e-12 |h|: the corner breaks the contact condition
    where g . drive > 0 (h . tau > 1e-12 sum |h_j tau_j|; None for ``free``); ``e`` (2, S) the
    cut line's direction of increasing F_t; ``abs_ad`` (1, S) = |a . e| per unit step;
    ``k_drive`` = 1/|e| where the line meets the drive-side bound, else 0; ``s_other`` =
    (opposite bound)/|e| where it meets the other bound, inf where e = 0 (0 for the first joint
    where h = 0: the line is then no constraint and the step is 0).
    """

    FIELDS = ("sign", "abs_a", "b", "g", "e", "abs_ad", "k_drive", "s_other")


def prepare(a, b, other_Nm, *, hand_contact="grip", grip_coefficient=1.5) -> Cut:
    """:class:`Cut` from a, b (``S + (2,)``) and each joint's bound magnitude against its drive
    direction ``other_Nm`` (``S + (2,)``, >= 0: -lo where a > 0, else hi)."""
    a0, a1 = np.moveaxis(np.asarray(a, float), -1, 0)
    b_ = np.moveaxis(np.asarray(b, float), -1, 0)
    sign = np.stack([np.where(a0 > 0, 1.0, -1.0), np.where(a1 > 0, 1.0, -1.0)])
    abs_a = np.stack([np.abs(a0), np.abs(a1)])
    if hand_contact == "free":
        return Cut.pack(sign=sign, abs_a=abs_a, b=b_)
    if hand_contact == "grip":
        h0, h1 = a0 - grip_coefficient * b_[0], a1 - grip_coefficient * b_[1]
    elif hand_contact == "press":
        h0, h1 = -b_[0], -b_[1]
    else:
        raise ValueError(f"hand_contact = {hand_contact!r}: allowed {', '.join(CONTACT_RULES)}")
    h = np.stack([h0, h1])
    # the cut line h . tau = 0: tau = s e, s >= 0, e = +-(-h1, h0) towards increasing F_t
    ad = a0 * -h1 + a1 * h0
    up = np.where(ad > 0, 1.0, -1.0)
    e = np.stack([-h1 * up, h0 * up])
    other = np.moveaxis(np.asarray(other_Nm, float), -1, 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / np.abs(e)                       # inf where e = 0: no bound on that joint
        on_drive = (e > 0) == (sign > 0)            # e meets the drive-side bound of the joint
        k_drive = np.where(on_drive & (e != 0), inv, 0.0)
        s_other = np.where(e == 0, np.inf, np.where(on_drive, 0.0, other * inv))
    s_other[0] = np.where((e[0] == 0) & (e[1] == 0), 0.0, s_other[0])
    return Cut.pack(sign=sign, abs_a=abs_a, b=b_, g=h * sign - 1e-12 * np.abs(h), e=e,
                    abs_ad=np.abs(ad)[None], k_drive=k_drive, s_other=s_other)


def tangential(cut: Cut, drive_Nm, *, out_of_plane_factor=1.0, full=False):
    """F_t [N] of the best admissible pair given each joint's drive-side bound ``drive_Nm``
    (2, S) (>= 0); with ``full``, ``(f_t, tau (2, S))`` before the out-of-plane factor."""
    d0, d1 = drive_Nm[0], drive_Nm[1]
    best = cut.abs_a[0] * d0
    best += cut.abs_a[1] * d1                        # the box's best corner: a . tau
    if cut.g is not None:
        bad = cut.g[0] * d0
        bad += cut.g[1] * d1
        bad = bad > 0.0                             # the corner breaks the contact condition
        if bad.any():                               # the best end of the cut line in the box
            s = cut.k_drive[0] * d0
            s += cut.s_other[0]
            s1 = cut.k_drive[1] * d1
            s1 += cut.s_other[1]
            s = np.minimum(s, s1)
            best = np.where(bad, s * cut.abs_ad[0], best)
    else:
        bad = None
    best = np.maximum(best, 0.0)
    k = float(out_of_plane_factor)
    if not full:
        return best * k if k != 1.0 else best
    pos = best > 0
    t0, t1 = cut.sign[0] * d0, cut.sign[1] * d1
    if bad is not None and bad.any():
        t0, t1 = np.where(bad, s * cut.e[0], t0), np.where(bad, s * cut.e[1], t1)
    tau = np.stack([np.where(pos, t0, 0.0), np.where(pos, t1, 0.0)])
    return best, tau


class DriveTerms(Cut):
    """The speed-independent parts of the best hand force at each hand position, arrays
    ``(2,) + S`` (joint first): the contact :class:`Cut`'s fields, the isometric torque of each
    joint's drive-side actuator (flexion where a > 0, else extension; 0 where the sign rule
    forbids it), and its concentric bound's speed dependence: T = max(0, (iso + num v) /
    (1 + den v)) for the separable torque models (joint speed w = |a| v k, so num = iso b |a| k,
    den = c |a| k with the velocity factor's b, c), ``act`` / ``w_per_v`` / ``q`` / ``allowed``
    (the sign rule's 0/1, None: all) for the others."""

    FIELDS = Cut.FIELDS + ("iso", "num", "den", "act", "w_per_v", "q", "allowed")

    @property
    def cut(self) -> Cut:
        return self


def drive_terms(a, b, iso_Nm, q_rad, model, *, sign_rule="concentric", hand_contact="grip",
                grip_coefficient=1.5, joint_speed_per_v=1.0) -> DriveTerms:
    """:class:`DriveTerms` from the hand geometry a, b ``S + (2,)``, the isometric torques
    ``iso_Nm`` ``S + (2, 2)`` [joint, flexion|extension], the joint angles ``q_rad`` ``S + (2,)``
    and a :class:`rcmodel.model.body.strength.TorqueModel`; the joint speeds are |a| x
    ``joint_speed_per_v`` x v.

    The bounds are those of :func:`torque_bounds` for a hand moving with the rim (v >= 0):
    a joint that drives the rim turns in its drive direction (concentric), the other direction is
    eccentric (``ECCENTRIC_FACTOR`` x isometric; at v = 0 the two agree as the factor is 1).
    """
    up = np.moveaxis(np.asarray(a) > 0, -1, 0)          # (2, S): the joint drives by flexing
    iso = np.moveaxis(np.asarray(iso_Nm, float), -2, 0)  # (2, S, 2): [joint, ..., direction]
    drive = np.where(up, iso[..., 0], iso[..., 1])
    other = ECCENTRIC_FACTOR * np.where(up, iso[..., 1], iso[..., 0])
    allowed = None
    if sign_rule == "push":   # shoulder flexion and elbow extension only
        allowed = np.stack([up[0], ~up[1]])
        drive, other, allowed = drive * allowed, other * ~allowed, allowed * 1.0
    elif sign_rule != "concentric":
        raise ValueError(f"sign_rule = {sign_rule!r}: allowed 'concentric' or 'push'")
    cut = prepare(a, b, np.moveaxis(other, 0, -1), hand_contact=hand_contact,
                  grip_coefficient=grip_coefficient)
    w_per_v = cut.abs_a * float(joint_speed_per_v)
    direction = np.where(up, 0, 1)
    joint = np.arange(2).reshape((2,) + (1,) * (up.ndim - 1))
    if model.separable:
        vb, vc = model.vf_b.reshape(2, 2), model.vf_c.reshape(2, 2)
        return DriveTerms.pack(**cut.fields(), iso=drive, num=drive * vb[joint, direction] * w_per_v,
                               den=vc[joint, direction] * w_per_v)
    return DriveTerms.pack(**cut.fields(), iso=drive, act=2 * joint + direction, w_per_v=w_per_v,
                           q=np.moveaxis(np.asarray(q_rad, float), -1, 0), allowed=allowed)


def drive_bounds(pre: DriveTerms, model, v_m_s):
    """Each joint's torque bound in its drive direction at chair speed ``v_m_s`` (>= 0),
    ``(2,) + S`` [N m]: the concentric torque at the joint speed the rim imposes."""
    v = np.asarray(v_m_s, float)
    if pre.num is not None:
        d = pre.num * v
        d += pre.iso
        den = pre.den * v
        den += 1.0
        d /= den
        return np.maximum(d, 0.0, out=d) if d.ndim else max(float(d), 0.0)
    w = pre.w_per_v * v
    act, q = np.broadcast_arrays(pre.act.astype(int), pre.q, w)[:2]
    t = model.torque(act, q, w)
    return t if pre.allowed is None else t * pre.allowed


def best_drive(cut: Cut, drive_Nm, *, out_of_plane_factor=1.0) -> HandForce:
    """:class:`HandForce` of the best admissible pair given the drive-side bounds (2, S)."""
    best, tau = tangential(cut, np.asarray(drive_Nm, float), full=True)
    k = float(out_of_plane_factor)
    f_n = cut.b[0] * tau[0] + cut.b[1] * tau[1]
    f_abs = np.hypot(best, f_n)  # the hand's whole effort keeps the 2-D size
    return HandForce(tau_Nm=np.moveaxis(tau, 0, -1), f_t_N=k * best, f_n_N=k * f_n, f_abs_N=f_abs)
