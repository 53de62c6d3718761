"""Soak: ``rcmodel sweep`` of a squad of generated athletes, locally and on a Dask cluster.

A squad of :data:`N_LARGE` athletes (copies of the paper's athlete with other names, body masses
and pushrim diameters) is swept with ``--jobs 2`` and on a local ``dask.distributed`` cluster of
two one-thread workers, with the quick search grids and the paper's models (:data:`MODEL`); the
memory of the whole process tree (the sweep, its workers, their report kernels; for Dask also the
cluster) is sampled every
:data:`SAMPLE_S` seconds (psutil when installed, else ``/proc``). References, timed in the same
run: the same sweeps of the first :data:`N_SMALL` athletes. Figures and targets:

* memory flat in the number of athletes: peak tree memory of the large sweep at most
  :data:`MEMORY_RATIO` x that of the small one;
* time linear: within the large sweep, the pace of its second half of reports (time between
  report commits, from their files' mtimes) at most :data:`TIME_RATIO` x that of its first half,
  and its wall time per athlete at most :data:`TIME_RATIO` x the small sweep's (which carries the
  same fixed start-up: processes, workers, kernels, so it is the slower per athlete);
* none lost: every athlete has its report, its result and its inputs file, one summary row each,
  exit 0;
* the same bytes: the Dask sweep's per-athlete files equal the local sweep's, and those equal
  one-by-one sweeps (``rcmodel sweep ONE.yaml``) of :data:`N_SINGLE` athletes.

Prints the figures; exits 1 on a miss. Heavy (several minutes on 2 cores): run it as
``flock /tmp/rcmodel-heavy.lock .venv/bin/python benchmarks/bench_soak.py`` on a shared machine.
"""

from __future__ import annotations

import csv
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
N_LARGE, N_SMALL, N_SINGLE = 100, 10, 3
#: The paper's models alone: the soak measures the batch (memory, pace, loss, bytes), not the
#: models, and the push-recovery model would make it about twice as long.
MODEL = "paper"
MEMORY_RATIO, TIME_RATIO = 1.25, 1.25
SAMPLE_S = 0.25


def _tree_rss_bytes(pid: int) -> int:
    """Resident memory of ``pid`` and all its descendants [bytes]."""
    try:
        import psutil
    except ImportError:
        psutil = None
    if psutil is not None:
        try:
            root = psutil.Process(pid)
            procs = [root, *root.children(recursive=True)]
        except psutil.NoSuchProcess:
            return 0
        total = 0
        for p in procs:
            try:
                total += p.memory_info().rss
            except psutil.NoSuchProcess:
                pass
        return total
    total, todo, page = 0, [pid], os.sysconf("SC_PAGE_SIZE")
    while todo:   # the tree through each thread's list of children (Linux 3.5 and later)
        p = todo.pop()
        try:
            total += int(Path(f"/proc/{p}/statm").read_text().split()[1]) * page
            for task in Path(f"/proc/{p}/task").iterdir():
                todo += [int(c) for c in (task / "children").read_text().split()]
        except (OSError, IndexError, ValueError):
            pass
    return total


