"""The arm's inertia: upper arm and forearm + hand, from de Leva (1996) by sex, scaled to the athlete.

The recovery (:mod:`rcmodel.model.push.recovery`) moves the unloaded arm with the two-link equations
of motion of :mod:`rcmodel.model.body.armdynamics`; they need, per link, the mass m, the distance c of
its centre of mass from the proximal joint and its moment of inertia I about that centre of mass,
for rotation in the wheel's (sagittal) plane.

Values (``data/inertia/de_leva_1996.csv``): de Leva P. (1996), Adjustments to Zatsiorsky-Seluyanov's
segment inertia parameters, J Biomech 29(9):1223-1230, Table 4 (mass / body mass, CoM / length from
the proximal end, radii of gyration / length) and Table 1 (mean lengths). Certainty **Q**: the paper
itself was not read; three public transcriptions agree on every number used here
(``research/posture-recovery.md`` sec. 2 cites two; a third labels the radii's axes as
antero-posterior, medio-lateral and vertical).

Radius-axis caveat. De Leva's radii are about the sagittal, transverse and longitudinal axes; secondary
sources use the labels inconsistently. The trunk (wider than deep) has r_sag > r_trans and the head
(deeper than wide) r_trans > r_sag, which fits "sagittal" meaning the antero-posterior axis (rotation
in the frontal plane), and the third transcription says so. A flexion-extension in the sagittal plane
turns about the medio-lateral axis, so **r_transverse** is used (for the arm the two differ by 4-6 %).

Links, at the model's own lengths (``athlete.arm_length_mm`` L_a and ``athlete.forearm_length_mm``
L_f, elbow to the grip, the convention of :mod:`rcmodel.inputs.anthropometry`: forearm plus half the
hand). The upper arm is de Leva's SJC-EJC segment of length L_a:

.. math:: m_1 = p_1 m_{body},\\quad c_1 = k_1 L_a,\\quad I_1 = m_1 (r_1 L_a)^2 .

The forearm + hand link joins the forearm (EJC-WJC) and the hand (WJC-MET3), held rigid at the wrist
(an ASSUMPTION: the wrist's own motion is not modelled), each scaled so that elbow to grip
(forearm + half hand, de Leva's mean lengths l_fa, l_h) is L_f: s = L_f / (l_fa + l_h / 2),

.. math:: m_2 = m_{fa} + m_h,\\quad c_2 = \\frac{m_{fa} k_{fa} s l_{fa} + m_h (s l_{fa} + k_h s l_h)}{m_2},

.. math:: I_2 = m_{fa} ((r_{fa} s l_{fa})^2 + (k_{fa} s l_{fa} - c_2)^2)
          + m_h ((r_h s l_h)^2 + (s l_{fa} + k_h s l_h - c_2)^2)

(parallel axes). Spinal-cord injury: de Leva's sample are young non-disabled adults. In chronic SCI the
mass shifts from the legs to the trunk and upper arms (Fang et al. 2017, J Biomech,
doi:10.1016/j.jbiomech.2017.01.036), and arm lean mass is lower (Spungen et al. 2003, J Appl Physiol
95:2398): a wheelchair racer's arm fractions may differ either way, and no athlete-specific values
were found. Every value can be replaced in the athlete file (``athlete.upper_arm_mass_kg``,
``athlete.forearm_hand_mass_kg``, ``athlete.upper_arm_inertia_kg_m2``,
``athlete.forearm_hand_inertia_kg_m2``, the inertia about the link's own centre of mass; the
centres of mass stay de Leva's fractions); ``athlete.sex`` picks de Leva's table (default
``male``: the paper's subject is not described; flagged).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass

from rcmodel.inputs.config import DATA_DIR

DE_LEVA_CSV = DATA_DIR / "inertia" / "de_leva_1996.csv"
SEXES = ("male", "female")
#: Sex used when the athlete file says none (ASSUMPTION, module docstring).
DEFAULT_SEX = "male"


@dataclass(frozen=True)
class ArmInertia:
    """Two links, SI: lengths l [m], masses m [kg], CoM distance from the proximal joint c [m],
    moment of inertia about the link's own CoM in the wheel plane I [kg m^2]; ``source`` says, per
    link, whether de Leva's table or an athlete-file value gave it."""

    l1_m: float
    l2_m: float
    m1_kg: float
    m2_kg: float
    c1_m: float
    c2_m: float
    i1_kg_m2: float
    i2_kg_m2: float
    source: str = ""

    @property
    def shoulder_inertia_kg_m2(self) -> float:
        """Both links about the shoulder, arm straight: I1 + m1 c1^2 + I2 + m2 (l1 + c2)^2."""
        return (self.i1_kg_m2 + self.m1_kg * self.c1_m ** 2 + self.i2_kg_m2
                + self.m2_kg * (self.l1_m + self.c2_m) ** 2)


