"""The book's notebook execution cache (jupyter-cache, ``execute_notebooks: cache``): its key and
its executed notebooks.

Usage (the Makefile's book targets run both)::

    python book/_ext/nbcache.py clear-stale [BUILD_DIR]   # before jupyter-book build
    python book/_ext/nbcache.py materialise [BUILD_DIR]   # after it (BUILD_DIR default _build)

``clear-stale``
    jupyter-cache keys each executed notebook on its code cells only, so a change in ``src/`` or
    ``data/`` would otherwise publish outputs computed by the old code. The key here hashes every
    file of ``src/`` (without ``__pycache__``, ``*.pyc``, ``*.egg-info``), ``data/``,
    ``requirements.txt`` and ``pyproject.toml``; when it differs from the one kept in
    ``BUILD_DIR/.jupyter_cache.key`` (or that file is missing) the notebook cache, the executed
    notebooks, Sphinx's doctrees, the HTML and the athlete reports (``book/athletes``, made by
    ``make sweep``) are removed and the new key is written. CI caches the key file together with
    ``BUILD_DIR/.jupyter_cache``.
``materialise``
    myst-nb 1.4 writes ``BUILD_DIR/jupyter_execute/<page>.ipynb`` from the notebook as read, so
    for a notebook taken from the cache that copy has no outputs although the page shows them.
    This rewrites each such copy with the executed notebook from the cache (what the page was
    rendered from), for ``book/_ext/check_site.py`` and ``tests/test_notebooks.py``.

Each command prints one line saying what it did.
"""

from __future__ import annotations

import hashlib
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
INPUTS = ("src", "data", "requirements.txt", "pyproject.toml")
SKIP_PARTS = {"__pycache__", ".ipynb_checkpoints"}
#: What an input change invalidates, relative to the build folder (then the repository root).
STALE_IN_BUILD = (".jupyter_cache", "jupyter_execute", ".doctrees", "html")
STALE_IN_ROOT = ("book/athletes",)


def _files(root: Path):
    for name in INPUTS:
        path = root / name
        if path.is_file():
            yield path
        elif path.is_dir():
            for p in sorted(path.rglob("*")):
                rel = p.relative_to(root)
                if (p.is_file() and not SKIP_PARTS.intersection(rel.parts)
                        and not any(part.endswith(".egg-info") for part in rel.parts)
                        and p.suffix != ".pyc"):
                    yield p


def inputs_key(root: Path = ROOT) -> str:
    """SHA-256 over the relative paths and contents of the inputs the notebooks depend on."""
    h = hashlib.sha256()
    for p in _files(root):
        h.update(p.relative_to(root).as_posix().encode() + b"\0")
        h.update(hashlib.sha256(p.read_bytes()).digest())
    return h.hexdigest()


def clear_stale(build: Path) -> str:
    key_file = build / ".jupyter_cache.key"
    key = inputs_key()
    old = key_file.read_text(encoding="utf-8").strip() if key_file.is_file() else None
    if old == key:
        return f"package and data unchanged ({key[:12]}): notebook cache kept"
    for path in [build / p for p in STALE_IN_BUILD] + [ROOT / p for p in STALE_IN_ROOT]:
        shutil.rmtree(path, ignore_errors=True)
    build.mkdir(parents=True, exist_ok=True)
    key_file.write_text(key + "\n", encoding="utf-8")
    why = "no key yet" if old is None else "package or data changed"
    return (f"{why} ({key[:12]}): cleared the notebook cache, executed notebooks, doctrees, "
            "HTML and athlete reports")


def materialise(build: Path) -> str:
    import nbformat
    from jupyter_cache import get_cache

    executed = build / "jupyter_execute"
    cache_dir = build / ".jupyter_cache"
    if not (executed.is_dir() and cache_dir.is_dir()):
        return f"no {executed} or {cache_dir}: nothing to do"
    cache = get_cache(cache_dir)
    written = 0
    for copy in sorted(executed.rglob("*.ipynb")):
        source = ROOT / copy.relative_to(executed)
        if not source.is_file():
            continue
        try:
            _, merged = cache.merge_match_into_notebook(nbformat.read(source, as_version=4))
        except KeyError:   # not executed through the cache (excluded, e.g. book/athletes)
            continue
        nbformat.write(merged, copy)
        written += 1
    return f"{written} executed notebooks written from the cache into {executed}"


def main(argv: list[str]) -> int:
    commands = {"clear-stale": clear_stale, "materialise": materialise}
    if not argv or argv[0] not in commands or len(argv) > 2:
        print(f"usage: python book/_ext/nbcache.py {{{'|'.join(commands)}}} [BUILD_DIR]",
              file=sys.stderr)
        return 2
    build = ROOT / (argv[1] if len(argv) > 1 else "_build")
    print(f"nbcache {argv[0]}: {commands[argv[0]](build)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
