"""Benchmark: the test suite's wall time (issue "Fast where users wait", item 3).

Times, in this run:

* the unit tests (``make unit``: ``-m "not slow and not book and not browser"``), target <= 60 s;
* ``make test`` on a fresh clone of the committed ``HEAD`` (its own ``.venv`` from the warm pip
  cache, the sweep, the book built once, the browser tests), target <= 8 min; skipped with
  ``--no-clone``. Uncommitted changes are not in the clone.

Reference, timed in the same run: the plain float64 vectorised bisection over the paper's 2 mm
grid (``bench_longdist.bisection_map``), a fixed piece of model work; every figure is also given
as a multiple of it, so a loaded machine (the load average is printed) shows as a slower
reference rather than as a slower suite. Exits 1 if a target is missed or a run fails.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from bench_longdist import bisection_map
from rcmodel.inputs.config import load
from rcmodel.model.search import grid_mm

ROOT = Path(__file__).resolve().parents[1]
UNIT_TARGET_S = 60.0
MAKE_TEST_TARGET_S = 8 * 60.0


def reference_s() -> float:
    """Wall time of the float64 bisection over the 2 mm grid [s]."""
    setup, params = load()
    yy, xx = np.meshgrid(grid_mm(200, 500, 2), grid_mm(-100, 200, 2), indexing="ij")
    t0 = time.perf_counter()
    bisection_map(setup, params, xx / 1000, yy / 1000)
    return time.perf_counter() - t0


def timed(cmd, cwd, env=None) -> tuple[float, int, str]:
    t0 = time.perf_counter()
    run = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    tail = "\n".join((run.stdout + run.stderr).strip().splitlines()[-5:])
    return time.perf_counter() - t0, run.returncode, tail


def main(argv: list[str]) -> int:
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    ref = reference_s()
    print(f"reference: float64 bisection over the 2 mm grid {ref:.1f} s")
    pytest = [sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-q"]
    ok = True
    wall, rc, tail = timed([*pytest, "-m", "not slow and not book and not browser"], ROOT)
    print(f"unit tests: {wall:.1f} s = {wall / ref:.2f} x reference (exit {rc}); target <= "
          f"{UNIT_TARGET_S:.0f} s: {'met' if wall <= UNIT_TARGET_S else 'MISSED'}")
    if rc != 0:
        print(tail)
    ok = ok and rc == 0 and wall <= UNIT_TARGET_S
    if "--no-clone" in argv:
        print("make test on a fresh clone: skipped (--no-clone)")
    else:
        with tempfile.TemporaryDirectory(prefix="bench_tests.") as tmp:
            clone = Path(tmp) / "rcmodel"
            subprocess.run(["git", "clone", "--quiet", str(ROOT), str(clone)], check=True)
            env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "PYTHONPATH")}
            wall, rc, tail = timed(["make", "test"], clone, env)
            shutil.rmtree(clone / ".venv", ignore_errors=True)
        met = rc == 0 and wall <= MAKE_TEST_TARGET_S
        print(f"make test on a fresh clone of HEAD (warm pip cache): {wall / 60:.1f} min = "
              f"{wall / ref:.1f} x reference (exit {rc}); target <= "
              f"{MAKE_TEST_TARGET_S / 60:.0f} min: {'met' if met else 'MISSED'}")
        if rc != 0:
            print(tail)
        ok = ok and met
    print("targets met" if ok else "TARGET MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
