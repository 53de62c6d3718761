"""book/_ext/nbcache.py: the notebook cache's key, the book's notebooks, their parallel execution."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]


sys.path.insert(0, str(ROOT / "book" / "_ext"))   # spawn workers get this path too
import nbcache  # noqa: E402


def test_book_notebooks_are_the_toc_ipynb_pages_without_the_athlete_reports():
    listed = re.findall(r"^\s*(?:-\s*)?(?:root|file):\s*(\S+)\s*$",
                        (ROOT / "_toc.yml").read_text(encoding="utf-8"), flags=re.M)
    expected = [ROOT / f"{name}.ipynb" for name in listed
                if (ROOT / f"{name}.ipynb").is_file() and not name.startswith("book/athletes/")]
    got = nbcache.book_notebooks()
    assert got == expected
    assert ROOT / "book" / "reproduction.ipynb" in got
    assert not any("athletes" in p.parts for p in got)


def test_inputs_key_follows_the_package_and_data_not_bytecode(tmp_path):
    (tmp_path / "src" / "pkg" / "__pycache__").mkdir(parents=True)
    (tmp_path / "data").mkdir()
    (tmp_path / "src" / "pkg" / "a.py").write_text("x = 1\n")
    (tmp_path / "data" / "d.yaml").write_text("v: 1\n")
    key = nbcache.inputs_key(tmp_path)
    (tmp_path / "src" / "pkg" / "__pycache__" / "a.cpython-311.pyc").write_bytes(b"\0")
    assert nbcache.inputs_key(tmp_path) == key
    (tmp_path / "data" / "d.yaml").write_text("v: 2\n")
    assert nbcache.inputs_key(tmp_path) != key


def _notebook(path: Path, source: str) -> None:
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(source)])
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    nbformat.write(nb, path)


@pytest.mark.slow
def test_execute_caches_what_succeeds_and_leaves_a_failure_to_the_build(tmp_path):
    from jupyter_cache import get_cache

    (tmp_path / "book").mkdir()
    (tmp_path / "_toc.yml").write_text("format: jb-book\nroot: book/intro\nchapters:\n"
                                       "  - file: book/good\n  - file: book/bad\n")
    (tmp_path / "_config.yml").write_text("execute:\n  timeout: 60\n")
    (tmp_path / "book" / "intro.md").write_text("# Intro\n")
    _notebook(tmp_path / "book" / "good.ipynb", "import os\nprint(os.path.basename(os.getcwd()))")
    _notebook(tmp_path / "book" / "bad.ipynb", "1 / 0")
    build = tmp_path / "_build"
    text = nbcache.execute(build, jobs=2, root=tmp_path)
    assert "1 of 2 notebooks executed and cached" in text and "book/bad.ipynb" in text
    cache = get_cache(build / ".jupyter_cache")
    good = nbformat.read(tmp_path / "book" / "good.ipynb", as_version=4)
    _, merged = cache.merge_match_into_notebook(good)   # what myst-nb's cache mode looks up
    assert merged.cells[0].outputs[0]["text"] == "book\n"   # ran in the notebook's folder
    with pytest.raises(KeyError):
        cache.match_cache_notebook(nbformat.read(tmp_path / "book" / "bad.ipynb", as_version=4))
    again = nbcache.execute(build, jobs=2, root=tmp_path)   # the cached one is not run again
    assert again.startswith("0 of 1 notebooks") and again.endswith("left to the build: book/bad.ipynb")
