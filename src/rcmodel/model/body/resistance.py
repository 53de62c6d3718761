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


#: Drag-area ends of the ``drag_posture`` rules: MacLeish et al. 1993 (JRRD 30(2):233-249, scale model
#: in a wind tunnel: frontal area about +30 % with the trunk up; certainty A) and Forte et al. 2018
#: (PLoS ONE 13(2):e0193658, CFD on a scanned sprinter: C_dA 0.24-0.41 m2 across the stroke; A).
TRUNK_UP_FRONTAL_GAIN = 0.30
FORTE_DRAG_AREA_M2 = (0.24, 0.41)


def trunk_height_m(beta_rad, torso_m, trunk_depth_m):
    """Height of the trunk's frontal projection [m]: h(beta) = L |sin(beta)| + d cos(beta) (a band of
    length L and depth d at beta to the horizontal, seen from ahead; head-down shows as much as up)."""
    beta = np.asarray(beta_rad, float)
    return torso_m * np.abs(np.sin(beta)) + trunk_depth_m * np.cos(beta)


def posture_drag_area(setup, rule, beta_rad, torso_m, trunk_depth_m):
    """C_d A [m^2] at trunk angle beta for the ``drag_posture`` rule (``Params.drag_posture``).

    With s(beta) = (h(beta) - h_ref) / (h(90 deg) - h(0)) the trunk's projected height
    (:func:`trunk_height_m`) as a share of its rise from lying (beta = 0) to upright:

    ``frontal_area`` (default)
        C_dA = C_dA_file (1 + 0.30 s), h_ref = h(seat.torso_deg): the file's drag area holds at the
        file's trunk angle and grows by MacLeish et al.'s +30 % from trunk down to trunk up (C_d
        held constant: a frontal-area model). ASSUMPTION: the +30 % spread linearly over the
        projected trunk height between beta = 0 and 90 deg (the study's angles are not in the abstract).
    ``forte_range``
        C_dA = 0.24 + 0.17 s, h_ref = h(0): Forte et al.'s CFD range across the stroke put on the
        trunk angle (ASSUMPTION: the study varies arm and trunk together; which phase has the most
        drag is not in the abstract).
    ``fixed``
        the file's drag area at every beta (the paper's model, :func:`drag_area`).
    """
    base = drag_area(setup)
    if rule == "fixed":
        return np.full(np.shape(beta_rad), base) if np.ndim(beta_rad) else base
    span = trunk_height_m(np.pi / 2, torso_m, trunk_depth_m) - trunk_height_m(0.0, torso_m, trunk_depth_m)
    h = trunk_height_m(beta_rad, torso_m, trunk_depth_m)
    if rule == "frontal_area":
        ref = trunk_height_m(np.deg2rad(setup.seat.torso_deg), torso_m, trunk_depth_m)
        out = base * (1.0 + TRUNK_UP_FRONTAL_GAIN * (h - ref) / span)
    elif rule == "forte_range":
        lo, hi = FORTE_DRAG_AREA_M2
        out = lo + (hi - lo) * (h - trunk_height_m(0.0, torso_m, trunk_depth_m)) / span
    else:
        raise ValueError(f"drag_posture = {rule!r}: allowed frontal_area, forte_range, fixed")
    return float(out) if np.ndim(out) == 0 else out
