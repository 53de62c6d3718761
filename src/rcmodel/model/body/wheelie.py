"""Wheelie check: does the front wheel lift while the chair accelerates? (paper sec. 4, ref. 17)

The paper ends with "a last model ... to determine the optimal position of the centre of mass of the
athlete and his wheelchair set in order to avoid the wheelie effect during the acceleration phase"
(Kirby et al. 2006, the manual-wheelchair wheelie review) and gives no equation. This is the
rigid-body moment balance that such a check rests on.

Chair and athlete are one rigid body of mass m (``setup.total_mass_kg``) that translates with
acceleration a while both wheels touch the ground. Its centre of mass G lies d ahead of the rear
axle (``chair.centre_of_mass_ahead_mm``) and h above the ground (``chair.centre_of_mass_height_mm``);
the front-wheel contact F is L ahead of the rear-wheel contact R (``chair.wheelbase_mm``); R lies
under the rear axle. External forces: the weight m g at G, the rear normal force and the traction
(propulsion minus rolling resistance) at R, the front normal force N_f and the front rolling
resistance at F. Moments about R (counter-clockwise, i.e. front-up, positive; +x forward, +y up):
the traction at R has no arm, the front rolling resistance acts along the ground through R's
height, and for a body that does not rotate the moments equal the moment of m a about R:

.. math:: L N_f - m g d = -m a h
          \\quad\\Longrightarrow\\quad N_f = \\frac{m (g d - a h)}{L}.

The front wheel unloads (N_f = 0) at the critical acceleration a_c = g d / h and lifts above it;
the wheelbase sets the front load, not the threshold. For a given peak acceleration a_max the
centre of mass must lie at least d_min = a_max h / g ahead of the rear axle.

Neglected (small at the start): air drag, which acts above the ground and would add a front-up
moment (zero at rest), and the spin-up of the rear wheels, whose angular momentum grows with the
speed and adds I_w a / R_wheel to m a h (for two racing wheels of ~0.065 kg m^2 each, an
unverified figure, that is ~0.37 a N m against m a h ~ 21 a N m, i.e. h raised by ~5 mm).

The accelerations come from the sprint model (:mod:`rcmodel.model.paper.sprint`): ``acceleration_m_s2`` is
each cycle's mean, (W - E_n) / (m pi D_wheel), the quantity checked here. Within a push the force
is concentrated on the contact phase, so the instantaneous peak is larger than the cycle mean; the
sprint table's ``peak_acceleration_m_s2`` (the largest 1 deg step's force) shows it, but at rest
(the first cycle, every joint isometric) the model's step force near a straight elbow is the toggle
lever's, unlimited by grip (thousands of newtons in one degree), so it is not used for the verdict.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def geometry(setup):
    """(d, h, L) [m]: centre of mass ahead of the rear axle, its height, and the wheelbase."""
    c = setup.chair
    return (c.centre_of_mass_ahead_mm / 1000.0, c.centre_of_mass_height_mm / 1000.0,
            c.wheelbase_mm / 1000.0)


def critical_acceleration(setup) -> float:
    """a_c = g d / h [m/s^2]: above it the front wheel lifts."""
    d, h, _ = geometry(setup)
    return setup.environment.gravity_m_s2 * d / h


def front_wheel_load(setup, acceleration_m_s2):
    """N_f = m (g d - a h) / L [N] (negative: the wheel would have to pull the ground; it lifts)."""
    d, h, L = geometry(setup)
    a = np.asarray(acceleration_m_s2, float)
    out = setup.total_mass_kg * (setup.environment.gravity_m_s2 * d - a * h) / L
    return float(out) if out.ndim == 0 else out


def minimum_ahead_mm(setup, acceleration_m_s2) -> float:
    """d_min = a h / g [mm]: the smallest centre-of-mass distance ahead of the rear axle that keeps
    the front wheel down at acceleration a."""
    _, h, _ = geometry(setup)
    return float(np.max(acceleration_m_s2)) * h / setup.environment.gravity_m_s2 * 1000.0


@dataclass(frozen=True)
class WheelieCheck:
    """Result of :func:`check` (accelerations in m/s^2, loads in N, distances in mm)."""

    lifts: bool
    a_max_m_s2: float
    cycle_of_max: int
    a_critical_m_s2: float
    margin_m_s2: float
    front_load_min_N: float
    front_load_static_N: float
    centre_of_mass_ahead_mm: float
    d_min_mm: float

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def check(setup, acceleration_m_s2) -> WheelieCheck:
    """Wheelie check over a race's per-cycle mean accelerations [m/s^2].

    ``margin_m_s2`` = a_c - a_max (> 0: the front wheel stays down); ``cycle_of_max`` is 1-based.
    """
    a = np.asarray(acceleration_m_s2, float).reshape(-1)
    if a.size == 0:
        raise ValueError("no acceleration given")
    i = int(np.nanargmax(a))
    a_max = float(a[i])
    a_c = critical_acceleration(setup)
    return WheelieCheck(
        lifts=bool(a_max > a_c), a_max_m_s2=a_max, cycle_of_max=i + 1, a_critical_m_s2=a_c,
        margin_m_s2=a_c - a_max, front_load_min_N=front_wheel_load(setup, a_max),
        front_load_static_N=front_wheel_load(setup, 0.0),
        centre_of_mass_ahead_mm=setup.chair.centre_of_mass_ahead_mm,
        d_min_mm=minimum_ahead_mm(setup, a_max))


def check_race(setup, result) -> WheelieCheck:
    """:func:`check` on a :class:`rcmodel.model.paper.sprint.SprintResult` (its table's accelerations)."""
    return check(setup, result.table["acceleration_m_s2"])
