"""``rcmodel sweep``: papermill reports per athlete, atomic writes, safe names, parameter grids.

The report runs use the template's ``quick`` parameter (coarse search grids) so that each
notebook executes in a few seconds; the module shares one two-athlete sweep between tests.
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
import yaml

from rcmodel import io
from rcmodel.apps import sweep
from rcmodel.errors import InputError
from rcmodel.inputs.config import DEFAULT_ATHLETE, Setup
from rcmodel.report import markdown, names, notebook
from rcmodel.studies import grid

SAFE_NAME = "José / T54 sprinter"


def athlete_file(folder: Path, stem: str, name: str, **changes) -> Path:
    """A copy of the paper's athlete file with another name and dotted-field changes."""
    data = yaml.safe_load(DEFAULT_ATHLETE.read_text(encoding="utf-8"))
    data["name"] = name
    for key, value in changes.items():
        section, _, field = key.partition(".")
        data[section][field] = value
    path = folder / f"{stem}.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True, sort_keys=False), encoding="utf-8")
    return path


def rcmodel(*args, cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONIOENCODING": "utf-8"}
    return subprocess.run([sys.executable, "-m", "rcmodel.apps.cli", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout, env=env)


def snapshot(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


@pytest.fixture(scope="module")
def squad(tmp_path_factory):
    """Two good athlete files and one bad one, swept once with --jobs 2 (quick grids)."""
    root = tmp_path_factory.mktemp("squad")
    good_a = athlete_file(root, "alice", "Alice T53")
    good_b = athlete_file(root, "jose", SAFE_NAME, **{"chair.pushrim_diameter_mm": 370})
    bad = athlete_file(root, "bad", "Bad file", **{"chair.mass_kg": 90})
    out = root / "out"
    # --no-progress: on a loaded machine a sweep past 30 s prints a progress line to a log
    run = rcmodel("sweep", good_a.name, bad.name, good_b.name, "--out", out, "--jobs", 2,
                  "--quick", "--no-progress", cwd=root)
    return {"root": root, "out": out, "run": run, "files": (good_a, good_b, bad),
            "snapshot": snapshot(out)}


# ---------------------------------------------------------------------------------------------
# A sweep over good and bad files
# ---------------------------------------------------------------------------------------------

@pytest.mark.slow
def test_two_good_one_bad_gives_two_reports_one_error_line_exit_1(squad):
    run, out = squad["run"], squad["out"]
    assert run.returncode == 1, run.stderr
    lines = [ln for ln in run.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, run.stderr
    assert "bad.yaml" in lines[0] and "chair.mass_kg" in lines[0] and "90" in lines[0]
    assert "allowed range 3 to 40 kg" in lines[0]
    names = sorted(p.name for p in out.iterdir())
    assert names == ["alice-t53.inputs.json", "alice-t53.ipynb", "alice-t53.json", "index.md",
                     "jose-t54-sprinter.inputs.json", "jose-t54-sprinter.ipynb",
                     "jose-t54-sprinter.json", "summary.csv"]


@pytest.mark.slow
def test_report_notebook_is_executed_titled_and_tidy(squad):
    nb = nbformat.read(squad["out"] / "jose-t54-sprinter.ipynb", as_version=4)
    first_md = next(c for c in nb.cells if c.cell_type == "markdown")
    assert first_md.source.splitlines()[0] == f"# Athlete report: {markdown.md_text(SAFE_NAME)}"
    injected = [c for c in nb.cells if "injected-parameters" in c.metadata.get("tags", [])]
    assert len(injected) == 1 and "remove-input" in injected[0].metadata["tags"]
    assert nb.metadata["kernelspec"]["name"] == "python3"
    assert nb.metadata["papermill"]["exception"] is None
    assert not any(o.get("output_type") == "error" for c in nb.cells for o in c.get("outputs", []))
    plotly = [c for c in nb.cells for o in c.get("outputs", [])
              if "application/vnd.plotly.v1+json" in o.get("data", {})]
    assert len(plotly) >= 4  # workspace, speed map, energy vs alpha, speed curve
    text = (squad["out"] / "jose-t54-sprinter.ipynb").read_text(encoding="utf-8")
    assert str(squad["root"]) not in text  # no machine paths


@pytest.mark.slow
def test_result_json_matches_the_notebook_and_has_no_paths(squad):
    out = squad["out"]
    text = (out / "jose-t54-sprinter.json").read_text(encoding="utf-8")
    result = json.loads(text)
    nb = nbformat.read(out / "jose-t54-sprinter.ipynb", as_version=4)
    assert io.canonical(notebook.result_from_notebook(nb)) == result
    assert result["athlete"] == {"name": SAFE_NAME, "file": "jose.yaml",
                                 "source": result["setup"]["source"]}
    assert result["setup"]["chair"]["pushrim_diameter_mm"] == 370
    assert result["options"]["quick"] is True
    assert result["long"]["best"]["v_max_m_s"] >= result["long"]["seat"]["v_max_m_s"] > 0
    assert str(squad["root"]) not in text and "time" not in json.dumps(result["options"])
    assert text == json.dumps(result, sort_keys=True, indent=2, ensure_ascii=False) + "\n"


@pytest.mark.slow
def test_summary_table_lists_every_file(squad):
    out = squad["out"]
    rows = (out / "summary.csv").read_text(encoding="utf-8").splitlines()
    assert rows[0].startswith("athlete,file,report,status")
    assert len(rows) == 4
    assert any(r.startswith("Bad file,bad.yaml,,failed") for r in rows)
    index = (out / "index.md").read_text(encoding="utf-8")
    assert index.startswith("# Squad summary\n")
    assert f"[{markdown.md_text(SAFE_NAME)}](jose-t54-sprinter.ipynb)" in index
    assert "[Alice T53](alice-t53.ipynb)" in index
    assert "## Failed runs" in index and "chair.mass_kg" in markdown.markdown_html(index)


@pytest.mark.slow
def test_rerun_is_byte_identical_in_the_result_json(squad, tmp_path):
    root = squad["root"]
    out = tmp_path / "again"
    run = rcmodel("sweep", "jose.yaml", "--out", out, "--quick", cwd=root)
    assert run.returncode == 0, run.stderr
    assert (out / "jose-t54-sprinter.json").read_bytes() == \
        squad["snapshot"]["jose-t54-sprinter.json"]


# ---------------------------------------------------------------------------------------------
# Failed and interrupted runs leave no partial file and keep the previous good report
# ---------------------------------------------------------------------------------------------

def _slow_template(folder: Path) -> Path:
    """The report template with a cell that signals it started (``folder/started.marker``) and hangs."""
    nb = nbformat.read(notebook.TEMPLATE, as_version=4)
    hang = nbformat.v4.new_code_cell(
        f"import pathlib, time\npathlib.Path({str(folder / 'started.marker')!r}).write_text('1')\n"
        "time.sleep(120)")
    nb.cells.insert(len(nb.cells) - 1, hang)
    path = folder / "slow_report.ipynb"
    nbformat.write(nb, path)
    return path


@pytest.mark.slow
def test_killed_run_leaves_no_partial_file_and_keeps_the_previous_report(squad, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    for name in ("jose-t54-sprinter.ipynb", "jose-t54-sprinter.json"):
        (out / name).write_bytes(squad["snapshot"][name])
    before = snapshot(out)
    (tmp_path / "jose.yaml").write_bytes(squad["files"][1].read_bytes())
    template = _slow_template(tmp_path)
    env = {**os.environ, "PYTHONIOENCODING": "utf-8"}
    proc = subprocess.Popen([sys.executable, "-m", "rcmodel.apps.cli", "sweep", "jose.yaml", "--out",
                             str(out), "--quick", "--template", str(template)], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    marker = tmp_path / "started.marker"
    deadline = time.monotonic() + 90
    while not marker.exists() and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)
    assert marker.exists(), proc.communicate(timeout=30)
    proc.send_signal(signal.SIGTERM)  # midway: the kernel is executing the report
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "interrupted" in stderr
    assert snapshot(out) == before  # no temporary or partial file, the old report untouched


@pytest.mark.slow
def test_failing_run_is_one_line_and_keeps_the_previous_report(squad, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    for name in ("jose-t54-sprinter.ipynb", "jose-t54-sprinter.json"):
        (out / name).write_bytes(squad["snapshot"][name])
    # valid as a file, but the dynamometer table it names does not exist: fails inside the kernel
    athlete_file(tmp_path, "jose", SAFE_NAME, **{"athlete.strength_table": "missing.csv"})
    run = rcmodel("sweep", "jose.yaml", "--out", out, "--quick", cwd=tmp_path)
    assert run.returncode == 1
    lines = [ln for ln in run.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("rcmodel sweep: error: jose.yaml: ")
    assert "missing.csv" in lines[0] and "strength table" in lines[0]
    for name in ("jose-t54-sprinter.ipynb", "jose-t54-sprinter.json"):
        assert (out / name).read_bytes() == squad["snapshot"][name]
    assert not [p for p in out.iterdir() if p.name.startswith(".")]
    assert "failed: previous report kept" in (out / "summary.csv").read_text(encoding="utf-8")


def test_commit_files_writes_nothing_when_one_write_fails(tmp_path):
    good = tmp_path / "a.json"
    good.write_text("old\n")
    with pytest.raises(OSError):
        io.commit_files({good: "new\n", tmp_path / "missing" / "b.json": "x"})
    assert good.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.json"]


# ---------------------------------------------------------------------------------------------
# File names
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("name, slug", [
    (SAFE_NAME, "jose-t54-sprinter"),
    ("Zoë Müller-Ødegård", "zoe-muller-degard"),
    ("../../etc/passwd", "etc-passwd"),
    ("  ", "athlete"),
    ("Index", "index-athlete"),
    ("李", "athlete"),
])
def test_slugify_gives_safe_ascii_names(name, slug):
    assert names.slugify(name) == slug


def test_unique_slugs_number_repeats():
    assert names.unique_slugs(["A b", "a-b", "A/B", "c"]) == ["a-b", "a-b-2", "a-b-3", "c"]


# ---------------------------------------------------------------------------------------------
# Parameter grids
# ---------------------------------------------------------------------------------------------

def test_parse_grid_inclusive_range_and_list():
    g = grid.parse_grid("chair.pushrim_diameter_mm=330:410:20")
    assert g.values == (330, 350, 370, 390, 410) and g.label == "chair.pushrim_diameter_mm"
    assert grid.parse_grid("seat.shoulder_mm[1]=300,320").label == "seat.shoulder_mm[1]"


@pytest.mark.parametrize("spec, words", [
    ("chair.pushrim_diameter_mm=330:900:100", ["chair.pushrim_diameter_mm", "allowed range"]),
    ("chair.pushrim_mm=330:410:20", ["unknown field", "did you mean"]),
    ("chair.pushrim_diameter_mm=330:410:0", ["STEP", "> 0"]),
    ("pushrim=330", ["expected FIELD="]),
    ("seat.torso_deg[1]=20,30", ["not a pair"]),
])
def test_bad_grid_is_one_line_error(spec, words):
    setup = Setup.from_yaml()
    with pytest.raises(InputError) as err:
        grid.grid_points(setup, [grid.parse_grid(spec)])
    msg = str(err.value)
    assert "\n" not in msg and all(w in msg for w in words), msg


@pytest.mark.slow
def test_bad_grid_on_the_command_line_exits_2(tmp_path):
    run = rcmodel("sweep", DEFAULT_ATHLETE, "--out", tmp_path / "o",
                  "--grid", "chair.pushrim_diameter_mm=330:900:100", cwd=tmp_path)
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and "chair.pushrim_diameter_mm" in lines[0] and "600" in lines[0]
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").iterdir())


@pytest.mark.slow
def test_grid_sweep_has_one_row_per_point(tmp_path, capsys):
    f = athlete_file(tmp_path, "grid", "Grid athlete")
    report = sweep.run([str(f)], tmp_path / "out", quick=True, progress=False, grids=[
        "chair.pushrim_diameter_mm=330:410:40", "seat.shoulder_mm[1]=300,340"])
    assert report.exit_status == 0
    out = tmp_path / "out"
    rows = (out / "grid-athlete-grid.csv").read_text(encoding="utf-8").splitlines()
    assert len(rows) == 1 + 3 * 2
    assert rows[0].startswith("athlete,chair.pushrim_diameter_mm,seat.shoulder_mm[1],")
    doc = json.loads((out / "grid-athlete-grid.json").read_text(encoding="utf-8"))
    assert [(r["chair.pushrim_diameter_mm"], r["seat.shoulder_mm[1]"]) for r in doc["rows"]] == [
        (330, 300), (330, 340), (370, 300), (370, 340), (410, 300), (410, 340)]
    assert all(r["seat_shoulder_y_mm"] == r["seat.shoulder_mm[1]"] for r in doc["rows"])
    fig = json.loads((out / "grid-athlete-grid-figure.json").read_text(encoding="utf-8"))
    assert len(fig["data"]) >= 4  # best and seat lines for each second-field value
    html = (out / "grid-athlete-grid-figure.html").read_text(encoding="utf-8")
    assert 'id="grid-athlete-grid-figure"' in html and "<script src" not in html
    page = (out / "grid-athlete-grid.md").read_text(encoding="utf-8")
    assert page.startswith("# Parameter sweep: Grid athlete\n")
    assert ":file: grid-athlete-grid-figure.html" in page


# ---------------------------------------------------------------------------------------------
# Example athletes and canonical results
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("path", sorted(DEFAULT_ATHLETE.parent.glob("*.yaml")), ids=lambda p: p.stem)
def test_example_athletes_validate_and_say_where_their_numbers_come_from(path):
    setup = Setup.from_yaml(path)
    assert len(setup.source) > 40 and "assum" in setup.source.lower() or path.stem == "paper"
    assert 0.1 < setup.athlete.arm_length_m < 0.4 and 0.1 < setup.athlete.forearm_length_m < 0.4


def test_there_are_at_least_three_example_athletes_besides_the_paper():
    stems = {p.stem for p in DEFAULT_ATHLETE.parent.glob("*.yaml")}
    assert "paper" in stems and len(stems - {"paper"}) >= 3
    athletes = [Setup.from_yaml(p).name for p in DEFAULT_ATHLETE.parent.glob("*.yaml")]
    assert len(set(names.unique_slugs(athletes))) == len(athletes)


# ---------------------------------------------------------------------------------------------
# Canonical results
# ---------------------------------------------------------------------------------------------

def test_canonical_rounds_and_cleans():
    import numpy as np

    got = io.canonical({"a": np.float64(1.23456789), "b": -0.0, "c": float("nan"),
                           "d": (1, np.int64(2)), "e": np.array([0.1 + 0.2]), "f": np.bool_(True)})
    assert got == {"a": 1.234568, "b": 0.0, "c": None, "d": [1, 2], "e": [0.3], "f": True}
    assert io.canonical_json({"b": 1, "a": 2.0}) == '{\n  "a": 2.0,\n  "b": 1\n}\n'
