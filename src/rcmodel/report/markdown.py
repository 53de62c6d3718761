"""Markdown of the athlete report's sections and of the sweep's book pages, every number from a result.

Every user string (an athlete's name, a source text, a parameter set's name, an error message that
quotes a value from a file) goes through :func:`md_text` before it lands in Markdown: every ASCII
punctuation character that means something inside a line of CommonMark or MyST is
backslash-escaped (CommonMark allows a backslash before any of them), so is one that means
something at the start of a line (a list, a heading, a MyST comment ``%``, a block break ``+++``,
a colon fence), and line breaks become spaces. So a name cannot open HTML (``<script>``), a MyST
role or directive (``{include}``), a link, a table cell (``|``), math (``$``), an entity or a
code span: it shows as typed, in JupyterLab, in the book (MyST) and in the HTML that
:func:`markdown_html` renders.
"""

from __future__ import annotations

import re

from markdown_it import MarkdownIt

_INLINE = re.compile(r"([\\`*_{}\[\]<>|~$&!()\"])")  # meaningful anywhere in a line
_LEADING = re.compile(r"^([-+=:%#>.]|\d+[.)])")  # meaningful at the start of a line


def md_text(text, limit: int | None = None) -> str:
    """``text`` as literal Markdown/MyST: punctuation escaped, whitespace runs one space.

    ``limit`` cuts long texts (error messages that quote a value) to that many characters first.
    """
    s = " ".join(str(text).split())
    if limit is not None and len(s) > limit:
        s = s[: limit - 1] + "…"
    s = _INLINE.sub(r"\\\1", s)
    return _LEADING.sub(lambda m: m.group(0)[:-1] + "\\" + m.group(0)[-1], s)


def md_code(text) -> str:
    """``text`` as one inline code span (a command to copy): fenced by one backtick more than its
    longest run of backticks, so nothing in it is read as Markdown and ``--`` stays two hyphens."""
    s = " ".join(str(text).split())
    fence = "`" * (max((len(r) for r in re.findall(r"`+", s)), default=0) + 1)
    pad = " " if s.startswith("`") or s.endswith("`") else ""
    return f"{fence}{pad}{s}{pad}{fence}"


def md_table(head: list[str], rows: list[list[str]]) -> str:
    """A GFM table from cells that are already Markdown (escape user strings with :func:`md_text`)."""
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


#: Columns of one table of a grid page (its headers are long field names).
GRID_TABLE_COLUMNS = 4
#: Columns of one squad-summary table (the first, the athlete, repeated in each): more would run
#: out of the book's content column (about 690 px).
MAX_TABLE_COLUMNS = 6


def md_tables(head: list[str], rows: list[list[str]], max_columns: int = MAX_TABLE_COLUMNS,
              keys: int = 1) -> str:
    """:func:`md_table`, split into tables of at most ``max_columns`` columns when wider, each
    repeating the first ``keys`` columns (what names the row), so that no table is wider than the
    page."""
    if len(head) <= max_columns:
        return md_table(head, rows)
    step = max(1, max_columns - keys)
    parts = []
    for start in range(keys, len(head), step):
        cols = [*range(keys), *range(start, min(start + step, len(head)))]
        parts.append(md_table([head[i] for i in cols], [[r[i] for i in cols] for r in rows]))
    return "\n\n".join(parts)


def markdown_html(md: str) -> str:
    """CommonMark plus tables, as HTML; raw HTML in ``md`` is escaped, never passed through."""
    return MarkdownIt("commonmark", {"html": False}).enable("table").render(md)


def _mm(pair) -> str:
    """A position in whole millimetres (what a builder can set; the search steps are 2 mm)."""
    return "–" if not pair or pair[0] is None else f"({pair[0]:.0f}, {pair[1]:.0f})"


def _num(v, digits=3) -> str:
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        return f"{v:.{digits}f}"
    return md_text(v)


def _runs(runs) -> str:
    return ", ".join(f"{a:g}–{b:g}" for a, b in runs) if runs else "none"


def _run_section(result: dict) -> str:
    o = result["options"]
    return md_table(["athlete", "athlete file", "parameter set", "search grids", "rcmodel"], [[
        md_text(result["athlete"]["name"]), md_text(result["athlete"]["file"] or "–"),
        md_text(result["params"]["name"]), ("quick (coarse)" if o["quick"] else "the paper's"),
        md_text(result["rcmodel_version"])]])


