"""``rcmodel sweep``: one athlete report per athlete file, or a parameter grid; the batch runner.

``rcmodel sweep FILE... --out DIR`` writes, per athlete,

* ``DIR/<slug>.ipynb`` -- the executed report (its first heading "Athlete report: <name>"),
* ``DIR/<slug>.json`` -- the machine-readable result of that run,

plus the squad summary ``DIR/summary.csv`` and ``DIR/index.md`` (the book's squad page).

How a run works
---------------
1. The sweep's own arguments are checked first (``--out``, ``--jobs``, ``--params``, ``--grid``,
   ``--template``, ``--scheduler``): a bad one is one line and exit 2, before anything runs.
2. Every athlete file is read and validated (:meth:`Setup.from_yaml`, the parameter set's
   overrides). Any failure while preparing or running one athlete -- a bad file, a model error, a
   failing kernel -- becomes that athlete's one-line error and a ``failed`` row; the others go on.
3. A task per athlete (:func:`report_task`, in a worker of the executor) computes the result once,
   outside the kernel (:func:`rcmodel.studies.athlete.athlete_result`) while the worker's kernel
   clears itself and imports (:mod:`rcmodel.report.kernel`: one warm kernel per worker), executes
   the template there, in memory, with the result as a papermill parameter (the notebook draws the
   figures and shows the numbers), checks that the notebook handed the same result back, titles
   and normalises the notebook (:mod:`rcmodel.report.notebook`), and returns the two files' texts.
4. The sweep (the client) writes each athlete's two files atomically (:func:`rcmodel.io.commit_files`)
   as they come back, with their inputs file (:mod:`rcmodel.apps.resume`), then the summary. A
   failed, timed-out or interrupted run (SIGINT, SIGTERM) leaves no partial file and never
   replaces a previous good report; workers never write. A report kernel that dies or hangs is
   retried once in a fresh kernel (:func:`rcmodel.report.kernel.run`), then that athlete fails.

One folder, one truth: a sweep holds a lock on its ``--out`` folder while it runs
(:mod:`rcmodel.apps.outlock`; a second sweep there is one line and exit 2, naming the holder), and
``summary.csv`` and ``index.md`` list every report in the folder, whichever sweep wrote it. With
``--resume`` an athlete whose report's inputs are unchanged keeps its report, not computed again
and its files untouched. A progress line on stderr (:mod:`rcmodel.apps.progress`) says how many
runs are done, failed and reused, and when the sweep should end.

Reruns are byte-identical (canonical JSON, normalised notebooks) and no output holds a machine
path: the kernel runs in ``DIR``, and the report names the athlete file relative to it.

``--model both`` (default) runs the paper's models and the push-recovery model (result key
``cycle``, :func:`rcmodel.studies.athlete.push_result`); ``--model paper`` the paper's alone, the
report as it was before the push-recovery model (the template's ``model-cycle`` cells are dropped,
:func:`rcmodel.report.notebook.select_models`); ``--model push`` the push-recovery model alone.

``--grid FIELD=START:STOP:STEP`` (:mod:`rcmodel.studies.grid`) computes each grid point directly
(no notebook per point) and writes ``<slug>-grid.csv``, ``.json``, a book page ``<slug>-grid.md``
and the figure as ``<slug>-grid-figure.json`` (Plotly JSON) and ``-figure.html`` (a lean ``<div>``
the page embeds). ``--jobs N`` and ``--scheduler`` choose the executor (:mod:`rcmodel.apps.executors`).
"""

from __future__ import annotations

import dataclasses
import json
import os
import re
import signal
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from rcmodel import __version__
from rcmodel.apps import executors, outlock
from rcmodel.apps import resume as reuse
from rcmodel.apps.progress import Progress
from rcmodel.errors import InputError, one_line
from rcmodel.inputs import origins, safeyaml
from rcmodel.inputs.config import PARAMETERS_DIR, Params, Setup
from rcmodel.io import canonical, canonical_json, commit_files
from rcmodel.model.push import settings as push_settings
from rcmodel.report import kernel, markdown, notebook, tables
from rcmodel.report.names import unique_slugs
from rcmodel.studies.athlete import MODELS, athlete_result, models_of
from rcmodel.studies.grid import Grid, check_values, grid_points, parse_grids

