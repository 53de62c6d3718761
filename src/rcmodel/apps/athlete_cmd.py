"""``rcmodel athlete new`` and ``rcmodel athlete check``: a new athlete's file, and what a file holds.

``new`` writes a complete, commented athlete file from stature, body mass, sex and class
(:func:`rcmodel.inputs.newfile.athlete_file_text`): the segments as ``estimate`` with their
estimated value, source and landmarks in a comment, everything else the paper's dataset, each
commented. It never replaces an existing file without ``--force`` and writes atomically
(:func:`rcmodel.io.write_atomic`). ``check`` validates a file and lists, field by field, what is
measured (given in the file), estimated (and how to measure it), given but equal to the paper's
dataset, defaulted (not in the file) or left empty (:mod:`rcmodel.inputs.origins`).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from rcmodel import io
from rcmodel.errors import InputError
from rcmodel.inputs import anthropometry, fields, origins
from rcmodel.inputs.config import Setup, field_range

DESCRIPTION = ("Start an athlete file from stature, body mass, sex and class (new), or see what a "
               "file measures, estimates or leaves to the paper's dataset (check).")
NEW_DESCRIPTION = (
    "Write a complete athlete file. The segment lengths (and the posture model's depths) are "
    "written as 'estimate': filled from stature, mass and sex (de Leva 1996 proportions) when the "
    "file is read, with the estimated value, its source and the landmarks to measure in the "
    "comment above each; measure them and write the numbers. Chair, joint limits, seat and "
    "environment are the paper's dataset, each commented: replace them with this athlete's.")
CHECK_DESCRIPTION = ("Validate an athlete file and list every field: measured (in the file), "
                     "estimated (with how to measure it), in the file but the paper's value, "
                     "defaulted (not in the file), or left empty. Exit 0 when valid, 2 with one "
                     "line when not.")

#: The groups ``check`` lists, in order: key -> heading.
GROUPS = {
    "measured": "measured (in the file)",
    "estimated": "estimated from stature, mass and sex: measure these",
    "paper_value": "in the file, equal to the paper's dataset: check them against this athlete "
                   "and chair",
    "default": "not in the file: the paper's dataset is used",
    "empty": "left empty (optional: not used, or the model's own estimate)",
}


def _option_number(option: str, path: str, unit: str, text: str) -> float:
    lo, hi = field_range(path)
    try:
        v = float(text)
    except ValueError:
        raise InputError(f"{option} = {text[:40]!r}: not a number") from None
    if not lo <= v <= hi:
        hint = " (a value above 3 looks like cm)" if unit == "m" and v > 3 else ""
        raise InputError(f"{option} = {v:g}: allowed range {lo:g} to {hi:g} {unit}{hint}")
    return v


def add_parser(sub, formatter=argparse.HelpFormatter) -> None:
    """The ``athlete`` command and its ``new`` and ``check`` subcommands."""
    p = sub.add_parser("athlete", help="start an athlete file (new) or check one (check)",
                       description=DESCRIPTION, formatter_class=formatter)
    asub = p.add_subparsers(dest="athlete_command", required=True, metavar="{new,check}",
                            parser_class=type(p))
    n = asub.add_parser("new", help="write a complete, commented athlete file",
                        description=NEW_DESCRIPTION, formatter_class=formatter)
    n.add_argument("--height-m", required=True, metavar="H",
                   help="stature [m], e.g. 1.68 (1 to 2.5)")
    n.add_argument("--mass-kg", required=True, metavar="M",
                   help="body mass [kg], e.g. 55 (20 to 200)")
    n.add_argument("--sex", required=True, choices=("f", "m", "female", "male"), type=str.lower,
                   help="the proportions the estimates use (de Leva 1996: female or male)")
    n.add_argument("--class", dest="classification", required=True, metavar="CLASS",
                   choices=tuple(origins.CLASSES), type=str.upper,
                   help=f"racing class ({', '.join(origins.CLASSES)}), recorded in the file; the "
                        "model does not change with it")
    n.add_argument("--name", default="New athlete", help="the athlete's name in the file")
    n.add_argument("--out", required=True, metavar="FILE", help="the athlete file to write (YAML)")
    n.add_argument("--force", action="store_true", help="replace FILE if it exists")
    n.set_defaults(func=cmd_new)
    c = asub.add_parser("check", help="validate a file; list what is measured, estimated, default",
                        description=CHECK_DESCRIPTION, formatter_class=formatter)
    c.add_argument("file", metavar="FILE", help="an athlete file (YAML)")
    c.add_argument("--json", action="store_true",
                   help="print every field with its value and origin as JSON")
    c.set_defaults(func=cmd_check)


def cmd_new(args) -> int:
    from rcmodel.inputs.newfile import athlete_file_text

    height = _option_number("--height-m", "athlete.height_m", "m", args.height_m)
    mass = _option_number("--mass-kg", "athlete.body_mass_kg", "kg", args.mass_kg)
    out = Path(args.out)
    if out.exists() and not args.force:
        raise InputError(f"--out {args.out}: the file exists; add --force to replace it")
    command = (f"rcmodel athlete new --height-m {height:g} --mass-kg {mass:g} --sex {args.sex} "
               f"--class {args.classification}")
    text = athlete_file_text(height, mass, args.sex, args.classification, args.name,
                             command=command)
    io.write_atomic(out, text)
    setup = Setup.from_yaml(out)
    asked = [k for k, v in setup.origins.items() if v.startswith(origins.ESTIMATE)]
    print(f"wrote {args.out}: {len(asked)} segments estimated (measure them: the comments say "
          f"how); next: rcmodel athlete check {args.out}")
    return 0


def classify(setup: Setup) -> list[dict]:
    """Every field of ``setup`` with its value, group (:data:`GROUPS`) and detail."""
    defaults = Setup(name="defaults")
    rows = []
    for path, origin in setup.origins.items():
        value = fields.get(setup, path)
        if origin.startswith(origins.ESTIMATE):
            group, detail = "estimated", origin.split(": ", 1)[1]
        elif origin == origins.DEFAULT:
            group, detail = ("empty" if value is None else "default"), ""
        elif origin == origins.FILE and path.split(".")[1] not in origins.REQUIRED and (
                value == fields.get(defaults, path) and value is not None):
            group, detail = "paper_value", ""
        else:
            group, detail = "measured", "" if origin == origins.FILE else origin
        rows.append({"field": path, "value": list(value) if isinstance(value, tuple) else value,
                     "group": group, "detail": detail})
    return rows


def _how(setup: Setup) -> dict:
    a = setup.athlete
    if a.sex is None:
        return {}
    return {f"athlete.{k}": e.how_to_measure
            for k, e in anthropometry.estimate(a.height_m, a.body_mass_kg, a.sex).items()}


def _show(value) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(f"{v:g}" for v in value) + "]"
    return f"{value:g}" if isinstance(value, float) else str(value)


def cmd_check(args) -> int:
    setup = Setup.from_yaml(args.file)
    rows = classify(setup)
    if args.json:
        sys.stdout.write(json.dumps(io.canonical({"file": args.file, "name": setup.name,
                                                  "valid": True, "fields": rows}, digits=None),
                                    indent=2) + "\n")
        return 0
    a = setup.athlete
    who = ", ".join(str(x) for x in (a.classification, a.sex) if x)
    print(f"{args.file}: a valid athlete file, {setup.name!r} ({who + ', ' if who else ''}"
          f"{a.height_m:g} m, {a.body_mass_kg:g} kg)")
    how = _how(setup)
    for group, heading in GROUPS.items():
        mine = [r for r in rows if r["group"] == group]
        if not mine:
            continue
        print(f"\n{heading} ({len(mine)}):")
        for r in mine:
            detail = f"  [{r['detail']}]" if r["detail"] else ""
            print(f"  {r['field']} = {_show(r['value'])}{detail}")
            if group == "estimated" and r["field"] in how:
                print(f"      measure: {how[r['field']]}")
    return 0