def _athlete_section(result: dict) -> str:
    s = result["setup"]
    rows = []
    for sec in ("athlete", "chair", "limits", "seat", "environment"):
        for k, v in s[sec].items():
            if v is None:
                continue
            text = (f"[{v[0]:g}, {v[1]:g}]" if isinstance(v, list)
                    else f"{v:g}" if isinstance(v, float) else md_text(v))
            rows.append([f"`{sec}.{k}`", text])
    src = md_text(result["athlete"]["source"] or "(no source given)")
    return f"**Source:** {src}\n\n" + md_table(["field", "value"], rows)


def _long_section(result: dict) -> str:
    lg = result["long"]
    opt = lg["optimum"]
    steps = result["options"]["long_steps_mm"]
    rows = [
        ["the athlete file's seat", _mm(lg["seat"]["shoulder_mm"]), _num(lg["seat"]["v_max_m_s"]),
         _runs(lg["seat"]["contact_deg"])],
        [f"coarse grid ({steps[0]:g} mm)", _mm(opt["coarse"]["shoulder_mm"]),
         _num(opt["coarse"]["v_max_m_s"]), ""],
        [f"fine grid ({steps[1]:g} mm)", _mm(opt["fine"]["shoulder_mm"]),
         _num(opt["fine"]["v_max_m_s"]), ""],
        ["refined (best)" if result["options"]["refine"] else "best (no refinement)",
         _mm(lg["best"]["shoulder_mm"]), _num(lg["best"]["v_max_m_s"]),
         _runs(lg["best"]["contact_deg"])],
    ]
    return md_table(["shoulder", "X, Y [mm]", "v_max [m/s]", "contact, alpha [deg]"], rows)


def _race_row(label: str, r: dict) -> list[str]:
    if "error" in r:
        return [label, _mm(r["pelvis_mm"]), "–", "–", md_text(r["error"], 200)]
    return [label, _mm(r["pelvis_mm"]), _num(r.get("t_100m_s")), _num(r.get("v_max_m_s")),
            f"{r['beta_deg_range'][0]:g}–{r['beta_deg_range'][1]:g} deg"]


def _sprint_section(result: dict) -> str:
    sp = result["sprint"]
    opt = sp["optimum"]
    steps = sp["steps_mm"]
    rows = [
        _race_row("the athlete file's seat", sp["seat"]),
        [f"coarse grid ({steps[0]:g} mm)", _mm(opt["coarse"]["pelvis_mm"]),
         _num(opt["coarse"].get("t_100m_s")), _num(opt["coarse"].get("v_max_m_s")), ""],
        [f"fine grid ({steps[1]:g} mm)", _mm(opt["fine"]["pelvis_mm"]),
         _num(opt["fine"].get("t_100m_s")), _num(opt["fine"].get("v_max_m_s")), ""],
        _race_row("refined (best)" if sp["refine"] else "best (no refinement)", sp["best"]),
    ]
    text = md_table(["pelvis", "X, Y [mm]", "100 m time [s]", "v_max [m/s]", "torso angle"], rows)
    if opt.get("at_edge"):
        box = opt["search_box_mm"]
        text += (f"\n\nThe best pelvis lies on the edge of the search box (X {box['x'][0]:g} to "
                 f"{box['x'][1]:g} mm, Y {box['y'][0]:g} to {box['y'][1]:g} mm): the "
                 "unconstrained optimum is outside it.")
    return text


_WHEELIE_ROWS = (
    ("a_max_m_s2", "largest cycle-mean acceleration of the race [m/s²]", 2),
    ("cycle_of_max", "in push cycle", 0),
    ("a_critical_m_s2", "critical acceleration g d / h, above which the front wheel lifts [m/s²]", 2),
    ("margin_m_s2", "margin, critical minus largest [m/s²]", 2),
    ("front_load_static_N", "front-wheel load at rest [N]", 1),
    ("front_load_min_N", "front-wheel load at the largest acceleration [N]", 1),
    ("centre_of_mass_ahead_mm", "centre of mass ahead of the rear axle, d [mm]", 0),
    ("d_min_mm", "smallest d that keeps the front wheel down [mm]", 0),
)