#: An absolute path in a message (its folders, then its last part).
_ABSOLUTE = re.compile(r"(?<![\w.])((?:/[^/\s:'\"]+)*/)([^/\s:'\"]+)")
#: Default per-cell execution timeout [s] (papermill has none by default).
DEFAULT_TIMEOUT_S = 600.0


@dataclass
class Job:
    """One athlete file of a sweep (or one point of a grid)."""

    file: str                       # as given on the command line
    path: str = ""                  # absolute (tasks may run in another folder or machine)
    slug: str = ""
    name: str | None = None
    setup: Setup | None = None
    error: str | None = None        # one-line reason when the file is bad
    grid_values: dict = field(default_factory=dict)


@dataclass
class Outcome:
    index: int
    ok: bool
    message: str = ""
    result: dict | None = None
    files: dict = field(default_factory=dict)  # file name -> text, written by the sweep


@dataclass
class SweepReport:
    """What a sweep did: outcome per athlete (or grid point) and the files it wrote."""

    jobs: list[Job]
    outcomes: list[Outcome]
    written: list[Path]
    reused: int = 0                 # reports kept by --resume (inputs unchanged)

    @property
    def failed(self) -> list[Outcome]:
        return [o for o in self.outcomes if not o.ok]

    @property
    def exit_status(self) -> int:
        return 1 if self.failed else 0


# ----------------------------------------------------------------------------------------------
# Preparing: the sweep's arguments (exit 2) and the athlete files (one failure each)
# ----------------------------------------------------------------------------------------------


def check_out_dir(out_dir: str | Path) -> Path:
    """The output folder, created if missing and probed for writing; :class:`InputError` if not."""
    out = Path(out_dir)
    shown = str(out_dir)[:200]
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {shown}: not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".probe.", dir=out)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(f"--out {shown}: cannot write there ({exc.strerror or type(exc).__name__})"
                         ) from None
    return out


def _file_error(path: str, exc: BaseException) -> str:
    path = str(path) if len(str(path)) <= 200 else str(path)[:199] + "…"
    if isinstance(exc, InputError):
        text = one_line(exc)
        return text if text.startswith(str(path)) else f"{path}: {text}"
    return f"{path}: {type(exc).__name__}: {one_line(exc) or 'no message'}"


def _prepare_one(f: str, params: Params) -> Job:
    job = Job(file=str(f), path=os.path.abspath(f))
    try:
        if not Path(f).is_file():
            raise InputError(f"{f}: not a regular file" if Path(f).exists() else f"{f}: no such file")
        # messages name the file as given; the setup keeps its absolute path (strength tables)
        job.setup = dataclasses.replace(params.apply(Setup.from_yaml(f)), path=job.path)
        job.name = job.setup.name
    except Exception as exc:  # any failure of one file is that file's one line
        job.setup, job.error = None, _file_error(f, exc)
        job.name = _name_of_bad_file(f)
    return job


def _name_of_bad_file(path) -> str | None:
    """The ``name`` of an athlete file that failed validation, when it can still be read."""
    try:
        data = safeyaml.load(path)
    except Exception:
        return None
    name = data.get("name") if isinstance(data, dict) else None
    return name[:200] if isinstance(name, str) and name.strip() else None


def prepare_jobs(files: list[str], params: Params) -> list[Job]:
    """One :class:`Job` per distinct athlete file (bad files carry their one-line error)."""
    jobs, seen = [], set()
    for f in files:
        key = os.path.abspath(f)
        if key in seen:
            continue
        seen.add(key)
        jobs.append(_prepare_one(f, params))
    slugs = unique_slugs([j.name if j.name is not None else Path(j.file).stem for j in jobs])
    for j, s in zip(jobs, slugs, strict=True):
        j.slug = s
    return jobs


def _check_template(template: str | Path | None) -> Path:
    tpl = Path(template) if template is not None else notebook.TEMPLATE
    if not tpl.is_file():
        raise InputError(f"--template {str(tpl)[:200]}: report template not found")
    try:
        import papermill as pm

        declared = pm.inspect_notebook(str(tpl))
    except Exception as exc:
        raise InputError(f"--template {tpl.name}: not a readable notebook ({one_line(exc, 120)})"
                         ) from None
    if "athlete_file" not in declared:
        raise InputError(f"--template {tpl.name}: no 'athlete_file' in its parameters cell")
    return tpl.resolve()


