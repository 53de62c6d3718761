"""``rcmodel`` command line: a thin layer over the package (contract in DESIGN.md).

Every command takes ``--athlete FILE`` (default: the paper's dataset) and ``--params NAME``
(``literature``, ``calibrated`` or a file). Bad input ends with one line on stderr naming the
file or option, the field, the value and the allowed range, and exit status 2; output files are
written atomically (a temporary file renamed into place), so a failed run never leaves half a file.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

from rcmodel.inputs.config import InputError, Setup, load


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse prints usage + message otherwise)
        self.exit(2, f"{self.prog}: error: {message}\n")


def write_atomic(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder and a rename."""
    path = Path(path)
    if not path.parent.exists():
        raise InputError(f"output {path}: folder {path.parent} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _emit_table(df, dest: str) -> None:
    text = df.to_csv(index=False, lineterminator="\n")
    if dest == "-":
        sys.stdout.write(text)
    else:
        write_atomic(dest, text)


def _emit_json(obj) -> None:
    sys.stdout.write(json.dumps(_jsonable(obj), indent=2) + "\n")


def _jsonable(obj):
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def _number(name, lo, hi, unit):
    """argparse type: a finite float within [lo, hi], with a one-line message naming the option."""
    def parse(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} = {text!r}: not a number") from None
        if not (math.isfinite(v) and lo <= v <= hi):
            raise argparse.ArgumentTypeError(
                f"{name} = {text}: allowed range {lo:g} to {hi:g} {unit}".rstrip())
        return v
    return parse


def _common(p):
    p.add_argument("--athlete", metavar="FILE", default=None,
                   help="athlete file (default: data/athletes/paper.yaml, the paper's dataset)")
    p.add_argument("--params", metavar="NAME", default=None,
                   help="parameter set: literature (default), calibrated, or a YAML file")


POS_MM = _number("position", -1500, 1500, "mm")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="rcmodel", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("kinematics", help="Annex joint angles over alpha at one shoulder")
    _common(p)
    p.add_argument("--shoulder-mm", nargs=2, type=POS_MM, required=True, metavar=("X", "Y"))
    p.add_argument("--beta-deg", type=_number("--beta-deg", -90, 90, "deg"), default=None,
                   help="torso angle to the horizontal (default: the seat's torso_deg)")
    p.add_argument("--csv", required=True, metavar="FILE|-", help="output table ('-': stdout)")
    p.set_defaults(func=cmd_kinematics)

    p = sub.add_parser("cycle", help="energy of one push cycle at one shoulder and speed")
    _common(p)
    p.add_argument("--shoulder-mm", nargs=2, type=POS_MM, required=True, metavar=("X", "Y"))
    p.add_argument("--speed-m-s", type=_number("--speed-m-s", 0, 30, "m/s"), required=True)
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--csv", metavar="FILE|-", help="per-alpha energy, torques and joint speeds")
    p.set_defaults(func=cmd_cycle)

    p = sub.add_parser("long", help="long-distance model: v_max at a shoulder, or the optimum")
    _common(p)
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--shoulder-mm", nargs=2, type=POS_MM, metavar=("X", "Y"))
    g.add_argument("--optimise", "--optimize", action="store_true",
                   help="the paper's coarse-to-fine search, then a continuous refinement")
    p.add_argument("--step-mm", nargs=2, type=_number("--step-mm", 0.5, 200, "mm"),
                   default=[20.0, 2.0], metavar=("COARSE", "FINE"))
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_long)

    p = sub.add_parser("map", help="v_max and cycle energy over a shoulder grid")
    _common(p)
    p.add_argument("--x-mm", nargs=2, type=POS_MM, required=True, metavar=("A", "B"))
    p.add_argument("--y-mm", nargs=2, type=POS_MM, required=True, metavar=("A", "B"))
    p.add_argument("--step-mm", type=_number("--step-mm", 0.5, 500, "mm"), required=True)
    p.add_argument("--speed-m-s", type=_number("--speed-m-s", 0, 30, "m/s"), default=None,
                   help="speed of the energy column (default 8.88 m/s, the paper's optimum)")
    p.add_argument("--csv", metavar="FILE|-", default="-")
    p.set_defaults(func=cmd_map)
    p = sub.add_parser("calibrate", help="fit named unknowns to the paper's numbers")
    _common(p)
    p.add_argument("--targets", nargs="+", default=None, metavar="NAME",
                   help="targets (default: v_max_at_80_332 t_100m_at_100_50 t_100m_at_optimum)")
    p.add_argument("--unknowns", nargs="+", default=None, metavar="NAME",
                   help="unknowns (default: athlete.strength_scale velocity_scale "
                        "environment.drag_area_m2 environment.rolling_coefficient)")
    p.add_argument("--variant", metavar="NAME", default=None,
                   help="start from a named variant of the parameter set (rcmodel.studies.variants)")
    p.add_argument("--out", metavar="FILE", default=None,
                   help="output parameter file (default: data/parameters/calibrated.yaml)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_calibrate)

    p = sub.add_parser("reproduce", help="the paper's numbers beside the model's")
    p.add_argument("--athlete", metavar="FILE", default=None)
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_reproduce)
    p = sub.add_parser("sweep", help="one papermill report per athlete file, or a parameter grid")
    p.add_argument("files", nargs="+", metavar="FILE", help="athlete files (YAML)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created if missing)")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="parallel runs (processes)")
    p.add_argument("--params", metavar="NAME", default=None,
                   help="parameter set: literature (default), calibrated, or a YAML file")
    p.add_argument("--grid", action="append", default=[], metavar="FIELD=START:STOP:STEP",
                   help="vary an athlete-file field (dotted name, inclusive range or A,B,C); "
                        "repeat for a second field. No notebooks: a table and a figure")
    p.add_argument("--quick", action="store_true", help="coarse search grids (tests, previews)")
    p.add_argument("--timeout", type=_number("--timeout", 1, 86400, "s"), default=600.0,
                   help="per-cell execution timeout of a report [s] (default 600)")
    p.add_argument("--template", metavar="NOTEBOOK", default=None,
                   help="report template (default: the athlete report shipped in rcmodel/report)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=cmd_sweep)
    p = sub.add_parser("sprint", help="sprint model: a race from rest at a pelvis, or the optimum")
    _common(p)
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--pelvis-mm", nargs=2, type=POS_MM, metavar=("X", "Y"),
                   help="pelvis relative to the rear axle (X backwards, as in the Annex)")
    g.add_argument("--optimise", "--optimize", action="store_true",
                   help="coarse-to-fine search of the pelvis for the shortest time")
    p.add_argument("--distance-m", type=_number("--distance-m", 1, 10000, "m"), default=100.0,
                   help="race length (default 100 m)")
    p.add_argument("--step-mm", nargs=2, type=_number("--step-mm", 0.5, 200, "mm"),
                   default=[20.0, 2.0], metavar=("COARSE", "FINE"))
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--csv", metavar="FILE|-", help="per-cycle table ('-': stdout)")
    p.set_defaults(func=cmd_sprint)
    return parser


