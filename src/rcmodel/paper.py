"""Every number Loiseau et al. (2022) report, each with the section, figure or table it comes from.

This module is the only place where the paper's numbers are typed. The model, the studies, the
figures, the book and the tests that compare with the paper import them from here
(``from rcmodel import paper``; ``paper.LONG_FINE_V_MAX_M_S``). It imports nothing, so that every
layer may use it.

Units are in the names (mm, deg, m/s, s), as everywhere at the package's boundaries. Positions are
``(X, Y)`` pairs relative to the rear-wheel centre, X forward, Y up (paper Fig. 2).

References
----------
Loiseau A, Marsan T, Navarro P, Watier B, Landon Y. Optimizing racing wheelchair design through
coupled biomechanical-mechanical simulation. JCM 2022, Ischia, Italy. hal-03887092.
"""

from __future__ import annotations

# --------------------------------------------------------------------------------------------
# Sec. 2.3: the dataset used to test the models (one of the authors; a racing wheelchair)
# --------------------------------------------------------------------------------------------

ARM_LENGTH_MM = 250.0                  #: sec. 2.3
FOREARM_LENGTH_MM = 300.0              #: sec. 2.3
TORSO_LENGTH_MM = 550.0                #: sec. 2.3
WHEEL_DIAMETER_MM = 700.0              #: sec. 2.3, rear wheel
PUSHRIM_DIAMETER_MM = 350.0            #: sec. 2.3
TORSO_DEG = (20.0, 45.0)               #: sec. 2.3, beta_min, beta_max
SHOULDER_DEG = (-30.0, 170.0)          #: sec. 2.3, delta_min, delta_max
ELBOW_DEG = (20.0, 175.0)              #: sec. 2.3, theta_min, theta_max

# --------------------------------------------------------------------------------------------
# Sec. 3.1: the long-distance race model (fixed shoulder, maximal cruising speed)
# --------------------------------------------------------------------------------------------

LONG_COARSE_STEP_MM = 20.0             #: sec. 3.1, first grid step in X and Y
LONG_COARSE_V_MAX_M_S = 8.33           #: sec. 3.1, best v_max on the 20 mm grid
LONG_COARSE_SHOULDER_MM = (100.0, 350.0)   #: sec. 3.1, where the 20 mm grid found it
LONG_FINE_STEP_MM = 2.0                #: sec. 3.1, second grid step
LONG_FINE_V_MAX_M_S = 8.88             #: sec. 3.1 and sec. 4, v_max at the optimal shoulder
LONG_FINE_SHOULDER_MM = (80.0, 332.0)  #: sec. 3.1, the optimal shoulder (2 mm grid)
GOOD_REGION_X_MM = (0.0, 90.0)         #: sec. 3.1 (Fig. 3), "optimal position between"
GOOD_REGION_Y_MM = (300.0, 400.0)      #: sec. 3.1 (Fig. 3) and sec. 3.2
CONTACT_DEG = (70.0, 260.0)            #: sec. 3.1, Fig. 4: alpha range where the hand holds the rim

# --------------------------------------------------------------------------------------------
# Sec. 3.2: the sprint race model (moving torso, 100 m from standstill)
# --------------------------------------------------------------------------------------------

RACE_DISTANCE_M = 100.0                #: sec. 2.2 and 3.2
SPRINT_START_PELVIS_MM = (100.0, 50.0)  #: sec. 3.2, the first pelvis position tried
SPRINT_START_T_100M_S = 21.21          #: sec. 3.2, t_100m there
SPRINT_START_V_MAX_M_S = 5.8           #: sec. 3.2, v_max there
SPRINT_OPT_PELVIS_MM = (386.0, 386.0)  #: sec. 3.2, the optimal pelvis ("hip")
SPRINT_OPT_T_100M_S = 14.35            #: sec. 3.2, t_100m at the optimum
SPRINT_OPT_V_MAX_M_S = 9.08            #: sec. 3.2, v_max at the optimum (still rising, Fig. 5)

# --------------------------------------------------------------------------------------------
# Sec. 4: the measurements the paper compares with (Sauret et al. 2021, IMU, two athletes)
# --------------------------------------------------------------------------------------------

SAURET_V_MAX_M_S = (8.86, 8.09)        #: sec. 4, maximal speed of the first and second athlete
SAURET_BEST_T_100M_S = 15.38           #: sec. 4, the better athlete's 100 m time
SAURET_BEST_V_END_M_S = 8.86           #: sec. 4, his speed at the end of that 100 m