def _params_argument(params: str | None, out: Path) -> str:
    """The ``params`` parameter of the report: a set's name, or its file relative to ``out``."""
    if params and not (PARAMETERS_DIR / f"{params}.yaml").exists() and Path(params).exists():
        return Path(os.path.relpath(Path(params).resolve(), out.resolve())).as_posix()
    return params or "literature"


# ----------------------------------------------------------------------------------------------
# Tasks (run in the executor's workers; they return texts and never write)
# ----------------------------------------------------------------------------------------------


def _failure_message(job: Job, exc: BaseException) -> str:
    from nbclient.exceptions import CellExecutionError

    kind = type(exc).__name__
    if isinstance(exc, kernel.KernelFault):
        return f"{job.file}: report failed: {one_line(exc)}"
    if "Timeout" in kind or isinstance(exc, TimeoutError):
        return f"{job.file}: report timed out ({kind}: {one_line(exc)})"
    if isinstance(exc, CellExecutionError):
        why = one_line(exc.evalue) or exc.ename
        return f"{job.file}: report failed in the notebook: {exc.ename}: {why}"
    if isinstance(exc, InputError):
        return _file_error(job.file, exc)
    return f"{job.file}: report failed: {kind}: {one_line(exc)}"


def render_report(job: Job, *, params: Params, params_arg: str, quick: bool, timeout_s: float,
                  template: Path, out_dir: Path, model: str = "both") -> tuple[dict, dict]:
    """The result and the texts of ``<slug>.ipynb`` and ``<slug>.json`` for one athlete.

    The model runs here, once; the kernel (working directory ``out_dir``) only draws and shows it,
    with the template's cells of the race models in the result (``model``: paper, cycle, both).
    Raises on any failure.
    """
    import nbformat

    kernel.warm(out_dir)  # the kernel starts and imports while the model runs here
    result = athlete_result(job.setup, params, quick=quick, model=model)
    executors.check_parent()
    nb = notebook.execute(template, {
        "athlete_file": Path(os.path.relpath(Path(job.path).resolve(), out_dir)).as_posix(),
        "params": params_arg, "quick": bool(quick), "result": result,
    }, cwd=out_dir, timeout_s=timeout_s, models=models_of(result))
    back = notebook.result_from_notebook(nb)
    if not isinstance(back, dict) or "athlete" not in back:
        raise RuntimeError(f"the report ran but emitted no result ({notebook.RESULT_MIME} output missing)")
    if canonical(back) != result:
        raise RuntimeError("the report emitted a result that differs from the one it was given")
    notebook.postprocess(nb, job.name or result["athlete"]["name"], template_name=template.name)
    return result, {f"{job.slug}.ipynb": nbformat.writes(nb) + "\n",
                    f"{job.slug}.json": canonical_json(result)}


def report_task(payload) -> Outcome:
    """One athlete report (:func:`render_report`) as an :class:`Outcome`; never raises an Exception."""
    index, job, kw = payload
    try:
        executors.check_parent()
        result, files = render_report(job, **kw)
        executors.check_parent()
    except Exception as exc:  # one line per failure; the sweep goes on
        return Outcome(index, False, _failure_message(job, exc))
    return Outcome(index, True, result=result, files=files)


def grid_task(payload) -> Outcome:
    """One grid point: the athlete result at that point (no notebook)."""
    index, job, kw = payload
    try:
        executors.check_parent()
        result = athlete_result(job.setup, kw["params"], quick=kw["quick"], model=kw["model"])
    except Exception as exc:
        bad = ", ".join(f"{k}={v:g}" for k, v in job.grid_values.items())
        return Outcome(index, False, f"{job.file} ({bad}): {type(exc).__name__}: {one_line(exc)}")
    return Outcome(index, True, result=result)


def _lost(payload, exc) -> Outcome:
    index, job, _ = payload
    return Outcome(index, False, f"{job.file}: the cluster could not run it: {type(exc).__name__}: "
                                 f"{one_line(exc)}")


# ----------------------------------------------------------------------------------------------
# The sweep
# ----------------------------------------------------------------------------------------------