def cmd_kinematics(args) -> int:
    from rcmodel.model import kinematics

    setup, params = load(args.athlete, args.params)
    x, y = (v / 1000 for v in args.shoulder_mm)
    beta = None if args.beta_deg is None else np.deg2rad(args.beta_deg)
    k = kinematics.for_setup(setup, x, y, beta_rad=beta, inc_form=params.inc_form)
    import pandas as pd

    df = pd.DataFrame({
        "alpha_deg": kinematics.ALPHA_DEG.astype(int),
        "nu_deg": np.rad2deg(k.nu), "L_mm": k.L * 1000, "theta_deg": np.rad2deg(k.theta),
        "psi_deg": np.rad2deg(k.psi), "mu_deg": np.rad2deg(k.mu), "phi_deg": np.rad2deg(k.phi),
        "delta_deg": np.rad2deg(k.delta),
        "reachable": np.where(k.reachable, "true", "false"),
    })
    _emit_table(df.round(6), args.csv)
    return 0


def cmd_cycle(args) -> int:
    from rcmodel.model import cycle

    setup, params = load(args.athlete, args.params)
    x, y = (v / 1000 for v in args.shoulder_mm)
    r = cycle.evaluate(setup, params, x, y, args.speed_m_s)
    if args.csv:
        _emit_table(r.to_frame().round(9), args.csv)
    out = {"shoulder_mm": list(args.shoulder_mm), "speed_m_s": r.v_m_s, "energy_J": r.energy_J,
           "energy_needed_J": r.energy_needed_J, "contact_deg": r.contact_deg,
           "athlete": setup.name, "params": params.name}
    if args.json:
        _emit_json(out)
    elif args.csv != "-":
        print(f"W = {r.energy_J:.3f} J, E_n = {r.energy_needed_J:.3f} J at {r.v_m_s:g} m/s; "
              f"contact {r.contact_deg} deg")
    return 0


def cmd_long(args) -> int:
    from rcmodel.model import longdist

    setup, params = load(args.athlete, args.params)
    if args.optimise:
        opt = longdist.optimise(setup, params, steps_mm=tuple(args.step_mm))
        best = opt.refined
        out = longdist.at_shoulder(setup, params, best["shoulder_mm"][0] / 1000,
                                   best["shoulder_mm"][1] / 1000)
        out.update({"coarse": opt.coarse, "fine": opt.fine, "refined": opt.refined})
    else:
        x, y = (v / 1000 for v in args.shoulder_mm)
        out = longdist.at_shoulder(setup, params, x, y)
    out.update({"athlete": setup.name, "params": params.name})
    if args.json:
        _emit_json(out)
    else:
        msg = f" ({longdist.REASONS[out['reason']]})" if out["reason"] else ""
        print(f"v_max = {out['v_max_m_s']:.3f} m/s at shoulder {out['shoulder_mm']} mm{msg}")
    return 0


