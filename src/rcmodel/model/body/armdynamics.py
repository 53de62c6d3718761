"""Two-link planar arm, shoulder fixed: mass matrix, velocity terms, gravity, in the model's joint angles.

Joint angles are those of :mod:`rcmodel.model.body.strength` (flexion positive): q_s = delta, the
shoulder flexion from the trunk line, and q_e = pi - gamma, the elbow flexion. With the torso at beta
the links point at (:func:`rcmodel.model.body.kinematics.forward`)

.. math:: \\varphi_1 = \\beta + \\pi + q_s,\\qquad \\varphi_2 = \\varphi_1 + q_e,

so both joint torques (flexion positive) turn their links counter-clockwise. With the link data of
:class:`rcmodel.model.body.inertia.ArmInertia` (l_1, m_i, c_i, I_i about each CoM) the Lagrangian gives

.. math:: M(q)\\,\\ddot q + h(q, \\dot q) + G(q) = \\tau,

.. math:: M_{11} = I_1 + m_1 c_1^2 + I_2 + m_2 (l_1^2 + c_2^2 + 2 l_1 c_2 \\cos q_e),\\quad
          M_{12} = I_2 + m_2 (c_2^2 + l_1 c_2 \\cos q_e),\\quad M_{22} = I_2 + m_2 c_2^2,

.. math:: h = m_2 l_1 c_2 \\sin q_e \\,(-2 \\dot q_s \\dot q_e - \\dot q_e^2,\\; \\dot q_s^2),

.. math:: G = g\\,(m_1 c_1 \\cos\\varphi_1 + m_2 (l_1 \\cos\\varphi_1 + c_2 \\cos\\varphi_2),\\;
          m_2 c_2 \\cos\\varphi_2)

(e.g. Spong, Hutchinson & Vidyasagar, Robot Modeling and Control, 2006, sec. 7.4, in relative angles).
The shoulder is fixed in the chair's frame: the trunk's own motion (7.8 deg in the push, R88) and the
chair's deceleration while coasting (|a| = F_res / M, about 0.3 m/s^2 against g = 9.81 m/s^2, a
pseudo-force not included) are neglected; the motion is planar (the arm's abduction and the shoulder's
3-D motion are not modelled). Every function broadcasts over leading axes (``q``, ``qd`` ``S + (2,)``).
"""

from __future__ import annotations

import numpy as np


def _angles(q, beta_rad):
    q = np.asarray(q, float)
    phi1 = np.asarray(beta_rad, float) + np.pi + q[..., 0]
    return q, phi1, phi1 + q[..., 1]


def mass_matrix(q, arm):
    """M(q), shape ``S + (2, 2)`` [kg m^2]."""
    q = np.asarray(q, float)
    c = np.cos(q[..., 1])
    m2l = arm.m2_kg * arm.l1_m * arm.c2_m
    m22 = arm.i2_kg_m2 + arm.m2_kg * arm.c2_m ** 2
    m12 = m22 + m2l * c
    m11 = (arm.i1_kg_m2 + arm.m1_kg * arm.c1_m ** 2 + m22 + arm.m2_kg * arm.l1_m ** 2
           + 2 * m2l * c)
    return np.stack([np.stack([m11, m12], -1), np.stack([m12, np.broadcast_to(m22, m11.shape)], -1)],
                    -2)


def velocity_terms(q, qd, arm):
    """h(q, qd): Coriolis and centrifugal torques, ``S + (2,)`` [N m]."""
    q, qd = np.asarray(q, float), np.asarray(qd, float)
    k = arm.m2_kg * arm.l1_m * arm.c2_m * np.sin(q[..., 1])
    w1, w2 = qd[..., 0], qd[..., 1]
    return np.stack([-k * (2 * w1 * w2 + w2 * w2), k * w1 * w1], -1)


def gravity(q, arm, beta_rad, g_m_s2=9.81):
    """G(q) = dV/dq, ``S + (2,)`` [N m] (V: the links' potential energy)."""
    _, p1, p2 = _angles(q, beta_rad)
    g2 = g_m_s2 * arm.m2_kg * arm.c2_m * np.cos(p2)
    g1 = g_m_s2 * (arm.m1_kg * arm.c1_m + arm.m2_kg * arm.l1_m) * np.cos(p1) + g2
    return np.stack([g1, g2], -1)


def acceleration(q, qd, tau, arm, beta_rad, g_m_s2=9.81):
    """q_dd = M^-1 (tau - h - G), ``S + (2,)`` [rad/s^2] (the 2x2 inverse in closed form)."""
    m = mass_matrix(q, arm)
    rhs = np.asarray(tau, float) - velocity_terms(q, qd, arm) - gravity(q, arm, beta_rad, g_m_s2)
    det = m[..., 0, 0] * m[..., 1, 1] - m[..., 0, 1] * m[..., 1, 0]
    a1 = (m[..., 1, 1] * rhs[..., 0] - m[..., 0, 1] * rhs[..., 1]) / det
    a2 = (-m[..., 1, 0] * rhs[..., 0] + m[..., 0, 0] * rhs[..., 1]) / det
    return np.stack([a1, a2], -1)


def energy(q, qd, arm, beta_rad, g_m_s2=9.81):
    """Kinetic + potential energy [J] (potential zero at the shoulder's height)."""
    q, qd = np.asarray(q, float), np.asarray(qd, float)
    m = mass_matrix(q, arm)
    kin = 0.5 * np.einsum("...i,...ij,...j->...", qd, m, qd)
    _, p1, p2 = _angles(q, beta_rad)
    pot = g_m_s2 * (arm.m1_kg * arm.c1_m * np.sin(p1)
                    + arm.m2_kg * (arm.l1_m * np.sin(p1) + arm.c2_m * np.sin(p2)))
    return kin + pot
