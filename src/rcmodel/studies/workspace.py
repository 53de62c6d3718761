"""The workspace page: where the hand can hold the rim, at the paper's optimal shoulder.

:func:`study` runs the Annex kinematics (:func:`rcmodel.model.body.kinematics.for_setup`) at the
paper's optimal shoulder with the seat's trunk angle, the elbow-cut and torso scans of
:mod:`rcmodel.studies.scans`, and the shoulder behind the axle under both readings of the Annex's
``inc``; :func:`texts` and the table functions give what the page quotes and shows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rcmodel import paper
from rcmodel.inputs.config import Params, Setup, load
from rcmodel.model.body import kinematics
from rcmodel.studies import scans

#: The lowest interior elbow angles [deg] of the elbow-cut scan (after the stated limit).
ELBOW_CUTS_DEG = (60, 70, 80, 82, 84, 86, 90)
#: The cut that reproduces the paper's contact window [deg].
PAPER_CUT_DEG = 84
#: X [mm] of the shoulder behind the axle (at the paper's optimal height).
BEHIND_X_MM = -50.0
#: Torso-scan step [deg].
TORSO_STEP_DEG = 5.0
INC_FORMS = ("atan2", "literal")

_CUT_COLUMNS = {"elbow_min_deg": "lowest elbow angle gamma [deg]",
                "contact_start_deg": "contact from [deg]", "contact_end_deg": "to [deg]",
                "contact_arc_deg": "contact arc [deg]", "v_max_m_s": "v_max [m/s]"}


@dataclass(frozen=True)
class WorkspaceStudy:
    """The kinematics at the paper's shoulder and the page's scans."""

    setup: Setup
    shoulder_mm: tuple
    beta_deg: float
    kin: object                   # :class:`rcmodel.model.body.kinematics.Kinematics`
    runs: list                    # contact runs [(from, to)] [deg]
    cuts: object                  # :func:`rcmodel.studies.scans.elbow_cut_scan`
    torso: object                 # :func:`rcmodel.studies.scans.torso_angle_scan`
    behind_mm: tuple
    inclination_deg: np.ndarray   # inc of the shoulder behind the axle, atan2 then literal
    behind_arc_deg: dict          # contact arc there per inc form

    @property
    def gamma_deg(self):
        return np.rad2deg(self.kin.gamma)

    @property
    def delta_deg(self):
        return np.rad2deg(self.kin.delta)

    @property
    def cut_setup(self) -> Setup:
        """The athlete with the elbow cut at :data:`PAPER_CUT_DEG`."""
        return self.setup.replace(**{"limits.elbow_deg": [PAPER_CUT_DEG, self.setup.limits.elbow_deg[1]]})


def study(setup: Setup | None = None, params: Params | None = None) -> WorkspaceStudy:
    """The page's kinematics and scans (the paper's dataset and literature set by default)."""
    if setup is None or params is None:
        setup, params = load()
    shoulder = paper.LONG_FINE_SHOULDER_MM
    beta = setup.seat.torso_deg
    kin = kinematics.for_setup(setup, shoulder[0] / 1000, shoulder[1] / 1000,
                               beta_rad=np.deg2rad(beta))
    lim = setup.limits
    cuts = scans.elbow_cut_scan(setup, params, [lim.elbow_deg[0], *ELBOW_CUTS_DEG],
                                shoulder_mm=shoulder, beta_deg=beta)
    lo, hi = lim.torso_deg
    torso = scans.torso_angle_scan(setup, np.arange(lo, hi + 1, TORSO_STEP_DEG), shoulder_mm=shoulder)
    behind = (BEHIND_X_MM, shoulder[1])
    inc = np.rad2deg([float(kinematics.inclination(*behind, inc_form=f)) for f in INC_FORMS])
    arc = {f: int(scans.torso_angle_scan(setup, [beta], shoulder_mm=behind, inc_form=f)
                  ["contact_arc_deg"].iloc[0]) for f in INC_FORMS}
    return WorkspaceStudy(setup=setup, shoulder_mm=shoulder, beta_deg=beta, kin=kin,
                          runs=kinematics.contact_runs(kinematics.ALPHA_DEG, kin.reachable),
                          cuts=cuts, torso=torso, behind_mm=behind, inclination_deg=inc,
                          behind_arc_deg=arc)


def _window(s: WorkspaceStudy):
    (start, end), = s.runs
    return int(start), int(end)


def angle_table(s: WorkspaceStudy):
    """The joint angles at the ends of the model's and the paper's contact windows."""
    import pandas as pd

    start, end = _window(s)
    p0, p1 = (int(a) for a in paper.CONTACT_DEG)
    rows = sorted({start - 1, start, p0, p1, end, (end + 1) % 360})
    return pd.DataFrame({
        "alpha [deg]": rows,
        "delta, shoulder [deg]": np.round(s.delta_deg[rows], 1),
        "gamma, interior elbow [deg]": np.round(s.gamma_deg[rows], 1),
        "arm triangle closes": s.kin.triangle[rows],
        "hand can hold the rim": s.kin.reachable[rows]})


def cut_table(s: WorkspaceStudy):
    """The contact window and v_max as the lowest elbow angle rises."""
    return s.cuts[list(_CUT_COLUMNS)].rename(columns=_CUT_COLUMNS)


def torso_table(s: WorkspaceStudy):
    """The contact window for each torso angle."""
    t = s.torso.rename(columns={"beta_deg": "beta [deg]", "contact_start_deg": "contact from [deg]",
                                "contact_end_deg": "to [deg]", "contact_arc_deg": "contact arc [deg]"})
    return t


def texts(s: WorkspaceStudy) -> dict[str, str]:
    """The glue strings of the workspace page and its figure titles."""
    lim = s.setup.limits
    start, end = _window(s)
    reach = s.kin.reachable
    delta, gamma = s.delta_deg, s.gamma_deg
    p0, p1 = (int(a) for a in paper.CONTACT_DEG)
    cut = s.cuts.set_index("elbow_min_deg")
    row84, stated = cut.loc[PAPER_CUT_DEG], cut.iloc[0]
    first, last = s.torso.iloc[0], s.torso.iloc[-1]
    (x, y), (bx, by) = s.shoulder_mm, s.behind_mm
    return {
        "beta_deg": f"{s.beta_deg:g}", "reach_start": f"{start:.0f}", "reach_end": f"{end:.0f}",
        "reach_arc": f"{int(reach.sum())}",
        "shoulder_min": f"{lim.shoulder_deg[0]:g}", "shoulder_max": f"{lim.shoulder_deg[1]:g}",
        "elbow_min": f"{lim.elbow_deg[0]:g}", "elbow_max": f"{lim.elbow_deg[1]:g}",
        "delta_at_start": f"{delta[start]:.1f}", "delta_at_end": f"{delta[end]:.1f}",
        "delta_peak": f"{delta[reach].max():.0f}",
        "gamma_lo": f"{gamma[reach].min():.0f}", "gamma_hi": f"{gamma[reach].max():.0f}",
        "gamma_at_paper_start": f"{gamma[p0]:.1f}", "gamma_at_paper_end": f"{gamma[p1]:.1f}",
        "cut84_start": f"{row84['contact_start_deg']:.0f}", "cut84_end": f"{row84['contact_end_deg']:.0f}",
        "cut84_v": f"{row84['v_max_m_s']:.2f}", "stated_v": f"{stated['v_max_m_s']:.2f}",
        "beta_lo": f"{lim.torso_deg[0]:g}", "beta_hi": f"{lim.torso_deg[1]:g}",
        "beta_lo_start": f"{first['contact_start_deg']:.0f}",
        "beta_lo_end": f"{first['contact_end_deg']:.0f}",
        "beta_hi_start": f"{last['contact_start_deg']:.0f}",
        "beta_hi_end": f"{last['contact_end_deg']:.0f}",
        "inc_true": f"{s.inclination_deg[0]:.1f}", "inc_literal": f"{s.inclination_deg[1]:.1f}",
        "behind_arc_atan2": f"{s.behind_arc_deg['atan2']}",
        "behind_arc_literal": f"{s.behind_arc_deg['literal']}",
        "title_angles": f"Joint angles at shoulder ({x:.0f}, {y:.0f}) mm, beta = {s.beta_deg:g} deg",
        "title_cut": (f"With an elbow cut gamma >= {PAPER_CUT_DEG:g} deg: reachable alpha "
                      f"{row84['contact_start_deg']:.0f}-{row84['contact_end_deg']:.0f} deg"),
        "title_atan2": f"Shoulder ({bx:.0f}, {by:.0f}) mm, inc = atan2(Y, X)",
        "title_literal": f"Shoulder ({bx:.0f}, {by:.0f}) mm, literal inc = arctan(Y/X)",
    }
