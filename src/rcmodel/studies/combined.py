"""Combined study: which combination of interpretation choices makes the paper's numbers.

The variant study (:mod:`rcmodel.studies.variants`) changes one choice at a time and reproduces at
most a few of the paper's 11 compared numbers. Here the choices are combined. Each *dimension*
below is one thing the paper leaves open; its first option is the ``literature`` reading, the
others are readings its text still allows. A *combination* changes up to three dimensions
(pairs and triples) of the long-distance model, and then any of the sprint's two rules.

The search runs in three stages, cheapest first (:func:`search`):

1. **Long-distance screen.** Every combination of up to three long-distance changes, with the
   ``literature`` strength and resistance: the optimum shoulder on a 20 then 5 mm grid, v_max at
   the paper's shoulder and the contact window there (both alpha labels). The speeds are not
   scored here (calibration moves them); what is scored is what calibration hardly moves: the
   optimum's position, the contact window, and whether the model's best v_max is within the
   tolerance of its v_max at the paper's shoulder (then hitting 8.88 m/s there hits both).
2. **Sprint screen.** The best long-distance combinations, each with every sprint torso rule
   and start rule: the optimum pelvis on a 50 then 10 mm grid, and the race from the paper's first
   pelvis (whether v_max x t_100m there is the paper's 5.8 m/s x 21.21 s: calibration scales
   speeds and times together).
3. **Recalibration.** The best few are fitted on the three speed/time targets
   (:func:`rcmodel.studies.calibrate.fit`) and scored on the 11 numbers with the variant study's
   tolerances (:func:`score`).

Two readings are not screened because calibration absorbs them exactly: the work of *both* arms
against the chair's resistance is twice one arm's (``Params.arms``), i.e. the strength scale
doubled, and Samozino's drag area is one value of the fitted drag area. They change the fitted
values, not the score.

Run it with ``rcmodel calibrate --search``: the two screens take about two minutes on two cores
and each recalibration half a minute to several more (``--search-top 1``: 2.5 min; the committed
``--search-top 5`` record: 34 min, its ``seconds``). It writes
``data/reference/combined_search.json`` (every stage, the command that made it) and
``data/parameters/paper-like.yaml`` (the best recalibrated combination, with its provenance).
"""

from __future__ import annotations

import dataclasses
import itertools
import json
import time
from pathlib import Path

import numpy as np

from rcmodel import io, paper
from rcmodel.inputs.config import DATA_DIR, PARAMETERS_DIR, Params, Setup
from rcmodel.model import search as model_search  # not `search`: the module defines search()
from rcmodel.model.body import kinematics
from rcmodel.model.paper import longdist, sprint
from rcmodel.studies import calibrate, variants

SEARCH_PATH = DATA_DIR / "reference" / "combined_search.json"
PAPER_LIKE_PATH = PARAMETERS_DIR / "paper-like.yaml"

#: dimension -> {option: (parameter-set changes, athlete-file overrides, what it reads)}.
#: The first option of each dimension is the ``literature`` reading.
LONG_DIMENSIONS = {
    "elbow limit": {
        "as stated": ({}, {}, "gamma 20-175 deg, the interior elbow angle"),
        "flexion convention": ({}, {"limits.elbow_deg": [5.0, 160.0]},
                               "the paper's 20-175 deg as elbow flexion (gamma 5-160 deg)"),
        "cut 84 deg": ({}, {"limits.elbow_deg": [84.0, 175.0]},
                       "an unstated cut gamma >= 84 deg (the contact window check of the reproduction page)"),
    },
    "arctan": {
        "atan2": ({}, {}, "inc = atan2(Y, X)"),
        "literal": ({"inc_form": "literal"}, {},
                    "the Annex's arctan(Y/X): no reach behind the axle, so the box starts at X = 0"),
    },
    "sign rule": {
        "concentric": ({}, {}, "every joint pushes along its motion"),
        "concentric, rim reversed": ({"push_direction": "increasing"}, {},
                                     "the hand moves towards increasing alpha"),
        "push": ({"sign_rule": "push"}, {}, "shoulder flexion and elbow extension only"),
        "push, rim reversed": ({"sign_rule": "push", "push_direction": "increasing"}, {},
                               "push rule with the rim read the other way round"),
    },
    "long torso": {
        "20 deg": ({}, {}, "the trunk at the lower torso limit"),
        "30 deg": ({}, {"seat.torso_deg": 30.0}, "trunk at 30 deg"),
        "45 deg": ({}, {"seat.torso_deg": 45.0}, "trunk at the upper torso limit"),
    },
    "velocity curve": {
        "to zero": ({}, {}, "Anderson's factor, falling to zero at omega_max"),
        "held at 300 deg/s": ({"velocity_hold_deg_s": 300.0}, {},
                              "held at its value at 300 deg/s, the fastest isokinetic speed of "
                              "the shoulder sources"),
        "Hill": ({"strength_model": "separable", "velocity_factor": "hill"}, {},
                 "Gaussian angle x Hill velocity factor"),
        "linear": ({"strength_model": "separable", "velocity_factor": "linear"}, {},
                   "Gaussian angle x linear velocity factor"),
    },
    "energy needed": {
        "per revolution": ({}, {}, "resistance over pi D_wheel"),
        "per push arc": ({"energy_per": "push_arc"}, {}, "resistance over the contact arc only"),
    },
    "shoulder X": {
        "forward": ({}, {}, "the paper's X counts forward from the axle"),
        "backward": ({"shoulder_x": "backward"}, {}, "the paper's X counts backwards"),
    },
}
#: Scored both ways at no cost (a label, not a model change).
ALPHA_LABELS = {"ours": "alpha as ours (decreasing along the push)",
                "along_push": "the paper's alpha counts from the top along the push"}
