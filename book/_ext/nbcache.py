"""The book's notebook execution cache (jupyter-cache, ``execute_notebooks: cache``): its key and
its executed notebooks.

Usage (the Makefile's book targets run both)::

    python book/_ext/nbcache.py clear-stale [BUILD_DIR]   # before jupyter-book build
    python book/_ext/nbcache.py execute [BUILD_DIR]       # then (optional, 2 at a time)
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
``execute``
    jupyter-book runs the notebooks it finds missing from the cache one after the other, one
    kernel at a time. This executes them beforehand, :data:`JOBS` at a time (processes), exactly
    as myst-nb's cache mode would (:func:`jupyter_cache.executors.utils.single_nb_execution` in the
    notebook's folder, the ``execute.timeout`` of ``_config.yml``, errors not allowed) and stores
    each success in the cache, where the build then finds it. The pages are the ``.ipynb`` files
    of ``_toc.yml`` minus ``execute.exclude_patterns``. A notebook that fails is not stored and
    not reported here: the build executes it again and fails with its own error message, so the
    build stays the one judge of the book.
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
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
INPUTS = ("src", "data", "requirements.txt", "pyproject.toml")
SKIP_PARTS = {"__pycache__", ".ipynb_checkpoints"}
#: What an input change invalidates, relative to the build folder (then the repository root).
STALE_IN_BUILD = (".jupyter_cache", "jupyter_execute", ".doctrees", "html")
STALE_IN_ROOT = ("book/athletes",)
#: Notebooks ``execute`` runs at once (this machine has 2 cores; each kernel also uses threads).
JOBS = 2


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


def _execute_config(root: Path) -> dict:
    """The ``execute`` section of ``_config.yml`` (what myst-nb reads as its execution options)."""
    import yaml

    config = yaml.safe_load((root / "_config.yml").read_text(encoding="utf-8"))
    return config.get("execute") or {}


def book_notebooks(root: Path = ROOT) -> list[Path]:
    """The ``.ipynb`` pages of ``_toc.yml`` that the book executes (``execute.exclude_patterns``
    of ``_config.yml`` left out), in the order of the table of contents."""
    from pathlib import PurePosixPath

    import yaml

    toc = yaml.safe_load((root / "_toc.yml").read_text(encoding="utf-8"))
    excluded = _execute_config(root).get("exclude_patterns") or []
    files: list[str] = []

    def walk(node):
        if isinstance(node, dict):
            for key in ("root", "file"):
                if isinstance(node.get(key), str):
                    files.append(node[key])
            for value in node.values():
                if isinstance(value, (dict, list)):
                    walk(value)
        elif isinstance(node, list):
            for item in node:
                walk(item)

    walk(toc)
    pages = []
    for name in files:
        path = root / f"{name}.ipynb"
        rel = PurePosixPath(path.relative_to(root).as_posix())
        if path.is_file() and not any(rel.match(pat) for pat in excluded) and path not in pages:
            pages.append(path)
    return pages


def _execute_one(path: str, timeout_s: int):
    """Run one notebook as myst-nb's cache mode does; returns (path, executed nb or None, seconds)."""
    import nbformat
    from jupyter_cache.executors.utils import single_nb_execution

    nb = nbformat.read(path, as_version=4)
    result = single_nb_execution(nb, cwd=str(Path(path).parent), timeout=timeout_s,
                                 allow_errors=False, meta_override=True,
                                 extra_arguments=["--IPKernelApp.log_level=CRITICAL"])
    return path, (None if result.err is not None else result.nb), result.time


def execute(build: Path, jobs: int = JOBS, root: Path = ROOT) -> str:
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    import nbformat
    from jupyter_cache import get_cache
    from jupyter_cache.base import CacheBundleIn

    timeout_s = int(_execute_config(root).get("timeout", 30))
    cache = get_cache(build / ".jupyter_cache")
    todo = []
    for path in book_notebooks(root):
        try:
            cache.match_cache_notebook(nbformat.read(path, as_version=4))
        except KeyError:
            todo.append(path)
    if not todo:
        return "every notebook is in the cache already"
    stored, failed, started = [], [], time.perf_counter()
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(min(jobs, len(todo)), mp_context=ctx) as pool:
        futures = [pool.submit(_execute_one, str(p), timeout_s) for p in todo]
        for future in as_completed(futures):
            path, nb, seconds = future.result()
            name = Path(path).relative_to(root).as_posix()
            if nb is None:
                failed.append(name)
                continue
            record = cache.add_nb_to_project(path)
            cache.cache_notebook_bundle(CacheBundleIn(nb, record.uri,
                                                      data={"execution_seconds": seconds}),
                                        check_validity=False, overwrite=True)
            stored.append(name)
    text = (f"{len(stored)} of {len(todo)} notebooks executed and cached in "
            f"{time.perf_counter() - started:.0f} s, {min(jobs, len(todo))} at a time")
    if failed:
        text += f"; failed, left to the build: {', '.join(failed)}"
    return text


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
    commands = {"clear-stale": clear_stale, "execute": execute, "materialise": materialise}
    if not argv or argv[0] not in commands or len(argv) > 2:
        print(f"usage: python book/_ext/nbcache.py {{{'|'.join(commands)}}} [BUILD_DIR]",
              file=sys.stderr)
        return 2
    build = ROOT / (argv[1] if len(argv) > 1 else "_build")
    print(f"nbcache {argv[0]}: {commands[argv[0]](build)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