class Sampler:
    """Peak and samples of a process tree's memory, in a thread, until :meth:`stop`."""

    def __init__(self, pid: int):
        self.pid, self.samples, self._stop = pid, [], threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        while not self._stop.is_set():
            self.samples.append(_tree_rss_bytes(self.pid))
            self._stop.wait(SAMPLE_S)

    def stop(self) -> tuple[float, float]:
        """Peak and mean of the second half of the run [MiB]."""
        self._stop.set()
        self.thread.join()
        s = self.samples or [0]
        late = s[len(s) // 2:]
        return max(s) / 2**20, sum(late) / len(late) / 2**20


def make_squad(folder: Path, n: int) -> list[Path]:
    base = yaml.safe_load((ROOT / "data" / "athletes" / "paper.yaml").read_text(encoding="utf-8"))
    folder.mkdir(parents=True, exist_ok=True)
    files = []
    for k in range(n):
        data = {**base, "name": f"Soak athlete {k:03d}",
                "athlete": {**base["athlete"], "body_mass_kg": 50.0 + (k % 25)},
                "chair": {**base["chair"], "pushrim_diameter_mm": 330.0 + 10 * (k % 9)}}
        path = folder / f"a{k:03d}.yaml"
        path.write_text(yaml.safe_dump(data, allow_unicode=True, sort_keys=False), encoding="utf-8")
        files.append(path)
    return files


def sweep(files: list[Path], out: Path, *, cwd: Path, jobs: int = 2, scheduler: str | None = None,
          tree_of: int | None = None) -> dict:
    """One ``rcmodel sweep`` (quick grids): wall time, memory, exit status, stderr."""
    cmd = [sys.executable, "-m", "rcmodel.apps.cli", "sweep", *(str(f.relative_to(cwd)) for f in files),
           "--out", str(out.relative_to(cwd)), "--quick", "--no-progress", "--model", MODEL]
    cmd += ["--scheduler", scheduler] if scheduler else ["--jobs", str(jobs)]
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    sampler = Sampler(tree_of if tree_of is not None else proc.pid)
    stdout, stderr = proc.communicate()
    wall_s = time.perf_counter() - t0
    peak, late = sampler.stop()
    return {"wall_s": wall_s, "per_athlete_s": wall_s / len(files), "peak_mib": peak,
            "late_mib": late, "rc": proc.returncode, "stderr": stderr, "stdout": stdout,
            "n": len(files), "out": out}


def athlete_files(out: Path, slugs: list[str]) -> dict[str, bytes]:
    names = [f"{s}{ext}" for s in slugs for ext in (".ipynb", ".json", ".inputs.json")]
    return {n: (out / n).read_bytes() if (out / n).is_file() else b"" for n in names}


def differing(a: dict[str, bytes], b: dict[str, bytes]) -> list[str]:
    """Names whose bytes differ between two :func:`athlete_files` (over ``a``'s names)."""
    return [n for n in a if a[n] != b.get(n) or not a[n]]


def pace_ratio(out: Path) -> float:
    """Seconds per report in the second half of a sweep over those in its first half (the
    reports' commit times); 1 for a sweep whose pace holds, above 1 for one that slows down."""
    t = sorted(p.stat().st_mtime for p in out.glob("*.ipynb"))
    half = len(t) // 2
    first, second = (t[half - 1] - t[0]) / (half - 1), (t[-1] - t[half]) / (len(t) - half - 1)
    return second / first if first > 0 else float("inf")


def lost(run: dict, slugs: list[str]) -> list[str]:
    missing = [n for n, data in athlete_files(run["out"], slugs).items() if not data]
    with open(run["out"] / "summary.csv", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    if len(rows) != len(slugs) or any(r["status"] != "ok" for r in rows):
        missing.append(f"summary.csv: {len(rows)} rows, {sum(r['status'] == 'ok' for r in rows)} ok")
    return missing


def main() -> int:
    ok = True
    with tempfile.TemporaryDirectory(prefix="bench_soak.") as tmp:
        tmp = Path(tmp)
        files = make_squad(tmp / "athletes", N_LARGE)
        slugs = [f"soak-athlete-{k:03d}" for k in range(N_LARGE)]
        runs = {"local-small": sweep(files[:N_SMALL], tmp / "local-small", cwd=tmp),
                "local-large": sweep(files, tmp / "local-large", cwd=tmp)}
        try:
            from distributed import LocalCluster
        except ImportError:
            LocalCluster = None
            print("bench_soak: dask.distributed not installed: no cluster run")
        if LocalCluster is not None:
            with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                              dashboard_address=None) as cluster:
                for name, part in (("dask-small", files[:N_SMALL]), ("dask-large", files)):
                    runs[name] = sweep(part, tmp / name, cwd=tmp, scheduler=cluster.scheduler_address,
                                       tree_of=os.getpid())
        picks = [0, N_LARGE // 2, N_LARGE - 1][:N_SINGLE]
        singles = {}
        for k in picks:
            one = sweep([files[k]], tmp / f"single-{k:03d}", cwd=tmp, jobs=1)
            ok &= one["rc"] == 0
            singles.update(athlete_files(one["out"], [slugs[k]]))

        print(f"soak: {N_LARGE} generated athletes (quick grids); references: the first {N_SMALL}, "
              "in the same run")
        for kind in ("local", "dask"):
            small, large = runs.get(f"{kind}-small"), runs.get(f"{kind}-large")
            if small is None:
                continue
            where = "--jobs 2" if kind == "local" else "Dask LocalCluster, 2 workers x 1 thread"
            for r, n in ((small, N_SMALL), (large, N_LARGE)):
                missing = lost(r, slugs[:n])
                ok &= r["rc"] == 0 and not missing
                print(f"  {kind} {n:3d} athletes ({where}): {r['wall_s']:7.1f} s = "
                      f"{r['per_athlete_s']:.2f} s per athlete; peak memory {r['peak_mib']:7.1f} MiB, "
                      f"second-half mean {r['late_mib']:7.1f} MiB; exit {r['rc']}; "
                      f"lost {len(missing)}{': ' + ', '.join(missing[:5]) if missing else ''}")
                if r["rc"] != 0:
                    print("    stderr: " + r["stderr"][-1500:].replace("\n", "\n    "))
            mem, per = large["peak_mib"] / small["peak_mib"], large["per_athlete_s"] / small["per_athlete_s"]
            pace = pace_ratio(large["out"])
            mem_ok, time_ok = mem <= MEMORY_RATIO, per <= TIME_RATIO and pace <= TIME_RATIO
            ok &= mem_ok and time_ok
            print(f"  {kind}: pace of the {N_LARGE}-athlete sweep, second half / first half of its "
                  f"reports = {pace:.2f} (target <= {TIME_RATIO}: "
                  f"{'met' if pace <= TIME_RATIO else 'MISSED'})")
            print(f"  {kind}: peak memory {N_LARGE} / {N_SMALL} athletes = {mem:.2f} (target <= "
                  f"{MEMORY_RATIO}: {'met' if mem_ok else 'MISSED'}); time per athlete "
                  f"{N_LARGE} / {N_SMALL} = {per:.2f} (target <= {TIME_RATIO}: "
                  f"{'met' if time_ok else 'MISSED'})")
        local = athlete_files(runs["local-large"]["out"], slugs)
        checks = [(f"{N_SINGLE} one-by-one sweeps == the {N_LARGE}-athlete sweep", differing(singles, local)),
                  (f"{N_SMALL}-athlete sweep == its athletes in the {N_LARGE}",
                   differing(athlete_files(runs["local-small"]["out"], slugs[:N_SMALL]), local))]
        if "dask-large" in runs:
            checks.append((f"Dask sweep == local sweep, all {N_LARGE} athletes",
                           differing(athlete_files(runs["dask-large"]["out"], slugs), local)))
        for what, bad in checks:
            ok &= not bad
            print(f"  bytes (.ipynb, .json, .inputs.json): {what}: "
                  f"{'yes' if not bad else 'NO: ' + ', '.join(bad[:6])}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
