"""Energy of one push cycle: joint work step by step (paper sec. 2.1, Fig. 4).

For each 1 deg step of the hand on the rim where the hand can hold the rim, each joint gives its
maximal torque (:mod:`rcmodel.model.body.strength`)
at its current angle and angular speed, and the energy of the
step is the joint work

.. math:: \\Delta W_k = \\sum_{j \\in \\{s, e\\}} T_j(q_j, |\\dot q_j|)\\,|dq_j/d\\alpha|\\,\\Delta\\alpha,
          \\qquad |\\dot q_j| = |dq_j/d\\alpha|\\,v / R_{wheel},

which equals the paper's "tangential force times one degree of hand travel" (F = J^-T tau; tested).
The cycle energy is W(v) = sum_k Delta W_k; E_n(v) = (F_rr + F_a) pi D_wheel is what one cycle must
supply (:func:`rcmodel.model.body.resistance.energy_needed`).

Sign rules (parameter ``sign_rule``; the paper does not say):

``concentric`` (default)
    every joint gives its maximal torque in the direction it moves, so no step does negative work.
    This is the paper's "the torque value used was the maximal torque exerted".
``push``
    only shoulder flexion and elbow extension act; a step where the shoulder extends or the elbow
    flexes gives nothing from that joint (negative work clipped).

The speed-independent parts (angles, rates, the actuator in use, T_iso g(q)) are computed once per
position in :class:`CycleTerms`; W at any number of speeds reuses them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rcmodel.inputs.choices import CHOICES
from rcmodel.model.body import kinematics, strength
from rcmodel.model.body.kinematics import STEP_RAD
from rcmodel.model.body.resistance import energy_needed


@dataclass(frozen=True)
class CycleTerms:
    """Per position (shape ``S``), per alpha step (``n``), per joint (2: shoulder, elbow).

    ``actuator`` is the index into :data:`rcmodel.model.body.strength.ACTUATORS` of the muscle group in use
    (-1 where none may act); ``q`` the joint angle in the strength source's convention [rad];
    ``rate`` = |dq/d alpha|; ``speed_per_v`` = joint speed per unit chair speed [rad/s per m/s];
    ``amp`` = T_iso g(q) |dq/d alpha| Delta alpha [J] (separable models, zero where no work);
    ``vf_b``, ``vf_c`` the velocity-factor coefficients of the actuator in use.
    """

    kin: kinematics.ArmKinematics
    reach: np.ndarray
    actuator: np.ndarray
    q: np.ndarray
    rate: np.ndarray
    speed_per_v: np.ndarray
    amp: np.ndarray | None
    vf_b: np.ndarray | None
    vf_c: np.ndarray | None
    model: strength.TorqueModel
    wheel_radius_m: float

    @property
    def shape(self):
        return self.speed_per_v.shape[:-2]

    def solver_coefficients(self):
        """(b s, c s, A s (b - c)): the speed-independent factors of W and dW/dv (cached)."""
        cached = self.__dict__.get("_solver")
        if cached is None:
            s = self.speed_per_v
            cached = (self.vf_b * s, self.vf_c * s, self.amp * s * (self.vf_b - self.vf_c))
            object.__setattr__(self, "_solver", cached)
        return cached

    def take(self, index) -> CycleTerms:
        """The positions ``index`` of the flattened position grid (``kin`` is dropped)."""
        def pick(a, tail):
            return None if a is None else a.reshape(-1, *a.shape[a.ndim - tail:])[index]

        out = CycleTerms(
            kin=None, reach=pick(self.reach, 1), actuator=pick(self.actuator, 2),
            q=pick(self.q, 2), rate=pick(self.rate, 2), speed_per_v=pick(self.speed_per_v, 2),
            amp=pick(self.amp, 2), vf_b=pick(self.vf_b, 2), vf_c=pick(self.vf_c, 2),
            model=self.model, wheel_radius_m=self.wheel_radius_m)
        if "_solver" in self.__dict__:
            object.__setattr__(out, "_solver",
                               tuple(pick(a, 2) for a in self.__dict__["_solver"]))
        return out


def terms(setup, params, shoulder_x_m, shoulder_y_m, *, beta_rad=None, dtype=np.float64,
          torque_model=None) -> CycleTerms:
    """Speed-independent cycle terms at shoulder position(s) [m] (broadcast, any shape).

    ``beta_rad`` is the torso angle (default: the seat's); ``torque_model`` defaults to
    :func:`rcmodel.model.body.strength.for_setup`.
    """
    kin = kinematics.for_setup(setup, shoulder_x_m, shoulder_y_m, beta_rad=beta_rad,
                               inc_form=params.inc_form, dtype=dtype,
                               shoulder_x=params.shoulder_x)
    model = torque_model if torque_model is not None else strength.for_setup(setup, params)
    return terms_from_kinematics(kin, model, params.sign_rule,
                                 wheel_radius_m=setup.chair.wheel_radius_m,
                                 velocity_scale=params.velocity_scale,
                                 push_direction=params.push_direction)


def terms_from_kinematics(kin, model, sign_rule="concentric", *, wheel_radius_m,
                          velocity_scale=1.0, push_direction="decreasing") -> CycleTerms:
    """:class:`CycleTerms` from kinematics and a torque model (see module docstring).

    ``push_direction="increasing"`` reads the rim the other way round (the hand moves towards
    increasing alpha): every joint's direction of motion flips.
    """
    dtype = kin.delta.dtype
    for choice, name in (("sign_rule", sign_rule), ("push_direction", push_direction)):
        if name not in CHOICES[choice]:   # parameter sets are validated: a programming error
            raise ValueError(f"{choice} = {name!r}: allowed {', '.join(CHOICES[choice])}")
    # joint angles in the strength convention: shoulder flexion delta, elbow flexion pi - gamma
    q = (kin.delta, (np.pi - kin.gamma).astype(dtype))
    # dq/dalpha; the hand moves towards decreasing alpha, so q_dot = -dq/dalpha * v / R_wheel and
    # a joint flexes (positive direction) where dq/dalpha < 0
    dq = (kin.d_delta, -kin.d_gamma)
    if push_direction == "increasing":
        dq = (-dq[0], -dq[1])
    reach = kin.reachable
    per_joint = []
    for j in (strength.SHOULDER, strength.ELBOW):
        flexing = dq[j] < 0
        flex_act, ext_act = 2 * j + strength.FLEXION, 2 * j + strength.EXTENSION
        actuator = np.where(flexing, np.int8(flex_act), np.int8(ext_act))
        allowed = reach.copy()
        if sign_rule == "push":
            # shoulder flexion and elbow extension only
            allowed &= flexing if j == strength.SHOULDER else ~flexing
        actuator = np.where(allowed, actuator, np.int8(-1))
        rate = np.where(allowed, np.abs(dq[j]), 0)
        entry = {"actuator": actuator, "rate": rate,
                 "speed_per_v": rate * dtype.type(velocity_scale / wheel_radius_m)}
        if model.separable:
            g_flex = model.angle_torque(flex_act, q[j]).astype(dtype, copy=False)
            g_ext = model.angle_torque(ext_act, q[j]).astype(dtype, copy=False)
            entry["amp"] = np.where(allowed, np.where(flexing, g_flex, g_ext), 0) * (
                rate * dtype.type(STEP_RAD))
            entry["vf_b"] = np.where(flexing, dtype.type(model.vf_b[flex_act]),
                                     dtype.type(model.vf_b[ext_act]))
            entry["vf_c"] = np.where(flexing, dtype.type(model.vf_c[flex_act]),
                                     dtype.type(model.vf_c[ext_act]))
        per_joint.append(entry)
    stacked = {k: np.stack([per_joint[0][k], per_joint[1][k]], axis=-1) for k in per_joint[0]}
    amp = stacked.get("amp")
    vf_b, vf_c = stacked.get("vf_b"), stacked.get("vf_c")
    actuator, rate, speed_per_v = stacked["actuator"], stacked["rate"], stacked["speed_per_v"]
    q = np.stack(q, axis=-1)
    return CycleTerms(kin=kin, reach=kin.reachable, actuator=actuator, q=q, rate=rate,
                      speed_per_v=speed_per_v, amp=amp, vf_b=vf_b, vf_c=vf_c, model=model,
                      wheel_radius_m=wheel_radius_m)


def scale_work(t: CycleTerms, factor) -> CycleTerms:
    """Terms whose W(v) is ``factor`` (shape ``S``) times that of ``t`` at every speed.

    The joint speeds are unchanged; only the work per step scales (``amp`` and ``rate``).
    """
    import dataclasses

    f = np.asarray(factor, dtype=t.rate.dtype)[..., None, None]
    return dataclasses.replace(t, rate=t.rate * f, amp=None if t.amp is None else t.amp * f)


def _speeds(v_m_s):
    return np.asarray(v_m_s, float)[..., None, None]


def joint_speeds(t: CycleTerms, v_m_s):
    """|q_dot| per step and joint [rad/s], shape ``broadcast(V, S) + (n, 2)``."""
    return t.speed_per_v * _speeds(v_m_s)


def joint_torques(t: CycleTerms, v_m_s):
    """Maximal torque of the actuator in use per step and joint [N m] (0 where none acts)."""
    w = joint_speeds(t, v_m_s)
    act = np.broadcast_to(np.maximum(t.actuator, 0), w.shape)
    tau = t.model.torque(act, np.broadcast_to(t.q, w.shape), w)
    return np.where(np.broadcast_to(t.actuator, w.shape) >= 0, tau, 0.0)


def joint_work(t: CycleTerms, v_m_s):
    """Work of each joint in each step [J], shape ``broadcast(V, S) + (n, 2)``."""
    if t.model.separable:
        x = t.speed_per_v * _speeds(v_m_s)
        return t.amp * np.maximum(0, (1 + t.vf_b * x) / (1 + t.vf_c * x))
    return joint_torques(t, v_m_s) * t.rate * STEP_RAD


def step_energy(t: CycleTerms, v_m_s):
    """Energy delivered in each 1 deg step [J], shape ``broadcast(V, S) + (n,)``."""
    return joint_work(t, v_m_s).sum(axis=-1)


def work(t: CycleTerms, v_m_s):
    """W(v): energy of one push cycle [J], shape ``broadcast(V, S)``.

    Examples
    --------
    >>> from rcmodel.inputs.config import load
    >>> setup, params = load()
    >>> t = terms(setup, params, 0.080, 0.332)
    >>> w = work(t, [0.0, 5.0, 8.88])
    >>> bool(w[0] > w[1] > w[2] > 0)
    True
    """
    return step_energy(t, v_m_s).sum(axis=-1)


def work_and_slope(t: CycleTerms, v_m_s):
    """(W(v), dW/dv) for separable models, one pass over the terms (used by the solvers).

    .. math:: W = \\sum A \\max(0, \\frac{1 + b s v}{1 + c s v}),\\qquad
              \\frac{dW}{dv} = \\sum_{f > 0} \\frac{A s (b - c)}{(1 + c s v)^2}

    Sums run in the terms' precision (float32 maps: ~1e-6 relative).
    """
    bs, cs, k = t.solver_coefficients()
    n = bs.shape[:-2]
    return rational_work_and_slope(*(a.reshape(*n, -1) for a in (t.amp, bs, cs, k)), v_m_s)


def rational_work_and_slope(amp, bs, cs, k, v_m_s, *, slope=True):
    """(W(v), dW/dv or None) of the flattened coefficients (A, b s, c s, A s (b - c)) [..., i]
    of :func:`work_and_slope`, summed over the last axis; ``v_m_s`` broadcasts against ``...``.
    Float64 results."""
    v = np.asarray(v_m_s, float)[..., None].astype(bs.dtype)
    den = cs * v
    den += 1
    np.reciprocal(den, out=den)
    f = bs * v
    f += 1
    f *= den
    np.maximum(f, 0, out=f)
    w = np.einsum("...i,...i->...", amp, f).astype(float)
    if not slope:
        return w, None
    den *= den
    den *= f > 0
    return w, np.einsum("...i,...i->...", k, den).astype(float)


@dataclass(frozen=True)
class CycleResult:
    """One position at one speed: totals and per-alpha traces (1-D over alpha)."""

    v_m_s: float
    energy_J: float
    energy_needed_J: float
    contact_deg: list
    alpha_deg: np.ndarray
    step_energy_J: np.ndarray
    cumulative_energy_J: np.ndarray
    torque_Nm: np.ndarray      # (n, 2) shoulder, elbow
    joint_speed_rad_s: np.ndarray  # (n, 2)
    actuator: np.ndarray       # (n, 2)
    reachable: np.ndarray

    def to_frame(self):
        """Per-alpha table with units in the column names."""
        import pandas as pd

        names = [strength.ACTUATORS[i][1] if i >= 0 else "none" for i in range(-1, 4)]
        return pd.DataFrame({
            "alpha_deg": self.alpha_deg,
            "reachable": self.reachable,
            "step_energy_J": self.step_energy_J,
            "cumulative_energy_J": self.cumulative_energy_J,
            "shoulder_torque_Nm": self.torque_Nm[:, 0],
            "elbow_torque_Nm": self.torque_Nm[:, 1],
            "shoulder_speed_deg_s": np.rad2deg(self.joint_speed_rad_s[:, 0]),
            "elbow_speed_deg_s": np.rad2deg(self.joint_speed_rad_s[:, 1]),
            "shoulder_action": [names[i + 1] for i in self.actuator[:, 0]],
            "elbow_action": [names[i + 1] for i in self.actuator[:, 1]],
        })


def cumulative_energy(step_energy_J):
    """Energy accumulated over alpha = 0, 1, ... 359 deg [J], as the paper's Fig. 4 plots it.

    The hand moves towards decreasing alpha, but the cycle total does not depend on the order of
    the sum; accumulating with increasing alpha gives the paper's rising curve, flat where the hand
    cannot hold the rim.
    """
    return np.cumsum(np.asarray(step_energy_J), axis=-1)


def evaluate(setup, params, shoulder_x_m, shoulder_y_m, v_m_s, *, beta_rad=None) -> CycleResult:
    """Energy of one cycle at one position and one speed, with per-alpha traces."""
    t = terms(setup, params, float(shoulder_x_m), float(shoulder_y_m), beta_rad=beta_rad)
    v = float(v_m_s)
    step = step_energy(t, v)
    return CycleResult(
        v_m_s=v, energy_J=float(step.sum()), energy_needed_J=float(energy_needed(setup, v)),
        contact_deg=kinematics.contact_runs(kinematics.ALPHA_DEG, t.reach),
        alpha_deg=kinematics.ALPHA_DEG.copy(), step_energy_J=step,
        cumulative_energy_J=cumulative_energy(step), torque_Nm=joint_torques(t, v),
        joint_speed_rad_s=np.where(t.actuator >= 0, joint_speeds(t, v), 0.0),
        actuator=t.actuator, reachable=t.reach,
    )
