"""Segment estimates from stature, body mass and sex: the one home of the body's proportions.

:func:`estimate` returns, for every segment the posture model and the arm model use, an
:class:`Estimate` keyed by the athlete-file field it fills (``arm_length_mm``, ``thigh_depth_mm``, ...):
the value, its unit, the source of the proportion and the landmarks to measure instead. An athlete file
that gives a field wins; an estimate is used only where the file is silent, and is marked as one.

Lengths are de Leva's (1996) mean segment lengths as fractions of the sample's stature (Table 1;
male sample 1741 mm, female 1735 mm), the same proportions the repository's athlete files already use
for the arm (``data/athletes/*.yaml``: upper arm 0.1618 h, forearm + half hand 0.179 h):

====================  =============================================  ==============  ==============
field                 landmarks (de Leva's endpoints)                male / stature  female
====================  =============================================  ==============  ==============
arm_length_mm         shoulder joint centre - elbow joint centre     281.7 / 1741    275.1 / 1735
forearm_length_mm     elbow joint centre - grip (wrist + half hand)  268.9 + 86.2/2  264.3 + 78.0/2
torso_length_mm       hip joint centre - shoulder (de Leva: mid-hip   531.9           529.3
                      to C7, CERV-MIDH)
thigh_length_mm       hip joint centre - knee joint centre           422.2           368.5
shank_length_mm       knee joint centre - lateral malleolus          434.0           432.3
====================  =============================================  ==============  ==============

The male row is the one quoted in ``research/literature.md`` (READ in code citing de Leva's Table 4:
0.1618 h, 0.1545 h, 0.0495 h); the female row and the trunk, thigh and shank lengths are recalled from
de Leva's Table 1 and **not checked at the source** (certainty Q). The model's torso length runs from
the hip (pelvis) point to the shoulder joint (``Seat`` docstring, Annex); de Leva's trunk ends at C7,
which stands a few centimetres above the shoulder joint: an estimate, flagged as such.

Depths (front-to-back thickness, used by :mod:`rcmodel.model.body.posture` for the trunk meeting the
thighs and the hip's height above the seat) are **ASSUMPTIONS**: approximate means of the US Army
survey ANSUR II (Gordon et al. 2014; chest depth, thigh clearance, calf circumference / pi), recalled
and not verified at the source, scaled from the survey's mean stature and mass to the athlete's as the
square root of mass per stature (a cross-section whose area is mass / (density x length), both of its
widths growing alike). Chronic spinal-cord injury shifts mass from the legs to the trunk and arms
(Fang et al. 2017, posture-recovery.md sec. 2): a T54 athlete's thighs are likely thinner than these
estimates; measure them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from rcmodel.errors import InputError

#: The sexes :func:`estimate` accepts (an athlete file's ``athlete.sex``).
SEXES = ("male", "female")
#: Allowed input ranges (the athlete file's own ranges for stature and mass, ``inputs/config.py``).
HEIGHT_RANGE_M = (1.0, 2.5)
BODY_MASS_RANGE_KG = (20.0, 200.0)

_DE_LEVA = "de Leva 1996, J Biomech 29(9):1223-1230, Table 1 (mean length / sample stature)"
_ANSUR = ("ASSUMPTION: approximate ANSUR II mean (Gordon et al. 2014), not verified at the source, "
          "scaled by sqrt((m / h) / (m_ref / h_ref))")

#: de Leva (1996) sample statures [mm] and mean segment lengths [mm], Table 1.
_STATURE_MM = {"male": 1741.0, "female": 1735.0}
_LENGTH_MM = {
    "male": {"arm": 281.7, "forearm": 268.9, "hand": 86.2, "trunk": 531.9, "thigh": 422.2,
             "shank": 434.0},
    "female": {"arm": 275.1, "forearm": 264.3, "hand": 78.0, "trunk": 529.3, "thigh": 368.5,
               "shank": 432.3},
}
#: ANSUR II reference body (mean stature [m], mean mass [kg]) and depths [mm] (ASSUMPTION, see above).
_ANSUR_BODY = {"male": (1.756, 85.5), "female": (1.629, 67.8)}
_DEPTH_MM = {
    "male": {"trunk": 250.0, "thigh": 175.0, "shank": 123.0},
    "female": {"trunk": 240.0, "thigh": 165.0, "shank": 118.0},
}

_HOW = {
    "arm_length_mm": "shoulder joint centre (below the acromion) to the elbow joint centre (lateral "
                     "epicondyle), arm hanging",
    "forearm_length_mm": "elbow joint centre (lateral epicondyle) to the middle of the closed grip "
                         "(the wrist crease plus half the hand length to the third knuckle)",
    "torso_length_mm": "hip joint centre (greater trochanter) to the shoulder joint centre (below the "
                       "acromion), trunk straight, seated",
    "thigh_length_mm": "hip joint centre (greater trochanter) to the knee joint centre (lateral femoral "
                       "epicondyle)",
    "shank_length_mm": "knee joint centre (lateral femoral epicondyle) to the lateral malleolus",
    "trunk_depth_mm": "front-to-back depth of the trunk at the nipples (chest depth), standing, "
                      "calliper, end of a normal breath",
    "thigh_depth_mm": "seated: seat surface to the top of the thigh at its thickest (thigh clearance)",
    "shank_depth_mm": "calf circumference at its largest, divided by pi",
}


@dataclass(frozen=True)
class Estimate:
    """One estimated segment: the value, its unit, where the proportion comes from, how to measure it."""

    value: float
    unit: str
    source: str
    how_to_measure: str


def _check(height_m: float, body_mass_kg: float, sex: str) -> str:
    """Validate the inputs (InputError naming the field, the value and the allowed range)."""
    for name, value, (lo, hi), unit in (("athlete.height_m", height_m, HEIGHT_RANGE_M, "m"),
                                        ("athlete.body_mass_kg", body_mass_kg, BODY_MASS_RANGE_KG, "kg")):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                or not lo <= value <= hi:
            raise InputError(f"{name}: {value!r} is outside the allowed range [{lo:g}, {hi:g}] {unit}")
    key = str(sex).strip().lower()
    if key not in SEXES:
        raise InputError(f"athlete.sex: {sex!r} is not one of {', '.join(SEXES)}")
    return key


def estimate(height_m: float, body_mass_kg: float, sex: str) -> dict[str, Estimate]:
    """Estimate an athlete's segment lengths and depths [mm] from stature, mass and sex.

    Lengths: L = (L_deLeva / h_deLeva) * h (de Leva 1996, Table 1). Forearm: elbow to the grip,
    (L_forearm + L_hand / 2) / h_deLeva * h. Depths: d = d_ref * sqrt((m / h) / (m_ref / h_ref)) with
    the ANSUR II reference body (ASSUMPTION, module docstring).

    Parameters
    ----------
    height_m, body_mass_kg : stature [m] and body mass [kg]
    sex : ``"male"`` or ``"female"``

    Returns
    -------
    dict mapping the athlete-file field name to its :class:`Estimate`
    """
    key = _check(height_m, body_mass_kg, sex)
    h_mm = 1000.0 * float(height_m)
    ratio = h_mm / _STATURE_MM[key]
    lengths = _LENGTH_MM[key]
    src_len = f"{_DE_LEVA}, {key}"
    out = {
        "arm_length_mm": lengths["arm"] * ratio,
        "forearm_length_mm": (lengths["forearm"] + lengths["hand"] / 2.0) * ratio,
        "torso_length_mm": lengths["trunk"] * ratio,
        "thigh_length_mm": lengths["thigh"] * ratio,
        "shank_length_mm": lengths["shank"] * ratio,
    }
    result = {name: Estimate(round(v, 1), "mm", src_len, _HOW[name]) for name, v in out.items()}
    h_ref, m_ref = _ANSUR_BODY[key]
    scale = math.sqrt((float(body_mass_kg) / float(height_m)) / (m_ref / h_ref))
    for part, depth in _DEPTH_MM[key].items():
        name = f"{part}_depth_mm"
        result[name] = Estimate(round(depth * scale, 1), "mm", f"{_ANSUR}, {key}", _HOW[name])
    return result
