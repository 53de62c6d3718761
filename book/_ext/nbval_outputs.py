"""The outputs that ``pytest --nbval-lax`` compares: stored in the notebooks for their headline cells only.

The book's notebooks (and the athlete-report template) are kept in git without outputs: the book
build executes them (jupyter-cache). ``pytest --nbval-lax`` executes each notebook again and
compares the cells that nbval is told to check (tag ``nbval-check-output``) with the outputs
stored in the notebook; a cell stored unexecuted (no ``execution_count``) is not compared. So the
checked cells, and only they, carry their executed outputs in git: the headline numbers of each
page (rounded, no timings, no paths), printed by small cells tagged
``remove-cell`` + ``nbval-check-output``.

Usage::

    python book/_ext/nbval_outputs.py store [NOTEBOOK ...]    # execute, keep the checked outputs
    python book/_ext/nbval_outputs.py prepare-report OUT.ipynb   # the template, for nbval

``store``
    Executes each notebook (default: every book page of ``_toc.yml`` and the report template that
    has a checked cell), two at a time, each in its own folder as the book build does, the template
    through papermill with :func:`report_parameters`; then, in the notebook as it is on disk at that
    moment, gives every checked cell the outputs and execution count of its execution (matched by
    cell id; a cell whose source changed meanwhile is an error) and clears the outputs of every
    other code cell. Run it after a change of the model moved a headline number, look at the diff
    (``git diff book/ src/rcmodel/report/``), and commit it with the change that moved it.
``prepare-report``
    Writes the report template with :func:`report_parameters` injected by papermill (papermill's
    ``--prepare-only``: nothing is executed, the stored outputs stay), which ``make nbval`` then
    gives to ``pytest --nbval-lax``: the template is tested as ``rcmodel sweep`` runs it, through
    papermill's parameters, with the athlete file shipped in the package.

Which cells are checked is nbval's own decision (its tag and comment markers, read with
:mod:`nbval.plugin`'s functions), so this script and ``pytest --nbval-lax`` cannot disagree.
"""

from __future__ import annotations

import re
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parent))

import nbcache  # noqa: E402  (book/_ext is not a package)

#: The athlete-report template (package data).
TEMPLATE = ROOT / "src" / "rcmodel" / "report" / "athlete_report.ipynb"
#: Notebooks executed at once (this machine has 2 cores).
JOBS = 2


def report_parameters() -> dict:
    """The report's parameters under test: the paper's athlete file shipped in the package (an
    absolute path: nbval starts the kernel in the prepared copy's folder), full search grids."""
    from rcmodel.inputs import config

    return {"athlete_file": str(config.ATHLETES_DIR / "paper.yaml"), "params": "literature",
            "quick": False}


def checked(cell) -> bool:
    """True when ``pytest --nbval-lax`` compares this cell's outputs (nbval's markers)."""
    from nbval.plugin import find_comment_markers, find_metadata_tags

    if cell.get("cell_type") != "code":
        return False
    options = dict(find_metadata_tags(cell.get("metadata", {})))
    options.update(find_comment_markers(cell.get("source", "")))
    return bool(options.get("check")) and not options.get("skip")


def notebooks() -> list[Path]:
    """The book's executed pages and the report template, those with a checked cell."""
    import nbformat

    out = []
    for path in [*nbcache.book_notebooks(ROOT), TEMPLATE]:
        if any(checked(c) for c in nbformat.read(path, as_version=4).cells):
            out.append(path)
    return out


def prepare_report(out: Path) -> Path:
    """The template with :func:`report_parameters` injected by papermill (nothing executed)."""
    import papermill as pm

    out.parent.mkdir(parents=True, exist_ok=True)
    pm.execute_notebook(str(TEMPLATE), str(out), parameters=report_parameters(),
                        prepare_only=True, kernel_name="python3", progress_bar=False)
    return out


