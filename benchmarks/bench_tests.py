"""Benchmark: the test suite's wall time (issue "Fast where users wait", item 3).

Times, in this run:

* the unit tests (``make unit``: ``-m "not slow and not book and not browser"`` on both cores),
  target <= 60 s;
* ``make test`` on a fresh clone of the committed ``HEAD`` (its own ``.venv`` from the warm pip
  cache, the sweep, the book built once, the browser tests), target <= 8 min; skipped with
  ``--no-clone``. Uncommitted changes are not in the clone.

Reference, timed in the same run: the plain float64 vectorised bisection over the paper's 2 mm
grid (``bench_longdist.bisection_map``), a fixed piece of model work. The targets are ratios to
it: the issue's 60 s and 8 min on this 2-core machine, divided by the reference's time there
when the machine is idle (:data:`REFERENCE_IDLE_S`), so that a loaded or throttled machine (the
load average is printed) shows as a slower reference rather than as a slower suite. The wall
times are printed beside them, with the issue's absolute figures. Exits 1 if a ratio target is
missed or a run fails.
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
#: The reference on this machine when idle [s] (bench_longdist runs at load average <= 1.5:
#: 12.47, 12.55 s): the ratio targets are the issue's seconds over it.
REFERENCE_IDLE_S = 12.5
UNIT_TARGET_RATIO = UNIT_TARGET_S / REFERENCE_IDLE_S          # 4.8
MAKE_TEST_TARGET_RATIO = MAKE_TEST_TARGET_S / REFERENCE_IDLE_S  # 38.4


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
    print(f"  (idle: {REFERENCE_IDLE_S:g} s; this machine runs at "
          f"{REFERENCE_IDLE_S / ref:.0%} of its idle speed)")
    ok = True

    def verdict(wall, target_s, ratio_target):
        ratio = wall / ref
        return (f"= {ratio:.2f} x reference, target <= {ratio_target:.1f} x: "
                f"{'met' if ratio <= ratio_target else 'MISSED'} (wall {wall:.0f} s; the issue's "
                f"{target_s:.0f} s on the idle machine: "
                f"{'within' if wall <= target_s else 'over'})"), ratio <= ratio_target

    wall, rc, tail = timed(["make", "--no-print-directory", "unit"], ROOT)
    text, met = verdict(wall, UNIT_TARGET_S, UNIT_TARGET_RATIO)
    print(f"unit tests (make unit, both cores): {wall:.1f} s {text} (exit {rc})")
    if rc != 0:
        print(tail)
    ok = ok and rc == 0 and met
    if "--no-clone" in argv:
        print("make test on a fresh clone: skipped (--no-clone)")
    else:
        with tempfile.TemporaryDirectory(prefix="bench_tests.") as tmp:
            clone = Path(tmp) / "rcmodel"
            subprocess.run(["git", "clone", "--quiet", str(ROOT), str(clone)], check=True)
            env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "PYTHONPATH")}
            wall, rc, tail = timed(["make", "test"], clone, env)
            shutil.rmtree(clone / ".venv", ignore_errors=True)
        text, met = verdict(wall, MAKE_TEST_TARGET_S, MAKE_TEST_TARGET_RATIO)
        met = met and rc == 0
        print(f"make test on a fresh clone of HEAD (warm pip cache): {wall / 60:.1f} min {text} "
              f"(exit {rc})")
        if rc != 0:
            print(tail)
        ok = ok and met
    print("targets met" if ok else "TARGET MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