SPRINT_DIMENSIONS = {
    "sprint torso": {
        "per cycle": ({}, {}, "one torso angle per push cycle"),
        "per step": ({"torso_rule": "step"}, {}, "the best torso angle at every 1 deg step"),
        "fixed": ({"torso_rule": "fixed"}, {}, "the torso held at the seat's angle"),
    },
    "sprint start": {
        "static": ({}, {}, "first cycle from rest at uniform acceleration"),
        "trapezoid": ({"start_rule": "trapezoid"}, {}, "every cycle timed with its mean speed"),
    },
}
DIMENSIONS = {**LONG_DIMENSIONS, "alpha label": {k: ({"alpha_label": k}, {}, v)
                                                 for k, v in ALPHA_LABELS.items()},
              **SPRINT_DIMENSIONS}

#: The screen and the final scoring use the one quick setting (:data:`rcmodel.model.search.QUICK_GRIDS`).
QUICK = {"long_steps_mm": model_search.QUICK_GRIDS.long_steps_mm,
         "sprint_steps_mm": model_search.QUICK_GRIDS.sprint_steps_mm,
         "map_step_mm": model_search.QUICK_GRIDS.map_step_mm}


def default_choices() -> dict:
    """The ``literature`` reading: the first option of every dimension."""
    return {d: next(iter(opts)) for d, opts in DIMENSIONS.items()}


def changes(choices: dict) -> dict:
    """The dimensions whose option is not the ``literature`` reading."""
    base = default_choices()
    return {d: o for d, o in choices.items() if o != base[d]}


def label(choices: dict) -> str:
    """Short text of a combination: its changed options, or 'literature'."""
    ch = changes(choices)
    return "; ".join(f"{d}: {o}" for d, o in ch.items()) or "literature"


def params_for(choices: dict, base: Params | None = None, name: str = "combination") -> Params:
    """The parameter set of a combination (``base`` + every chosen option's changes)."""
    base = base if base is not None else Params.load("literature")
    fields, overrides = {}, dict(base.overrides)
    for dim, option in choices.items():
        f, o, _ = DIMENSIONS[dim][option]
        fields.update(f)
        overrides.update(o)
    return dataclasses.replace(base.replace(**fields), name=name, overrides=overrides)


def long_combinations(max_changes: int = 3):
    """Every long-distance combination with at most ``max_changes`` changed dimensions."""
    dims = list(LONG_DIMENSIONS)
    out = [{}]
    for k in range(1, max_changes + 1):
        for subset in itertools.combinations(dims, k):
            alts = [list(LONG_DIMENSIONS[d])[1:] for d in subset]
            for opts in itertools.product(*alts):
                out.append(dict(zip(subset, opts, strict=True)))
    base = {d: next(iter(o)) for d, o in LONG_DIMENSIONS.items()}
    return [{**base, **c} for c in out]


# --------------------------------------------------------------------------------------------
# Scoring against the paper
# --------------------------------------------------------------------------------------------

