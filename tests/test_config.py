"""Athlete files and parameter sets: the paper's dataset, round trips, and one-line errors."""

import dataclasses

import pytest
import yaml

from _athlete import BODY, athlete_yaml
from rcmodel.apps import cli
from rcmodel.errors import InputError
from rcmodel.inputs import origins
from rcmodel.inputs.config import DEFAULT_ATHLETE, Params, Setup


def test_paper_dataset_matches_paper_sec_2_3():
    """Loiseau et al. 2022 sec. 2.3: arm 250, forearm 300, torso 550 mm; wheel 700, rim 350 mm."""
    s = Setup.from_yaml()
    assert (s.athlete.arm_length_mm, s.athlete.forearm_length_mm, s.athlete.torso_length_mm) == (
        250, 300, 550)
    assert (s.chair.wheel_diameter_mm, s.chair.pushrim_diameter_mm) == (700, 350)
    assert s.limits.torso_deg == (20, 45)
    assert s.limits.shoulder_deg == (-30, 170)
    assert s.limits.elbow_deg == (20, 175)
    assert s.athlete.arm_length_m == pytest.approx(0.25)
    assert s.chair.rim_radius_m == pytest.approx(0.175)


def test_round_trip_through_yaml(tmp_path):
    s = Setup.from_yaml()
    p = tmp_path / "copy.yaml"
    p.write_text(yaml.safe_dump(s.to_dict()), encoding="utf-8")
    assert Setup.from_yaml(p) == s


def test_defaults_fill_missing_sections_and_are_named(tmp_path):
    p = tmp_path / "a.yaml"
    p.write_text(athlete_yaml("Minimal"), encoding="utf-8")
    s = Setup.from_yaml(p)
    assert s.athlete == type(s.athlete)() and s.chair == type(s.chair)()
    assert s.name == "Minimal"
    assert s.origins["athlete.arm_length_mm"] == "file" and s.origins["chair.mass_kg"] == "default"
    note = origins.defaults_note(s)
    assert "chair.mass_kg = 9" in note and "seat.shoulder_mm = [80, 332]" in note
    assert "athlete.arm_length_mm" not in note and "strength_table" not in note
    assert origins.defaults_note(Setup.from_yaml()) is None   # the paper's file gives everything


def test_a_file_with_only_a_name_is_refused(tmp_path):
    """The issue: 'name:' alone used to run as the paper's author (v_max 7.841 m/s)."""
    p = tmp_path / "a.yaml"
    p.write_text("name: New athlete\nathlete: {body_mass_kg: 55}\n", encoding="utf-8")
    with pytest.raises(InputError) as err:
        Setup.from_yaml(p)
    msg = str(err.value)
    assert "arm_length_mm, forearm_length_mm, torso_length_mm, height_m missing" in msg
    assert "body_mass_kg" not in msg.split("missing")[0] and "rcmodel athlete new" in msg


def test_estimate_fills_lengths_from_de_leva(tmp_path):
    """arm = 281.7 / 1741 x h (de Leva 1996 Table 1, female: 275.1 / 1735; forearm + half hand)."""
    p = tmp_path / "a.yaml"
    p.write_text("name: e\nathlete: {arm_length_mm: estimate, forearm_length_mm: estimate, "
                 "torso_length_mm: 520, body_mass_kg: 55, height_m: 1.68, sex: f}\n", encoding="utf-8")
    s = Setup.from_yaml(p)
    assert s.athlete.sex == "female"
    assert s.athlete.arm_length_mm == pytest.approx(275.1 / 1735 * 1680, abs=0.06)
    assert s.athlete.forearm_length_mm == pytest.approx((264.3 + 78.0 / 2) / 1735 * 1680, abs=0.06)
    assert s.athlete.torso_length_mm == 520
    assert s.origins["athlete.arm_length_mm"].startswith("estimate: de Leva 1996")
    assert s.origins["athlete.torso_length_mm"] == "file"


ESTIMATE_ERRORS = {
    "no sex": ("arm_length_mm: estimate, forearm_length_mm: 300, torso_length_mm: 550, "
               "body_mass_kg: 60, height_m: 1.75", ["athlete.arm_length_mm' = estimate",
                                                   "missing: athlete.sex"]),
    "mass": ("arm_length_mm: 250, forearm_length_mm: 300, torso_length_mm: 550, "
             "body_mass_kg: estimate, height_m: 1.75, sex: m", ["athlete.body_mass_kg' = estimate",
                                                               "give the value"]),
    "bad sex": (BODY + ", sex: x", ["athlete.sex' = 'x'", "allowed male, m, female, f"]),
    "bad class": (BODY + ", classification: T99", ["classification' = 'T99'", "T54"]),
}


@pytest.mark.parametrize("case", sorted(ESTIMATE_ERRORS))
def test_estimate_errors_are_one_line(case, tmp_path):
    body, needles = ESTIMATE_ERRORS[case]
    p = tmp_path / "a.yaml"
    p.write_text(f"name: a\nathlete: {{{body}}}\n", encoding="utf-8")
    with pytest.raises(InputError) as err:
        Setup.from_yaml(p)
    assert all(n in str(err.value) for n in needles), str(err.value)