def table(path=DE_LEVA_CSV) -> dict:
    """de Leva's rows: ``{(segment, sex): {mass_fraction, com_fraction, r_transverse, ...}}``."""
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    return {(r["segment"], r["sex"]): {k: float(v) for k, v in r.items()
                                       if k not in ("segment", "sex", "source")} for r in rows}


def de_leva(body_mass_kg: float, arm_length_m: float, forearm_length_m: float,
            sex: str = DEFAULT_SEX) -> ArmInertia:
    """The two links from de Leva's table at the model's lengths (module docstring)."""
    if sex not in SEXES:
        raise ValueError(f"sex = {sex!r}: allowed {', '.join(SEXES)}")
    t = table()
    ua, fa, ha = (t[(s, sex)] for s in ("upper_arm", "forearm", "hand"))
    m1 = ua["mass_fraction"] * body_mass_kg
    c1 = ua["com_fraction"] * arm_length_m
    i1 = m1 * (ua["r_transverse"] * arm_length_m) ** 2
    s = forearm_length_m / (fa["mean_length_mm"] + 0.5 * ha["mean_length_mm"]) * 1000.0
    l_fa, l_h = s * fa["mean_length_mm"] / 1000.0, s * ha["mean_length_mm"] / 1000.0
    m_fa, m_h = fa["mass_fraction"] * body_mass_kg, ha["mass_fraction"] * body_mass_kg
    x_fa, x_h = fa["com_fraction"] * l_fa, l_fa + ha["com_fraction"] * l_h
    m2 = m_fa + m_h
    c2 = (m_fa * x_fa + m_h * x_h) / m2
    i2 = (m_fa * ((fa["r_transverse"] * l_fa) ** 2 + (x_fa - c2) ** 2)
          + m_h * ((ha["r_transverse"] * l_h) ** 2 + (x_h - c2) ** 2))
    return ArmInertia(l1_m=arm_length_m, l2_m=forearm_length_m, m1_kg=m1, m2_kg=m2, c1_m=c1,
                      c2_m=c2, i1_kg_m2=i1, i2_kg_m2=i2, source=f"de Leva 1996, {sex}")


#: Athlete-file fields that replace a de Leva value (ArmInertia field, scale to SI).
OVERRIDES = {"upper_arm_mass_kg": ("m1_kg", 1.0), "forearm_hand_mass_kg": ("m2_kg", 1.0),
             "upper_arm_inertia_kg_m2": ("i1_kg_m2", 1.0),
             "forearm_hand_inertia_kg_m2": ("i2_kg_m2", 1.0)}


def for_setup(setup) -> ArmInertia:
    """The athlete's arm: de Leva's table by ``athlete.sex``, then the athlete file's overrides.

    An overridden mass keeps de Leva's radius of gyration for the link's inertia unless the inertia
    is given too (I scales with m at a fixed radius).
    """
    import dataclasses

    a = setup.athlete
    sex = getattr(a, "sex", None) or DEFAULT_SEX
    base = de_leva(a.body_mass_kg, a.arm_length_m, a.forearm_length_m, sex)
    changes, given = {}, []
    for name, (attr, scale) in OVERRIDES.items():
        value = getattr(a, name, None)
        if value is not None:
            changes[attr] = float(value) * scale
            given.append(name)
    for m, i in (("m1_kg", "i1_kg_m2"), ("m2_kg", "i2_kg_m2")):
        if m in changes and i not in changes:
            changes[i] = getattr(base, i) * changes[m] / getattr(base, m)
    if not changes:
        return base
    return dataclasses.replace(base, **changes,
                               source=base.source + "; athlete file: " + ", ".join(given))
