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

from _athlete import athlete_yaml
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


# ---------------------------------------------------------------------------------------------
# rcmodel athlete new / check (item 2)
# ---------------------------------------------------------------------------------------------

NEW = ("athlete", "new", "--height-m", "1.68", "--mass-kg", "55", "--sex", "F", "--class", "t54",
       "--name", "Coach's athlete")
#: de Leva (1996) Table 1, female sample (stature 1735 mm): arm 275.1 mm, forearm 264.3 mm, hand
#: 78.0 mm (the model's forearm runs to the grip: forearm + half the hand), trunk 529.3 mm.
DE_LEVA_FEMALE_MM = {"arm_length_mm": 275.1, "forearm_length_mm": 264.3 + 78.0 / 2,
                     "torso_length_mm": 529.3}


def test_athlete_new_writes_a_complete_commented_file(tmp_path):
    run = rcmodel(*NEW, "--out", "me.yaml", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert run.stderr == "" and "rcmodel athlete check me.yaml" in run.stdout
    text = (tmp_path / "me.yaml").read_text(encoding="utf-8")
    assert text.startswith("# Athlete file written by `rcmodel athlete new --height-m 1.68")
    lines = text.splitlines()
    for field in DE_LEVA_FEMALE_MM:
        i = next(k for k, ln in enumerate(lines) if ln.startswith(f"  {field}: "))
        assert lines[i].startswith(f"  {field}: estimate    # estimate: de Leva 1996")
        assert "measure: " in lines[i - 1] and "joint centre" in lines[i - 1]
    for key in ("wheelbase_mm", "centre_of_mass_ahead_mm", "pelvis_mm", "drag_area_m2"):
        line = next(ln for ln in lines if ln.startswith(f"  {key}:"))
        assert "# default: " in line, line
    assert "X counted BACKWARDS" in next(ln for ln in lines if ln.startswith("  pelvis_mm:"))
    assert "X FORWARD" in next(ln for ln in lines if ln.startswith("  shoulder_mm:"))
    setup = Setup.from_yaml(tmp_path / "me.yaml")
    assert setup.name == "Coach's athlete" and setup.athlete.classification == "T54"
    for field, length_mm in DE_LEVA_FEMALE_MM.items():
        assert getattr(setup.athlete, field) == pytest.approx(length_mm / 1735 * 1680, abs=0.06)
        assert setup.origins[f"athlete.{field}"].startswith("estimate: de Leva 1996")
    from rcmodel.inputs import origins

    assert origins.defaults_note(setup) is None   # complete: every run is silent about defaults


def test_athlete_new_never_overwrites_without_force(tmp_path):
    (tmp_path / "me.yaml").write_text("mine\n", encoding="utf-8")
    run = rcmodel(*NEW, "--out", "me.yaml", cwd=tmp_path)
    assert run.returncode == 2 and run.stdout == ""
    assert run.stderr.splitlines() == [
        "rcmodel athlete: error: --out me.yaml: the file exists; add --force to replace it"]
    assert (tmp_path / "me.yaml").read_text(encoding="utf-8") == "mine\n"
    forced = rcmodel(*NEW, "--out", "me.yaml", "--force", cwd=tmp_path)
    assert forced.returncode == 0, forced.stderr
    assert Setup.from_yaml(tmp_path / "me.yaml").athlete.height_m == 1.68
    assert sorted(p.name for p in tmp_path.iterdir()) == ["me.yaml"]  # no temporary left


@pytest.mark.parametrize("args, words", [
    (("--height-m", "168"), "--height-m = 168: allowed range 1 to 2.5 m (a value above 3 looks like cm)"),
    (("--mass-kg", "5"), "--mass-kg = 5: allowed range 20 to 200 kg"),
    (("--class", "T99"), "argument --class: invalid choice: 'T99'"),
    (("--sex", "x"), "argument --sex: invalid choice: 'x'"),
])
def test_athlete_new_bad_input_is_one_line(args, words, tmp_path):
    argv = list(NEW)
    for k in range(0, len(args), 2):
        argv[argv.index(args[k]) + 1] = args[k + 1]
    run = rcmodel(*argv, "--out", "me.yaml", cwd=tmp_path)
    assert run.returncode == 2
    assert len(run.stderr.splitlines()) == 1 and words in run.stderr, run.stderr
    assert not (tmp_path / "me.yaml").exists()


def test_athlete_check_lists_measured_estimated_and_defaulted(tmp_path):
    me = tmp_path / "me.yaml"
    me.write_text("name: Me\nathlete: {arm_length_mm: 262, forearm_length_mm: estimate, "
                  "torso_length_mm: estimate, body_mass_kg: 55, height_m: 1.68, sex: female}\n"
                  "chair: {wheel_diameter_mm: 700, pushrim_diameter_mm: 370}\n", encoding="utf-8")
    run = rcmodel("athlete", "check", "me.yaml", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    out = run.stdout
    measured = out.split("measured (in the file)")[1].split("\n\n")[0]
    assert "athlete.arm_length_mm = 262" in measured and "chair.pushrim_diameter_mm = 370" in measured
    estimated = out.split("estimated from stature")[1].split("\n\n")[0]
    assert "athlete.forearm_length_mm = 293.7" in estimated and "measure: elbow joint centre" in estimated
    assert "chair.wheel_diameter_mm = 700" in out.split("equal to the paper's dataset")[1]
    defaulted = out.split("not in the file: the paper's dataset is used")[1].split("\n\n")[0]
    assert "chair.mass_kg = 9" in defaulted and "seat.pelvis_mm = [100, 50]" in defaulted
    doc = json.loads(rcmodel("athlete", "check", "me.yaml", "--json", cwd=tmp_path).stdout)
    groups = {r["field"]: r["group"] for r in doc["fields"]}
    assert groups["athlete.arm_length_mm"] == "measured"
    assert groups["athlete.torso_length_mm"] == "estimated"
    assert groups["environment.drag_area_m2"] == "default"


def test_athlete_check_of_a_bad_file_is_one_line(tmp_path):
    (tmp_path / "me.yaml").write_text("name: Me\n", encoding="utf-8")
    run = rcmodel("athlete", "check", "me.yaml", cwd=tmp_path)
    assert run.returncode == 2 and run.stdout == ""
    assert len(run.stderr.splitlines()) == 1
    assert "me.yaml: athlete arm_length_mm, forearm_length_mm, torso_length_mm, body_mass_kg, " \
           "height_m missing" in run.stderr


# ---------------------------------------------------------------------------------------------
# Nothing silent on the command line (item 3)
# ---------------------------------------------------------------------------------------------

def test_defaults_are_announced_in_one_line_after_a_good_run(tmp_path):
    (tmp_path / "me.yaml").write_text(athlete_yaml("Me"), encoding="utf-8")
    run = rcmodel("long", "--athlete", "me.yaml", "--shoulder-mm", "80", "332", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    notes = run.stderr.splitlines()
    assert len(notes) == 1 and notes[0].startswith("rcmodel long: note: me.yaml: not in the file")
    assert "chair.mass_kg = 9" in notes[0] and "environment.drag_area_m2 = 0.22" in notes[0]
    assert rcmodel("long", "--shoulder-mm", "80", "332", cwd=tmp_path).stderr == ""


@pytest.mark.parametrize("argv", [["long", "--shoulder-mm", "0.06", "0.33"],
                                  ["sprint", "--pelvis-mm", "0.1", "0.05"],
                                  ["map", "--x-mm", "0", "0.1", "--y-mm", "300", "340",
                                   "--step-mm", "20"]])
def test_a_position_in_metres_on_the_command_line_is_refused(argv, tmp_path):
    """The issue: --shoulder-mm 0.06 0.33 ran and answered 4.56 m/s."""
    run = rcmodel(*argv, cwd=tmp_path)
    assert run.returncode == 2 and run.stdout == ""
    assert "the unit is mm; a value below 1 looks like metres" in run.stderr
    assert len(run.stderr.splitlines()) == 1


# ---------------------------------------------------------------------------------------------
# Help a person can use (item 5)
# ---------------------------------------------------------------------------------------------

def _commands():
    from rcmodel.apps import cli, clihelp

    parser = cli.build_parser()
    out = dict(clihelp.subparsers(parser))
    for name, sub in list(out.items()):
        out.update({f"{name} {k}": v for k, v in clihelp.subparsers(sub).items()})
    return out


@pytest.mark.parametrize("name", sorted(_commands()))
def test_every_command_and_option_says_what_it_is(name):
    import argparse

    sub = _commands()[name]
    assert sub.description and len(sub.description) > 40, name
    for action in sub._actions:
        if isinstance(action, (argparse._HelpAction, argparse._SubParsersAction)):
            continue
        assert action.help and len(action.help) > 10, f"{name} {action.dest}: no help"
        if action.dest.endswith("_mm") and action.nargs == 2:   # a position or a pair of steps
            assert "[mm]" in action.help, f"{name} {action.dest}"
        if action.dest in ("shoulder_mm", "pelvis_mm", "x_mm"):
            assert "rear-wheel centre" in action.help and (
                "forward" in action.help or "BACKWARDS" in action.help), f"{name} {action.dest}"
    text = sub.format_help()
    assert "``" not in text and ":func:" not in text and ":mod:" not in text


def test_defaults_are_shown():
    text = _commands()["long"].format_help()
    assert "(default: 20 2)" in text and "(default: paper)" in text
    assert "pelvis X counts BACKWARDS" in _commands()["sprint"].format_help()


def test_top_level_help_version_and_bare_usage(tmp_path):
    from importlib import metadata

    top = rcmodel("--help", cwd=tmp_path)
    assert top.returncode == 0 and "``" not in top.stdout and ":mod:" not in top.stdout
    assert "rcmodel athlete new --height-m" in top.stdout and "athlete " in top.stdout
    version = rcmodel("--version", cwd=tmp_path)
    assert version.returncode == 0 and version.stdout.strip() == f"rcmodel {metadata.version('rcmodel')}"
    bare = rcmodel(cwd=tmp_path)
    assert bare.returncode == 2 and bare.stdout == ""
    assert bare.stderr.startswith("usage: rcmodel [-h] [--version] COMMAND ...")
    assert "a command is needed: kinematics, cycle, long" in bare.stderr


@pytest.mark.slow
def test_from_athlete_new_to_a_report(tmp_path):
    """The README's 'A new athlete' walk, command by command, as a coach runs it."""
    assert rcmodel(*NEW, "--out", "me.yaml", cwd=tmp_path).returncode == 0
    check = rcmodel("athlete", "check", "me.yaml", cwd=tmp_path)
    assert check.returncode == 0 and "estimated from stature" in check.stdout
    long = rcmodel("long", "--athlete", "me.yaml", "--optimise", "--step-mm", "50", "10", "--json",
                   cwd=tmp_path)
    assert long.returncode == 0 and long.stderr == "", long.stderr
    doc = json.loads(long.stdout)
    assert doc["athlete"] == "Coach's athlete" and 5 < doc["v_max_m_s"] < 15
    sweep = rcmodel("sweep", "me.yaml", "--out", "reports", "--quick", "--no-progress",
                    cwd=tmp_path, timeout=600)
    assert sweep.returncode == 0, sweep.stderr
    assert sweep.stderr == ""                          # a complete file: no note
    result = json.loads((tmp_path / "reports" / "coach-s-athlete.json").read_text(encoding="utf-8"))
    assert result["athlete"]["name"] == "Coach's athlete"
    assert (tmp_path / "reports" / "coach-s-athlete.ipynb").is_file()
