"""``rcmodel`` command line: a thin layer over the package (contract in ARCHITECTURE.md).

Every command takes ``--athlete FILE`` (default: the paper's dataset) and ``--params NAME``
(``literature``, ``calibrated`` or a file). Bad input ends with one line on stderr naming the
file or option, the field, the value and the allowed range, and exit status 2; output files are
written atomically (a temporary file renamed into place), so a failed run never leaves half a file.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

import numpy as np

from rcmodel import io, paper
from rcmodel.apps import argtypes, athlete_cmd, clihelp
from rcmodel.errors import InputError
from rcmodel.inputs.config import Setup, load
from rcmodel.inputs.safeyaml import show


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse prints usage + message otherwise)
        self.exit(2, f"{self.prog}: error: {message}\n")


def _emit_table(df, dest: str) -> None:
    _emit_text(df.to_csv(index=False, lineterminator="\n"), dest)


def _emit_text(text: str, dest: str) -> None:
    if dest == "-":
        sys.stdout.write(text)
    else:
        io.write_atomic(dest, text)


def _emit_json(obj) -> None:
    sys.stdout.write(json.dumps(io.canonical(obj, digits=None), indent=2) + "\n")


def _common(p):
    p.add_argument("--athlete", metavar="FILE", default=None,
                   help="athlete file (default: data/athletes/paper.yaml, the paper's dataset)")
    p.add_argument("--params", metavar="NAME", default=None,
                   help="parameter set: literature (default), calibrated, paper-like, or a YAML file")


MODEL_HELP = ("paper: the paper's model (one push per wheel revolution, constant speed); push: the "
              "push-recovery model (pushes, recoveries, a speed that varies within the stroke)")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="rcmodel", description=__doc__.splitlines()[0],
                     epilog="File contracts (athlete file, parameter set, JSON keys) and the "
                            "package layout: ARCHITECTURE.md in the source repository.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("kinematics", help="Annex joint angles over alpha at one shoulder")
    _common(p)
    p.add_argument("--shoulder-mm", nargs=2, type=argtypes.POS_MM, required=True, metavar=("X", "Y"))
    p.add_argument("--beta-deg", type=argtypes.number("--beta-deg", -90, 90, "deg"), default=None,
                   help="torso angle to the horizontal (default: the seat's torso_deg)")
    p.add_argument("--csv", required=True, metavar="FILE|-", help="output table ('-': stdout)")
    p.set_defaults(func=cmd_kinematics)

    p = sub.add_parser("cycle", help="energy of one push cycle at one shoulder and speed")
    _common(p)
    p.add_argument("--shoulder-mm", nargs=2, type=argtypes.POS_MM, required=True, metavar=("X", "Y"))
    p.add_argument("--speed-m-s", type=argtypes.number("--speed-m-s", 0, 30, "m/s"), required=True)
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--csv", metavar="FILE|-", help="per-alpha energy, torques and joint speeds")
    p.set_defaults(func=cmd_cycle)

    p = sub.add_parser("long", help="long-distance model: v_max at a shoulder, or the optimum")
    _common(p)
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--shoulder-mm", nargs=2, type=argtypes.POS_MM, metavar=("X", "Y"))
    g.add_argument("--optimise", "--optimize", action="store_true",
                   help="the paper's coarse-to-fine search, then a continuous refinement")
    p.add_argument("--step-mm", nargs=2, type=argtypes.number("--step-mm", 0.5, 200, "mm"),
                   default=[20.0, 2.0], metavar=("COARSE", "FINE"))
    p.add_argument("--json", action="store_true")
    p.add_argument("--model", type=argtypes.model(("paper", "push")), default="paper",
                   help=MODEL_HELP + " (default: paper)")
    p.set_defaults(func=cmd_long)

    p = sub.add_parser("map", help="v_max and cycle energy over a shoulder grid")
    _common(p)
    p.add_argument("--x-mm", nargs=2, type=argtypes.POS_MM, required=True, metavar=("A", "B"))
    p.add_argument("--y-mm", nargs=2, type=argtypes.POS_MM, required=True, metavar=("A", "B"))
    p.add_argument("--step-mm", type=argtypes.number("--step-mm", 0.5, 500, "mm"), required=True)
    p.add_argument("--speed-m-s", type=argtypes.number("--speed-m-s", 0, 30, "m/s"), default=None,
                   help="speed of the energy column (default: the paper's optimal speed, "
                        f"{paper.LONG_FINE_V_MAX_M_S:g} m/s)")
    p.add_argument("--csv", metavar="FILE|-", default="-")
    p.add_argument("--model", type=argtypes.model(("paper", "push")), default="paper",
                   help="paper: v_max and the cycle energy W; push: the push-recovery model's "
                        "cruising stroke (default: paper)")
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
    p.add_argument("--search", action="store_true",
                   help="the combined search of interpretation choices (rcmodel.studies.combined): "
                        "writes data/reference/combined_search.json and "
                        "data/parameters/paper-like.yaml")
    p.add_argument("--search-top", type=int, default=4, metavar="N",
                   help="with --search: combinations recalibrated and scored (default 4)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_calibrate)

    p = sub.add_parser("reproduce", help="the paper's numbers beside the model's")
    p.add_argument("--athlete", metavar="FILE", default=None)
    p.add_argument("--params", metavar="NAME", default=None,
                   help="score one parameter set on the 11 compared numbers (default: the "
                        "literature and calibrated table)")
    p.add_argument("--quick", action="store_true",
                   help="with --params: coarse searches (shoulder 20/5 mm, pelvis 50/10 mm)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_reproduce)
    p = sub.add_parser("sweep", help="one papermill report per athlete file, or a parameter grid")
    p.add_argument("files", nargs="+", metavar="FILE", help="athlete files (YAML)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created if missing)")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="parallel runs (processes)")
    p.add_argument("--params", metavar="NAME", default=None,
                   help="parameter set: literature (default), calibrated, paper-like, or a YAML file")
    p.add_argument("--grid", action="append", default=[], metavar="FIELD=START:STOP:STEP",
                   help="vary an athlete-file field (dotted name, inclusive range or A,B,C); "
                        "repeat for a second field. No notebooks: a table and a figure")
    p.add_argument("--quick", action="store_true", help="coarse search grids (tests, previews)")
    p.add_argument("--timeout", type=argtypes.number("--timeout", 1, 86400, "s"), default=600.0,
                   help="per-cell execution timeout of a report [s] (default 600)")
    p.add_argument("--template", metavar="NOTEBOOK", default=None,
                   help="report template (default: the athlete report shipped in rcmodel/report)")
    p.add_argument("--no-progress", action="store_true",
                   help="no progress line on stderr (done/total, failed, reused, ETA)")
    p.add_argument("--resume", action="store_true",
                   help="keep the report of every athlete whose inputs (athlete file, strength table, "
                        "parameter set, grids, model, template, package) are unchanged since it was "
                        "written: not computed again, its files untouched")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT", default=None,
                   help="run the reports on a Dask cluster (dask.distributed) instead of --jobs "
                        "local processes; files are still written here (README: Sweeps on a cluster)")
    p.add_argument("--model", type=argtypes.model(("paper", "push", "both")), default="both",
                   help="race models in the reports: both (default: the paper's beside the "
                        "push-recovery model), paper (the paper's alone), push (the push-recovery "
                        "model alone)")
    p.set_defaults(func=cmd_sweep)
    p = sub.add_parser("sprint", help="sprint model: a race from rest at a pelvis, or the optimum")
    _common(p)
    p.add_argument("--model", type=argtypes.model(("paper", "push")), default="paper",
                   help=MODEL_HELP + " (default: paper)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--pelvis-mm", nargs=2, type=argtypes.POS_MM, metavar=("X", "Y"),
                   help="pelvis relative to the rear axle (X backwards, as in the Annex; "
                        "default: the athlete file's seat.pelvis_mm)")
    g.add_argument("--optimise", "--optimize", action="store_true",
                   help="coarse-to-fine search of the pelvis for the shortest time")
    p.add_argument("--distance-m", type=argtypes.number("--distance-m", 1, 10000, "m"), default=100.0,
                   help="race length (default 100 m)")
    p.add_argument("--step-mm", nargs=2, type=argtypes.number("--step-mm", 0.5, 200, "mm"),
                   default=[20.0, 2.0], metavar=("COARSE", "FINE"))
    p.add_argument("--jobs", type=argtypes.count("--jobs", 1, 256), default=None, metavar="N",
                   help="--model push --optimise: races run on N processes (default: every core)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--csv", metavar="FILE|-", help="per-cycle table ('-': stdout); --model push: "
                   "the speed trace (t_s, distance_m, v_m_s, phase)")
    p.set_defaults(func=cmd_sprint)
    _add_seat(sub)
    athlete_cmd.add_parser(sub, clihelp.Formatter)
    return clihelp.document(parser)


def _add_seat(sub) -> None:
    """``rcmodel seat``: the seat a builder sets, from the posture model (rcmodel.studies.seat_answer)."""
    p = sub.add_parser("seat", help="where to sit: hip X, Y from the rear axle and the trunk angle, "
                                    "inside the rules and the chair, with the 1 % region")
    _common(p)
    p.add_argument("--event", choices=("long", "sprint"), default="long",
                   help="long: cruising speed; sprint: 100 m from rest")
    p.add_argument("--model", type=argtypes.model(("paper", "push")), default="paper", help=MODEL_HELP)
    p.add_argument("--quick", action="store_true", help="coarser grids (a few mm less precise)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(func=cmd_seat)


def cmd_seat(args) -> int:
    from rcmodel.studies import seat_answer

    setup, params = load(args.athlete, args.params)
    out = seat_answer.answer(setup, params, args.event, args.model, quick=args.quick)
    if args.json:
        _emit_json(out)
        return 0
    key = "v_mean_m_s" if args.event == "long" else "t_100m_s"
    w = {k: ["?" if v is None else f"{v:.0f}" for v in pair] for k, pair in out["within_1pct_mm"].items()}
    print(f"{out['athlete']} ({out['posture']}), {args.event}, {args.model} model: hip "
          f"({out['seat_mm'][0]:.0f}, {out['seat_mm'][1]:.0f}) mm from the rear axle, trunk "
          f"{out['trunk_deg']:.1f} deg, shoulder ({out['shoulder_mm'][0]:.0f}, "
          f"{out['shoulder_mm'][1]:.0f}) mm, {key} {out[key]:.3f}; held by "
          f"{', '.join(out['active_constraints']) or 'the optimum itself'}; within 1 %: x "
          f"{w['x'][0]}..{w['x'][1]}, y {w['y'][0]}..{w['y'][1]} mm ({out['run_s']:.1f} s)")
    return 0


def cmd_kinematics(args) -> int:
    from rcmodel.model.body import kinematics

    setup, params = load(args.athlete, args.params)
    x, y = (v / 1000 for v in args.shoulder_mm)
    beta = None if args.beta_deg is None else np.deg2rad(args.beta_deg)
    k = kinematics.for_setup(setup, x, y, beta_rad=beta, inc_form=params.inc_form,
                             shoulder_x=params.shoulder_x)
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
    from rcmodel.model.paper import cycle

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
    from rcmodel.model import search
    from rcmodel.studies import families

    setup, params = load(args.athlete, args.params)
    fam = families.get(args.model)
    if args.optimise:
        if fam.optimise_cost is not None:
            box = search.SHOULDER_BOX_MM
            search.check_work("--step-mm", " ".join(f"{v:g}" for v in args.step_mm),
                              search.search_positions(box["x"], box["y"], tuple(args.step_mm)),
                              *fam.optimise_cost)
        out = fam.long_optimise(setup, params, tuple(args.step_mm))
    else:
        out = fam.long_at(setup, params, list(args.shoulder_mm))
    out.update({**fam.json_tag, "athlete": setup.name, "params": params.name})
    if args.json:
        _emit_json(out)
    else:
        print(fam.long_line(out, args.optimise))
    return 0


def cmd_map(args) -> int:
    from rcmodel.model import search
    from rcmodel.model.body import kinematics
    from rcmodel.model.paper import longdist
    from rcmodel.studies import families

    setup, params = load(args.athlete, args.params)
    for name, (a, b) in (("--x-mm", args.x_mm), ("--y-mm", args.y_mm)):
        if not a < b:
            raise InputError(f"{name} = {a:g} {b:g}: needs A < B")
    fam = families.get(args.model)
    n = search.grid_size(*args.x_mm, args.step_mm) * search.grid_size(*args.y_mm, args.step_mm)
    search.check_work("--step-mm", f"{args.step_mm:g}", n, kinematics.ALPHA_DEG.size, "alpha steps")
    search.check_work("--step-mm", f"{args.step_mm:g}", n, *fam.map_cost)
    xs = search.grid_mm(*args.x_mm, args.step_mm)
    ys = search.grid_mm(*args.y_mm, args.step_mm)
    if fam.name == "push":
        from rcmodel.model.push import seat as push_seat

        _emit_table(push_seat.cruise_map(setup, params, xs, ys).to_frame().round(6), args.csv)
        return 0
    m = longdist.speed_map(setup, params, xs, ys, speed_m_s=args.speed_m_s)
    _emit_text(m.to_csv(), args.csv)
    return 0


def cmd_calibrate(args) -> int:
    from rcmodel.inputs.config import PARAMETERS_DIR
    from rcmodel.studies import calibrate

    if args.search:
        return _calibrate_search(args)
    setup, params = load(args.athlete, args.params)
    if args.variant:
        from rcmodel.studies import variants

        if args.variant not in variants.VARIANTS:
            raise InputError(f"--variant {show(args.variant)}: allowed "
                             f"{', '.join(variants.VARIANTS)}")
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


def _calibrate_search(args) -> int:
    from rcmodel.studies import calibrate, combined

    for name, given in (("--variant", args.variant), ("--targets", args.targets),
                        ("--unknowns", args.unknowns), ("--out", args.out),
                        ("--params", args.params)):
        if given:
            raise InputError(f"{name}: not allowed with --search (the search starts from the "
                             "literature set and fits the default targets and unknowns)")
    if not 1 <= args.search_top <= 20:
        raise InputError(f"--search-top = {args.search_top}: allowed range 1 to 20")
    setup = Setup.from_yaml(args.athlete) if args.athlete else None
    record = combined.search(setup, final_top=args.search_top, command=calibrate.command_line(),
                             progress=None if args.json else
                             (lambda m: print(f"search: {m}", file=sys.stderr)))
    paths = combined.write(record)
    best = record["final"][0]
    if args.json:
        _emit_json({"best": best["label"], "score": best["score"], "hits": best["hits"],
                    "misses": best["misses"], "written": [p.name for p in paths]})
    else:
        for r in record["final"]:
            print(f"{r['score']:2d}/{len(r['numbers'])}  {r['label']}")
        print(f"written {', '.join(str(p) for p in paths)}")
    return 0


def cmd_reproduce(args) -> int:
    from rcmodel.studies import calibrate

    if args.params is not None:
        from rcmodel.inputs.config import Params
        from rcmodel.studies import combined

        out = combined.reproduce(Setup.from_yaml(args.athlete), Params.load(args.params),
                                 quick=args.quick)
        if args.json:
            _emit_json(out)
        else:
            print(combined.reproduce_text(out))
        return 0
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
    from rcmodel.model.body import wheelie
    from rcmodel.model.paper import sprint

    setup, params = load(args.athlete, args.params)
    if args.pelvis_mm is None:
        args.pelvis_mm = list(setup.seat.pelvis_mm)
    if args.model == "push":
        return _sprint_push(args, setup, params)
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
    if not res.ok:     # a model outcome: the same one line and exit status as bad input
        print(f"rcmodel {args.command}: error: {res.message}", file=sys.stderr)
        return 2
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


def _progress_line(what):
    """A progress reporter ``(stage, done, total)`` that rewrites one line on stderr, with the time
    waited so far."""
    import time

    t0 = time.perf_counter()

    def show(stage, done, total):
        print(f"\r{what}: {stage} {done}/{total} pelvis positions "
              f"({time.perf_counter() - t0:.0f} s)", end="\n" if done == total else "",
              file=sys.stderr, flush=True)
    return show


def _sprint_push(args, setup, params) -> int:
    """``sprint --model push``: the push-recovery race (:mod:`rcmodel.model.push.sprint`)."""
    from rcmodel.model.push import sprint as push_sprint

    if args.optimise:
        # the paper model's default grid (20 2) is too fine for integrated races: 50 10 instead
        steps = (push_sprint.STEPS_MM if list(args.step_mm) == [20.0, 2.0]
                 else tuple(args.step_mm))
        jobs = args.jobs or os.cpu_count() or 1
        opt, res = push_sprint.optimise_race(setup, params, steps_mm=steps,
                                             distance_m=args.distance_m,
                                             progress=_progress_line("sprint search"), jobs=jobs)
        opt = opt.to_dict()
        if res is None:       # no position races: the race at the box's first corner says why
            res = push_sprint.simulate(setup, params, *(v / 1000 for v in opt["pelvis_mm"]),
                                       distance_m=args.distance_m)
    else:
        opt = None
        res = push_sprint.simulate(setup, params, *(v / 1000 for v in args.pelvis_mm),
                                   distance_m=args.distance_m)
    if not res.ok:     # a model outcome: the same one line and exit status as bad input
        print(f"rcmodel {args.command}: error: {res.message}", file=sys.stderr)
        return 2
    out = res.to_dict()
    if opt is not None:
        out.update({k: opt[k] for k in ("coarse", "fine", "search_box_mm", "at_edge",
                                        "active_constraints")})
    out.update({"model": "push", "athlete": setup.name, "params": params.name})
    if args.csv:
        _emit_table(res.trace_csv(), args.csv)
    if args.json:
        _emit_json(out)
    elif args.csv != "-":
        print(f"{args.distance_m:g} m in {out['t_s']:.3f} s, v_finish {out['v_finish_m_s']:.3f} m/s, "
              f"{out['pushes']} pushes at {out['push_frequency_hz']:.2f} Hz, pelvis "
              f"{out['pelvis_mm']} mm (push-recovery model)")
        if opt is not None and opt["active_constraints"]:
            print(f"held there by: {', '.join(opt['active_constraints'])} (the search box is an "
                  "edge of the search, not of the chair: `rcmodel seat --event sprint --model push` "
                  "answers within the chair's and the body's limits)")
    return 0


def _check_work(args) -> None:
    """Refuse, before any work, a search grid too large (rcmodel.model.search.check_work)."""
    if args.command not in ("long", "sprint") or not getattr(args, "optimise", False):
        return
    if getattr(args, "model", "paper") != "paper":
        return  # the push-recovery model bounds its own search (rcmodel.model.push.sprint)
    from rcmodel.model import search
    from rcmodel.model.body import kinematics
    from rcmodel.model.paper import longdist, sprint

    value = " ".join(f"{v:g}" for v in args.step_mm)
    box = (longdist if args.command == "long" else sprint).SEARCH_BOX_MM
    n = search.search_positions(box["x"], box["y"], tuple(args.step_mm))
    if args.command == "long":
        search.check_work("--step-mm", value, n, kinematics.ALPHA_DEG.size, "alpha steps")
        return
    setup, params = load(args.athlete, args.params)
    betas = 1 if params.torso_rule == "fixed" else sprint.torso_grid_deg(setup).size
    cycles = sprint.cycle_count(args.distance_m, sprint.cycle_distance_m(setup))
    alpha = kinematics.ALPHA_DEG.size
    search.check_work("--step-mm", value, n, betas * (alpha + cycles),
                      f"{betas} torso angles x ({alpha} alpha steps + {cycles} cycles)",
                      search.MAX_SPRINT_WORK)


def _notes(args) -> list[str]:
    """Nothing silent: the line naming the fields of --athlete taken from the paper's dataset, and
    how the push family reads the parameter set (rcmodel.model.push.settings)."""
    from rcmodel.inputs import origins
    from rcmodel.model.push import settings

    out = []
    if getattr(args, "athlete", None) is not None:
        out.append(origins.defaults_note(load(args.athlete, getattr(args, "params", None))[0],
                                         args.athlete))
    if getattr(args, "model", None) == "push":
        out += settings.notes(load(None, getattr(args, "params", None))[1])
    return [f"rcmodel {args.command}: note: {n}" for n in out if n]


def _check_outputs(args) -> None:
    """Refuse, before any work, an output file that cannot be written (rcmodel.io.check_writable)."""
    if args.command == "sweep":
        return  # its --out is a folder (rcmodel.apps.sweep checks it)
    for option in ("csv", "out"):
        dest = getattr(args, option, None)
        if isinstance(dest, str) and dest != "-":
            io.check_writable(dest, f"--{option}")


#: Longest error message printed (a last guard: every message cuts its own values first).
MAX_MESSAGE_CHARS = 1000


def main(argv=None) -> int:
    parser = build_parser()
    if not (sys.argv[1:] if argv is None else argv):
        return clihelp.bare(parser)
    args = parser.parse_args(argv)
    try:
        _check_outputs(args)
        notes = _notes(args)
        _check_work(args)
        status = args.func(args)
        if status == 0:  # after the run (an error stays the one line of a failed run)
            print("".join(n + "\n" for n in notes), end="", file=sys.stderr)
        return status
    except InputError as exc:
        text = " ".join(str(exc).split())  # one line, whatever the message holds
        text = text if len(text) <= MAX_MESSAGE_CHARS else text[:MAX_MESSAGE_CHARS] + "..."
        print(f"rcmodel {args.command}: error: {text}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