def _wheelie_section(result: dict) -> str:
    w = result["sprint"].get("wheelie")
    if not w:
        return "_No race at the best pelvis, so no wheelie check._"
    verdict = ("**The front wheel lifts** during the race at the best pelvis." if w.get("lifts")
               else "The front wheel stays on the ground during the race at the best pelvis.")
    rows = [[label, _num(w.get(key), digits)] for key, label, digits in _WHEELIE_ROWS if key in w]
    return verdict + "\n\n" + md_table(["quantity", "value"], rows)


def _edge(pair, on_edge) -> str:
    if on_edge is None:
        return _mm(pair)
    return _mm(pair) + (", on the box edge" if on_edge else ", inside the box")


def _push_section(result: dict) -> str:
    """The two models side by side (the paper's column only when the result has it)."""
    cyc = result["push"]
    seat, opt, race = cyc["at_shoulder"], cyc["optimum"], cyc["sprint"]
    has_paper = "long" in result
    rows = [
        ["mean speed at the athlete file's shoulder [m/s]", _num(seat.get("v_mean_m_s"))],
        ["speed within the cycle, min–max [m/s]",
         f"{_num(seat.get('speed_min_m_s'))}–{_num(seat.get('speed_max_m_s'))}"],
        ["push frequency at the athlete file's shoulder [Hz]",
         _num(seat.get("push_frequency_hz"), 2)],
        ["best shoulder X, Y [mm]", _edge(opt.get("shoulder_mm"), opt.get("at_edge"))],
        ["mean speed at the best shoulder [m/s]", _num(opt.get("v_mean_m_s"))],
        ["100 m from rest at the athlete file's pelvis [s]",
         md_text(race["error"], 200) if "error" in race else _num(race.get("t_100m_s"), 2)],
    ]
    head = ["quantity", "push-recovery model"]
    if has_paper:
        lg, sp, pm = result["long"], result["sprint"], cyc.get("paper_model") or {}
        v = lg["seat"].get("v_max_m_s")
        paper = [_num(v), f"{_num(v)} (constant)",
                 _num(pm.get("seat_push_frequency_hz"), 2),
                 _edge(lg["best"].get("shoulder_mm"), pm.get("best_at_edge")),
                 _num(lg["best"].get("v_max_m_s")),
                 (md_text(sp["seat"]["error"], 200) if "error" in sp["seat"]
                  else _num(sp["seat"].get("t_100m_s"), 2))]
        rows = [[r[0], p, r[1]] for r, p in zip(rows, paper, strict=True)]
        head = ["quantity", "paper model", "push-recovery model"]
    text = md_table(head, rows)
    text += ("\n\nThe push-recovery model's pelvis search is not run in this report (it integrates "
             "one race per pelvis position: too slow here), so its 100 m time is the race at the "
             "athlete file's pelvis; `rcmodel sprint --model push --optimise` finds its best "
             "pelvis.")
    return text


def _seat_answers(result: dict) -> list[tuple[str, str, dict]]:
    """(family label, event, answer) of every posture seat answer a result holds."""
    out = []
    for label, answers in (("paper", result.get("seat_answer")),
                           ("push-recovery", (result.get("push") or {}).get("seat_answer"))):
        for event, a in (answers or {}).items():
            out.append((label, event, a))
    return out


def _span_mm(pair) -> str:
    return "–" if not pair or pair[0] is None else f"{pair[0]:.0f} to {pair[1]:.0f}"


