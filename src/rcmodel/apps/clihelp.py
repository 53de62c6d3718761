"""The command line's help a person can use: a description per command, every option's unit, origin,
axis direction and default, ``--version``, and the usage on a bare ``rcmodel``.

:func:`document` runs on the parser :func:`rcmodel.apps.cli.build_parser` builds: it gives each
command its description (:data:`DESCRIPTIONS`), each option the help of :data:`OPTIONS` where the
parser has none or a shorter one, a formatter that shows the default of every option that has one
(:class:`Formatter`), and the top level its plain-text description, epilog and ``--version``
(from the installed package's metadata). ``tests/test_new_athlete.py`` checks that every option of
every command has a help text and that every position says its origin and direction.
"""

from __future__ import annotations

import argparse
import re
import sys

#: The one sentence on positions (every command that takes one repeats it in its epilog).
POSITIONS = ("Positions are in mm from the rear-wheel centre (the origin), Y up; the shoulder's X "
             "counts FORWARD, the sprint's pelvis X counts BACKWARDS (the paper's Annex: "
             "X_shoulder = L_torso cos(beta) - X_pelvis).")
_SHOULDER = ("shoulder joint centre X Y [mm] from the rear-wheel centre: X forward (ahead of the "
             "axle positive), Y up; e.g. 80 332, the paper's optimum")

DESCRIPTION = ("rcmodel: racing-wheelchair propulsion after Loiseau et al. (2022): the paper's\n"
               "long-distance and sprint models, reproduced, beside a push-recovery model.")
#: One-line summaries in the list of commands, where the parser's own would mislead ("cycle" is
#: the paper's wheel revolution, not a push).
SUMMARIES = {
    "cycle": "the paper's energy of one wheel revolution at one shoulder and speed",
    "map": "v_max and the revolution's energy over a grid of shoulders",
}
EPILOG = """\
A new athlete, from the first file to a report:
  rcmodel athlete new --height-m 1.68 --mass-kg 55 --sex f --class T54 --out me.yaml
  rcmodel athlete check me.yaml          what is measured, estimated or the paper's
  rcmodel long --athlete me.yaml --optimise
  rcmodel sweep me.yaml --out reports    one report per athlete file

'rcmodel COMMAND --help' gives a command's options. Positions are in mm from the
rear-wheel centre, Y up; the shoulder's X counts forward, the sprint's pelvis X
backwards. File contracts (athlete file, parameter set, JSON keys): ARCHITECTURE.md.
"""

DESCRIPTIONS = {
    "kinematics": "The paper's Annex geometry at one shoulder: the joint angles at every degree "
                  "alpha of the rim (the hand on the rim at absolute angle alpha + 90 deg: alpha "
                  "0 is the top, 90 the rear), as CSV (alpha_deg, nu_deg, L_mm, theta_deg, "
                  "psi_deg, mu_deg, phi_deg, delta_deg, reachable).",
    "cycle": "The paper's energy W of one wheel revolution at one shoulder and one speed, beside "
             "the energy E_n the resistance takes over that revolution.",
    "long": "Long-distance model: the highest speed the athlete holds at a fixed shoulder (v_max, "
            "where W(v) = E_n(v)), or, with --optimise, the shoulder that gives the highest. "
            "--model push: the push-recovery model's cruising stroke (mean speed, push frequency, "
            "catch and release).",
    "map": "v_max and the revolution's energy W over a grid of shoulder positions (CSV); --model "
           "push: the push-recovery model's cruising stroke at each position.",
    "calibrate": "Fit named unknowns (by default the strength and velocity scales, the drag area "
                 "and the rolling coefficient) to the paper's reported numbers and write the "
                 "calibrated parameter set; --search: the combined search of the paper's "
                 "ambiguous readings, which writes the paper-like set.",
    "reproduce": "The paper's reported numbers beside the model's, with the literature and "
                 "calibrated sets (or one set, --params, scored on the 11 compared numbers).",
    "sweep": "One executed report notebook and its result JSON per athlete file, with the squad's "
             "summary.csv and index.md; or, with --grid, a table and a figure over a grid of "
             "athlete-file values (no notebooks).",
    "sprint": "Sprint model: a race from rest at one pelvis position, or, with --optimise, the "
              "pelvis with the shortest time. The trunk turns about the pelvis at the torso "
              "angle beta. --model push: pushes and recoveries with the continuous dynamics.",
    "seat": "Where to sit: the best seat of one athlete for one event and model, with the "
            "constraint that holds it.",
}
_WITH_POSITIONS = ("kinematics", "cycle", "long", "map", "sprint", "seat")

_ATHLETE = ("athlete file (YAML); default: data/athletes/paper.yaml, the paper's dataset. "
            "'rcmodel athlete new' starts one")