def score(numbers: dict) -> dict:
    """Which of the 11 compared numbers are within the variant study's tolerances.

    Returns ``{key: bool}`` over :data:`rcmodel.studies.variants.COMPARED`.
    """
    return {k: bool(variants.reproduced(k, numbers.get(k, np.nan))) for k in variants.COMPARED}


def rows(numbers: dict) -> list[dict]:
    """The reproduction rows of one parameter set: key, quantity, paper, model, unit, error,
    tolerance, within (the JSON contract of ``rcmodel reproduce --params NAME --json``).

    ``error`` is model / paper - 1 for speeds and times, model - paper [mm or deg] for positions
    and angles; ``tolerance`` is in the same terms.
    """
    units = {k: u for k, _, u in calibrate.ROWS}
    names = {k: q for k, q, _ in calibrate.ROWS}
    out = []
    for key, kind in variants.COMPARED.items():
        target, model = paper.value(key), numbers.get(key, np.nan)
        finite = model is not None and np.isfinite(model)
        if kind == "rel":
            err = model / target - 1 if finite else None
        else:
            err = model - target if finite else None
        out.append({"key": key, "quantity": names.get(key, variants.LABELS[key]),
                    "paper": target, "model": model if finite else None,
                    "unit": units.get(key, ""), "error": err,
                    "tolerance": variants.TOLERANCES[kind],
                    "within": bool(variants.reproduced(key, model))})
    return out


# --------------------------------------------------------------------------------------------
# Stage 1: long-distance screen
# --------------------------------------------------------------------------------------------

def _long_numbers(setup, params) -> dict:
    s = params.apply(setup)
    opt = longdist.optimise(s, params, steps_mm=model_search.QUICK_GRIDS.long_steps_mm, refine=False)
    x, y = (m / 1000 for m in paper.LONG_FINE_SHOULDER_MM)
    out = {"long_fine_x_mm": opt.fine["shoulder_mm"][0], "long_fine_y_mm": opt.fine["shoulder_mm"][1],
           "long_fine_v_max_m_s": opt.fine["v_max_m_s"],
           "long_v_max_at_paper_optimum_m_s": float(longdist.max_speed(s, params, x, y).v_max_m_s)}
    k = kinematics.for_setup(s, x, y, inc_form=params.inc_form, shoulder_x=params.shoulder_x)
    for lab in ALPHA_LABELS:
        out[f"contact_{lab}"] = kinematics.contact_window_deg(k.reachable, lab)
    return out


def _long_screen_row(choices, nums) -> list[dict]:
    """One row per alpha label: predicted long-distance hits of the calibrated model."""
    out = []
    ratio = nums["long_fine_v_max_m_s"] / max(nums["long_v_max_at_paper_optimum_m_s"], 1e-9)
    for lab in ALPHA_LABELS:
        c0, c1 = nums[f"contact_{lab}"]
        hits = {"long_fine_x_mm": variants.reproduced("long_fine_x_mm", nums["long_fine_x_mm"]),
                "long_fine_y_mm": variants.reproduced("long_fine_y_mm", nums["long_fine_y_mm"]),
                "contact_start_deg": variants.reproduced("contact_start_deg", c0),
                "contact_end_deg": variants.reproduced("contact_end_deg", c1),
                # after calibration v at the paper's shoulder is 8.88: the best is within 3 %
                "long_fine_v_max_m_s": bool(ratio <= 1 + variants.TOLERANCES["rel"])}
        dist = float(np.hypot(nums["long_fine_x_mm"] - paper.LONG_FINE_SHOULDER_MM[0],
                              nums["long_fine_y_mm"] - paper.LONG_FINE_SHOULDER_MM[1]))
        out.append({"choices": {**choices, "alpha label": lab},
                    "long_hits": int(sum(hits.values())), "hits": [k for k, v in hits.items() if v],
                    "optimum_mm": [nums["long_fine_x_mm"], nums["long_fine_y_mm"]],
                    "distance_mm": round(dist, 1), "v_ratio": round(ratio, 4),
                    "contact_deg": [c0, c1]})
    return out


def long_screen(setup, max_changes=3, progress=None, base: Params | None = None) -> list[dict]:
    """Stage 1 rows, best first (long-distance hits, then distance of the optimum to the paper's)."""
    base = base if base is not None else Params.load("literature")
    out = []
    combos = long_combinations(max_changes)
    for i, c in enumerate(combos):
        nums = _long_numbers(setup, params_for(c, base))
        out.extend(_long_screen_row(c, nums))
        if progress and i % 25 == 0:
            progress(f"long screen {i + 1}/{len(combos)}")
    out.sort(key=lambda r: (-r["long_hits"], r["distance_mm"]))
    return out


