"""Stamps that make an unchanged ``make book`` a no-op: the grid sweep and the site build are
skipped when nothing they read has changed.

Usage (the Makefile's book targets)::

    python book/_ext/buildstamp.py fresh STAGE [WORD...]   # exit 0: up to date (skip), 1: rebuild
    python book/_ext/buildstamp.py write STAGE [WORD...]   # after the stage succeeded

``STAGE`` is one of:

``grid``
    the parameter grid's pages in ``book/athletes`` (the first line of ``make sweep``; the athlete
    reports themselves are kept by ``rcmodel sweep --resume``, which does not cover a grid). Its
    key hashes what the sweep reads: ``src/`` (the package and the report template), ``data/``,
    ``requirements.txt`` and ``pyproject.toml`` (the pinned stack) -- :func:`nbcache.inputs_key`
    -- plus the ``WORD`` s (the grid's command-line arguments, so a changed grid reruns it). The
    stamp lives in ``book/athletes/.grid.key``, which ``nbcache.py clear-stale`` removes with the
    reports.
``site``
    the HTML in ``_build/html`` (``make book-build``). Its key adds every file of ``book/`` (the
    pages, the extension, the athlete reports), ``_config.yml`` and ``_toc.yml``; the stamp lives
    in ``_build/.site.key``.

``fresh`` answers 1 when the stamp is missing, differs, or the stage's output is gone. Each command
prints one line.
"""

from __future__ import annotations

import hashlib
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import nbcache  # noqa: E402 - the folder is put on the path just above

ROOT = nbcache.ROOT
SITE_INPUTS = ("book", "_config.yml", "_toc.yml")
#: stage -> (stamp file, a file that must exist for the stage's output to count as there)
STAGES = {
    "grid": (Path("book/athletes/.grid.key"), Path("book/athletes/index.md")),
    "site": (Path("_build/.site.key"), Path("_build/html/index.html")),
}


def _tree_hash(h, root: Path, names) -> None:
    for name in names:
        path = root / name
        files = [path] if path.is_file() else sorted(p for p in path.rglob("*") if p.is_file())
        for p in files:
            rel = p.relative_to(root)
            if nbcache.SKIP_PARTS.intersection(rel.parts) or p.suffix == ".pyc" or p.name.endswith(".key"):
                continue
            h.update(rel.as_posix().encode() + b"\0")
            h.update(hashlib.sha256(p.read_bytes()).digest())


def key(stage: str, words: list[str], root: Path = ROOT) -> str:
    """The stage's key: the package, data and stack (:func:`nbcache.inputs_key`), the words, and
    for ``site`` the book's own files."""
    h = hashlib.sha256(nbcache.inputs_key(root).encode())
    h.update("\0".join(words).encode())
    if stage == "site":
        _tree_hash(h, root, SITE_INPUTS)
    return h.hexdigest()


def fresh(stage: str, words: list[str], root: Path = ROOT) -> bool:
    stamp, output = (root / p for p in STAGES[stage])
    if not (stamp.is_file() and output.is_file()):
        return False
    return stamp.read_text(encoding="utf-8").strip() == key(stage, words, root)


def write(stage: str, words: list[str], root: Path = ROOT) -> str:
    stamp = root / STAGES[stage][0]
    stamp.parent.mkdir(parents=True, exist_ok=True)
    k = key(stage, words, root)
    stamp.write_text(k + "\n", encoding="utf-8")
    return k


def main(argv: list[str]) -> int:
    if len(argv) < 2 or argv[0] not in ("fresh", "write") or argv[1] not in STAGES:
        print(f"usage: python book/_ext/buildstamp.py fresh|write {'|'.join(STAGES)} [WORD...]",
              file=sys.stderr)
        return 2
    command, stage, words = argv[0], argv[1], argv[2:]
    if command == "write":
        print(f"buildstamp: {stage} stamped ({write(stage, words)[:12]})")
        return 0
    if fresh(stage, words):
        print(f"buildstamp: {stage} inputs unchanged: skipped")
        return 0
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