def _seat_answer_section(result: dict) -> str:
    """Where to sit: the posture seat search's answers (issue 24), leading the report."""
    answers = _seat_answers(result)
    if not answers:
        return "_No seat answer in this result._"
    rows = []
    for label, event, a in answers:
        value = (f"{_num(a.get('v_mean_m_s'))} m/s" if event == "long"
                 else f"{_num(a.get('t_100m_s'), 2)} s (100 m)")
        rows.append([f"{label}, {event}", _mm(a["seat_mm"]), f"{a['trunk_deg']:.1f}", _mm(a["shoulder_mm"]),
                     value, md_text(", ".join(a["active_constraints"]) or "interior"),
                     _span_mm(a["within_1pct_mm"]["x"]), _span_mm(a["within_1pct_mm"]["y"]),
                     f"{a['seat_surface_above_ground_mm']:.0f}"])
    head = ["model, event", "hip X, Y from the rear axle [mm]", "trunk [deg]", "shoulder X, Y [mm]",
            "speed or time", "held by", "hip X within 1 % [mm]", "hip Y within 1 % [mm]",
            "seat above ground [mm]"]
    a = answers[0][2]
    est = a.get("estimated_fields") or []
    checks = [f"{lab}, {ev}: {x['checks']['trunk_minus_measured_deg']:+.1f} deg"
              for lab, ev, x in answers if "checks" in x]
    text = (f"Posture: **{md_text(a['posture'])}**. The hip is what a builder sets (X forward, Y up "
            "from the rear axle); the trunk angle is the one the athlete takes between the trunk lying "
            "on the thighs and upright; the search region comes from World Para Athletics' rules "
            "(seat at most 0.50 m above the ground), the cage and the builders' axle range, not from "
            "a box (`rcmodel seat --event long|sprint --model paper|push`).\n\n")
    text += md_table(head, rows)
    if est:
        text += ("\n\nEstimated from stature, mass and sex (not in the athlete file): "
                 + md_text(", ".join(est)) + ". Measure them to sharpen the answer.")
    if checks:
        text += ("\n\nTrunk angle against the 48.2 deg measured in ergometer sprints (seated, thighs "
                 "horizontal; Vanlandewijck et al. 2011): " + md_text("; ".join(checks)) + ". No measured "
                 "racing seat position, shoulder position or lowest racing trunk angle was found, so "
                 "the hip position itself cannot be checked yet.")
    if any(lab == "push-recovery" for lab, _, _ in answers) and not any(
            lab == "push-recovery" and ev == "sprint" for lab, ev, _ in answers):
        text += ("\n\nThe push-recovery model's sprint seat is not searched in a report (tens of "
                 "seconds to minutes per athlete): `rcmodel seat --event sprint --model push`.")
    return text


SECTIONS = {"run": _run_section, "athlete": _athlete_section, "long": _long_section,
            "sprint": _sprint_section, "wheelie": _wheelie_section, "push": _push_section,
            "seat_answer": _seat_answer_section}


def report_markdown(result: dict, section: str) -> str:
    """Markdown for one section of the report notebook (:data:`SECTIONS`), every number from ``result``."""
    if section not in SECTIONS:
        raise ValueError(f"section = {section!r}: allowed {', '.join(SECTIONS)}")
    return SECTIONS[section](result)


def report_title(name: str) -> str:
    """The report's first heading (one per page, so the book's navigation tells athletes apart)."""
    return f"# Athlete report: {md_text(name)}"


def _fmt(v, digits=2) -> str:
    if v is None or v == "":
        return "–"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return md_text(v)


def _pair(r: dict, x: str, y: str) -> str:
    return f"{r[x]:.0f}, {r[y]:.0f}" if r.get(x) is not None else "–"


def _seat_cell(r: dict, model: str, event: str) -> str:
    p = f"seat_{model}_{event}_"
    if r.get(p + "hip_x_mm") is None:
        return "–"
    digits = 3 if event == "long" else 2
    return md_text(f"({r[p + 'hip_x_mm']:.0f}, {r[p + 'hip_y_mm']:.0f}), {r[p + 'trunk_deg']:.0f} deg, "
                   f"{r[p + 'value']:.{digits}f}; {r[p + 'constraints']}")