# --------------------------------------------------------------------------------------------
# Stage 2: sprint screen
# --------------------------------------------------------------------------------------------

def sprint_combinations(long_choices):
    """The long-distance combination with every sprint torso rule and start rule."""
    dims = list(SPRINT_DIMENSIONS)
    for opts in itertools.product(*(SPRINT_DIMENSIONS[d] for d in dims)):
        yield {**long_choices, **dict(zip(dims, opts, strict=True))}


def _sprint_screen_row(setup, choices, base) -> dict:
    p = params_for(choices, base)
    s = p.apply(setup)
    opt = sprint.optimise(s, p, steps_mm=model_search.QUICK_GRIDS.sprint_steps_mm, refine=False)
    res = sprint.simulate(s, p, *(m / 1000 for m in paper.SPRINT_START_PELVIS_MM))
    if not res.ok or not np.isfinite(opt.refined["t_100m_s"]):
        # no race from the paper's first pelvis, or none anywhere: not a candidate
        return {"choices": choices, "sprint_hits": 0, "hits": [], "error": res.message or "no race"}
    start = res.summary
    x, y = opt.refined["pelvis_mm"]
    product = start["v_max_m_s"] * start["t_100m_s"]
    target = paper.SPRINT_START_V_MAX_M_S * paper.SPRINT_START_T_100M_S
    hits = {"sprint_opt_x_mm": variants.reproduced("sprint_opt_x_mm", x),
            "sprint_opt_y_mm": variants.reproduced("sprint_opt_y_mm", y),
            # calibrating t_100m there to 21.21 s scales v_max by t / 21.21
            "sprint_start_v_max_m_s": bool(abs(product / target - 1) <= variants.TOLERANCES["rel"])}
    return {"choices": choices, "sprint_hits": int(sum(hits.values())),
            "hits": [k for k, v in hits.items() if v], "pelvis_mm": [x, y],
            "distance_mm": round(float(np.hypot(x - paper.SPRINT_OPT_PELVIS_MM[0],
                                                y - paper.SPRINT_OPT_PELVIS_MM[1])), 1),
            "v_t_ratio": round(product / target, 4)}


# --------------------------------------------------------------------------------------------
# Stage 3: recalibration and scoring
# --------------------------------------------------------------------------------------------

def _quick_optimum_target():
    def compute(setup, params):
        return float(sprint.optimise(setup, params, steps_mm=model_search.QUICK_GRIDS.sprint_steps_mm)
                     .refined["t_100m_s"])
    t = calibrate.TARGETS["t_100m_at_optimum"]
    return dataclasses.replace(t, compute=compute,
                               description=t.description + " (50 then 10 mm grid)")


#: The fit stops once every target is within this fraction of its tolerance (0.5 %, 0.5 %,
#: 0.75 %): tighter than ``rcmodel calibrate``'s 0.8, so that a model optimum within 3 % of the
#: fitted v_max at the paper's shoulder is also within 3 % of the paper's 8.88 m/s.
STOP_WITHIN = 0.25


def recalibrate(setup, choices, *, command=None, base: Params | None = None):
    """Fit the combination on the three speed/time targets; returns (Calibration, numbers, hits)."""
    p = params_for(choices, base, name=label(choices))
    s = p.apply(setup)
    cal = calibrate.fit(s, p, command=command, stop_within=STOP_WITHIN,
                        specs={"t_100m_at_optimum": _quick_optimum_target()})
    nums = calibrate.model_numbers(setup, cal.params, **QUICK)
    return cal, nums, score(nums)


