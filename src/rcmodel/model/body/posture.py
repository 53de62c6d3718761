"""The body in the chair: hip, thighs, trunk and cage, and the seat region the rules and the chair allow.

Frame of ``DESIGN.md``: origin at the rear-wheel centre, +X forward, +Y up, the ground at Y = -R_wheel.
The builder sets the hip (pelvis) position H = (X_h, Y_h); the athlete takes a trunk angle beta to the
horizontal; the shoulder is

.. math:: S = H + L_{torso} (\\cos\\beta, \\sin\\beta)

(the Annex's sprint relation X_s = L_t cos(beta) - X_p with X_p = -X_h, the sprint's pelvis counted
backwards).

**Thigh.** The knee rests on the cage (``kneeling``, T54 style: knees on the cage floor, shanks folded
back under the seat) or the feet rest on the cage floor with the shank vertical (``sitting``, knees up;
ASSUMPTION: shank vertical). Either way the knee centre has a height Y_k fixed by the chair, and the
thigh's angle to the horizontal (positive when the knee is above the hip) is

.. math:: \\theta_{th} = \\arcsin\\frac{Y_k - Y_h}{L_{thigh}},\\qquad
          Y_k = -R + c + \\begin{cases} d_{shank}/2 & \\text{kneeling} \\\\
                                          f + L_{shank} & \\text{sitting} \\end{cases}

with c the chair's ground clearance (``chair.ground_clearance_mm``: the cage floor's lowest height; the
knee or foot is put at it, which gives the lowest thigh and so the lowest trunk, see below) and f the
foot's height under the ankle, 0.039 h (Drillis & Contini 1966 via Winter 2009, Fig. 4.1; recalled,
certainty Q).

**Trunk on the thighs.** Trunk and thigh are bands of depth d_t and d_th about the hip-shoulder and
hip-knee lines (the joint centres lie near mid-depth; ASSUMPTION). Folding the trunk down closes the
angle psi = beta - theta_th between the lines; the front of the trunk and the top of the thigh, lines at
a = d_t / 2 and b = d_th / 2 inside the angle, cross at a distance s_th = (a + b cos psi) / sin psi from
the hip along the thigh (s_t = (b + a cos psi) / sin psi along the trunk). The trunk lies on the thighs
when that crossing reaches the knee (or the shoulder end), so

.. math:: \\psi_{min} = \\max\\Big(\\arctan\\frac{b}{L_{thigh}}
          + \\arcsin\\frac{a}{\\sqrt{L_{thigh}^2 + b^2}},
          \\ \\arctan\\frac{a}{L_{torso}} + \\arcsin\\frac{b}{\\sqrt{L_{torso}^2 + a^2}}\\Big),\\qquad
          \\beta \\ge \\beta_{min}(Y_h) = \\theta_{th}(Y_h) + \\psi_{min}.

**Seat region.** The hip sits above the seat surface by half the thigh depth (the hip joint at the
thigh's mid-depth, ASSUMPTION), and ahead of the seat's back by half the trunk depth (ASSUMPTION).
Bounds, each with its name (the names an optimum's ``active_constraints`` use):

``seat_height_rule``
    the seat surface, part of the chair's main body, at most 0.50 m above the ground (World Para
    Athletics rules; posture-recovery.md sec. 1, certainty G/Q). The rear wheel at most 0.70 m is checked
    on the chair (:func:`check_chair`).
``cage``
    kneeling: the seat above the folded shanks (Y_seat >= -R + c + d_shank) and the thigh no longer than
    the hip's height above the knee (|Y_k - Y_h| <= L_thigh); sitting: the seat above the ground
    clearance and the same thigh condition.
``axle_range``
    the axle 5-8 in (127-203 mm) ahead of the seat's back, at least 6 in (152 mm) for kneeling (Invacare
    Top End's fitting guide, posture-recovery.md sec. 1, certainty G; the guide does not state its
    reference point: the seat's back is our reading, flagged).
``trunk_on_thighs`` (with ``knee_clearance``)
    beta >= beta_min(Y_h); the knee (or foot) at the ground clearance is what makes this bound as low
    as it is, so both are named when the trunk lies on the thighs.
``trunk_clearance``
    the trunk's underside at the shoulder above the cage floor (:func:`trunk_clearance_deg`): with
    the hip high and the thighs steep, the trunk could otherwise fold head-down to the ground.
``trunk_upright``
    beta <= 90 deg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rcmodel.errors import InputError
from rcmodel.inputs import anthropometry

POSTURES = ("kneeling", "sitting")
#: World Para Athletics: the chair's main body at most 0.50 m above the ground; rear wheel at most
#: 0.70 m including the inflated tyre (posture-recovery.md sec. 1 and 5, certainty G/Q).
SEAT_MAX_HEIGHT_M = 0.50
WHEEL_MAX_DIAMETER_M = 0.70
#: Axle ahead of the seat's back [m], the builders' range (Top End: 5-8 in; kneeling at least 6 in).
AXLE_POSITION_M = {"kneeling": (6 * 0.0254, 8 * 0.0254), "sitting": (5 * 0.0254, 8 * 0.0254)}
#: Foot height under the ankle as a fraction of stature (Drillis & Contini 1966, Winter 2009 Fig. 4.1).
FOOT_HEIGHT_FRACTION = 0.039
#: Lowest trunk angle with the head up [deg]: ASSUMPTION (``head_up``). The geometry alone lets a
#: kneeling athlete with steep thighs fold head-down (beta < 0), and the arm models then push the
#: rim's front from below; no racer does (the athlete looks along the track), but no measured lowest
#: racing trunk angle was found (posture-recovery.md sec. 1: "not found"), so the bound is named
#: apart from the physical ones wherever it holds an answer.
HEAD_UP_MIN_DEG = 0.0
#: Head and neck beyond the shoulder along the trunk, as a fraction of stature (de Leva 1996 head
#: length 242.9 mm / 1741 mm, male; recalled, certainty Q): the head must clear the cage floor too.
HEAD_FRACTION = 0.1395
#: Upper bound of the trunk angle [deg]: upright.
TRUNK_UPRIGHT_DEG = 90.0

#: Athlete-file fields the posture needs; those the file leaves empty come from
#: :func:`rcmodel.inputs.anthropometry.estimate`.
SEGMENT_FIELDS = ("torso_length_mm", "thigh_length_mm", "shank_length_mm", "trunk_depth_mm",
                  "thigh_depth_mm", "shank_depth_mm")


@dataclass(frozen=True)
class Body:
    """The segments the posture uses [m], the posture, and which fields were estimated."""

    posture: str
    height_m: float
    torso_m: float
    thigh_m: float
    shank_m: float
    trunk_depth_m: float
    thigh_depth_m: float
    shank_depth_m: float
    estimated: tuple[str, ...]

    @property
    def hip_above_seat_m(self) -> float:
        """Hip joint centre above the seat surface: half the thigh depth (ASSUMPTION)."""
        return self.thigh_depth_m / 2.0

    @property
    def hip_ahead_of_back_m(self) -> float:
        """Hip joint centre ahead of the seat's back: half the trunk depth (ASSUMPTION)."""
        return self.trunk_depth_m / 2.0


