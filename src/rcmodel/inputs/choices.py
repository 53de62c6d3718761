"""The one table of the model's named choices: every rule a parameter set may select.

A parameter set (``data/parameters/*.yaml``) picks one name per choice; the validator of
:class:`rcmodel.inputs.config.Params`, the model modules that branch on a choice and the
interactive page's drop-downs all read :data:`CHOICES` (and :data:`DESCRIPTIONS` for labels), so a
new rule is added here once.
"""

from __future__ import annotations

from rcmodel.errors import InputError

#: choice -> the allowed names (the defaults are :class:`rcmodel.inputs.config.Params`'s).
CHOICES: dict[str, tuple[str, ...]] = {
    "strength_model": ("anderson", "separable"),
    "velocity_factor": ("anderson", "hill", "linear"),
    "sign_rule": ("concentric", "push"),
    "inc_form": ("atan2", "literal"),
    "torso_rule": ("cycle", "step", "fixed"),
    "start_rule": ("static", "trapezoid"),
    "push_direction": ("decreasing", "increasing"),
    "energy_per": ("revolution", "push_arc"),
    "arms": ("one", "both"),
    "shoulder_x": ("forward", "backward"),
    "alpha_label": ("ours", "along_push"),
    "hand_contact": ("grip", "press", "free"),
    "contact_rule": ("optimal", "window"),
    "recovery_rule": ("dynamics", "joints", "revolution"),
    "seat_constraint": ("none", "wheel_top"),
    "drag_posture": ("frontal_area", "forte_range", "fixed"),
}

#: (choice, name) -> one line saying what the name means (the methods page explains each).
DESCRIPTIONS: dict[tuple[str, str], str] = {
    ("strength_model", "anderson"): "Anderson et al. 2007 torque surface, gymnast coefficients",
    ("strength_model", "separable"): "Gaussian angle factor x a velocity factor",
    ("velocity_factor", "anderson"): "Anderson et al.'s rational velocity factor",
    ("velocity_factor", "hill"): "Hill's hyperbolic velocity factor",
    ("velocity_factor", "linear"): "a velocity factor falling linearly to omega_max",
    ("sign_rule", "concentric"): "every joint gives its maximal torque along its motion",
    ("sign_rule", "push"): "shoulder flexion and elbow extension only, negative work clipped",
    ("inc_form", "atan2"): "inc = atan2(Y, X), the true direction of the shoulder",
    ("inc_form", "literal"): "the Annex's inc = arctan(Y/X) as printed, wrong by pi for X < 0",
    ("torso_rule", "cycle"): "sprint: one torso angle per push cycle, the best one",
    ("torso_rule", "step"): "sprint: the best torso angle at every 1 deg step (an upper bound)",
    ("torso_rule", "fixed"): "sprint: the torso held at seat.torso_deg",
    ("start_rule", "static"): "sprint: the first cycle from rest at uniform acceleration",
    ("start_rule", "trapezoid"): "sprint: every cycle timed with its mean speed",
    ("push_direction", "decreasing"): "the hand moves towards decreasing alpha (forward rolling)",
    ("push_direction", "increasing"): "the rim read the other way round: increasing alpha",
    ("energy_per", "revolution"): "long-distance: resistance over one wheel revolution",
    ("energy_per", "push_arc"): "long-distance: resistance over the push arc only",
    ("arms", "one"): "one arm's joint work against the chair's whole resistance",
    ("arms", "both"): "both arms' joint work (twice one arm's) against the whole resistance",
    ("shoulder_x", "forward"): "the paper's shoulder X counts forward from the axle",
    ("shoulder_x", "backward"): "the paper's shoulder X counts backwards from the axle",
    ("alpha_label", "ours"): "contact angles in our alpha (decreasing along the push)",
    ("alpha_label", "along_push"): "contact angles counted from the top along the push",
    ("hand_contact", "grip"): "push–recovery model: the hand presses, F_t <= grip coefficient x F_n",
    ("hand_contact", "press"): "push–recovery model: the hand presses (F_n >= 0), friction unlimited",
    ("hand_contact", "free"): "push–recovery model: no contact condition (the paper's step energy)",
    ("contact_rule", "optimal"): "push–recovery model: catch and release for the highest mean speed",
    ("contact_rule", "window"): "push–recovery model: push the reach window until it stops paying",
    ("recovery_rule", "dynamics"): "push model: the arm's minimum-time recovery (its inertia and "
                                   "maximal torques), hand matched to the rim at the catch",
    ("recovery_rule", "joints"): "push–recovery model: recovery from the joint ranges at recovery speed",
    ("recovery_rule", "revolution"): "push–recovery model: recovery over the rest of the revolution",
    ("seat_constraint", "none"): "push–recovery model seat search: no constraint beyond the box",
    ("seat_constraint", "wheel_top"): "push–recovery model seat search: shoulder no lower than the "
                                      "wheel top (assumption)",
    ("drag_posture", "frontal_area"): "posture seat search: drag area + 30 % from trunk down to up "
                                      "(MacLeish et al. 1993), anchored at the file's value",
    ("drag_posture", "forte_range"): "posture seat search: drag area 0.24-0.41 m2 from trunk down "
                                     "to up (Forte et al. 2018 CFD range)",
    ("drag_posture", "fixed"): "posture seat search: the file's drag area at every trunk angle",
}


def check(choice: str, name: str) -> str:
    """``name`` if it is an allowed name of ``choice``, else ``InputError`` naming the choices."""
    if name not in CHOICES[choice]:
        raise InputError(f"{choice} = {name!r}: allowed {', '.join(CHOICES[choice])}")
    return name


def spelled(value, spellings: dict[str, str], where: str) -> str:
    """The stored name of a text field with accepted ``spellings`` (``{"f": "female", ...}``,
    case-insensitive), else ``InputError`` naming ``where``, the value and the allowed names."""
    from rcmodel.inputs.safeyaml import show

    allowed = {k.lower(): v for k, v in spellings.items()}
    key = value.strip().lower() if isinstance(value, str) else None
    if key not in allowed:
        raise InputError(f"{where} = {show(value)}: allowed {', '.join(spellings)}")
    return allowed[key]
