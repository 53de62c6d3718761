"""The book's notebooks under nbval, and their published copies.

``make nbval`` (part of ``make test``) runs ``pytest --nbval-lax`` over every book notebook and the
athlete-report template, prepared by papermill with the packaged athlete
(``book/_ext/nbval_outputs.py prepare-report``): nbval executes each notebook and compares the
cells tagged ``nbval-check-output``, each page's headline numbers, with the outputs stored in the
notebook (``book/_ext/nbval_outputs.py store`` writes them). This module checks what nbval does not:

* the stored side of that comparison: every checked cell carries an execution count and outputs
  (nbval skips a checked cell stored unexecuted, silently), rounded numbers, no error, no machine
  path; the headline cells are there; every other code cell is stored without outputs;
* that a stored headline nbval compares is a test that fails when the number changes (slow: one
  kernel);
* the template's preparation: papermill injects the packaged athlete after the parameters cell
  and keeps the stored outputs;
* the published copies in ``_build/jupyter_execute`` (marked ``book``, after a build): each holds
  the same code cells as its source notebook, and none of its cells raised.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
EXECUTED = ROOT / "_build" / "jupyter_execute"

sys.path.insert(0, str(ROOT / "book" / "_ext"))
import nbcache  # noqa: E402
import nbval_outputs  # noqa: E402

#: The headline cells by notebook (cell ids): v_max at the paper's shoulder, t_100m at the paper's
#: pelvis, the reproduction score, the push-recovery rhythm, the seat answer, and the report's
#: long-distance and sprint tables.
HEADLINES = {
    "book/energy.ipynb": {"headline-v-max"},
    "book/sprint.ipynb": {"headline-t-100m"},
    "book/reproduction.ipynb": {"headline-score"},
    "book/beyond.ipynb": {"headline-push-rhythm"},
    "book/seat.ipynb": {"headline-seat"},
    "src/rcmodel/report/athlete_report.ipynb": {"5ae51e5f", "54984956"},
}
#: A number with more than three decimals: not rounded for a stable comparison.
UNROUNDED = re.compile(r"\d\.\d{4,}")


def _all_notebooks() -> list[Path]:
    return [*nbcache.book_notebooks(), nbval_outputs.TEMPLATE]


def _texts(outputs) -> list[str]:
    out = []
    for o in outputs:
        values = [o.get("text", "")] + list(o.get("data", {}).values())
        out += ["".join(v) if isinstance(v, list) else v for v in values if isinstance(v, (str, list))]
    return out


def test_the_headline_notebooks_are_book_pages():
    pages = {p.relative_to(ROOT).as_posix() for p in _all_notebooks()}
    assert set(HEADLINES) <= pages


@pytest.mark.parametrize("path", _all_notebooks(), ids=lambda p: p.name)
def test_checked_cells_store_their_outputs_and_no_other_cell_does(path):
    nb = nbformat.read(path, as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code"]
    checked = {c.get("id") for c in code if nbval_outputs.checked(c)}
    assert HEADLINES.get(path.relative_to(ROOT).as_posix(), set()) <= checked
    for cell in code:
        if cell.get("id") not in checked:
            assert not cell.outputs and cell.execution_count is None, (
                f"{path.name} cell {cell.get('id')}: outputs stored outside a checked cell")
            continue
        where = f"{path.name} cell {cell.get('id')}"
        assert cell.execution_count is not None and cell.outputs, (
            f"{where} is checked but stored unexecuted (nbval would skip it): run "
            "`python book/_ext/nbval_outputs.py store`")
        assert not any(o.get("output_type") == "error" for o in cell.outputs), where
        for text in _texts(cell.outputs):
            assert str(ROOT) not in text and "/tmp/" not in text, f"{where}: a machine path"
            assert not UNROUNDED.search(text), f"{where}: {UNROUNDED.search(text)[0]} is not rounded"


def _nb(*cells):
    nb = nbformat.v4.new_notebook()
    nb.cells = list(cells)
    return nb


def _code(source, cell_id, tags=(), outputs=(), count=None):
    cell = nbformat.v4.new_code_cell(source, id=cell_id, execution_count=count)
    cell.metadata["tags"] = list(tags)
    cell.outputs = [nbformat.v4.new_output("stream", name="stdout", text=t) for t in outputs]
    return cell


def test_store_keeps_the_checked_outputs_only():
    source = _nb(_code("print(1)", "a", outputs=["old\n"], count=4),
                 _code("print(2)", "b", tags=["nbval-check-output"]),
                 _code("# NBVAL_CHECK_OUTPUT\nprint(3)", "c"))
    executed = _nb(_code("print(1)", "a", outputs=["1\n"], count=1),
                   _code("print(2)", "b", tags=["nbval-check-output"], outputs=["2\n"], count=2),
                   _code("# NBVAL_CHECK_OUTPUT\nprint(3)", "c", outputs=["3\n"], count=3))
    changes = nbval_outputs.keep_checked_outputs(source, executed)
    a, b, c = source.cells
    assert (a.outputs, a.execution_count) == ([], None)
    assert (b.outputs[0]["text"], b.execution_count) == ("2\n", 2)
    assert (c.outputs[0]["text"], c.execution_count) == ("3\n", 3)
    assert changes == ["a (cleared)", "b", "c"]
    assert nbval_outputs.keep_checked_outputs(source, executed) == []


def test_store_refuses_a_checked_cell_changed_since_it_ran_or_that_raised():
    source = _nb(_code("print(2)", "b", tags=["nbval-check-output"]))
    with pytest.raises(ValueError, match="changed since"):
        nbval_outputs.keep_checked_outputs(source, _nb(_code("print(3)", "b", outputs=["3\n"], count=1)))
    raised = _code("print(2)", "b", count=1)
    raised.outputs = [nbformat.v4.new_output("error", ename="E", evalue="x", traceback=[])]
    with pytest.raises(ValueError, match="raised"):
        nbval_outputs.keep_checked_outputs(source, _nb(raised))
    skipped = _nb(_code("print(2)", "b", tags=["nbval-check-output", "nbval-skip"]))
    assert not nbval_outputs.checked(skipped.cells[0])


def test_the_report_template_is_prepared_with_the_packaged_athlete(tmp_path):
    out = nbval_outputs.prepare_report(tmp_path / "report.ipynb")
    nb, tpl = nbformat.read(out, as_version=4), nbformat.read(nbval_outputs.TEMPLATE, as_version=4)
    tags = [c.metadata.get("tags", []) for c in nb.cells]
    at = next(i for i, t in enumerate(tags) if "parameters" in t)
    assert "injected-parameters" in tags[at + 1]
    athlete = Path(nbval_outputs.report_parameters()["athlete_file"])
    assert athlete.is_file() and athlete.name == "paper.yaml"
    assert f'athlete_file = "{athlete}"' in nb.cells[at + 1].source
    stored = {c.id: c.outputs for c in tpl.cells if nbval_outputs.checked(c)}
    assert stored and stored == {c.id: c.outputs for c in nb.cells if c.id in stored}


@pytest.mark.slow
def test_nbval_fails_when_a_stored_headline_number_changes(tmp_path):
    """The mechanism end to end: a cell stored by ``store`` passes nbval-lax, one digit off fails."""
    from nbclient import NotebookClient

    path = tmp_path / "headline.ipynb"
    nb = _nb(_code("v_m_s = 2 ** 0.5 * 5", "setup"),
             _code('print(f"v: {v_m_s:.2f} m/s")', "headline", tags=["nbval-check-output"]))
    executed = nbformat.reads(nbformat.writes(nb), as_version=4)
    NotebookClient(executed, timeout=60, kernel_name="python3").execute()
    nbval_outputs.keep_checked_outputs(nb, executed)
    assert nb.cells[1].outputs[0]["text"] == "v: 7.07 m/s\n"

    def nbval():
        nbformat.write(nb, path)
        return subprocess.run([sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-q",
                               "--nbval-lax", str(path)], cwd=tmp_path, capture_output=True, text=True)

    assert nbval().returncode == 0
    nb.cells[1].outputs[0]["text"] = "v: 7.08 m/s\n"
    run = nbval()
    assert run.returncode == 1 and "Cell outputs differ" in run.stdout, run.stdout[-2000:]


def _toc_notebooks() -> list[str]:
    return [p.relative_to(ROOT).with_suffix("").as_posix() for p in nbcache.book_notebooks()]


@pytest.mark.book
@pytest.mark.parametrize("name", _toc_notebooks())
def test_published_copy_is_an_execution_of_its_source(name):
    executed = EXECUTED / f"{name}.ipynb"
    if not executed.is_file():
        pytest.fail(f"{executed.relative_to(ROOT)} does not exist: build the book first "
                    "(`make nbtest` builds it, then runs this test)", pytrace=False)
    src = [c for c in nbformat.read(ROOT / f"{name}.ipynb", as_version=4).cells if c.cell_type == "code"]
    run = [c for c in nbformat.read(executed, as_version=4).cells if c.cell_type == "code"]
    assert [c.source for c in run] == [c.source for c in src], (
        f"{executed.name} is not an execution of the current {name}.ipynb")
    for i, (s, r) in enumerate(zip(src, run, strict=True)):
        errors = [o for o in r.get("outputs", []) if o.get("output_type") == "error"]
        if errors and "raises-exception" not in s.metadata.get("tags", []):
            pytest.fail(f"{name}.ipynb code cell {i}: {errors[0].get('ename')}: "
                        f"{errors[0].get('evalue')}", pytrace=False)