def run(files: list[str], out_dir: str | Path, *, jobs: int = 1, params: str | None = None,
        quick: bool = False, grids: list[str] | None = None, timeout_s: float = DEFAULT_TIMEOUT_S,
        template: str | Path | None = None, progress: bool = True, scheduler: str | None = None,
        model: str = "both", prog: str = "rcmodel sweep", resume: bool = False) -> SweepReport:
    """Run a sweep (see the module docstring); failures are printed as one line each on stderr.

    Raises :class:`InputError` for bad arguments of the sweep (``--out``, ``--jobs``, parameter
    set, grid, template, scheduler, an ``--out`` folder another sweep holds); nothing about one
    athlete raises: it is reported and the others go on.
    """
    if jobs < 1:
        raise InputError(f"--jobs = {jobs}: allowed 1 or more")
    if model not in MODELS:
        raise InputError(f"--model = {str(model)[:40]!r}: allowed {', '.join(MODELS)}")
    p = Params.load(params)
    parsed = parse_grids(list(grids or []))
    if parsed:  # a value outside a field's range is a bad argument, whatever the athlete
        check_values(parsed)
    if parsed and resume:
        raise InputError("--resume: applies to athlete reports, not to --grid")
    tpl = None if parsed else _check_template(template)
    # the executor first: an unreachable scheduler then leaves no --out folder behind
    executor = executors.make_executor(jobs, scheduler)
    try:
        out = check_out_dir(out_dir)
        lock = outlock.acquire(out)
    except (InputError, OSError):
        executors.close(executor)
        raise
    try:
        return _run_locked(files, out, p, params, parsed, tpl, executor=executor, quick=quick,
                           timeout_s=timeout_s, progress=progress, model=model, prog=prog,
                           resume=resume)
    finally:
        lock.release()


def _run_locked(files, out, p, params, parsed, tpl, *, executor, quick, timeout_s, progress, model,
                prog, resume) -> SweepReport:
    """The sweep once its folder is locked (:func:`run`)."""
    say = Progress(0, enabled=False).say   # notes before the progress line
    all_jobs = prepare_jobs(list(files), p)
    for j in all_jobs:  # nothing silent: the fields a file leaves to the paper's dataset
        note = origins.defaults_note(j.setup, j.file) if j.setup is not None else None
        if note:
            say(f"{prog}: note: {note}")
    for note in push_settings.notes(p) if model != "paper" else ():
        say(f"{prog}: note: {note}")
    if parsed:
        return _run_grid(all_jobs, out, parsed, p, executor=executor, quick=quick,
                         progress=progress, prog=prog, model=model)
    kw = {"params": p, "params_arg": _params_argument(params, out), "quick": quick,
          "timeout_s": timeout_s, "template": tpl, "out_dir": out.resolve(), "model": model}
    try:
        return _run_reports(all_jobs, out, p, kw, executor=executor, progress=progress, prog=prog,
                            resume=resume)
    finally:
        kernel.shutdown()  # the kernel of a --jobs 1 run (workers stop theirs when they end)


def _commit(out: Path, outcome: Outcome, job: Job, record: dict | None = None) -> list[Path]:
    """Write one athlete's files (its inputs file, for ``record``, renamed last); a failure to write
    is that athlete's failure."""
    paths = {out / name: text for name, text in outcome.files.items()}
    if record is not None:
        name, text = reuse.inputs_file(job.slug, record, outcome.files)
        paths[out / name] = text
    try:
        commit_files(paths)
    except OSError as exc:
        outcome.ok, outcome.result = False, None
        outcome.message = f"{job.file}: cannot write the report ({exc.strerror or type(exc).__name__})"
        return []
    return list(paths)


def _outcomes(executor, task, payloads, *, bar, prog):
    """Every task's outcome, in the order they finish; after the caller has handled one (it may
    still turn it into a failure, e.g. a report that cannot be written), a failure is said in one
    line and the progress bar ticks."""
    for o in executors.run_all(executor, task, payloads, _lost):
        yield o
        if not o.ok:
            bar.say(f"{prog}: error: {o.message}")
        bar.update(ok=o.ok)


def _run_reports(all_jobs, out, p, kw, *, executor, progress, prog, resume=False) -> SweepReport:
    outcomes: dict[int, Outcome] = {}
    written: list[Path] = []
    records = {i: resume_record(j, kw) for i, j in enumerate(all_jobs) if j.error is None}
    bar = Progress(len(all_jobs), enabled=progress, what="athlete reports", prog=prog)
    reused = 0
    try:
        for i, j in enumerate(all_jobs):
            if j.error is not None:
                outcomes[i] = Outcome(i, False, j.error)
                bar.say(f"{prog}: error: {j.error}")
                bar.update(ok=False, computed=False)
            elif resume and (kept := reuse.reusable(out, j.slug, records[i])) is not None:
                outcomes[i] = Outcome(i, True, result=kept)
                reused += 1
                bar.update(reused=True)
        payloads = [(i, j, kw) for i, j in enumerate(all_jobs) if i not in outcomes]
        for o in _outcomes(executor, report_task, payloads, bar=bar, prog=prog):
            if o.ok:
                written += _commit(out, o, all_jobs[o.index], records[o.index])
            o.files = {}
            outcomes[o.index] = o
    finally:
        bar.close()
    ordered = [outcomes[i] for i in range(len(all_jobs))]
    written += write_summary(all_jobs, ordered, out, p)
    return SweepReport(all_jobs, ordered, written, reused)