#: (command or "*", option dest) -> help text. "*": every command with that option.
OPTIONS = {
    ("*", "athlete"): _ATHLETE,
    ("*", "params"): "parameter set: literature (literature values, no fit; the default), "
                     "calibrated or paper-like (fitted to the paper's numbers), or a YAML file",
    ("*", "json"): "print the result as JSON on stdout",
    ("*", "shoulder_mm"): _SHOULDER,
    ("kinematics", "beta_deg"): "torso angle beta to the horizontal [deg] (default: the athlete "
                                "file's seat.torso_deg)",
    ("kinematics", "csv"): "write the table to FILE ('-': stdout)",
    ("cycle", "speed_m_s"): "chair speed [m/s] over the revolution",
    ("cycle", "csv"): "write the per-alpha energy, torques and joint speeds to FILE ('-': stdout)",
    ("long", "optimise"): "search the shoulder for the highest speed: the paper's coarse grid, a "
                          "fine grid around its best, then a continuous refinement",
    ("long", "step_mm"): "coarse and fine grid steps of the shoulder search [mm]",
    ("map", "x_mm"): "shoulder X from A to B [mm] from the rear-wheel centre, forward positive",
    ("map", "y_mm"): "shoulder Y from A to B [mm] above the rear-wheel centre",
    ("map", "step_mm"): "grid step in X and Y [mm]",
    ("map", "csv"): "write the table to FILE ('-': stdout)",
    ("calibrate", "json"): "print the fitted values and residuals as JSON",
    ("sweep", "jobs"): "reports computed at once (local processes)",
    ("sweep", "grid"): "vary an athlete-file field by its dotted name: FIELD=START:STOP:STEP "
                       "(inclusive) or FIELD=A,B,C, e.g. chair.pushrim_diameter_mm=330:410:20; "
                       "seat.shoulder_mm[1]=300,340 varies one coordinate, "
                       "seat.shoulder_mm=0:100:50 both; repeat for a second field. No notebooks: "
                       "a table and a figure",
    ("sprint", "pelvis_mm"): "hip joint centre X Y [mm] from the rear-wheel centre: X counts "
                             "BACKWARDS (behind the axle positive, the paper's Annex), Y up "
                             "(default: the athlete file's seat.pelvis_mm)",
    ("sprint", "optimise"): "search the pelvis for the shortest time (coarse grid, then a fine "
                            "grid around its best)",
    ("sprint", "distance_m"): "race length [m]",
    ("sprint", "jobs"): "--model push --optimise: the grid's races on N processes (default: "
                        "every core; the answer is the same for any N)",
    ("sprint", "step_mm"): "coarse and fine grid steps of the pelvis search [mm] (--model push "
                           "uses 50 10 when these are left at 20 2)",
}


class Formatter(argparse.HelpFormatter):
    """Help with every option's default shown, unless it has none or its help says it already."""

    def _get_help_string(self, action):
        text = action.help or ""
        default = action.default
        if ("default" in text or default in (None, False, argparse.SUPPRESS)
                or isinstance(default, list) and not default):
            return text
        shown = " ".join(f"{v:g}" for v in default) if isinstance(default, list) else default
        return f"{text} (default: {shown})"


def version() -> str:
    """The installed package's version (its metadata), or the source tree's."""
    from importlib import metadata

    try:
        return metadata.version("rcmodel")
    except metadata.PackageNotFoundError:
        from rcmodel import __version__

        return __version__


def _commands_action(parser: argparse.ArgumentParser):
    return next((a for a in parser._actions if isinstance(a, argparse._SubParsersAction)), None)


def subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    """The commands of ``parser`` by name."""
    action = _commands_action(parser)
    return dict(action.choices) if action is not None else {}


def _literal_percent(text):
    """argparse %-formats help texts: a lone '%' ('the 1 % region') is written '%%'."""
    return re.sub(r"(?<!%)%(?![(%])", "%%", text) if isinstance(text, str) else text


def document(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """``parser`` with the descriptions, help texts, defaults and ``--version`` above."""
    parser.description, parser.epilog = DESCRIPTION, EPILOG
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.add_argument("--version", action="version", version=f"rcmodel {version()}")
    commands = _commands_action(parser)
    commands.metavar = "COMMAND"
    for choice in commands._choices_actions:
        choice.help = _literal_percent(SUMMARIES.get(choice.dest, choice.help))
    for name, sub in subparsers(parser).items():
        sub.formatter_class = Formatter
        sub.description = sub.description or DESCRIPTIONS.get(name)
        if name in _WITH_POSITIONS and not sub.epilog:
            sub.epilog = POSITIONS
        for action in sub._actions:
            text = OPTIONS.get((name, action.dest)) or OPTIONS.get(("*", action.dest))
            if text and len(text) > len(action.help or ""):
                action.help = text
            action.help = _literal_percent(action.help)
    return parser


def bare(parser: argparse.ArgumentParser) -> int:
    """A bare ``rcmodel``: the usage and the commands on stderr, exit status 2."""
    commands = ", ".join(subparsers(parser))
    sys.stderr.write(parser.format_usage()
                     + f"rcmodel: error: a command is needed: {commands}\n"
                     + "'rcmodel --help' says what each does; 'rcmodel COMMAND --help' its "
                       "options.\n")
    return 2
