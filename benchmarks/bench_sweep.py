"""Benchmark: one full athlete report, and ``rcmodel sweep`` of four athletes with ``--jobs 2``.

Full reports: the paper's 20 mm then 2 mm search grids and the continuous refinement, for the
shoulder and for the pelvis, each executed by papermill in its own kernel, written into a
temporary folder, exactly as ``make sweep`` does into ``book/athletes``.

Reference, timed in the same run: the model alone, :func:`rcmodel.studies.athlete.athlete_result`
for the paper's athlete in this process (the work a report cannot avoid). Figures:

* one report (``rcmodel sweep paper.yaml``, the whole process) -- target <= 10 s on the 2-core
  development machine, i.e. at most :data:`REPORT_RATIO` x the reference;
* four athletes with ``--jobs 2`` -- target <= 25 s there, at most :data:`SWEEP_RATIO` x the
  reference;
* the same results: the report's result file equals the reference's result, number for number.

Prints the figures; exits 1 if a ratio target is missed, a run fails or a result differs.
"""

from __future__ import annotations

import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from rcmodel.inputs.config import load
from rcmodel.io import canonical
from rcmodel.studies.athlete import athlete_result

ROOT = Path(__file__).resolve().parents[1]
#: The issue's targets on the 2-core machine [s].
REPORT_TARGET_S, SWEEP_TARGET_S = 10.0, 25.0
#: Ratio targets against the model alone (there about 4.5 s for the paper's athlete).
REPORT_RATIO, SWEEP_RATIO = 2.2, 5.5


def _children_cpu_s() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def sweep(files: list[str], out: str, jobs: int) -> tuple[float, float, subprocess.CompletedProcess]:
    """Wall time and CPU time (the sweep, its workers and kernels) of one ``rcmodel sweep``."""
    t0, c0 = time.perf_counter(), _children_cpu_s()
    run = subprocess.run([sys.executable, "-m", "rcmodel.apps.cli", "sweep", *files, "--out", out,
                          "--jobs", str(jobs), "--no-progress"], cwd=ROOT, capture_output=True,
                         text=True)
    return time.perf_counter() - t0, _children_cpu_s() - c0, run


def main() -> int:
    files = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "data" / "athletes").glob("*.yaml"))
    if len(files) < 4:
        print(f"bench_sweep: expected at least 4 athlete files, found {len(files)}")
        return 1
    files = files[:4]
    paper = "data/athletes/paper.yaml"
    setup, params = load(ROOT / paper, None)
    t0, c0 = time.perf_counter(), time.process_time()
    reference = athlete_result(setup, params)
    model_s, model_cpu_s = time.perf_counter() - t0, time.process_time() - c0
    ok = True
    with tempfile.TemporaryDirectory(prefix="bench_sweep.") as tmp:
        report_s, report_cpu_s, run = sweep([paper], f"{tmp}/one", 1)
        ok &= run.returncode == 0
        same = ok and canonical(json.loads(next(Path(f"{tmp}/one").glob("*.json")).read_text())) \
            == reference
        sweep_s, sweep_cpu_s, run4 = sweep(files, f"{tmp}/four", 2)
        ok &= run4.returncode == 0 and len(list(Path(f"{tmp}/four").glob("*.ipynb"))) == 4
    r_report, r_sweep = report_s / model_s, sweep_s / model_s

    def verdict(value, target):
        return "met" if value <= target else "MISSED"

    print(f"reference: the model alone for the paper's athlete (full grids), in process: {model_s:.2f} s")
    print(f"one full athlete report (rcmodel sweep, 1 athlete): {report_s:.1f} s = {r_report:.2f} x "
          f"the reference; ratio target <= {REPORT_RATIO}: {verdict(r_report, REPORT_RATIO)}; "
          f"<= {REPORT_TARGET_S:.0f} s: {verdict(report_s, REPORT_TARGET_S)}")
    print(f"sweep of 4 athletes (--jobs 2): {sweep_s:.1f} s = {r_sweep:.2f} x the reference; ratio "
          f"target <= {SWEEP_RATIO}: {verdict(r_sweep, SWEEP_RATIO)}; <= {SWEEP_TARGET_S:.0f} s: "
          f"{verdict(sweep_s, SWEEP_TARGET_S)}")
    print(f"CPU time (load-independent): model {model_cpu_s:.1f} s; report {report_cpu_s:.1f} s = "
          f"{report_cpu_s / model_cpu_s:.2f} x; 4-athlete sweep {sweep_cpu_s:.1f} s = "
          f"{sweep_cpu_s / model_cpu_s:.2f} x (on 2 idle cores about {sweep_cpu_s / 2:.1f} s wall)")
    print(f"report's result file == the model's result in process: {'yes' if same else 'NO'}")
    if not ok:
        print(f"bench_sweep: a sweep failed:\n{run.stderr}\n{run4.stderr}")
    return 0 if ok and same and r_report <= REPORT_RATIO and r_sweep <= SWEEP_RATIO else 1


if __name__ == "__main__":
    sys.exit(main())
