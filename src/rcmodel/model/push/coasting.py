"""The chair coasting against its resistance, M dv/dt = -(f0 + f2 v^2): closed forms.

The recovery phase of the push-recovery model (:mod:`rcmodel.model.push.stroke`): the hands are
off the rims and only the rolling and air resistance (:mod:`rcmodel.model.body.resistance`,
F_res = f0 + f2 v^2) act on the effective mass M.
"""

from __future__ import annotations

import numpy as np


def coast(v0_m_s, t_s, *, mass_kg, f0_N, f2_N_s2_m2):
    """Speed and distance after coasting ``t_s`` from ``v0_m_s``: M dv/dt = -(f0 + f2 v^2).

    .. math:: v = c \\tan(\\varphi_0 - k t),\\quad x = \\frac{M}{f_2}
              \\ln\\frac{\\cos(\\varphi_0 - k t)}{\\cos\\varphi_0},\\quad c = \\sqrt{f_0/f_2},\\;
              k = \\sqrt{f_0 f_2}/M,\\; \\varphi_0 = \\arctan(v_0/c)

    (and its limits f0 = 0, f2 = 0); the chair stays at rest once stopped. Broadcasts.
    """
    v0 = np.asarray(v0_m_s, float)
    t = np.asarray(t_s, float)
    m, f0, f2 = float(mass_kg), float(f0_N), float(f2_N_s2_m2)
    if f0 > 0 and f2 > 0:
        c, k = np.sqrt(f0 / f2), np.sqrt(f0 * f2) / m
        phi0 = np.arctan(v0 / c)
        tt = np.minimum(t, phi0 / k)
        return c * np.tan(phi0 - k * tt), m / f2 * np.log(np.cos(phi0 - k * tt) / np.cos(phi0))
    if f2 > 0:
        s = 1 + f2 * v0 * t / m
        return v0 / s, m / f2 * np.log(s)
    if f0 > 0:
        tt = np.minimum(t, m * v0 / f0)
        return v0 - f0 * tt / m, v0 * tt - f0 * tt * tt / (2 * m)
    return v0 + 0 * t, v0 * t


def coast_time(v0_m_s, distance_m, *, mass_kg, f0_N, f2_N_s2_m2):
    """Time to coast ``distance_m`` from ``v0_m_s`` (inverse of :func:`coast`; inf if it stops)."""
    v0 = np.asarray(v0_m_s, float)
    d = np.asarray(distance_m, float)
    m, f0, f2 = float(mass_kg), float(f0_N), float(f2_N_s2_m2)
    with np.errstate(divide="ignore", invalid="ignore"):
        if f0 > 0 and f2 > 0:
            c, k = np.sqrt(f0 / f2), np.sqrt(f0 * f2) / m
            phi0 = np.arctan(v0 / c)
            arg = np.cos(phi0) * np.exp(f2 * d / m)
            return np.where(arg <= 1, (phi0 - np.arccos(np.minimum(arg, 1))) / k, np.inf)
        if f2 > 0:
            return (np.expm1(f2 * d / m)) * m / (f2 * v0)
        if f0 > 0:
            disc = v0 * v0 - 2 * f0 * d / m
            return np.where(disc >= 0, (v0 - np.sqrt(np.maximum(disc, 0))) * m / f0, np.inf)
        return d / v0


def coast_down_time(v0_m_s, v1_m_s, *, mass_kg, f0_N, f2_N_s2_m2):
    """Time for the coasting chair to slow from ``v0_m_s`` to ``v1_m_s`` (<= v0) [s]:

    .. math:: t = \\frac{M}{\\sqrt{f_0 f_2}} \\Big(\\arctan\\frac{v_0}{c} - \\arctan\\frac{v_1}{c}\\Big),
              \\quad c = \\sqrt{f_0 / f_2}

    (and its limits f0 = 0, f2 = 0; inf without resistance); 0 where v1 >= v0. Broadcasts.
    """
    v0, v1 = np.asarray(v0_m_s, float), np.asarray(v1_m_s, float)
    v1 = np.minimum(v1, v0)
    m, f0, f2 = float(mass_kg), float(f0_N), float(f2_N_s2_m2)
    with np.errstate(divide="ignore", invalid="ignore"):
        if f0 > 0 and f2 > 0:
            c = np.sqrt(f0 / f2)
            t = m / np.sqrt(f0 * f2) * (np.arctan(v0 / c) - np.arctan(v1 / c))
        elif f2 > 0:
            t = m / f2 * (1 / v1 - 1 / v0)
        elif f0 > 0:
            t = m * (v0 - v1) / f0
        else:
            t = np.where(v1 < v0, np.inf, 0.0)
    return np.where(v1 >= v0, 0.0, t)
