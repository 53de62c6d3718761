"""The faults of issue 27 with real report kernels and real concurrent sweeps (slow).

* a report kernel killed (SIGKILL) before or during its report is retried once in a fresh kernel;
  killed again, or hung (SIGSTOP) past the timeout twice, the athlete fails with one line naming
  it and the cause, and nothing else reaches stderr (no ``atexit`` traceback from nbclient);
* a second sweep into a folder another sweep is writing is one line and exit 2 naming the holder,
  and the folder's summary, squad page and reports agree;
* ``--resume`` with real reports: one athlete changed among three is the only one computed.

The fast versions (reports faked, lock and progress units) are ``tests/test_sweep_faults.py``.
"""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest

from rcmodel.report import notebook
from test_sweep import athlete_file
from test_sweep_processes import _descendants

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(not sys.platform.startswith("linux"), reason="uses /proc")]


def _marking_template(folder: Path, *, sleep_s: float = 3.0, wait_for: str | None = None) -> Path:
    """The report template with a cell that writes ``kernel-<pid>`` into ``folder``, then sleeps
    (or waits for the file ``wait_for`` in ``folder``)."""
    nb = nbformat.read(notebook.TEMPLATE, as_version=4)
    code = (f"import os, pathlib, time\nfolder = pathlib.Path({str(folder)!r})\n"
            "(folder / f'kernel-{os.getpid()}').write_text('1')\n")
    if wait_for:
        code += (f"deadline = time.monotonic() + 120\nwhile not (folder / {wait_for!r}).exists() "
                 "and time.monotonic() < deadline:\n    time.sleep(0.1)\n")
    else:
        code += f"time.sleep({sleep_s})\n"
    nb.cells.insert(len(nb.cells) - 1, nbformat.v4.new_code_cell(code))
    path = folder / "marking.ipynb"
    nbformat.write(nb, path)
    return path


def _start(args, cwd: Path) -> subprocess.Popen:
    env = {**os.environ, "PYTHONIOENCODING": "utf-8"}
    return subprocess.Popen([sys.executable, "-m", "rcmodel.apps.cli", "sweep", *map(str, args)],
                            cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)


def _kernels_of(pid: int) -> list[int]:
    found = []
    for p in _descendants(pid):
        try:
            cmd = Path(f"/proc/{p}/cmdline").read_bytes()
        except OSError:
            continue
        if b"ipykernel" in cmd:
            found.append(p)
    return found


def _marked(folder: Path) -> list[int]:
    return sorted(int(p.name.split("-")[1]) for p in folder.glob("kernel-*"))


def _run_and_signal(tmp_path, *, sig, times: int, when: str, timeout_s: float = 60):
    """A one-athlete sweep whose first ``times`` report kernels get ``sig``: ``when`` "cell" (in
    the marking cell) or "start" (as soon as the kernel exists, while the model runs)."""
    athlete_file(tmp_path, "ann", "Ann")
    template = _marking_template(tmp_path)
    out = tmp_path / "out"
    proc = _start(["ann.yaml", "--out", out, "--quick", "--no-progress", "--template", template,
                   "--timeout", timeout_s], tmp_path)
    hit: list[int] = []
    deadline = time.monotonic() + 400
    while proc.poll() is None and time.monotonic() < deadline:
        seen = _kernels_of(proc.pid) if when == "start" else _marked(tmp_path)
        for pid in seen:
            if pid not in hit and len(hit) < times:
                os.kill(pid, sig)
                hit.append(pid)
        time.sleep(0.05)
    stdout, stderr = proc.communicate(timeout=60)
    return proc.returncode, stdout, stderr, hit, out


def test_a_kernel_killed_while_the_model_runs_is_replaced_and_the_report_made(tmp_path):
    rc, stdout, stderr, hit, out = _run_and_signal(tmp_path, sig=signal.SIGKILL, times=1,
                                                   when="start")
    assert len(hit) == 1
    assert rc == 0 and stderr == "", stderr
    assert (out / "ann.ipynb").is_file() and (out / "ann.json").is_file()


