"""The nomenclature: every name the package emits (JSON key, CSV column, result field), one meaning.

As pvlib's variables page does, one table holds each output name with its unit and meaning; the
book shows it (``book/nomenclature.ipynb``) and ``tests/test_nomenclature.py`` checks that every
key the command line, the sweep and the studies emit is here. Input fields (athlete files,
parameter sets) are documented where they are defined (:mod:`rcmodel.inputs.config`).

Conventions the names keep:

* the unit is the suffix (``_mm``, ``_m``, ``_deg``, ``_s``, ``_m_s``, ``_J``, ``_N``, ``_hz``);
* ``cycle`` is the paper's: one wheel revolution, the energy W of one push per revolution
  (``cycles`` counts revolutions); the push-recovery model counts ``pushes``, one push and its
  recovery being a *stroke*;
* ``catch_deg`` and ``release_deg`` are always the hand's alpha (the Annex angle; the hand on the
  rim at absolute angle alpha + 90 deg, pushing towards decreasing alpha); the angle along the
  hand's travel, as measured studies give it, is ``*_travel_deg``
  (:func:`rcmodel.model.body.kinematics.travel_angle_deg`);
* ``at_edge`` is the one flag of an optimum on its search region's edge;
* ``v_finish_m_s`` is the speed at the finish line; traces have ``t_s`` and ``v_m_s``.
"""

from __future__ import annotations

