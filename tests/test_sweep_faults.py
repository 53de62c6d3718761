"""Batches that survive faults, resume, and say how far they are (issue 27).

* one folder, one truth: a sweep locks its ``--out`` folder (a second one there is one line and
  exit 2 naming the holder; a dead holder's lock is taken over), and the summary and the squad
  page list every report in the folder, whichever sweep wrote it;
* ``--resume``: an athlete whose report's inputs are unchanged keeps its files, untouched;
* the progress line: done/total, failures, reused, ETA; rewritten in place on a terminal, a plain
  line at most every 30 s elsewhere.

Fast here (reports faked, as in ``tests/test_sweep_batch.py``); the same faults with real kernels
and real concurrent processes are ``tests/test_sweep_kernels.py`` (slow).
"""

from __future__ import annotations

import csv
import io
import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rcmodel.apps import outlock, progress, resume, sweep
from rcmodel.errors import InputError
from test_sweep import athlete_file


@pytest.fixture(scope="module")
def base_result():
    from rcmodel.inputs.config import load
    from rcmodel.studies.athlete import athlete_result

    return athlete_result(*load(None, None), quick=True)


@pytest.fixture
def counted_reports(monkeypatch, base_result):
    """Reports without kernels (a real quick result under the athlete's name); the files asked for."""
    asked: list[str] = []

    def render(job, **kw):
        asked.append(Path(job.file).name)
        result = {**base_result, "athlete": {**base_result["athlete"], "name": job.name,
                                             "file": Path(job.file).name}}
        return result, {f"{job.slug}.ipynb": json.dumps({"report": job.name}) + "\n",
                        f"{job.slug}.json": json.dumps(result, sort_keys=True) + "\n"}

    monkeypatch.setattr(sweep, "render_report", render)
    monkeypatch.setattr(sweep, "_check_template", lambda template: Path(__file__))
    return asked


def _rows(out: Path) -> list[dict]:
    with open(out / "summary.csv", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def _mtimes(out: Path) -> dict[str, int]:
    return {p.name: p.stat().st_mtime_ns for p in out.iterdir()}


# ---------------------------------------------------------------------------------------------
# One folder, one truth
# ---------------------------------------------------------------------------------------------

def test_summary_and_index_list_every_report_in_the_folder(tmp_path, counted_reports):
    files = [athlete_file(tmp_path, s, s.title()) for s in ("ann", "bob", "cy")]
    out = tmp_path / "out"
    sweep.run([str(f) for f in files[:2]], out, progress=False)
    report = sweep.run([str(files[2])], out, progress=False)   # another sweep, one athlete
    assert report.exit_status == 0
    assert [(r["athlete"], r["report"], r["status"]) for r in _rows(out)] == [
        ("Ann", "ann.ipynb", "ok"), ("Bob", "bob.ipynb", "ok"), ("Cy", "cy.ipynb", "ok")]
    index = (out / "index.md").read_text(encoding="utf-8")
    assert all(f"]({s}.ipynb)" in index for s in ("ann", "bob", "cy"))
    # the same folder from one sweep of the three gives the same summary, byte for byte
    again = tmp_path / "again"
    sweep.run([str(f) for f in files], again, progress=False)
    assert (again / "summary.csv").read_bytes() == (out / "summary.csv").read_bytes()
    assert (again / "index.md").read_bytes() == (out / "index.md").read_bytes()


def test_a_failure_keeps_the_folders_previous_report_and_lists_a_new_one(tmp_path, counted_reports):
    ann = athlete_file(tmp_path, "ann", "Ann")
    out = tmp_path / "out"
    sweep.run([str(ann)], out, progress=False)
    ann.write_text("name: [not, text]\n", encoding="utf-8")
    report = sweep.run([str(ann), str(tmp_path / "gone.yaml")], out, progress=False)
    assert report.exit_status == 1
    rows = {r["file"]: r for r in _rows(out)}
    assert rows["ann.yaml"]["status"] == "failed: previous report kept"
    assert rows["ann.yaml"]["report"] == "ann.ipynb"
    assert rows["gone.yaml"]["status"] == "failed" and rows["gone.yaml"]["report"] == ""


_HOLDER = """
import sys, time
from pathlib import Path
from rcmodel.apps import outlock
lock = outlock.acquire(Path(sys.argv[1]))
print("held", flush=True)
time.sleep(120)
"""


def _holder(out: Path) -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, "-c", _HOLDER, str(out)], stdout=subprocess.PIPE,
                            text=True)
    assert proc.stdout.readline().strip() == "held"
    return proc


