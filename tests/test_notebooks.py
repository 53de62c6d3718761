"""Output checks of the book's notebooks, on the copies the book build executed and publishes.

The book build (``make site-test`` / ``make nbtest`` / ``make book``) executes every notebook
once, through jupyter-cache, renders the pages from the executed notebooks and writes them to
``_build/jupyter_execute`` (``book/_ext/nbcache.py materialise`` copies the cached outputs there).
This module checks those copies instead of executing the notebooks a second time. For each
notebook of ``_toc.yml`` in ``book/``:

* the executed copy exists and holds the same code cells as the source notebook (it is not a
  leftover of an older version);
* no cell raised (an ``error`` output), except cells tagged ``raises-exception``;
* every cell tagged ``nbval-check-output`` (or with a ``# NBVAL_CHECK_OUTPUT`` comment) has the
  outputs stored in the source notebook, compared as ``pytest --nbval-lax`` does: per output key
  and MIME type, in order, consecutive streams joined, ignoring metadata, execution counts,
  tracebacks, images and widget views; cells tagged ``nbval-skip`` are not compared.

The checks of the executed copies are marked ``book``; run them after a build with
``.venv/bin/python -m pytest -m book tests/test_notebooks.py``.
"""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
EXECUTED = ROOT / "_build" / "jupyter_execute"
#: Output keys and MIME types nbval does not compare (nbval 0.11 ``IPyNbFile.skip_compare``).
SKIP_COMPARE = {"metadata", "traceback", "prompt_number", "output_type", "name", "execution_count",
                "application/vnd.jupyter.widget-view+json", "image/png", "image/jpeg"}


def _toc_files(node) -> list[str]:
    out = []
    if isinstance(node, dict):
        if isinstance(node.get("file"), str):
            out.append(node["file"])
        for value in node.values():
            out += _toc_files(value)
    elif isinstance(node, list):
        for value in node:
            out += _toc_files(value)
    return out


def _notebooks() -> list[str]:
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text(encoding="utf-8"))
    names = [toc["root"], *_toc_files(toc)]
    return sorted({n for n in names if (ROOT / f"{n}.ipynb").is_file()})


def _source(cell) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else src


def _tags(cell) -> set[str]:
    return set(cell.get("metadata", {}).get("tags", []))


def _checked(cell) -> bool:
    return "nbval-check-output" in _tags(cell) or "# NBVAL_CHECK_OUTPUT" in _source(cell)


def _text(value) -> str:
    return "".join(value) if isinstance(value, list) else value


def comparable(outputs) -> dict:
    """nbval's view of a cell's outputs: {key or MIME type: [values in order]}."""
    merged = []
    for out in outputs:   # consecutive outputs of one stream are joined, as nbval does
        if (out.get("output_type") == "stream" and merged
                and merged[-1].get("output_type") == "stream"
                and merged[-1].get("name") == out.get("name")):
            merged[-1] = {**merged[-1], "text": _text(merged[-1]["text"]) + _text(out["text"])}
        else:
            merged.append(out)
    flat = defaultdict(list)
    for out in merged:
        for key, value in out.items():
            if key in SKIP_COMPARE:
                continue
            if key == "data":
                for mime, data in value.items():
                    if mime not in SKIP_COMPARE:
                        flat[mime].append(_text(data))
            else:
                flat[key].append(_text(value))
    return dict(flat)


def _load(path: Path):
    return json.loads(path.read_text(encoding="utf-8"))


def test_every_book_notebook_is_in_the_toc_check():
    assert len(_notebooks()) >= 5, "expected the book's notebooks in _toc.yml"


@pytest.mark.book
@pytest.mark.parametrize("name", _notebooks())
def test_executed_notebook_matches_its_source(name):
    executed = EXECUTED / f"{name}.ipynb"
    if not executed.is_file():
        pytest.fail(f"{executed.relative_to(ROOT)} does not exist: build the book first "
                    "(`make nbtest` builds it, then runs this test)", pytrace=False)
    src_cells = [c for c in _load(ROOT / f"{name}.ipynb")["cells"] if c["cell_type"] == "code"]
    run_cells = [c for c in _load(executed)["cells"] if c["cell_type"] == "code"]
    assert [_source(c) for c in run_cells] == [_source(c) for c in src_cells], (
        f"{executed.name} is not an execution of the current {name}.ipynb")
    for i, (src, run) in enumerate(zip(src_cells, run_cells, strict=True)):
        errors = [o for o in run.get("outputs", []) if o.get("output_type") == "error"]
        if errors and "raises-exception" not in _tags(src):
            pytest.fail(f"{name}.ipynb code cell {i}: {errors[0].get('ename')}: "
                        f"{errors[0].get('evalue')}", pytrace=False)
        if _checked(src) and "nbval-skip" not in _tags(src):
            assert comparable(run.get("outputs", [])) == comparable(src.get("outputs", [])), (
                f"{name}.ipynb code cell {i} (nbval-check-output): the executed output differs "
                "from the one stored in the notebook")


def test_comparison_follows_nbval():
    """Streams join, metadata and counts are ignored, a changed number is a difference."""
    a = [{"output_type": "stream", "name": "stdout", "text": "v = 8."},
         {"output_type": "stream", "name": "stdout", "text": "88\n"},
         {"output_type": "execute_result", "execution_count": 3, "metadata": {"x": 1},
          "data": {"text/plain": "1.5", "image/png": "AAAA"}}]
    b = [{"output_type": "stream", "name": "stdout", "text": ["v = 8.88\n"]},
         {"output_type": "execute_result", "execution_count": 9, "metadata": {},
          "data": {"text/plain": ["1.5"], "image/png": "BBBB"}}]
    assert comparable(a) == comparable(b)
    b[1]["data"]["text/plain"] = "1.6"
    assert comparable(a) != comparable(b)