# --------------------------------------------------------------------------------------------
# The results as one table, keyed like rcmodel.studies.calibrate.model_numbers
# --------------------------------------------------------------------------------------------

#: key -> (value, unit, where the paper gives it). The keys are those of the reproduction table.
RESULTS = {
    "long_coarse_v_max_m_s": (LONG_COARSE_V_MAX_M_S, "m/s", "sec. 3.1, 20 mm grid"),
    "long_coarse_x_mm": (LONG_COARSE_SHOULDER_MM[0], "mm", "sec. 3.1, 20 mm grid"),
    "long_coarse_y_mm": (LONG_COARSE_SHOULDER_MM[1], "mm", "sec. 3.1, 20 mm grid"),
    "long_fine_v_max_m_s": (LONG_FINE_V_MAX_M_S, "m/s", "sec. 3.1, 2 mm grid"),
    "long_fine_x_mm": (LONG_FINE_SHOULDER_MM[0], "mm", "sec. 3.1, 2 mm grid"),
    "long_fine_y_mm": (LONG_FINE_SHOULDER_MM[1], "mm", "sec. 3.1, 2 mm grid"),
    "long_v_max_at_paper_optimum_m_s": (LONG_FINE_V_MAX_M_S, "m/s", "sec. 3.1"),
    "good_region_x_min_mm": (GOOD_REGION_X_MM[0], "mm", "sec. 3.1, Fig. 3"),
    "good_region_x_max_mm": (GOOD_REGION_X_MM[1], "mm", "sec. 3.1, Fig. 3"),
    "good_region_y_min_mm": (GOOD_REGION_Y_MM[0], "mm", "sec. 3.1, Fig. 3"),
    "good_region_y_max_mm": (GOOD_REGION_Y_MM[1], "mm", "sec. 3.1, Fig. 3"),
    "contact_start_deg": (CONTACT_DEG[0], "deg", "sec. 3.1, Fig. 4"),
    "contact_end_deg": (CONTACT_DEG[1], "deg", "sec. 3.1, Fig. 4"),
    "sprint_start_t_100m_s": (SPRINT_START_T_100M_S, "s", "sec. 3.2, pelvis (100, 50) mm"),
    "sprint_start_v_max_m_s": (SPRINT_START_V_MAX_M_S, "m/s", "sec. 3.2, pelvis (100, 50) mm"),
    "sprint_opt_t_100m_s": (SPRINT_OPT_T_100M_S, "s", "sec. 3.2, optimal pelvis"),
    "sprint_opt_v_max_m_s": (SPRINT_OPT_V_MAX_M_S, "m/s", "sec. 3.2, optimal pelvis"),
    "sprint_opt_x_mm": (SPRINT_OPT_PELVIS_MM[0], "mm", "sec. 3.2, optimal pelvis"),
    "sprint_opt_y_mm": (SPRINT_OPT_PELVIS_MM[1], "mm", "sec. 3.2, optimal pelvis"),
    "sprint_t_100m_at_paper_optimum_s": (SPRINT_OPT_T_100M_S, "s", "sec. 3.2"),
}


def value(key: str) -> float:
    """The paper's number for a key of :data:`RESULTS` (``KeyError`` naming the allowed keys)."""
    try:
        return RESULTS[key][0]
    except KeyError:
        raise KeyError(f"{key!r}: not a paper result; allowed {', '.join(RESULTS)}") from None


def text() -> dict[str, str]:
    """Every paper number as the text the book prints, for ``glue`` (``paper_<name>`` keys).

    Scalars print as the paper prints them (``8.88``), positions as ``(80, 332)``, ranges as
    ``70–260``, so that a page writes ``{glue:text}`paper_long_fine_v_max_m_s` m/s``.
    """
    def fmt(v):
        return f"{v:g}"

    out = {}
    for name, v in globals().items():
        if not name.isupper() or name == "RESULTS":
            continue
        key = "paper_" + name.lower()
        if isinstance(v, tuple) and name.endswith(("_DEG", "_RANGE", "_X_MM", "_Y_MM")):
            out[key] = f"{fmt(v[0])}–{fmt(v[1])}"
        elif isinstance(v, tuple):
            out[key] = "(" + ", ".join(fmt(x) for x in v) + ")"
        else:
            out[key] = fmt(v)
    return out