def test_a_held_folder_is_one_line_naming_the_holder_and_nothing_is_written(tmp_path,
                                                                           counted_reports):
    out = tmp_path / "out"
    out.mkdir()
    proc = _holder(out)
    try:
        with pytest.raises(InputError) as err:
            sweep.run([str(athlete_file(tmp_path, "ann", "Ann"))], out, progress=False)
    finally:
        proc.kill()
        proc.wait()
    text = str(err.value)
    assert "another sweep is writing there" in text and "\n" not in text
    assert f"pid {proc.pid} on host {socket.gethostname()}" in text and "started 20" in text
    assert counted_reports == [] and [p.name for p in out.iterdir()] == [outlock.LOCK_NAME]


def test_the_lock_of_a_killed_sweep_is_taken_over_and_removed_at_the_end(tmp_path, counted_reports):
    out = tmp_path / "out"
    out.mkdir()
    proc = _holder(out)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    stale = (out / outlock.LOCK_NAME).read_text()
    assert f'"pid": {proc.pid}' in stale                       # its lock file is still there
    report = sweep.run([str(athlete_file(tmp_path, "ann", "Ann"))], out, progress=False)
    assert report.exit_status == 0 and counted_reports == ["ann.yaml"]
    assert not (out / outlock.LOCK_NAME).exists()


def test_a_lock_file_removed_by_its_finishing_holder_is_not_shared(tmp_path):
    """A newcomer that locks the file its holder has just removed locks a new file instead."""
    first = outlock.acquire(tmp_path)
    fd = os.open(tmp_path / outlock.LOCK_NAME, os.O_RDWR)   # a newcomer opened the old file
    first.release()
    second = outlock.acquire(tmp_path)                         # a third sweep: a new file
    try:
        import fcntl

        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)       # the old inode is free...
        assert os.fstat(fd).st_ino != os.stat(tmp_path / outlock.LOCK_NAME).st_ino  # ...but unlinked
        with pytest.raises(InputError, match=f"pid {os.getpid()}"):
            outlock.acquire(tmp_path)                          # so a newcomer still meets the third
    finally:
        os.close(fd)
        second.release()
    assert not (tmp_path / outlock.LOCK_NAME).exists()


# ---------------------------------------------------------------------------------------------
# --resume
# ---------------------------------------------------------------------------------------------

def test_resume_recomputes_only_the_changed_athlete_and_leaves_the_others_untouched(
        tmp_path, counted_reports):
    files = [athlete_file(tmp_path, s, s.title()) for s in ("ann", "bob", "cy")]
    out = tmp_path / "out"
    sweep.run([str(f) for f in files], out, progress=False)
    assert sorted(counted_reports) == ["ann.yaml", "bob.yaml", "cy.yaml"]
    first = _mtimes(out)
    counted_reports.clear()
    athlete_file(tmp_path, "bob", "Bob", **{"athlete.body_mass_kg": 71.0})   # one athlete changes
    time.sleep(0.01)
    report = sweep.run([str(f) for f in files], out, progress=False, resume=True)
    assert report.exit_status == 0 and report.reused == 2
    assert counted_reports == ["bob.yaml"]
    now = _mtimes(out)
    for name in ("ann.ipynb", "ann.json", "ann.inputs.json", "cy.ipynb", "cy.json", "cy.inputs.json"):
        assert now[name] == first[name], name
    for name in ("bob.ipynb", "bob.json", "bob.inputs.json"):
        assert now[name] > first[name], name
    assert [r["status"] for r in _rows(out)] == ["ok", "ok", "ok"]


def test_resume_recomputes_for_another_parameter_set_model_or_edited_report(tmp_path,
                                                                            counted_reports):
    files = [athlete_file(tmp_path, s, s.title()) for s in ("ann", "bob")]
    out = tmp_path / "out"
    sweep.run([str(f) for f in files], out, progress=False)
    counted_reports.clear()
    assert sweep.run([str(f) for f in files], out, progress=False, resume=True).reused == 2
    assert sweep.run([str(f) for f in files], out, progress=False).reused == 0   # no --resume
    assert len(counted_reports) == 2
    counted_reports.clear()
    assert sweep.run([str(f) for f in files], out, progress=False, resume=True,
                     params="calibrated").reused == 0
    assert sweep.run([str(f) for f in files], out, progress=False, resume=True,
                     params="calibrated", quick=True).reused == 0
    assert sweep.run([str(f) for f in files], out, progress=False, resume=True,
                     params="calibrated", quick=True, model="paper").reused == 0
    assert len(counted_reports) == 6
    (out / "ann.ipynb").write_text("edited by hand\n")
    report = sweep.run([str(f) for f in files], out, progress=False, resume=True,
                       params="calibrated", quick=True, model="paper")
    assert report.reused == 1 and counted_reports[-1] == "ann.yaml"


