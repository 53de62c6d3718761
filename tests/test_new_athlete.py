"""Issue 26: a coach with a new athlete, as a user meets it: from stature and mass to a report.

``rcmodel athlete new`` and ``check``, nothing silent (required fields, the defaults note, seats in
metres), every named parameter set with every model family, grids over seat coordinates, and the
command line's help. Reference values: de Leva (1996) Table 1 proportions recomputed here, the
paper's dataset (sec. 2.3), and the argparse contract.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from rcmodel.errors import InputError
from rcmodel.inputs.config import DEFAULT_ATHLETE, Params, Setup, load
from rcmodel.model.push import settings
from rcmodel.model.push import sprint as push_sprint
from rcmodel.studies import grid

SETS = ("literature", "calibrated", "paper-like")


def rcmodel(*args, cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    """The installed command line as a user runs it (``python -m rcmodel``)."""
    env = {**os.environ, "PYTHONIOENCODING": "utf-8"}
    return subprocess.run([sys.executable, "-m", "rcmodel", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout, env=env,
                          stdin=subprocess.DEVNULL)


# ---------------------------------------------------------------------------------------------
# Every named parameter set with every model family (item 4)
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", SETS)
def test_push_family_reads_every_named_set(name):
    """A set's torso_rule 'step' (calibrated, paper-like) is the push model's 'cycle', said once."""
    params = Params.load(name)
    assert settings.torso_rule(params) in push_sprint.TORSO_RULES
    notes = settings.notes(params)
    if params.torso_rule == "step":
        assert any(f"parameter set {name!r}: torso_rule = 'step'" in n and "'cycle'" in n
                   for n in notes)
    assert all("\n" not in n for n in notes)


def test_step_is_raced_as_cycle_and_an_explicit_step_is_refused():
    setup, params = load(None, "calibrated")
    assert params.torso_rule == "step"
    race = push_sprint.simulate(setup, params, 0.10, 0.05, distance_m=20)
    same = push_sprint.simulate(setup, params.replace(torso_rule="cycle"), 0.10, 0.05,
                                distance_m=20)
    assert race.ok and race.torso_rule == "cycle"
    assert race.to_dict()["t_s"] == same.to_dict()["t_s"]
    with pytest.raises(InputError, match="torso_rule = 'step'"):
        push_sprint.simulate(setup, params, 0.10, 0.05, distance_m=20, torso_rule="step")


def test_paper_only_settings_are_named_not_silent():
    notes = settings.notes(Params.load("paper-like"))
    assert any("push_direction = 'increasing'" in n and "does not use" in n for n in notes)
    assert settings.notes(Params.load("literature")) == []


@pytest.mark.parametrize("name", ["calibrated", "paper-like"])
def test_push_sprint_with_a_paper_set_runs_and_says_so(name, tmp_path):
    """The issue: `sprint --model cycle --params calibrated` exited 2 on torso_rule = 'step'."""
    run = rcmodel("sprint", "--model", "push", "--params", name, "--distance-m", "20", "--json",
                  cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["torso_rule"] == "cycle"
    assert f"note: parameter set {name!r}: torso_rule = 'step'" in run.stderr


# ---------------------------------------------------------------------------------------------
# Grids over seat coordinates (item 4)
# ---------------------------------------------------------------------------------------------

def test_a_pair_without_index_grids_both_coordinates():
    grids = grid.parse_grids(["seat.shoulder_mm=0:100:50"])
    assert [g.label for g in grids] == ["seat.shoulder_mm[0]", "seat.shoulder_mm[1]"]
    points = grid.grid_points(Setup.from_yaml(), grids)
    assert [p.seat.shoulder_mm for _, p in points] == [
        (x, y) for x in (0, 50, 100) for y in (0, 50, 100)]
    assert points[0][1].origins["seat.shoulder_mm"] == "set: --grid"


def test_a_grid_value_out_of_range_names_no_packaged_file():
    with pytest.raises(InputError) as err:
        grid.check_values(grid.parse_grids(["chair.mass_kg=100"]))
    msg = str(err.value)
    assert msg.startswith("--grid chair.mass_kg=100 (chair.mass_kg=100): field 'chair.mass_kg'")
    assert "paper.yaml" not in msg and "allowed range 3 to 40 kg" in msg


def test_grid_of_seat_coordinates_in_metres_is_refused():
    with pytest.raises(InputError, match="looks like metres"):
        grid.check_values(grid.parse_grids(["seat.pelvis_mm[0]=0.1,0.2"]))


@pytest.mark.slow
def test_sweep_grid_over_the_seat_names_the_users_file(tmp_path):
    me = tmp_path / "me.yaml"
    me.write_text(DEFAULT_ATHLETE.read_text(encoding="utf-8").replace(
        "name: Paper test subject", "name: Me"), encoding="utf-8")
    run = rcmodel("sweep", "me.yaml", "--out", "out", "--grid", "seat.shoulder_mm=0:100:100",
                  "--quick", "--model", "paper", "--no-progress", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    rows = (tmp_path / "out" / "me-grid.csv").read_text(encoding="utf-8").splitlines()
    assert rows[0].startswith("athlete,seat.shoulder_mm[0],seat.shoulder_mm[1],")
    assert len(rows) == 1 + 4
    # a value this athlete's file cannot take: the error names me.yaml, as given
    bad = rcmodel("sweep", "me.yaml", "--out", "out2", "--grid", "limits.torso_deg[0]=30,50",
                  "--quick", "--model", "paper", "--no-progress", cwd=tmp_path)
    assert bad.returncode == 1
    line = next(ln for ln in bad.stderr.splitlines() if "error" in ln)
    assert line.startswith("rcmodel sweep: error: me.yaml: --grid limits.torso_deg[0]=30,50")
    assert "[50.0, 45.0]: needs min < max" in line and "paper.yaml" not in line