def resume_record(job: Job, kw: dict) -> dict:
    """The inputs of one athlete's report (:func:`rcmodel.apps.resume.inputs_record`)."""
    return reuse.inputs_record(job, params=kw["params"], params_arg=kw["params_arg"],
                              quick=kw["quick"], model=kw["model"], template=kw["template"],
                              out_dir=kw["out_dir"])


def write_summary(jobs: list[Job], outcomes: list[Outcome], out: Path, params: Params) -> list[Path]:
    """``summary.csv`` and ``index.md`` (the squad page) of the folder ``out``; returns their paths.

    One row per report in the folder (:func:`rcmodel.apps.resume.reports_in`), whichever sweep
    wrote it, and one per athlete of this sweep that failed with no report there; in the order of
    the reports' file names. A failed athlete with a previous good report keeps its row (from that
    report's result file), marked ``failed: previous report kept``; the failures of this sweep are
    listed on the page.
    """
    failures, status, failed_rows = [], {}, {}
    for j, o in zip(jobs, outcomes, strict=True):
        if o.ok:
            continue
        failures.append(o.message)
        status[j.slug] = "failed: previous report kept"
        failed_rows[j.slug] = {"athlete": j.name or "", "file": Path(j.file).name, "report": "",
                               "status": "failed", "params": params.name}
    found = reuse.reports_in(out)
    rows = []
    for slug in sorted(set(found) | set(failed_rows)):
        if slug not in found:
            rows.append(failed_rows[slug])
            continue
        row = tables.summary_row(found[slug])
        row.update({"report": f"{slug}.ipynb", "status": status.get(slug, "ok")})
        rows.append(row)
    names = sorted({r["params"] for r in rows if r.get("params")}) or [params.name]
    columns = tables.SUMMARY_COLUMNS + [c for c in tables.SPRINT_SUMMARY_COLUMNS
                                        + tables.PUSH_SUMMARY_COLUMNS
                                        if any(c in r for r in rows)]
    grids = sorted(g.name for g in out.glob("*-grid.md"))
    failures = [_ABSOLUTE.sub(r"\2", f) for f in failures]  # no machine paths in the page
    files = {out / "summary.csv": tables.table_csv(rows, columns),
             out / "index.md": markdown.index_md(rows, failures, " and ".join(names), grids)}
    commit_files(files)
    return list(files)


# ----------------------------------------------------------------------------------------------
# Grids
# ----------------------------------------------------------------------------------------------


def _grid_points_of(j: Job, grids: list[Grid]) -> list[Job]:
    return [Job(file=j.file, path=j.path, slug=j.slug, name=j.name, setup=point, grid_values=values)
            for values, point in grid_points(j.setup, grids)]


def _run_grid(all_jobs, out, grids, p, *, executor, quick, progress, prog,
              model="both") -> SweepReport:
    labels = [g.label for g in grids]
    points: list[tuple[int, Job]] = []  # (athlete index, job per point)
    errors: list[Outcome] = []
    for ai, j in enumerate(all_jobs):
        if j.error is None:
            try:
                points += [(ai, pj) for pj in _grid_points_of(j, grids)]
            except InputError as exc:  # a grid value outside the range for this athlete
                j.error = f"{j.file}: {one_line(exc)}"
        if j.error is not None:
            errors.append(Outcome(ai, False, j.error))
    bar = Progress(len(points) + len(errors), enabled=progress, what="grid points", prog=prog)
    results: dict[int, Outcome] = {}
    try:
        for o in errors:
            bar.say(f"{prog}: error: {o.message}")
            bar.update(ok=False, computed=False)
        payloads = [(k, pj, {"params": p, "quick": quick, "model": model})
                    for k, (_, pj) in enumerate(points)]
        for o in _outcomes(executor, grid_task, payloads, bar=bar, prog=prog):
            results[o.index] = o
    finally:
        bar.close()
    written: list[Path] = []
    for ai, j in enumerate(all_jobs):
        mine = [(pj, results[k]) for k, (a, pj) in enumerate(points) if a == ai]
        if not mine or not all(o.ok for _, o in mine):
            continue  # a partial grid is never written over a previous complete one
        rows = [tables.grid_row(pj.grid_values, o.result) for pj, o in mine]
        written += write_grid(j, rows, labels, out, p, quick=quick,
                              specs=list(dict.fromkeys(g.spec for g in grids)), model=model)
    ordered = errors + [results[k] for k in range(len(points))]
    return SweepReport(all_jobs, ordered, written)