def search(setup: Setup | None = None, *, max_changes=3, long_top=12, final_top=4,
           command="rcmodel calibrate --search", progress=None) -> dict:
    """The three stages (module docstring); returns the JSON-ready record of the search."""
    setup = setup if setup is not None else Setup.from_yaml()
    base = Params.load("literature")
    t0 = time.time()
    screen = long_screen(setup, max_changes, progress, base)
    # the best distinct long-distance combinations (an alpha label counts as part of one)
    top_long = screen[:long_top]
    sprint_rows = []
    for i, r in enumerate(top_long):
        if progress:
            progress(f"sprint screen {i + 1}/{len(top_long)}: {label(r['choices'])}")
        for c in sprint_combinations(r["choices"]):
            row = _sprint_screen_row(setup, c, base)
            row["long_hits"] = r["long_hits"]
            row["long_distance_mm"] = r["distance_mm"]
            # the three targets are assumed hit by the recalibration
            row["predicted"] = r["long_hits"] + row["sprint_hits"] + 3
            sprint_rows.append(row)
            if progress:
                progress(f"  predicted {row['predicted']}: pelvis {row.get('pelvis_mm')} "
                         f"v*t ratio {row.get('v_t_ratio')} ({label(c)})")
    sprint_rows.sort(key=lambda r: (-r["predicted"], r["long_distance_mm"],
                                    r.get("distance_mm", 1e9)))
    finals = []
    seen = set()
    for r in sprint_rows:
        # the best sprint rules of each long-distance combination only: distinct candidates
        long_key = label({d: o for d, o in r["choices"].items() if d not in SPRINT_DIMENSIONS})
        if long_key in seen:
            continue
        seen.add(long_key)
        key = label(r["choices"])
        if progress:
            progress(f"recalibrating {len(finals) + 1}/{final_top}: {key}")
        cal, nums, hits = recalibrate(setup, r["choices"], command=command, base=base)
        if progress:
            progress(f"  score {sum(hits.values())}: {[k for k, v in hits.items() if v]}")
        finals.append({"choices": r["choices"], "label": key, "predicted": r["predicted"],
                       "score": int(sum(hits.values())),
                       "hits": [k for k, v in hits.items() if v],
                       "misses": [k for k, v in hits.items() if not v],
                       "numbers": {k: nums.get(k) for k in variants.COMPARED},
                       "fitted": cal.fitted, "residuals": cal.residuals,
                       "params": cal.params.to_dict()})
        if len(finals) >= final_top:
            break
    finals.sort(key=lambda r: -r["score"])
    return {"command": command, "seconds": round(time.time() - t0, 1),
            "tolerances": variants.TOLERANCES,
            "long_screen": screen, "sprint_screen": sprint_rows, "final": finals}


# --------------------------------------------------------------------------------------------
# Output
# --------------------------------------------------------------------------------------------

def explains(record: dict, choices: dict) -> dict:
    """What each changed dimension of ``choices`` explains: the numbers the screen loses when that
    one dimension goes back to the ``literature`` reading (the others kept).

    Long-distance dimensions are looked up in the long-distance screen (which holds every subset
    of a screened combination), sprint dimensions in the sprint screen; ``None`` where the reduced
    combination was not screened. Screen hits are predictions of the calibrated model (module
    docstring), so this is a guide, not a refit.
    """
    base = default_choices()

    def find(rows_, want):
        key = label(want)
        return next((r for r in rows_ if label(r["choices"]) == key), None)

    long_dims = {**LONG_DIMENSIONS, "alpha label": None}
    full_long = {d: o for d, o in choices.items() if d in long_dims}
    full_row = find(record["long_screen"], full_long)
    full_sprint = find(record["sprint_screen"], choices)
    out = {}
    for dim in changes(choices):
        if dim in long_dims:
            row = find(record["long_screen"], {**full_long, dim: base[dim]})
            ref = full_row
        else:
            row = find(record["sprint_screen"], {**choices, dim: base[dim]})
            ref = full_sprint
        out[dim] = (None if row is None or ref is None
                    else [k for k in ref["hits"] if k not in row["hits"]])
    return out


def paper_like(record: dict) -> Params:
    """The best recalibrated combination as the ``paper-like`` parameter set, with provenance."""
    best = record["final"][0]
    data = dict(best["params"])
    prov = dict(data.get("provenance", {}))
    prov.update({
        "command": record["command"],
        "search": "rcmodel.studies.combined.search; every stage in data/reference/"
                  "combined_search.json",
        "score": f"{best['score']} of {len(variants.COMPARED)} compared numbers within tolerance",
        "reproduced": best["hits"], "missed": best["misses"],
        "choices": {d: {"option": o, "what": DIMENSIONS[d][o][2],
                        "explains": ("not screened" if lost is None else
                                     "; ".join(variants.LABELS[k] for k in lost)
                                     or "no screened number alone")}
                    for (d, o), lost in zip(changes(best["choices"]).items(),
                                            explains(record, best["choices"]).values(),
                                            strict=True)},
    })
    data.update(name="paper-like", provenance=prov,
                description=("the combination of interpretation choices that reproduces the most "
                             f"of the paper's numbers ({best['label']}), recalibrated on its three "
                             "speed/time targets"))
    return Params.from_dict(data, origin="paper-like")


