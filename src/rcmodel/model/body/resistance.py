"""Rolling resistance, aerodynamic drag and the energy one push cycle must supply.

The paper names its models (rolling: Masson 2015, not retrievable; drag: "adapted from" Samozino et
al. 2016) but gives no number; the values are those of research/literature.md sec. 3 and 4.
"""

from __future__ import annotations

import numpy as np

RHO0_KG_M3 = 1.293  #: dry air at 0 C, 760 Torr (Samozino et al. 2016)


def rolling_force(v_m_s, mass_kg, mu, mu2_s2_m2=0.0, gravity_m_s2=9.81):
    """Rolling resistance F_rr = (mu0 + mu2 v^2) m g [N].

    Constant mu (the default, mu2 = 0) or the weak speed dependence reported for coast-down tests of
    sports wheelchairs (Chua et al.; literature.md 3b). Typical racing values 0.005-0.012.

    >>> round(rolling_force(8.0, 69.0, 0.008), 4)
    5.4151
    """
    v = np.asarray(v_m_s, float)
    out = (mu + mu2_s2_m2 * v * v) * mass_kg * gravity_m_s2
    return float(out) if out.ndim == 0 else out


def drag_force(v_m_s, drag_area_m2, air_density_kg_m3=1.205):
    """Aerodynamic drag F_a = 1/2 rho CdA v^2 [N] (still air).

    >>> round(drag_force(8.88, 0.22), 4)
    10.4517
    """
    v = np.asarray(v_m_s, float)
    out = 0.5 * air_density_kg_m3 * drag_area_m2 * v * v
    return float(out) if out.ndim == 0 else out


def samozino_frontal_area(height_m, mass_kg):
    """Frontal area A_f = 0.2025 h^0.725 m^0.425 x 0.266 [m^2] (Samozino et al. 2016).

    Du Bois body surface area times the frontal fraction 0.266 (Arsac & Locatelli 2002). A standing
    runner's area: it overestimates a racing posture 1.3-2.7x (literature.md 4a).
    doi:10.1111/sms.12490

    >>> round(samozino_frontal_area(1.75, 60), 3)
    0.46
    """
    return 0.2025 * height_m ** 0.725 * mass_kg ** 0.425 * 0.266


def samozino_drag_area(height_m, mass_kg, drag_coefficient=0.9):
    """C_d A_f with C_d = 0.9 (van Ingen Schenau et al. 1991, used by Samozino et al. 2016) [m^2]."""
    return drag_coefficient * samozino_frontal_area(height_m, mass_kg)


def air_density(pressure_torr=760.0, temperature_c=20.0):
    """rho = rho0 (P/760) 273/(273 + T) [kg/m^3] (Samozino et al. 2016).

    >>> round(air_density(760, 20), 3)
    1.205
    """
    return RHO0_KG_M3 * (pressure_torr / 760.0) * 273.0 / (273.0 + temperature_c)


def drag_area(setup) -> float:
    """The setup's C_d A [m^2]: the given value, or Samozino's when the file says ``samozino``."""
    env = setup.environment
    if env.drag_area_m2 == "samozino":
        return samozino_drag_area(setup.athlete.height_m, setup.athlete.body_mass_kg)
    return float(env.drag_area_m2)


def cycle_distance_m(setup) -> float:
    """Distance of one push cycle, one revolution of the rear wheel, pi D_wheel [m] (sec. 2.1).

    The one definition of the cycle length: the resistances (E_n per cycle), the sprint's cycle
    count and the push frequency all use it.
    """
    return float(np.pi * setup.chair.wheel_diameter_mm / 1000.0)


def energy_needed_coefficients(setup) -> tuple[float, float]:
    """(e0, e2) with E_n(v) = e0 + e2 v^2, the energy per cycle against resistance [J].

    .. math:: E_n(v) = (\\mu_0 m g + (\\mu_2 m g + \\tfrac12 \\rho C_dA) v^2)\\,\\pi D_{wheel}
    """
    env = setup.environment
    m, g = setup.total_mass_kg, env.gravity_m_s2
    dist = cycle_distance_m(setup)
    e0 = env.rolling_coefficient * m * g * dist
    e2 = (env.rolling_coefficient_v2_s2_m2 * m * g
          + 0.5 * env.air_density_kg_m3 * drag_area(setup)) * dist
    return e0, e2


def energy_needed(setup, v_m_s):
    """E_n(v) = (F_rr + F_a) pi D_wheel [J], the energy per cycle that holds speed v (sec. 2.1)."""
    e0, e2 = energy_needed_coefficients(setup)
    v = np.asarray(v_m_s, float)
    out = e0 + e2 * v * v
    return float(out) if out.ndim == 0 else out
