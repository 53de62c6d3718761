"""The energy page ("Energy per push cycle"): the paper model's cycle at the paper's optimal shoulder.

:func:`reference` is the paper model at the paper's optimal shoulder (sec. 3.1): its cruising speed
v_max (the root of W(v) = E_n(v), :func:`rcmodel.model.paper.longdist.max_speed`) and the cycle at
the paper's cruising speed (:func:`rcmodel.model.paper.cycle.evaluate`). :func:`reference_texts`
words the numbers both the methods page and the energy page quote (the one place they are
computed and rounded). :func:`study` adds what the energy page shows (the cycle at 5 m/s and at
v_max, W(v) against E_n(v), both sign rules); :func:`texts` gives its glue strings.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rcmodel import paper
from rcmodel.inputs.config import Params, Setup, load
from rcmodel.model.body import resistance, strength
from rcmodel.model.paper import cycle, longdist
from rcmodel.studies import scans

#: The slow speed the page compares with [m/s] and the speeds of its W(v) figure.
SLOW_M_S = 5.0
CURVE_SPEEDS_M_S = np.round(np.linspace(0.0, 12.0, 121), 2)


def _load(setup, params):
    return load() if setup is None or params is None else (setup, params)


@dataclass(frozen=True)
class Reference:
    """The paper model at the paper's optimal shoulder (:data:`rcmodel.paper.LONG_FINE_SHOULDER_MM`)."""

    shoulder_m: tuple[float, float]
    v_paper_m_s: float            # the paper's cruising speed there (sec. 3.1)
    v_max_m_s: float              # the model's cruising speed there
    at_paper: cycle.CycleResult   # the cycle at the paper's speed
    cycle_m: float                # distance per cycle, pi D_wheel [m]
    hand_speed_m_s: float         # the hand's speed along the rim at the paper's speed


def reference(setup: Setup | None = None, params: Params | None = None) -> Reference:
    """The model's v_max and the cycle at v = 8.88 m/s at the paper's optimal shoulder.

    The hand moves along the rim at v r_rim / r_wheel (it rolls with the pushrim of radius r_rim
    while the chair moves at v on wheels of radius r_wheel).
    """
    setup, params = _load(setup, params)
    x, y = (c / 1000 for c in paper.LONG_FINE_SHOULDER_MM)
    v = paper.LONG_FINE_V_MAX_M_S
    chair = setup.chair
    return Reference(shoulder_m=(x, y), v_paper_m_s=v,
                     v_max_m_s=float(longdist.max_speed(setup, params, x, y).v_max_m_s),
                     at_paper=cycle.evaluate(setup, params, x, y, v),
                     cycle_m=float(resistance.cycle_distance_m(setup)),
                     hand_speed_m_s=v * chair.rim_radius_m / chair.wheel_radius_m)


def joint_speeds_deg_s(result: cycle.CycleResult) -> np.ndarray:
    """(n, 2) shoulder and elbow speeds [deg/s] over the steps where the hand holds the rim."""
    return np.rad2deg(result.joint_speed_rad_s[result.reachable])


def reference_texts(ref: Reference) -> dict[str, str]:
    """The numbers the methods page and the energy page both quote, rounded once."""
    speeds = joint_speeds_deg_s(ref.at_paper)
    return {"cycle_m": f"{ref.cycle_m:.3f}", "hand_speed": f"{ref.hand_speed_m_s:.2f}",
            "median_shoulder_speed": f"{np.median(speeds[:, 0]):.0f}",
            "median_elbow_speed": f"{np.median(speeds[:, 1]):.0f}",
            "En_888": f"{ref.at_paper.energy_needed_J:.1f}"}


@dataclass(frozen=True)
class EnergyStudy:
    """Everything the energy page shows."""

    ref: Reference
    at_slow: cycle.CycleResult      # the cycle at :data:`SLOW_M_S`
    at_vmax: cycle.CycleResult      # the cycle at the model's v_max
    omega_max_deg_s: np.ndarray     # the speed at which each actuator's torque reaches zero
    curves: dict                    # :func:`rcmodel.studies.scans.energy_vs_speed`
    sign_table: object              # :func:`rcmodel.studies.scans.sign_rule_table` (numbers)


def study(setup: Setup | None = None, params: Params | None = None) -> EnergyStudy:
    """The page's cycles, curves and the sign-rule table (the paper's dataset by default)."""
    setup, params = _load(setup, params)
    ref = reference(setup, params)
    x, y = ref.shoulder_m
    model = strength.for_setup(setup, params)
    return EnergyStudy(
        ref=ref, at_slow=cycle.evaluate(setup, params, x, y, SLOW_M_S),
        at_vmax=cycle.evaluate(setup, params, x, y, ref.v_max_m_s),
        omega_max_deg_s=np.rad2deg(strength.omega_max(model.vf_b, model.vf_c)),
        curves=scans.energy_vs_speed(setup, params, CURVE_SPEEDS_M_S),
        sign_table=scans.sign_rule_table(setup, params, speeds_m_s=(SLOW_M_S, ref.v_paper_m_s)))


def _columns(v_paper_m_s):
    return (f"W at {SLOW_M_S:g} m/s [J]", f"W at {v_paper_m_s:g} m/s [J]",
            f"E_n at {v_paper_m_s:g} m/s [J]")


def texts(s: EnergyStudy) -> dict[str, str]:
    """The glue strings of the energy page (with :func:`reference_texts`) and its figure labels."""
    ref, at = s.ref, s.ref.at_paper
    (c0, c1), = at.contact_deg
    w_slow, w_paper, _ = _columns(ref.v_paper_m_s)
    push = s.sign_table.set_index("sign rule").loc["push"]
    return {
        **reference_texts(ref),
        "v_max": f"{ref.v_max_m_s:.2f}",
        "W_5": f"{s.at_slow.energy_J:.1f}", "En_5": f"{s.at_slow.energy_needed_J:.1f}",
        "W_888": f"{at.energy_J:.1f}", "W_vmax": f"{s.at_vmax.energy_J:.1f}",
        "contact_start": f"{c0:.0f}", "contact_end": f"{c1:.0f}",
        "W_ratio_888": f"{at.energy_J / at.energy_needed_J:.0%}",
        "peak_speed_888": f"{joint_speeds_deg_s(at).max():.0f}",
        "omega_max_lo": f"{s.omega_max_deg_s.min():.0f}",
        "omega_max_hi": f"{s.omega_max_deg_s.max():.0f}",
        "W_5_push": f"{push[w_slow]:.1f}", "W_888_push": f"{push[w_paper]:.1f}",
        "v_max_push": f"{push['v_max [m/s]']:.2f}",
        "push_freq_vmax": f"{ref.v_max_m_s / ref.cycle_m:.1f}",
        "push_freq_888": f"{ref.v_paper_m_s / ref.cycle_m:.1f}",
        "curve_mark": f"paper {ref.v_paper_m_s:g} m/s",
        "curve_title": ("Energy per push cycle against speed, shoulder "
                        f"{paper.text()['paper_long_fine_shoulder_mm']} mm"),
    }
