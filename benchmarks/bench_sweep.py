"""Benchmark: ``rcmodel sweep`` over the four athletes of ``data/athletes/`` with ``--jobs 2``.

Full reports (the paper's 20 mm then 2 mm search grids and the continuous refinement, for the
shoulder and for the pelvis), each executed by papermill in its own kernel, written into a
temporary folder, exactly as ``make sweep`` does into ``book/athletes``.

Target (issue "Batch reruns"): <= 60 s wall on this 2-core machine. Prints the figures; exits 1
if the target is missed or a run fails.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET_S = 60.0


def main() -> int:
    files = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "data" / "athletes").glob("*.yaml"))
    if len(files) < 4:
        print(f"bench_sweep: expected at least 4 athlete files, found {len(files)}")
        return 1
    files = files[:4]
    with tempfile.TemporaryDirectory(prefix="bench_sweep.") as out:
        t0 = time.perf_counter()
        run = subprocess.run([sys.executable, "-m", "rcmodel.apps.cli", "sweep", *files, "--out", out,
                              "--jobs", "2", "--no-progress"], cwd=ROOT, capture_output=True,
                             text=True)
        wall = time.perf_counter() - t0
        reports = sorted(p.name for p in Path(out).glob("*.ipynb"))
    ok = run.returncode == 0 and len(reports) == len(files)
    print(f"sweep of {len(files)} athletes (--jobs 2, full search grids): {wall:.1f} s wall, "
          f"{wall / len(files):.1f} s per report; target <= {TARGET_S:.0f} s: "
          f"{'met' if wall <= TARGET_S else 'MISSED'}")
    print(f"reports: {', '.join(reports)}")
    if not ok:
        print(f"bench_sweep: the sweep failed (exit {run.returncode}):\n{run.stderr}")
    return 0 if ok and wall <= TARGET_S else 1


if __name__ == "__main__":
    sys.exit(main())