def body(setup) -> Body:
    """The athlete's :class:`Body`: the file's segments, estimates where the file gives none
    (:func:`rcmodel.inputs.anthropometry.estimate`; without ``athlete.sex``, the male proportions,
    and ``sex`` is listed among the estimates)."""
    a = setup.athlete
    sex = getattr(a, "sex", None) or "male"
    est = anthropometry.estimate(a.height_m, a.body_mass_kg, sex)
    values, estimated = {}, []
    for name in SEGMENT_FIELDS:
        given = getattr(a, name, None)
        if given is None:
            estimated.append(name)
            given = est[name].value
        values[name] = float(given) / 1000.0
    if estimated and not getattr(a, "sex", None):
        estimated.append("sex")   # not given: the male proportions (the athlete files' own)
    posture = getattr(a, "posture", None) or "kneeling"
    if posture not in POSTURES:
        raise InputError(f"athlete.posture = {posture!r}: allowed {', '.join(POSTURES)}")
    return Body(posture=posture, height_m=float(a.height_m), torso_m=values["torso_length_mm"],
                thigh_m=values["thigh_length_mm"], shank_m=values["shank_length_mm"],
                trunk_depth_m=values["trunk_depth_mm"], thigh_depth_m=values["thigh_depth_mm"],
                shank_depth_m=values["shank_depth_mm"], estimated=tuple(estimated))


