"""book/_ext/buildstamp.py: an unchanged book is a no-op, any input change rebuilds."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

EXT = Path(__file__).resolve().parents[1] / "book" / "_ext"


@pytest.fixture(scope="module")
def bs():
    sys.path.insert(0, str(EXT))
    try:
        spec = importlib.util.spec_from_file_location("buildstamp", EXT / "buildstamp.py")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    finally:
        sys.path.remove(str(EXT))
    return module


@pytest.fixture
def root(tmp_path):
    for name, text in {"src/rcmodel/a.py": "x = 1\n", "data/athletes/p.yaml": "name: p\n",
                       "requirements.txt": "numpy\n", "pyproject.toml": "[project]\n",
                       "book/intro.md": "# Intro\n", "book/athletes/index.md": "# Squad\n",
                       "_config.yml": "title: t\n", "_toc.yml": "root: book/intro\n",
                       "_build/html/index.html": "<html></html>\n"}.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    return tmp_path


def test_site_stamp_skips_only_an_unchanged_book(bs, root):
    assert not bs.fresh("site", [], root)          # never built
    bs.write("site", [], root)
    assert bs.fresh("site", [], root)
    (root / "book" / "_ext").mkdir()
    (root / "book" / "_ext" / "__pycache__").mkdir()
    (root / "book" / "_ext" / "__pycache__" / "x.pyc").write_bytes(b"\0")
    assert bs.fresh("site", [], root)              # byte-code is not an input
    for changed in ("book/intro.md", "src/rcmodel/a.py", "data/athletes/p.yaml", "_toc.yml",
                    "requirements.txt", "book/athletes/index.md"):
        path = root / changed
        old = path.read_text()
        path.write_text(old + "more\n")
        assert not bs.fresh("site", [], root), changed
        path.write_text(old)
        assert bs.fresh("site", [], root), changed
    (root / "_build" / "html" / "index.html").unlink()
    assert not bs.fresh("site", [], root)          # the output is gone


def test_grid_stamp_follows_its_arguments(bs, root):
    bs.write("grid", ["paper.yaml --grid chair.mass_kg=9,10"], root)
    assert bs.fresh("grid", ["paper.yaml --grid chair.mass_kg=9,10"], root)
    assert not bs.fresh("grid", ["paper.yaml --grid chair.mass_kg=9,11"], root)
    assert bs.main(["fresh", "nothing"]) == 2