def _execute(path: str) -> tuple[str, str | None, str]:
    """Execute one notebook in its folder; returns (path, executed notebook as JSON or None, error)."""
    import nbformat

    try:
        if Path(path) == TEMPLATE:
            import papermill as pm

            with tempfile.TemporaryDirectory(prefix="rcmodel-nbval-") as tmp:
                out = Path(tmp) / TEMPLATE.name
                pm.execute_notebook(str(TEMPLATE), str(out), parameters=report_parameters(),
                                    kernel_name="python3", cwd=tmp, progress_bar=False)
                nb = nbformat.read(out, as_version=4)
        else:
            import yaml
            from nbclient import NotebookClient

            nb = nbformat.read(path, as_version=4)
            config = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))
            timeout_s = int((config.get("execute") or {}).get("timeout", 30))   # as the book's
            NotebookClient(nb, timeout=timeout_s, kernel_name=nb.metadata["kernelspec"]["name"],
                           resources={"metadata": {"path": str(Path(path).parent)}},
                           extra_arguments=["--IPKernelApp.log_level=CRITICAL"]).execute()
    except Exception as exc:  # noqa: BLE001  (reported per notebook, the others still stored)
        last = re.sub(r"\x1b\[[0-9;]*m", "", (str(exc).strip().splitlines() or [""])[-1])
        return path, None, f"{type(exc).__name__}: {last}"
    return path, nbformat.writes(nb), ""


def keep_checked_outputs(source, executed) -> list[str]:
    """Give ``source``'s checked cells the outputs of ``executed`` (same cell id, same source) and
    clear the other code cells' outputs; returns what changed. Raises ValueError when a checked
    cell is missing from the execution, changed since, or raised."""
    run = {c.get("id"): c for c in executed.cells if c.cell_type == "code"}
    changes = []
    for cell in source.cells:
        if cell.cell_type != "code":
            continue
        if checked(cell):
            got = run.get(cell.get("id"))
            if got is None or got.source != cell.source:
                raise ValueError(f"checked cell {cell.get('id')!r} changed since it was executed: "
                                 "run store again")
            if any(o.get("output_type") == "error" for o in got.outputs):
                raise ValueError(f"checked cell {cell.get('id')!r} raised")
            if not got.outputs:
                raise ValueError(f"checked cell {cell.get('id')!r} has no output to compare")
            if cell.outputs != got.outputs or cell.execution_count != got.execution_count:
                changes.append(cell.get("id"))
            cell.outputs, cell.execution_count = got.outputs, got.execution_count
        elif cell.outputs or cell.execution_count is not None:
            cell.outputs, cell.execution_count = [], None
            changes.append(f"{cell.get('id')} (cleared)")
    return changes


def store(paths: list[Path]) -> tuple[str, bool]:
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    import nbformat

    paths = [p.resolve() for p in paths] or notebooks()
    lines, ok = [], True
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(min(JOBS, len(paths)), mp_context=ctx) as pool:
        for path, text, error in pool.map(_execute, [str(p) for p in paths]):
            name = Path(path).relative_to(ROOT).as_posix()
            if text is None:
                lines.append(f"{name}: execution failed, left as it was ({error})")
                ok = False
                continue
            source = nbformat.read(path, as_version=4)   # as it is now (others edit the book too)
            try:
                changes = keep_checked_outputs(source, nbformat.reads(text, as_version=4))
            except ValueError as exc:
                lines.append(f"{name}: {exc}; left as it was")
                ok = False
                continue
            if changes:
                nbformat.write(source, path)
            lines.append(f"{name}: " + (f"stored {', '.join(changes)}" if changes else "unchanged"))
    return "\n".join(lines), ok


def main(argv: list[str]) -> int:
    if argv[:1] == ["store"]:
        text, ok = store([Path(a) for a in argv[1:]])
        print(text)
        return 0 if ok else 1
    if argv[:1] == ["prepare-report"] and len(argv) == 2:
        out = prepare_report(Path(argv[1]))
        print(f"nbval_outputs: {TEMPLATE.name} with the packaged athlete's parameters in {out}")
        return 0
    print("usage: python book/_ext/nbval_outputs.py store [NOTEBOOK ...] | prepare-report OUT.ipynb",
          file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