def write(record: dict, search_path: Path = SEARCH_PATH, params_path: Path = PAPER_LIKE_PATH):
    """Write the search record (JSON) and ``paper-like.yaml`` together (all or nothing)."""
    import yaml

    p = paper_like(record)
    header = ("# Written by `rcmodel calibrate --search` (rcmodel.studies.combined): do not edit by "
              "hand.\n# provenance: the choices, the score, the fitted values and the command.\n")
    text = header + yaml.safe_dump(p.to_dict(), sort_keys=False, allow_unicode=True)
    io.commit_files({Path(search_path): json.dumps(io.canonical(record), indent=1) + "\n",
                     Path(params_path): text})
    return Path(search_path), Path(params_path)


def load_record(path: Path = SEARCH_PATH) -> dict:
    """The committed search record (what the book reads; it never reruns the search)."""
    return json.loads(Path(path).read_text(encoding="utf-8"))


def final_table(record: dict):
    """DataFrame of the recalibrated combinations: choices, score, and each number's hit."""
    import pandas as pd

    out = []
    for r in record["final"]:
        row = {"combination": r["label"], "score": r["score"]}
        for k in variants.COMPARED:
            row[variants.LABELS[k]] = "yes" if k in r["hits"] else "no"
        out.append(row)
    return pd.DataFrame(out)


def reproduce(setup: Setup, params: Params, *, quick=False) -> dict:
    """``{params, rows, reproduced, of}``: one parameter set scored on the 11 compared numbers.

    ``setup`` is the athlete file before the set's overrides. ``quick`` uses the screen's coarse
    searches (:data:`QUICK`); otherwise the paper's 20 then 2 mm grids.
    """
    nums = calibrate.model_numbers(setup, params, **(QUICK if quick else {}))
    out = rows(nums)
    return {"params": params.name, "rows": out, "reproduced": sum(r["within"] for r in out),
            "of": len(out)}


def reproduce_text(result: dict) -> str:
    """The :func:`reproduce` result as a plain table."""
    lines = [f"{'quantity':58s} {'paper':>8s} {'model':>9s}  unit  within"]
    for r in result["rows"]:
        model = "" if r["model"] is None else f"{r['model']:.4g}"
        lines.append(f"{r['quantity'][:58]:58s} {r['paper']:8.4g} {model:>9s}  {r['unit']:4s}  "
                     f"{'yes' if r['within'] else 'no'}")
    lines.append(f"{result['params']}: {result['reproduced']} of {result['of']} within tolerance")
    return "\n".join(lines)


def best_maps(setup: Setup, params: Params, *, step_mm=10.0, pelvis_step_mm=25.0):
    """The paper's Fig. 3 map (long-distance search box) and the 100 m time over the sprint's
    pelvis box, under one parameter set: ``(SpeedMap, (x_mm, y_mm, t_s))``."""
    from rcmodel.model.search import grid_mm

    s = params.apply(setup)
    box = longdist.SEARCH_BOX_MM
    m = longdist.speed_map(s, params, grid_mm(*box["x"], step_mm), grid_mm(*box["y"], step_mm),
                           speed_m_s=paper.LONG_FINE_V_MAX_M_S)
    sb = sprint.SEARCH_BOX_MM
    xs, ys = grid_mm(*sb["x"], pelvis_step_mm), grid_mm(*sb["y"], pelvis_step_mm)
    yy, xx = np.meshgrid(ys, xs, indexing="ij")
    t = sprint.simulate_many(s, params, xx / 1000, yy / 1000).t_s
    return m, (xs, ys, t)


def dimension_table():
    """DataFrame of every dimension and option the search combines (the first is literature's)."""
    import pandas as pd

    out = []
    for dim, opts in DIMENSIONS.items():
        for i, (opt, (_, _, what)) in enumerate(opts.items()):
            out.append({"dimension": dim, "option": opt + (" (literature)" if i == 0 else ""),
                        "what it reads": what})
    return pd.DataFrame(out)