#: name -> (unit, meaning). Units: "" for a number without unit, "text", "bool", "list", "map".
NAMES: dict[str, tuple[str, str]] = {
    # ---- who and with what
    "athlete": ("text", "the athlete file's name (a result's athlete section: name, file, source)"),
    "name": ("text", "a name (athlete, parameter set)"),
    "file": ("text", "an athlete file's name, without its folder"),
    "source": ("text", "where an athlete file's numbers come from"),
    "params": ("text", "the parameter set's name (a result file: its settings)"),
    "model": ("text", "the model family of an answer: push (the paper's family adds no key)"),
    "rcmodel_version": ("text", "the package version that computed a result"),
    "setup": ("map", "the validated athlete file a result was computed on"),
    "options": ("map", "the search options of a result (grids, refinement, search box)"),
    "quick": ("bool", "coarse preview grids instead of the paper's"),
    "refine": ("bool", "a continuous refinement after the grid search"),
    "long_steps_mm": ("mm", "coarse and fine grid steps of the shoulder search"),
    "steps_mm": ("mm", "coarse and fine grid steps of a search"),
    "status": ("text", "a sweep row's outcome: ok or failed"),
    "report": ("text", "a sweep row's report file"),
    "unit": ("text", "the unit of a reproduced quantity"),
    "quantity": ("text", "one of the paper's reported numbers"),
    "paper": ("", "the paper's value of a reproduced quantity"),
    "literature": ("", "the value with the literature parameter set"),
    "calibrated": ("", "the value with the calibrated parameter set"),
    "literature_rel_error": ("", "relative error of the literature set against the paper"),
    "calibrated_rel_error": ("", "relative error of the calibrated set against the paper"),
    # ---- positions and search
    "shoulder_mm": ("mm", "shoulder [X, Y] from the rear-wheel centre, X forward, Y up"),
    "pelvis_mm": ("mm", "pelvis [X, Y] from the rear-wheel centre, X BACKWARDS (the Annex), Y up"),
    "x_mm": ("mm", "a map's shoulder X (forward from the rear-wheel centre)"),
    "y_mm": ("mm", "a map's shoulder Y (up from the rear-wheel centre)"),
    "x": ("mm", "a search region's X range [lo, hi]"),
    "y": ("mm", "a search region's Y range [lo, hi]"),
    "search_box_mm": ("mm", "the search region {x: [lo, hi], y: [lo, hi]}"),
    "coarse": ("map", "best position of the coarse grid"),
    "fine": ("map", "best position of the fine grid around the coarse best"),
    "refined": ("map", "best position after the continuous refinement"),
    "optimum": ("map", "a search's stages (coarse, fine, refined) and its edge flag"),
    "at_edge": ("bool", "the optimum lies on its search region's edge (the true one is outside)"),
    "optimum_at_box_edge": ("bool", "the paper sprint CLI's name of at_edge (kept for scripts)"),
    "best_at_edge": ("bool", "the paper model's best shoulder lies on the search box's edge"),
    "on_seat_constraint": ("bool", "the push model's best shoulder lies on the seat constraint"),
    "seat": ("map", "the answer at the athlete file's seat"),
    "best": ("map", "the answer at the best position"),
    "at_shoulder": ("map", "the push model's stroke at the athlete file's shoulder"),
    "reason": ("text", "why a position has no answer: no_reach, too_weak, stalled ('' = none)"),
    "error": ("text", "one line saying why a race could not be run"),
    # ---- the paper's long-distance model
    "long": ("map", "the paper's long-distance model in a result"),
    "v_max_m_s": ("m/s", "maximal speed: cruising (long distance) or the race's top speed"),
    "energy_J": ("J", "W: the joint work of one push cycle (one wheel revolution) at a speed"),
    "energy_needed_J": ("J", "E_n: the resistive energy of one wheel revolution at a speed"),
    "speed_m_s": ("m/s", "the speed an energy is evaluated at"),
    "contact_deg": ("deg", "alpha ranges where the hand reaches the rim [[from, to], ...]"),
    # ---- kinematics (Annex)
    "alpha_deg": ("deg", "the hand's angle on the rim (0 top, 90 rear, 180 bottom)"),
    "nu_deg": ("deg", "Annex nu: direction from the shoulder to the hand"),
    "L_mm": ("mm", "Annex L: shoulder-hand distance"),
    "theta_deg": ("deg", "Annex theta = -gamma: the elbow angle (gamma interior)"),
    "psi_deg": ("deg", "Annex psi = -atan(R sin nu / (D - R cos nu)): the hand seen from the shoulder"),
    "mu_deg": ("deg", "Annex mu: the upper arm's direction in the Annex frame (not a friction coefficient)"),
    "phi_deg": ("deg", "Annex phi = mu + theta: the forearm's direction"),
    "delta_deg": ("deg", "shoulder flexion delta"),
    "reachable": ("bool", "the hand reaches the rim at this alpha"),
    # ---- the paper's sprint
    "sprint": ("map", "a sprint race (the paper's or the push model's) in a result"),
    "distance_m": ("m", "race distance, or distance covered in a trace"),
    "t_100m_s": ("s", "100 m time from rest"),
    "t_s": ("s", "time: a race's time for its distance, or the time of a trace row"),
    "v_m_s": ("m/s", "speed of a trace row (the paper's table: at the start of the cycle)"),
    "v_end_m_s": ("m/s", "the paper's per-cycle table: speed at the end of that cycle"),
    "v_finish_m_s": ("m/s", "speed at the finish line"),
    "cycles": ("", "wheel revolutions started before the finish (the paper's sprint)"),
    "cycle": ("", "the paper's per-cycle table: the revolution's number (1-based)"),
    "cycle_m": ("m", "distance of one wheel revolution, pi D_wheel"),
    "cycle_fraction": ("", "the part of the last revolution run before the line"),
    "energy_first_cycle_J": ("J", "W of the first revolution from rest"),
    "beta_deg": ("deg", "torso angle to the horizontal"),
    "beta_deg_range": ("deg", "lowest and highest torso angle of a race"),
    "mass_kg": ("kg", "athlete + chair mass"),
    "torso_rule": ("text", "how the torso angle is chosen in the sprint"),
    "start_rule": ("text", "how the first revolution from rest is timed"),
    "acceleration_m_s2": ("m/s²", "mean acceleration over a revolution"),
    "peak_acceleration_m_s2": ("m/s²", "peak acceleration of a revolution"),
    "peak_force_N": ("N", "peak tangential hand force of a revolution"),
    "wheelie": ("map", "the front-wheel check of a race"),
    "lifts": ("bool", "the front wheel lifts during the race"),
    "a_max_m_s2": ("m/s²", "the race's largest acceleration"),
    "a_critical_m_s2": ("m/s²", "the acceleration that lifts the front wheel"),
    "margin_m_s2": ("m/s²", "a_critical - a_max (> 0: the front wheel stays down)"),
    "cycle_of_max": ("", "the revolution of the largest acceleration (1-based)"),
    "front_load_static_N": ("N", "front-wheel load at rest"),
    "front_load_min_N": ("N", "lowest front-wheel load in the race"),
    "d_min_mm": ("mm", "the centre of mass's lowest horizontal distance ahead of the rear axle"),
    "centre_of_mass_ahead_mm": ("mm", "centre of mass ahead of the rear axle"),
    # ---- the push-recovery model
    "push": ("map", "the push-recovery model's part of a result"),
    "v_mean_m_s": ("m/s", "mean speed of a periodic stroke (push + recovery)"),
    "push_frequency_hz": ("Hz", "pushes per second"),
    "push_frequency_last_hz": ("Hz", "the last push's frequency in a race"),
    "relative_push_time": ("", "push time / stroke time"),
    "relative_push_time_last": ("", "the last stroke's relative push time in a race"),
    "push_time_s": ("s", "duration of one push (hands on the rims)"),
    "recovery_time_s": ("s", "duration of one recovery (hands off the rims)"),
    "catch_deg": ("deg", "the hand's alpha at the catch"),
    "release_deg": ("deg", "the hand's alpha at the release"),
    "catch_travel_deg": ("deg", "catch from top dead centre along the hand's travel, 360 - alpha"),
    "release_travel_deg": ("deg", "release from top dead centre along the hand's travel"),
    "contact_arc_deg": ("deg", "rim angle from catch to release"),
    "contact_arc_last_deg": ("deg", "the last push's contact arc in a race"),
    "speed_min_m_s": ("m/s", "lowest speed within the stroke"),
    "speed_max_m_s": ("m/s", "highest speed within the stroke"),
    "speed_catch_m_s": ("m/s", "the chair's speed at the catch"),
    "work_per_push_J": ("J", "joint work of both arms in one push"),
    "resistive_energy_J": ("J", "energy the resistance takes over one stroke"),
    "force_effectiveness": ("", "tangential / total hand force over the push"),
    "peak_joint_speed_deg_s": ("deg/s", "peak joint speeds in the push {shoulder, elbow}"),
    "recovery_joint_speed_deg_s": ("deg/s", "peak joint speeds in the recovery {shoulder, elbow}: "
                                   "under recovery_rule dynamics the peaks of the closed-form "
                                   "approximation's per-joint one-switch profiles (an estimate of "
                                   "the full minimum-time solution's, its error in "
                                   "recovery_approximation.csv); under joints and revolution "
                                   "recovery_profile_factor (15/8, minimum jerk) x the mean joint "
                                   "speed |q_catch - q_release| / recovery_time_s"),
    "recovery_shoulder_speed_deg_s": ("deg/s", "peak shoulder speed in the recovery (a push "
                                      "table's row; as recovery_joint_speed_deg_s)"),
    "recovery_elbow_speed_deg_s": ("deg/s", "peak elbow speed in the recovery (a push table's "
                                   "row; as recovery_joint_speed_deg_s)"),
    "peak_shoulder_speed_deg_s": ("deg/s", "peak shoulder speed in the push"),
    "peak_elbow_speed_deg_s": ("deg/s", "peak elbow speed in the push"),
    "shoulder": ("", "the shoulder joint's entry of a per-joint map"),
    "elbow": ("", "the elbow joint's entry of a per-joint map"),
    "pushes": ("", "pushes started before the finish (the push model's sprint)"),
    "phase": ("text", "a trace row's phase: push or recovery"),
    "sprint_optimised": ("bool", "the push model's pelvis search was run"),
    "paper_model": ("map", "the paper model's numbers beside the push model's in a report"),
    "seat_push_frequency_hz": ("Hz", "the paper model's push frequency at the seat (one per rev.)"),
    "hand_speed_catch_m_s": ("m/s", "the hand's speed at the catch"),
    "catch_rule": ("text", "how the hand meets the rim at the catch"),
    # ---- the seat a builder sets (posture model)
    "event": ("text", "long (cruising) or sprint (100 m)"),
    "seat_mm": ("mm", "hip [X, Y] from the rear axle, X forward, Y up: the seat a builder sets"),
    "trunk_deg": ("deg", "trunk angle to the horizontal the athlete takes"),
    "active_constraints": ("list", "the physical limits that hold an optimum where it is"),
    "within_1pct_mm": ("mm", "the seats within 1 % of the best: {x: [lo, hi], y: [lo, hi]}"),
    "within_0p5pct_mm": ("mm", "the seats within 0.5 % of the best: {x: [lo, hi], y: [lo, hi]}"),
    "posture": ("text", "the athlete's racing posture: kneeling or sitting"),
    "held_by": ("map", "per coordinate (x, y, trunk): the constraint holding the seat, or interior"),
    "trunk": ("text", "what holds the trunk angle of a seat answer (held_by)"),
    "seat_surface_above_ground_mm": ("mm", "the seat surface's height above the ground"),
    "axle_ahead_of_seat_back_mm": ("mm", "the rear axle ahead of the seat's back (builders' axle "
                                         "position)"),
    "thigh_deg": ("deg", "thigh angle to the horizontal, + with the knee above the hip"),
    "drag_area_m2": ("m^2", "the drag area C_d A at the answer's trunk angle"),
    "drag_posture": ("text", "the parameter set's rule for drag area against trunk angle"),
    "seat_region": ("map", "the hip region the rules and the chair allow, and what bounds it"),
    "x_bounds": ("list", "the constraints at the seat region's low and high X"),
    "y_bounds": ("list", "the constraints at the seat region's low and high Y"),
    "trunk_max_deg": ("deg", "highest trunk angle of the seat search (upright)"),
    "estimated_fields": ("list", "athlete fields the posture took from anthropometric estimates"),
    "evaluations": ("", "model evaluations a search made"),
    "run_s": ("s", "wall time of a search"),
    "seat_answer": ("map", "the posture seat search's answers of a report, per event"),
    "checks": ("map", "an answer compared with what was measured"),
    "measured_trunk_deg": ("deg", "measured trunk angle (Vanlandewijck et al. 2011, ergometer)"),
    "inside_measured_range": ("bool", "the trunk angle lies inside the measured range"),
    "trunk_minus_measured_deg": ("deg", "the answer's trunk angle minus the measured one"),
    "note": ("text", "a caveat on a check"),
    # seat_<model>_<event>_<field> columns of summary.csv: added below the table
    # ---- the sweep's summary.csv
    "seat_shoulder_x_mm": ("mm", "the athlete file's shoulder X"),
    "seat_shoulder_y_mm": ("mm", "the athlete file's shoulder Y"),
    "seat_v_max_m_s": ("m/s", "paper model: v_max at the file's shoulder"),
    "best_shoulder_x_mm": ("mm", "paper model: best shoulder X"),
    "best_shoulder_y_mm": ("mm", "paper model: best shoulder Y"),
    "best_v_max_m_s": ("m/s", "paper model: v_max at the best shoulder"),
    "seat_pelvis_x_mm": ("mm", "the athlete file's pelvis X (backwards)"),
    "seat_pelvis_y_mm": ("mm", "the athlete file's pelvis Y"),
    "seat_t_100m_s": ("s", "paper model: 100 m time at the file's pelvis"),
    "best_pelvis_x_mm": ("mm", "paper model: best pelvis X (backwards)"),
    "best_pelvis_y_mm": ("mm", "paper model: best pelvis Y"),
    "best_t_100m_s": ("s", "paper model: 100 m time at the best pelvis"),
    "best_sprint_v_max_m_s": ("m/s", "paper model: top speed of the best race"),
    "best_pelvis_at_edge": ("bool", "paper model: the best pelvis is on the search box's edge"),
    "wheelie_margin_m_s2": ("m/s²", "front-wheel margin of the best race"),
    "wheelie_lifts": ("bool", "the front wheel lifts in the best race"),
    "push_seat_v_mean_m_s": ("m/s", "push model: mean speed at the file's shoulder"),
    "push_seat_frequency_hz": ("Hz", "push model: push frequency at the file's shoulder"),
    "push_best_shoulder_x_mm": ("mm", "push model: best shoulder X"),
    "push_best_shoulder_y_mm": ("mm", "push model: best shoulder Y"),
    "push_best_v_mean_m_s": ("m/s", "push model: mean speed at the best shoulder"),
    "push_best_at_edge": ("bool", "push model: the best shoulder is on the search box's edge"),
    "push_seat_t_100m_s": ("s", "push model: 100 m time at the file's pelvis"),
}


