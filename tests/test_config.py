"""Athlete files and parameter sets: the paper's dataset, round trips, and one-line errors."""

import dataclasses

import pytest
import yaml

from rcmodel.apps import cli
from rcmodel.errors import InputError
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


def test_defaults_fill_missing_sections(tmp_path):
    p = tmp_path / "a.yaml"
    p.write_text("name: Minimal\n", encoding="utf-8")
    s = Setup.from_yaml(p)
    assert s.athlete == type(s.athlete)()
    assert s.name == "Minimal"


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
