"""``rcmodel sweep`` as a process (issue 16, item 5; issue 17, the Dask scheduler).

* workers and report kernels die with the sweep however it dies (SIGKILL, SIGTERM, SIGINT),
  nothing is written after, and a rerun recovers;
* an unreachable ``--scheduler`` is one line and exit 2, at once;
* an installed copy of the package (``pip install .``, no editable link) finds its template and
  athletes from another folder.

Apart from ``tests/test_sweep_batch.py`` so that ``make slow`` (``pytest -n 2 --dist loadfile``)
can share these seconds-long tests between its two workers.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest

from rcmodel.apps.outlock import LOCK_NAME
from rcmodel.inputs.config import DEFAULT_ATHLETE
from rcmodel.report import notebook
from test_sweep import athlete_file, snapshot
from test_sweep_batch import ROOT, rcmodel

# ---------------------------------------------------------------------------------------------
# Workers die with the sweep (slow: real kernels)
# ---------------------------------------------------------------------------------------------

def _descendants(pid: int) -> set[int]:
    children: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        children.setdefault(int(fields[1]), []).append(int(stat.parent.name))
    out, todo = set(), [pid]
    while todo:
        for c in children.get(todo.pop(), []):
            out.add(c)
            todo.append(c)
    return out


def _alive(pids) -> set[int]:
    alive = set()
    for p in pids:
        try:
            state = Path(f"/proc/{p}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z":
            alive.add(p)
    return alive


def _hanging_template(folder: Path) -> Path:
    """The report template with a cell that marks that it started, waits, then writes a file."""
    nb = nbformat.read(notebook.TEMPLATE, as_version=4)
    code = (f"import pathlib, time\nfolder = pathlib.Path({str(folder)!r})\n"
            "(folder / f'started-{athlete_file.rsplit(\"/\", 1)[-1]}').write_text('1')\n"
            "time.sleep(25)\n(folder / 'late.marker').write_text('the parent is gone')")
    nb.cells.insert(len(nb.cells) - 1, nbformat.v4.new_code_cell(code))
    path = folder / "hanging.ipynb"
    nbformat.write(nb, path)
    return path


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux's")
@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM, signal.SIGINT],
                         ids=["SIGKILL", "SIGTERM", "SIGINT"])
def test_workers_and_kernels_die_with_the_sweep_and_a_rerun_recovers(tmp_path, sig):
    for stem in ("a", "b"):
        athlete_file(tmp_path, stem, stem.upper())
    out = tmp_path / "out"
    template = _hanging_template(tmp_path)
    env = {**os.environ, "PYTHONIOENCODING": "utf-8"}
    proc = subprocess.Popen([sys.executable, "-m", "rcmodel.apps.cli", "sweep", "a.yaml", "b.yaml",
                             "--out", str(out), "--jobs", "2", "--quick", "--no-progress",
                             "--template", str(template)], cwd=tmp_path, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while len(list(tmp_path.glob("started-*"))) < 2 and time.monotonic() < deadline:
        assert proc.poll() is None
        time.sleep(0.2)
    assert len(list(tmp_path.glob("started-*"))) == 2
    family = _descendants(proc.pid)
    assert len(family) >= 4  # two workers, two kernels
    before = {k: v for k, v in snapshot(out).items() if k != LOCK_NAME}
    proc.send_signal(sig)
    proc.wait(timeout=60)
    deadline = time.monotonic() + 30
    while _alive(family) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not _alive(family), "workers or kernels outlived the sweep"
    time.sleep(1)
    after = snapshot(out)
    # a SIGKILL leaves the sweep's lock file (its lock died with it); SIGTERM and SIGINT remove it
    assert (LOCK_NAME in after) == (sig == signal.SIGKILL)
    assert {k: v for k, v in after.items() if k != LOCK_NAME} == before
    assert not (tmp_path / "late.marker").exists()
    assert not [p for p in out.iterdir() if p.name.startswith(".") and p.name != LOCK_NAME]
    if sig != signal.SIGKILL:
        return   # the rerun below once, after the signal that leaves no chance to clean up
    rerun = rcmodel("sweep", "a.yaml", "b.yaml", "--out", out, "--jobs", 2, "--quick",
                    "--no-progress", cwd=tmp_path)
    assert rerun.returncode == 0, rerun.stderr
    assert {"a.ipynb", "a.json", "b.ipynb", "b.json", "index.md", "summary.csv"} <= set(
        p.name for p in out.iterdir())
    assert not [p for p in out.iterdir() if p.name.startswith(".")]   # the stale lock taken over


@pytest.mark.slow
def test_a_bad_scheduler_is_one_line_exit_2(tmp_path):
    pytest.importorskip("distributed")
    run = rcmodel("sweep", DEFAULT_ATHLETE, "--out", tmp_path / "o", "--quick",
                  "--scheduler", "tcp://127.0.0.1:9", cwd=tmp_path, timeout=120)
    assert run.returncode == 2, run.stderr
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and "--scheduler tcp://127.0.0.1:9: cannot connect" in lines[0]
    assert not (tmp_path / "o").exists()   # nothing written, not even an empty folder


@pytest.mark.slow
def test_an_installed_copy_finds_its_template_and_athletes(tmp_path):
    """``pip install .`` (no editable link) into a fresh venv, then a sweep from another folder."""
    import site
    import venv

    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    py = env_dir / "bin" / "python"
    lib = next((env_dir / "lib").glob("python3*")) / "site-packages"
    deps = [p for p in site.getsitepackages() if Path(p).is_dir()]
    (lib / "zz_deps.pth").write_text("\n".join(deps) + "\n")  # the test stack, after the copy
    pip = subprocess.run([str(py), "-m", "pip", "install", "--quiet", "--no-deps", str(ROOT)],
                         capture_output=True, text=True, timeout=600)
    assert pip.returncode == 0, pip.stderr[-2000:]
    where = subprocess.run([str(py), "-c", "import rcmodel, rcmodel.report.notebook as n; "
                            "print(rcmodel.__file__); print(n.TEMPLATE.is_file())"],
                           capture_output=True, text=True, cwd=tmp_path)
    assert where.stdout.splitlines() == [str(lib / "rcmodel" / "__init__.py"), "True"], where.stderr
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    athlete_file(elsewhere, "kim", "Kim")
    run = rcmodel("sweep", "kim.yaml", "--out", "reports", "--quick", "--no-progress",
                  cwd=elsewhere, python=str(py), env={"PATH": f"{env_dir / 'bin'}:{os.environ['PATH']}"})
    assert run.returncode == 0, run.stderr
    result = json.loads((elsewhere / "reports" / "kim.json").read_text())
    assert result["athlete"]["name"] == "Kim" and result["long"]["best"]["v_max_m_s"] > 0
    default = subprocess.run([str(py), "-c", "from rcmodel.inputs.config import Setup, Params; "
                              "print(Setup.from_yaml().name, Params.load().name)"],
                             capture_output=True, text=True, cwd=elsewhere)
    assert default.returncode == 0 and default.stdout.strip(), default.stderr