def index_md(rows: list[dict], failures: list[str], params_name: str, grids: list[str]) -> str:
    """The squad page: one row per athlete file (summary rows), the failures, the grid pages."""
    has_sprint = any("best_t_100m_s" in r for r in rows)
    has_push = any(r.get("push_best_v_mean_m_s") is not None for r in rows)
    lines = [
        "# Squad summary",
        "",
        "One report per athlete file, generated by `rcmodel sweep` (for the book: `make sweep`, "
        f"over `data/athletes/*.yaml`) with the parameter set {md_text(params_name)}. Every number "
        "below is read from that run's result file (`<athlete>.json`, next to its report); the "
        "whole table is also in {download}`summary.csv`.",
        "",
        "Long distance: v_max is the highest steady speed, at the athlete file's seat shoulder "
        "and at the best shoulder of the coarse-to-fine search.",
        "",
    ]
    if has_push:
        lines += [
            "Push-recovery model (`--model push`, beside the paper's): v_mean is the mean speed "
            "of the fastest periodic push-and-recovery cycle, at the athlete file's seat shoulder "
            "and at that model's best shoulder.",
            "",
        ]
    if has_sprint:
        lines += [
            "Sprint: the 100 m time from rest at the athlete file's seat pelvis and at the best "
            "pelvis; the wheelie margin is the critical acceleration g d / h minus the race's "
            "largest cycle-mean acceleration at the best pelvis (negative: the front wheel lifts).",
            "",
        ]
    seat_cols = [(m, e) for m, e in (("paper", "long"), ("paper", "sprint"), ("push", "long"))
                 if any(r.get(f"seat_{m}_{e}_hip_x_mm") is not None for r in rows)]
    if seat_cols:
        lines += [
            "Where to sit (the posture seat search, `rcmodel seat`): the hip X, Y [mm] from the rear "
            "axle that a builder sets, the trunk angle, the speed (long) or 100 m time (sprint), and "
            "the constraints that hold the seat there; the 1 % region is in `summary.csv`.",
            "",
        ]
    head = ["Athlete", *(f"seat, {m} {e}" for m, e in seat_cols),
            "v_max, seat shoulder [m/s]", "best shoulder X, Y [mm]", "v_max, best shoulder [m/s]"]
    if has_sprint:
        head += ["100 m, seat pelvis [s]", "best pelvis X, Y [mm]", "100 m, best pelvis [s]",
                 "wheelie margin [m/s²]"]
    if has_push:
        head += ["push-recovery v_mean, seat shoulder [m/s]",
                 "push-recovery best shoulder X, Y [mm]", "push-recovery v_mean, best shoulder [m/s]"]
    head.append("status")
    body = []
    for r in rows:
        name = md_text(r.get("athlete") or r.get("file") or "", 120)
        cells = [f"[{name}]({r['report']})" if r.get("report") else name,
                 *(_seat_cell(r, m, e) for m, e in seat_cols),
                 _fmt(r.get("seat_v_max_m_s")), _pair(r, "best_shoulder_x_mm", "best_shoulder_y_mm"),
                 _fmt(r.get("best_v_max_m_s"))]
        if has_sprint:
            cells += [_fmt(r.get("seat_t_100m_s")), _pair(r, "best_pelvis_x_mm", "best_pelvis_y_mm"),
                      _fmt(r.get("best_t_100m_s")), _fmt(r.get("wheelie_margin_m_s2"))]
        if has_push:
            cells += [_fmt(r.get("push_seat_v_mean_m_s")),
                      _pair(r, "push_best_shoulder_x_mm", "push_best_shoulder_y_mm"),
                      _fmt(r.get("push_best_v_mean_m_s"))]
        body.append(cells + [md_text(r.get("status", ""))])
    lines.append(md_tables(head, body))
    if failures:
        lines += ["", "## Failed runs", "", "The sweep reported these errors (one line each):", ""]
        lines += [f"* {md_text(f, 300)}" for f in failures]
    if grids:
        lines += ["", "## Parameter sweeps", ""]
        lines += [f"* [{md_text(g[:-len('-grid.md')])}]({g})" for g in grids]
    return "\n".join(lines) + "\n"


def grid_md(name: str, rows: list[dict], keep: list[str], cells: list[list[str]],
            params_name: str, stem: str, command: str) -> str:
    """A grid's book page: the command, the figure (the embedded HTML div) and a compact table.

    ``keep`` are the table's columns and ``cells`` its rows as plain text (escaped here); the
    leading grid fields (dotted names) are repeated in each part of a split table.
    """
    n_keys = next((i for i, c in enumerate(keep) if "." not in c), len(keep)) or 1
    lines = [
        f"# Parameter sweep: {md_text(name)}",
        "",
        f"{md_code(command)} with the parameter set {md_text(params_name)}: {len(rows)} grid "
        "points, each validated as an athlete file and computed by the package. Solid lines: the "
        "best position of each search; dotted: the athlete file's seat"
        + ("; dashed and dash-dotted: the push-recovery model's mean speed at its best shoulder "
           "and at the seat" if any(r.get("push_best_v_mean_m_s") is not None for r in rows)
           else "")
        + ". The table shows the "
        f"columns that change; all of them are in {{download}}`{stem}.csv`.",
        "",
        "```{raw} html",
        f":file: {stem}-figure.html",
        "```",
        "",
        md_tables([md_text(c.replace("_", " ")) for c in keep], [[md_text(c) for c in r] for r in cells],
                  max_columns=GRID_TABLE_COLUMNS + n_keys, keys=n_keys),
    ]
    return "\n".join(lines) + "\n"