def test_inputs_record_names_every_input_and_no_machine_path(tmp_path, monkeypatch):
    from rcmodel.inputs.config import Params

    table = tmp_path / "table.csv"
    table.write_text("x\n")
    f = athlete_file(tmp_path, "ann", "Ann", **{"athlete.strength_table": "table.csv"})
    job = sweep.prepare_jobs([str(f)], Params.load(None))[0]
    assert job.error is None, job.error
    kw = {"params": Params.load(None), "params_arg": "literature", "quick": True, "model": "both",
          "template": Path(sweep.notebook.TEMPLATE), "out_dir": tmp_path / "out"}
    record = sweep.resume_record(job, kw)
    text = json.dumps(record)
    assert str(tmp_path) not in text and record["athlete_file"] == "../ann.yaml"
    assert record["strength_table"] == "table.csv" and record["strength_table_sha256"]
    before = resume.inputs_hash(record)
    table.write_text("y\n")   # the strength table's bytes are an input
    assert resume.inputs_hash(sweep.resume_record(job, kw)) != before


def test_resume_with_a_grid_is_one_line():
    with pytest.raises(InputError, match="--resume: applies to athlete reports, not to --grid"):
        sweep.run(["x.yaml"], "unused", grids=["athlete.body_mass_kg=60,70"], resume=True)


# ---------------------------------------------------------------------------------------------
# The progress line
# ---------------------------------------------------------------------------------------------

class _Clock:
    def __init__(self):
        self.t = 1000.0

    def __call__(self):
        return self.t


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_on_a_terminal_is_one_line_rewritten_in_place():
    clock, term = _Clock(), _Terminal()
    bar = progress.Progress(4, stream=term, clock=clock, what="athlete reports")
    bar.update(reused=True)
    assert term.getvalue().endswith("1/4 athlete reports done, 0 failed, 1 reused, ETA –")
    clock.t += 10
    bar.update()
    clock.t += 10
    bar.say("rcmodel sweep: error: c.yaml: bad")
    bar.update(ok=False)
    text = term.getvalue()
    assert "\n" not in text.replace("rcmodel sweep: error: c.yaml: bad\n", "")  # one line, redrawn
    # 3 of 4 done after 20 s, two of them computed: 10 s each, one to go
    assert text.endswith("\r\x1b[Krcmodel sweep: 3/4 athlete reports done, 1 failed, 1 reused, "
                         "ETA 0:10")
    clock.t += 3600
    bar.update()
    assert term.getvalue().endswith("4/4 athlete reports done, 1 failed, 1 reused, took 1:00:20")
    bar.close()
    assert term.getvalue().endswith("\r\x1b[K")


def test_progress_in_a_log_is_a_plain_line_at_most_every_30_s_never_one_per_report():
    clock, log = _Clock(), io.StringIO()
    bar = progress.Progress(100, stream=log, clock=clock)
    for _ in range(50):              # fifty reports in 25 s: no line
        clock.t += 0.5
        bar.update()
    assert log.getvalue() == ""
    for _ in range(50):              # fifty more, one every 2 s: a line each 30 s
        clock.t += 2
        bar.update(ok=bool(bar.done % 10))
    lines = log.getvalue().splitlines()
    # lines at 31 s (53 done), 61 s (68), 91 s (83), 121 s (98); none at the end (stdout says it)
    assert len(lines) == 4 and "\r" not in log.getvalue()
    assert lines[0] == "rcmodel sweep: 53/100 runs done, 1 failed, ETA 0:27"   # 31 s / 53 x 47
    assert lines[3].startswith("rcmodel sweep: 98/100 runs done, 5 failed, ETA ")
    assert all(" failed, ETA " in ln for ln in lines)


def test_a_sweep_shows_done_failed_and_eta_on_a_terminal(tmp_path, counted_reports, monkeypatch):
    term = _Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    files = [athlete_file(tmp_path, s, s.title()) for s in ("ann", "bob")]
    sweep.run([str(files[0]), str(tmp_path / "gone.yaml"), str(files[1])], tmp_path / "out")
    text = term.getvalue()
    assert "rcmodel sweep: error: " in text and "gone.yaml" in text
    assert "3/3 athlete reports done, 1 failed, took" in text
    assert "2/3 athlete reports done, 1 failed, ETA " in text
    assert text.endswith("\r\x1b[K")   # the line is cleared at the end