def check_chair(setup) -> None:
    """InputError when the chair breaks the wheel rule (rear wheel at most 0.70 m)."""
    d = setup.chair.wheel_diameter_mm
    if d > WHEEL_MAX_DIAMETER_M * 1000 + 1e-9:
        raise InputError(f"chair.wheel_diameter_mm = {d:g}: World Para Athletics allows at most "
                         f"{WHEEL_MAX_DIAMETER_M * 1000:g} mm for a race (posture model)")


def ground_clearance_m(setup) -> float:
    """The cage floor's lowest height above the ground [m] (``chair.ground_clearance_mm``)."""
    return float(getattr(setup.chair, "ground_clearance_mm", 60.0)) / 1000.0


def knee_y_m(setup, b: Body) -> float:
    """Knee centre height relative to the axle [m] (module docstring)."""
    floor = -setup.chair.wheel_radius_m + ground_clearance_m(setup)
    if b.posture == "kneeling":
        return floor + b.shank_depth_m / 2.0
    return floor + FOOT_HEIGHT_FRACTION * b.height_m + b.shank_m


def contact_angle_rad(b: Body) -> float:
    """psi_min, the smallest trunk-thigh angle before the trunk lies on the thighs [rad]."""
    a, c = b.trunk_depth_m / 2.0, b.thigh_depth_m / 2.0

    def fold(length, near, far):   # solves (far + near cos psi) = length sin psi
        return math.atan2(near, length) + math.asin(min(1.0, far / math.hypot(length, near)))

    return max(fold(b.thigh_m, c, a), fold(b.torso_m, a, c))


def thigh_angle_rad(setup, b: Body, hip_y_m):
    """Thigh angle to the horizontal [rad], + when the knee is above the hip (NaN: cannot reach)."""
    s = (knee_y_m(setup, b) - np.asarray(hip_y_m, float)) / b.thigh_m
    with np.errstate(invalid="ignore"):
        return np.where(np.abs(s) <= 1.0, np.arcsin(np.clip(s, -1.0, 1.0)), np.nan)


def trunk_on_thighs_deg(setup, b: Body, hip_y_m):
    """theta_th(Y_h) + psi_min [deg]: the trunk lying on the thighs (NaN: the thigh cannot reach)."""
    return np.rad2deg(thigh_angle_rad(setup, b, hip_y_m) + contact_angle_rad(b))


def trunk_clearance_deg(setup, b: Body, hip_y_m):
    """Lowest beta [deg] with the underside of trunk and head (L' = L_torso + 0.1395 h) above the
    cage floor:

    .. math:: Y_h + L'\\sin\\beta - \\tfrac{d_t}{2}\\cos\\beta \\ge -R + c \\iff
              \\beta \\ge \\arctan\\frac{d_t/2}{L'} + \\arcsin\\frac{-R + c - Y_h}{\\sqrt{L'^2 + d_t^2/4}}
    """
    a, reach = b.trunk_depth_m / 2.0, b.torso_m + HEAD_FRACTION * b.height_m
    floor = -setup.chair.wheel_radius_m + ground_clearance_m(setup)
    s = (floor - np.asarray(hip_y_m, float)) / math.hypot(reach, a)
    return np.rad2deg(math.atan2(a, reach) + np.arcsin(np.clip(s, -1.0, 1.0)))


def _lower_bounds(setup, b: Body, hip_y_m):
    return {"trunk_on_thighs": trunk_on_thighs_deg(setup, b, hip_y_m),
            "trunk_clearance": trunk_clearance_deg(setup, b, hip_y_m),
            "head_up": np.full(np.shape(hip_y_m), HEAD_UP_MIN_DEG)}