def cmd_map(args) -> int:
    from rcmodel.model import longdist

    setup, params = load(args.athlete, args.params)
    for name, (a, b) in (("--x-mm", args.x_mm), ("--y-mm", args.y_mm)):
        if not a < b:
            raise InputError(f"{name} = {a:g} {b:g}: needs A < B")
    xs = longdist.grid_mm(*args.x_mm, args.step_mm)
    ys = longdist.grid_mm(*args.y_mm, args.step_mm)
    if xs.size * ys.size > 2_000_000:
        raise InputError(f"--step-mm = {args.step_mm:g}: {xs.size * ys.size} positions; "
                         "allowed at most 2000000")
    m = longdist.speed_map(setup, params, xs, ys, speed_m_s=args.speed_m_s)
    _emit_table(m.to_frame().drop(columns="reason").round(6), args.csv)
    return 0


def cmd_calibrate(args) -> int:
    from rcmodel.inputs.config import PARAMETERS_DIR
    from rcmodel.studies import calibrate

    setup, params = load(args.athlete, args.params)
    if args.variant:
        from rcmodel.studies import variants

        if args.variant not in variants.VARIANTS:
            raise InputError(f"--variant {args.variant!r}: allowed {', '.join(variants.VARIANTS)}")
        params = variants.variant_params(params, args.variant)
        setup = params.apply(setup)
    cal = calibrate.fit(setup, params,
                        targets=tuple(args.targets or calibrate.DEFAULT_TARGETS),
                        unknowns=tuple(args.unknowns or calibrate.DEFAULT_UNKNOWNS),
                        command=calibrate.command_line(), progress=not args.json)
    out = calibrate.write(cal, Path(args.out) if args.out else PARAMETERS_DIR / "calibrated.yaml")
    result = {"fitted": cal.fitted, "model": cal.targets, "relative_residual": cal.residuals,
              "success": cal.success, "written": out.name}
    if args.json:
        _emit_json(result)
    else:
        for t, r in cal.residuals.items():
            print(f"{t}: model {cal.targets[t]:.4g} (residual {r:+.2%})")
        print(f"fitted {cal.fitted}; written to {out}")
    return 0


def cmd_reproduce(args) -> int:
    from rcmodel.studies import calibrate

    table = calibrate.reproduction_table(Setup.from_yaml(args.athlete) if args.athlete else None)
    rows = []
    for _, r in table.iterrows():
        rows.append({"quantity": r["quantity"], "paper": r["paper"],
                     "literature": r.get("literature"), "calibrated": r.get("calibrated"),
                     "unit": r["unit"], "literature_rel_error": r.get("literature_rel_error"),
                     "calibrated_rel_error": r.get("calibrated_rel_error")})
    if args.json:
        _emit_json(rows)
    else:
        print(table.drop(columns="key").to_string(index=False))
    return 0


def cmd_sweep(args) -> int:
    from rcmodel.apps import sweep

    return sweep.main(args)


def cmd_sprint(args) -> int:
    from rcmodel.model import sprint, wheelie

    setup, params = load(args.athlete, args.params)
    extra = {}
    if args.optimise:
        opt = sprint.optimise(setup, params, steps_mm=tuple(args.step_mm),
                              distance_m=args.distance_m)
        x, y = (v / 1000 for v in opt.refined["pelvis_mm"])
        extra = {"coarse": opt.coarse, "fine": opt.fine, "refined": opt.refined,
                 "search_box_mm": opt.box_mm, "optimum_at_box_edge": opt.at_edge}
    else:
        x, y = (v / 1000 for v in args.pelvis_mm)
    res = sprint.simulate(setup, params, x, y, args.distance_m)
    out = res.to_dict()
    out["wheelie"] = wheelie.check_race(setup, res).to_dict()
    out.update(extra)
    out.update({"athlete": setup.name, "params": params.name})
    if args.csv:
        _emit_table(res.table.round(9), args.csv)
    if args.json:
        _emit_json(out)
    elif args.csv != "-":
        w = out["wheelie"]
        print(f"{args.distance_m:g} m in {out['t_s']:.3f} s, v_max {out['v_max_m_s']:.3f} m/s, "
              f"{out['cycles']} cycles at pelvis {out['pelvis_mm']} mm; front wheel "
              f"{'LIFTS' if w['lifts'] else 'stays down'} (a_max {w['a_max_m_s2']:.2f} m/s^2, "
              f"critical {w['a_critical_m_s2']:.2f} m/s^2)")
    return 0


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except InputError as exc:
        print(f"rcmodel {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