def unit(name: str) -> str:
    """The unit of an output name."""
    return NAMES[name][0]


def meaning(name: str) -> str:
    """What an output name means."""
    return NAMES[name][1]


def rows() -> list[dict]:
    """The table as rows (name, unit, meaning), sorted by name, for the book's page."""
    return [{"name": k, "unit": u, "meaning": m} for k, (u, m) in sorted(NAMES.items())]


def _seat_columns() -> dict[str, tuple[str, str]]:
    """The squad table's seat-answer columns (rcmodel.report.tables.seat_columns), one entry each."""
    meaning = {"hip_x_mm": ("mm", "hip X from the rear axle (forward)"),
               "hip_y_mm": ("mm", "hip Y from the rear axle (up)"),
               "trunk_deg": ("deg", "trunk angle to the horizontal"),
               "value": ("", "v_mean [m/s] (long) or 100 m time [s] (sprint)"),
               "constraints": ("text", "the active constraints, space-separated"),
               "x_1pct_lo_mm": ("mm", "lowest hip X within 1 % of the best"),
               "x_1pct_hi_mm": ("mm", "highest hip X within 1 % of the best"),
               "y_1pct_lo_mm": ("mm", "lowest hip Y within 1 % of the best"),
               "y_1pct_hi_mm": ("mm", "highest hip Y within 1 % of the best")}
    out = {}
    for model, events in (("paper", ("long", "sprint")), ("push", ("long", "sprint"))):
        for event in events:
            for f, (unit, text) in meaning.items():
                out[f"seat_{model}_{event}_{f}"] = (unit, f"posture seat answer, {model} model, {event}: "
                                                          f"{text}")
    return out


NAMES.update(_seat_columns())