def test_a_kernel_killed_mid_report_is_retried_in_a_fresh_kernel(tmp_path):
    rc, stdout, stderr, hit, out = _run_and_signal(tmp_path, sig=signal.SIGKILL, times=1,
                                                   when="cell")
    assert rc == 0 and stderr == "", stderr
    assert len(hit) == 1 and len(_marked(tmp_path)) == 2   # the retry ran in another kernel
    nb = nbformat.read(out / "ann.ipynb", as_version=4)
    assert notebook.result_from_notebook(nb)["athlete"]["name"] == "Ann"


@pytest.mark.parametrize("sig, timeout_s, cause", [
    (signal.SIGKILL, 120, "the report kernel died"),
    (signal.SIGSTOP, 10, "the report kernel gave no reply within 10 s")], ids=["killed", "hung"])
def test_a_kernel_that_dies_or_hangs_twice_is_one_line_and_nothing_else(tmp_path, sig, timeout_s,
                                                                        cause):
    rc, stdout, stderr, hit, out = _run_and_signal(tmp_path, sig=sig, times=2, when="cell",
                                                   timeout_s=timeout_s)
    assert rc == 1, stderr
    assert len(hit) == 2
    lines = stderr.splitlines()
    assert len(lines) == 1, stderr   # no "Exception ignored in atexit callback", no traceback
    assert lines[0].startswith("rcmodel sweep: error: ann.yaml: report failed: " + cause)
    assert "in 2 tries, the later in a fresh kernel" in lines[0]
    assert not (out / "ann.ipynb").exists()
    with open(out / "summary.csv", encoding="utf-8") as fh:
        assert [r["status"] for r in csv.DictReader(fh)] == ["failed"]
    for pid in hit:   # the stopped or killed kernels are gone, not left behind
        state = Path(f"/proc/{pid}/stat").read_text().split()[2] if Path(f"/proc/{pid}").exists() \
            else "gone"
        assert state in ("gone", "Z"), (pid, state)


def test_two_concurrent_sweeps_one_folder_the_second_is_refused_naming_the_first(tmp_path):
    athlete_file(tmp_path, "ann", "Ann")
    athlete_file(tmp_path, "bob", "Bob")
    template = _marking_template(tmp_path, wait_for="go")
    out = tmp_path / "out"
    first = _start(["ann.yaml", "--out", out, "--quick", "--no-progress", "--template", template],
                   tmp_path)
    deadline = time.monotonic() + 300
    while not _marked(tmp_path) and first.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)
    assert _marked(tmp_path), first.communicate(timeout=60)
    second = _start(["bob.yaml", "--out", out, "--quick", "--no-progress"], tmp_path)
    _, err2 = second.communicate(timeout=300)
    (tmp_path / "go").write_text("1")
    _, err1 = first.communicate(timeout=300)
    assert second.returncode == 2, err2
    lines = err2.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"rcmodel sweep: error: --out {out}: another "
                                                   f"sweep is writing there (pid {first.pid} on host ")
    assert first.returncode == 0, err1
    reports = sorted(p.stem for p in out.glob("*.ipynb"))
    with open(out / "summary.csv", encoding="utf-8") as fh:
        rows = [r["report"] for r in csv.DictReader(fh)]
    index = (out / "index.md").read_text(encoding="utf-8")
    assert reports == ["ann"] and rows == ["ann.ipynb"] and "](ann.ipynb)" in index
    assert "bob" not in index and not [p for p in out.iterdir() if p.name.startswith(".")]


def test_resume_with_real_reports_computes_only_the_changed_athlete(tmp_path, capsys):
    from rcmodel.apps import sweep

    files = [athlete_file(tmp_path, s, s.title()) for s in ("ann", "bob", "cy")]
    out = tmp_path / "out"
    first = sweep.run([str(f) for f in files], out, quick=True, progress=False)
    assert first.exit_status == 0
    before = {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in out.iterdir()}
    athlete_file(tmp_path, "bob", "Bob", **{"chair.pushrim_diameter_mm": 370})
    again = sweep.run([str(f) for f in files], out, quick=True, progress=False, resume=True)
    assert again.exit_status == 0 and again.reused == 2
    after = {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in out.iterdir()}
    for stem in ("ann", "cy"):
        for ext in (".ipynb", ".json", ".inputs.json"):
            assert after[stem + ext] == before[stem + ext], stem + ext
    assert after["bob.json"][1] != before["bob.json"][1]   # computed again, with the new rim
    assert b'"pushrim_diameter_mm": 370' in after["bob.json"][1]
    assert capsys.readouterr().err == ""