def screen_hit_counts(record: dict):
    """How often the long-distance screen hits each number, alone and together with each other.

    Returns a square DataFrame over the screened long-distance numbers: the diagonal counts the
    screened combinations (alpha label included) that hit a number, each off-diagonal cell those
    that hit both. A zero off the diagonal is evidence that two numbers pull against each other
    within the screened readings.
    """
    import pandas as pd

    keys = ["long_fine_x_mm", "long_fine_y_mm", "contact_start_deg", "contact_end_deg",
            "long_fine_v_max_m_s"]
    rows_ = record["long_screen"]
    m = np.array([[sum(1 for r in rows_ if a in r["hits"] and b in r["hits"]) for b in keys]
                  for a in keys])
    names = [variants.LABELS[k] for k in keys]
    return pd.DataFrame(m, index=names, columns=names)


def page_text(record: dict) -> dict[str, str]:
    """Glue texts (``comb_*``) of the reproduction page's combined section, from the record."""
    best = record["final"][0]
    labels = variants.LABELS
    long_rows, sprint_rows = record["long_screen"], record["sprint_screen"]
    both_xy = sum(1 for r in long_rows
                  if "long_fine_x_mm" in r["hits"] and "long_fine_y_mm" in r["hits"])
    nearest_long = min(long_rows, key=lambda r: r["distance_mm"])
    raced = [r for r in sprint_rows if "distance_mm" in r]
    nearest_sprint = min(raced, key=lambda r: r["distance_mm"]) if raced else None
    fitted = best["fitted"]
    out = {
        "comb_best": best["label"], "comb_score": str(best["score"]),
        "comb_of": str(len(variants.COMPARED)),
        "comb_hits": "; ".join(labels[k] for k in best["hits"]) or "none",
        "comb_misses": "; ".join(labels[k] for k in best["misses"]) or "none",
        "comb_command": record["command"], "comb_minutes": f"{record['seconds'] / 60:.0f}",
        "comb_n_long": str(len(long_rows) // len(ALPHA_LABELS)),
        "comb_n_long_rows": str(len(long_rows)), "comb_n_sprint": str(len(sprint_rows)),
        "comb_n_final": str(len(record["final"])),
        "comb_both_xy": str(both_xy),
        "comb_nearest_long": label(nearest_long["choices"]),
        "comb_nearest_long_mm": f"({nearest_long['optimum_mm'][0]:.0f}, "
                                f"{nearest_long['optimum_mm'][1]:.0f})",
        "comb_nearest_long_dist": f"{nearest_long['distance_mm']:.0f}",
        "comb_strength": f"{fitted.get('athlete.strength_scale', float('nan')):.2f}",
        "comb_strength_both": f"{fitted.get('athlete.strength_scale', float('nan')) / 2:.2f}",
        "comb_vscale": f"{fitted.get('velocity_scale', float('nan')):.2f}",
        "comb_drag": f"{fitted.get('environment.drag_area_m2', float('nan')):.3f}",
        "comb_mu": f"{fitted.get('environment.rolling_coefficient', float('nan')):.4f}",
    }
    # the recalibrated combinations that get the optimal shoulder X: what they lose
    x_final = [r for r in record["final"] if "long_fine_x_mm" in r["hits"]]
    targets = ("long_v_max_at_paper_optimum_m_s", "sprint_start_t_100m_s", "sprint_opt_t_100m_s")
    lost = sorted({k for r in x_final for k in targets if k not in r["hits"]})
    at_bound = sorted({u for r in x_final for u, v in r["fitted"].items()
                       if min(abs(v - b) for b in calibrate.UNKNOWNS[u]) <= 1e-3 * abs(v)})
    out["comb_x_n"] = str(len(x_final))
    out["comb_x_labels"] = " | ".join(r["label"] for r in x_final) or "none"
    out["comb_x_lost"] = "; ".join(labels[k] for k in lost) or "none of the fitted targets"
    out["comb_x_bounds"] = ", ".join(at_bound) or "no bound"
    if nearest_sprint is not None:
        out["comb_nearest_sprint"] = label(nearest_sprint["choices"])
        out["comb_nearest_sprint_mm"] = (f"({nearest_sprint['pelvis_mm'][0]:.0f}, "
                                         f"{nearest_sprint['pelvis_mm'][1]:.0f})")
        out["comb_nearest_sprint_dist"] = f"{nearest_sprint['distance_mm']:.0f}"
    return out