def write_grid(job: Job, rows: list[dict], labels: list[str], out: Path, params: Params, *,
               quick: bool = False, specs: list[str] | None = None,
               model: str = "both") -> list[Path]:
    """The grid's table (CSV, JSON, a book page) and figure (Plotly JSON and an HTML div)."""
    import plotly.io as pio

    from rcmodel.figures import renderer
    from rcmodel.figures.grid import grid_figure

    stem = f"{job.slug}-grid"
    fig = grid_figure(rows, labels, title=f"{job.name}: parameter sweep over {', '.join(labels)}")
    # the book's figure rules (the page embeds this div as it is): title clear of the modebar
    fig.update_layout(renderer.clear_of_the_modebar(fig.layout.to_plotly_json()))
    html = pio.to_html(fig, include_plotlyjs=False, include_mathjax=False, full_html=False,
                       default_width="100%", default_height=520, div_id=f"{stem}-figure",
                       validate=False, config=renderer.MODEBAR_CONFIG)
    columns = list(rows[0].keys()) if rows else []
    doc = {"athlete": job.name, "file": Path(job.file).name, "grid": labels,
           "params": params.name, "quick": bool(quick), "rows": rows,
           "rcmodel_version": __version__}
    # the page's table: the grid fields and the result columns that vary, plus the two headline ones
    keep = [c for c in columns if c in labels or c in ("best_v_max_m_s", "best_t_100m_s") or (
        c not in ("athlete", "params") and len({json.dumps(r.get(c)) for r in rows}) > 1)]
    command = " ".join([f"rcmodel sweep {Path(job.file).name}"] + [f"--grid {s}" for s in specs or labels]
                       + (["--quick"] if quick else [])
                       + ([f"--model {model}"] if model != "both" else []))
    files = {
        out / f"{stem}.csv": tables.table_csv(rows, columns),
        out / f"{stem}.json": canonical_json(doc),
        out / f"{stem}-figure.json": json.dumps(json.loads(fig.to_json()), sort_keys=True) + "\n",
        out / f"{stem}-figure.html": html + "\n",
        out / f"{stem}.md": markdown.grid_md(job.name, rows, keep,
                                             [[tables.cell(r.get(c)) for c in keep] for r in rows],
                                             params.name, stem, command),
    }
    commit_files(files)
    return list(files)


# ----------------------------------------------------------------------------------------------
# Command line (``rcmodel sweep``; the parser lives in cli.py)
# ----------------------------------------------------------------------------------------------


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")


def main(args) -> int:
    """Entry point of ``rcmodel sweep``: 0 all good, 1 some run failed, 2 bad arguments, 130 interrupted."""
    previous = None
    try:
        previous = signal.signal(signal.SIGTERM, _raise_interrupt)
    except ValueError:  # not the main thread
        previous = None
    try:
        report = run(args.files, args.out, jobs=args.jobs, params=args.params, quick=args.quick,
                     grids=args.grid, timeout_s=args.timeout, template=args.template,
                     progress=not args.no_progress, scheduler=getattr(args, "scheduler", None),
                     model=getattr(args, "model", "both"), resume=getattr(args, "resume", False))
    except KeyboardInterrupt:
        print("rcmodel sweep: interrupted; no report was left half-written or replaced",
              file=sys.stderr)
        return 130
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
    ok = sum(o.ok for o in report.outcomes)
    kept = f" ({report.reused} reused, inputs unchanged)" if getattr(args, "resume", False) else ""
    print(f"rcmodel sweep: {ok} of {len(report.outcomes)} runs succeeded{kept}; files in {args.out}")
    return report.exit_status