def trunk_min_deg(setup, b: Body, hip_y_m):
    """beta_min(Y_h) [deg]: the largest of the trunk on the thighs, the trunk and head clear of the
    cage floor, and the head-up bound (NaN where the thigh cannot reach the knee)."""
    bounds = _lower_bounds(setup, b, hip_y_m)
    out = np.fmax(np.fmax(bounds["trunk_on_thighs"], bounds["trunk_clearance"]), bounds["head_up"])
    return np.where(np.isfinite(thigh_angle_rad(setup, b, hip_y_m)), out, np.nan)


def trunk_bound_name(setup, b: Body, hip_y_m: float) -> str:
    """Which bound gives beta_min at this hip height (``trunk_on_thighs``, ``trunk_clearance`` or
    ``head_up``)."""
    bounds = {k: float(v) for k, v in _lower_bounds(setup, b, hip_y_m).items()}
    return max(bounds, key=bounds.get)


def shoulder_m(b: Body, hip_x_m, hip_y_m, beta_deg):
    """Shoulder [m] from the hip and the trunk angle: S = H + L_torso (cos beta, sin beta)."""
    beta = np.deg2rad(np.asarray(beta_deg, float))
    return (np.asarray(hip_x_m, float) + b.torso_m * np.cos(beta),
            np.asarray(hip_y_m, float) + b.torso_m * np.sin(beta))


@dataclass(frozen=True)
class SeatBounds:
    """The hip region [m] and what bounds each side (constraint names of the module docstring)."""

    x_m: tuple[float, float]
    y_m: tuple[float, float]
    x_names: tuple[str, str]
    y_names: tuple[str, str]
    trunk_max_deg: float = TRUNK_UPRIGHT_DEG

    def to_dict(self) -> dict:
        return {"x_mm": [1000 * v for v in self.x_m], "y_mm": [1000 * v for v in self.y_m],
                "x_bounds": list(self.x_names), "y_bounds": list(self.y_names),
                "trunk_max_deg": self.trunk_max_deg}


def seat_bounds(setup, b: Body | None = None) -> SeatBounds:
    """The hip region from the rules and the chair (module docstring); InputError if it is empty."""
    check_chair(setup)
    b = body(setup) if b is None else b
    r, c = setup.chair.wheel_radius_m, ground_clearance_m(setup)
    lo_ax, hi_ax = AXLE_POSITION_M[b.posture]
    x = (-hi_ax + b.hip_ahead_of_back_m, -lo_ax + b.hip_ahead_of_back_m)
    ky = knee_y_m(setup, b)
    rule_hi = -r + SEAT_MAX_HEIGHT_M + b.hip_above_seat_m
    lows = {"cage": ky - b.thigh_m,
            "cage_floor": -r + c + (b.shank_depth_m if b.posture == "kneeling" else 0.0)
            + b.hip_above_seat_m}
    highs = {"seat_height_rule": rule_hi, "cage": ky + b.thigh_m}
    lo_name = max(lows, key=lows.get)
    hi_name = min(highs, key=highs.get)
    y = (lows[lo_name], highs[hi_name])
    if not y[0] < y[1]:
        raise InputError(f"{setup.path or setup.name}: no seat height fits this athlete in this chair "
                         f"(hip between {1000 * y[0]:.0f} and {1000 * y[1]:.0f} mm): check "
                         "chair.ground_clearance_mm and the thigh and shank fields")
    return SeatBounds(x_m=x, y_m=y, x_names=("axle_range", "axle_range"),
                      y_names=("cage" if lo_name == "cage_floor" else lo_name, hi_name))


def seat_surface_mm(b: Body, hip_y_m: float, wheel_radius_m: float) -> float:
    """Seat surface height above the ground [mm] for a hip height relative to the axle [m]."""
    return 1000.0 * (hip_y_m - b.hip_above_seat_m + wheel_radius_m)