@pytest.mark.parametrize("seat", ["shoulder_mm: [0.06, 0.33]", "pelvis_mm: [0.1, 0.05]",
                                  "shoulder_mm: [80, 0.332]"])
def test_a_seat_in_metres_is_refused(seat, tmp_path):
    """The issue: shoulder_mm [0.06, 0.33] ran and answered 4.56 m/s."""
    p = tmp_path / "a.yaml"
    p.write_text(athlete_yaml() + f"seat: {{{seat}}}\n", encoding="utf-8")
    with pytest.raises(InputError, match="a value below 1 looks like metres"):
        Setup.from_yaml(p)


def test_a_seat_at_zero_is_a_position(tmp_path):
    p = tmp_path / "a.yaml"
    p.write_text(athlete_yaml() + "seat: {pelvis_mm: [0, 50], shoulder_mm: [-20, 300]}\n",
                 encoding="utf-8")
    assert Setup.from_yaml(p).seat.pelvis_mm == (0, 50)


def test_overrides_and_grid_points_are_not_defaults(tmp_path):
    p = tmp_path / "a.yaml"
    p.write_text(athlete_yaml(), encoding="utf-8")
    s = Params.load("calibrated").apply(Setup.from_yaml(p))
    assert s.origins["environment.drag_area_m2"] == "set: parameter set calibrated"
    assert "drag_area_m2" not in origins.defaults_note(s)


def test_setups_are_frozen():
    s = Setup.from_yaml()
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.name = "x"


BAD_FILES = {
    "missing name": ("athlete: {arm_length_mm: 250}\n", ["'name'", "missing"]),
    "negative length": ("name: a\nathlete: {forearm_length_mm: -300}\n",
                        ["athlete.forearm_length_mm", "-300", "100 to 600 mm"]),
    "metres not mm": ("name: a\nathlete: {arm_length_mm: 0.25}\n",
                      ["athlete.arm_length_mm", "0.25", "unit is mm"]),
    "unknown key": ("name: a\nathlete: {arm_lenght_mm: 250}\n",
                    ["athlete.arm_lenght_mm", "did you mean 'athlete.arm_length_mm'"]),
    "not yaml": ("name: a\nathlete: {arm_length_mm: [250\n", ["not valid YAML"]),
    "not a mapping": ("- just\n- a list\n", ["must be a mapping"]),
    "text for a number": ("name: a\nchair: {mass_kg: heavy}\n", ["chair.mass_kg", "'heavy'",
                                                                 "must be a number"]),
    "python tag refused": ("name: !!python/object/apply:os.system ['true']\n",
                           ["not valid YAML"]),
    "limits reversed": ("name: a\nlimits: {elbow_deg: [175, 20]}\n", ["limits.elbow_deg",
                                                                      "min < max"]),
}


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_bad_athlete_file_is_one_line_and_exit_2(case, tmp_path, capsys):
    text, needles = BAD_FILES[case]
    p = tmp_path / "bad.yaml"
    p.write_text(text, encoding="utf-8")
    rc = cli.main(["long", "--shoulder-mm", "80", "332", "--athlete", str(p)])
    err = capsys.readouterr().err
    assert rc == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert str(p) in lines[0]
    assert "Traceback" not in err
    for needle in needles:
        assert needle in lines[0]


def test_missing_file_is_one_line(capsys):
    rc = cli.main(["long", "--shoulder-mm", "80", "332", "--athlete", "no/such/file.yaml"])
    assert rc == 2
    assert "file not found" in capsys.readouterr().err


def test_bad_cli_number_is_one_line(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["cycle", "--shoulder-mm", "80", "332", "--speed-m-s", "-3"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--speed-m-s = -3" in err[0] and "0 to 30 m/s" in err[0]


def test_params_sets_and_errors(tmp_path):
    lit = Params.load()
    assert lit.name == "literature" and lit.sign_rule == "concentric"
    p = tmp_path / "p.yaml"
    p.write_text("name: x\nsign_rule: pull\n", encoding="utf-8")
    with pytest.raises(InputError, match="sign_rule.*'pull'.*concentric, push"):
        Params.load(p)
    with pytest.raises(InputError, match="no such parameter set"):
        Params.load("nonexistent-set")


def test_params_overrides_are_validated(tmp_path):
    p = tmp_path / "p.yaml"
    p.write_text("name: x\noverrides: {athlete.arm_length_mm: 0.3}\n", encoding="utf-8")
    with pytest.raises(InputError, match="unit is mm"):
        Params.load(p).apply(Setup.from_yaml(DEFAULT_ATHLETE))
    p.write_text("name: x\noverrides: {athlete.strength_scale: 1.5}\n", encoding="utf-8")
    assert Params.load(p).apply(Setup.from_yaml()).athlete.strength_scale == 1.5
