"""Hostile inputs (issue 16): every malformed file or option is one line on stderr and exit 2.

Each case writes a malformed athlete file, parameter set, strength table or output path (made by a
fixture in a temporary folder), runs the real command line in-process (``cli.main``) and asserts the
contract: status 2, exactly one line on stderr, no traceback, the line names the file and the field
(the ``needles``) and stays readable (< 400 characters). Paths that could block a reader (a FIFO,
``/dev/zero``) run in a subprocess with a timeout. The "silently wrong" readings of the issue are
checked for the right answer: a duplicate key is refused, ``6e1`` is 60, ``4:10`` is refused.
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from _athlete import athlete_yaml
from rcmodel import io
from rcmodel.apps import cli
from rcmodel.errors import InputError
from rcmodel.inputs import safeyaml
from rcmodel.inputs.config import Params, Setup
from rcmodel.model import search
from rcmodel.model.body import strength

CYCLE = ["cycle", "--shoulder-mm", "80", "332", "--speed-m-s", "5", "--json"]
MAX_LINE = 400


def run(argv, capsys):
    try:
        rc = cli.main(argv)
    except SystemExit as exc:  # argparse errors
        rc = exc.code
    return rc, capsys.readouterr().err


def assert_one_line(rc, err, needles=()):
    assert rc == 2, err[:500]
    assert "Traceback" not in err
    lines = err.strip("\n").split("\n")
    assert len(lines) == 1 and "\r" not in lines[0], err[:500]
    assert len(lines[0]) < MAX_LINE, f"{len(lines[0])} characters: {lines[0][:200]}"
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])
    return lines[0]


def _laughs(levels=9, width=9):
    """A "billion laughs" list: level i holds ``width`` aliases of level i - 1 (width**levels)."""
    items = ["&l0 [" + ", ".join(["lol"] * width) + "]"]
    items += [f"&l{i} [" + ", ".join([f"*l{i - 1}"] * width) + "]" for i in range(1, levels)]
    return "[" + ", ".join(items) + "]"


def _deep(n):
    return "[" * n + "]" * n


N = "name: a\n"
BIG_INT = "1" * 400
HUGE_INT = "9" * 5000  # past Python's 4300-digit int limit
LONG = "x" * 50_000

# text of the athlete file -> needles of the one line
ATHLETE = {
    # duplicate keys and sections (the last used to win silently)
    "dup key": (N + "athlete:\n  arm_length_mm: 250\n  arm_length_mm: 260\n",
                ["duplicate key 'athlete.arm_length_mm'", "line 4", "first at line 3"]),
    "dup section": (N + "athlete: {arm_length_mm: 250}\nchair: {}\nathlete: {body_mass_kg: 70}\n",
                    ["duplicate key 'athlete'", "line 4", "first at line 2"]),
    "dup name": ("name: a\nname: b\n", ["duplicate key 'name'"]),
    "dup flow": (N + "chair: {mass_kg: 9, mass_kg: 10}\n", ["duplicate key 'chair.mass_kg'"]),
    "dup quoted": (N + "athlete: {arm_length_mm: 250, 'arm_length_mm': 251}\n",
                   ["duplicate key 'athlete.arm_length_mm'"]),
    "dup deep": (N + "limits:\n  elbow_deg: [20, 175]\n  elbow_deg: [30, 170]\n",
                 ["duplicate key 'limits.elbow_deg'"]),
    # YAML 1.1 readings: base 60, underscores, yes/no are text under YAML 1.2
    "sexagesimal": (N + "athlete: {body_mass_kg: 4:10}\n",
                    ["athlete.body_mass_kg", "'4:10'", "must be a number", "20 to 200 kg"]),
    "sexagesimal float": (N + "chair: {mass_kg: 1:30.5}\n", ["chair.mass_kg", "'1:30.5'"]),
    "underscore": (N + "chair: {wheelbase_mm: 1_500}\n", ["chair.wheelbase_mm", "'1_500'"]),
    "yes": (N + "chair: {mass_kg: yes}\n", ["chair.mass_kg", "'yes'", "must be a number"]),
    "on": (N + "chair: {mass_kg: on}\n", ["chair.mass_kg", "'on'"]),
    "comma decimal": (N + "athlete: {height_m: '1,75'}\n", ["athlete.height_m", "'1,75'"]),
    "bool": (N + "chair: {mass_kg: true}\n", ["chair.mass_kg", "True", "must be a number"]),
    "null value": (N + "chair: {mass_kg: ~}\n", ["chair.mass_kg", "None", "must be a number"]),
    "explicit str": (N + "chair: {mass_kg: !!str 9}\n", ["chair.mass_kg", "'9'"]),
    # non-finite and too large numbers
    "inf": (N + "chair: {mass_kg: .inf}\n", ["chair.mass_kg", "inf", "finite", "3 to 40 kg"]),
    "-inf": (N + "chair: {mass_kg: -.inf}\n", ["chair.mass_kg", "-inf", "finite"]),
    "nan": (N + "athlete: {strength_scale: .nan}\n", ["athlete.strength_scale", "nan", "finite"]),
    "NaN caps": (N + "athlete: {strength_scale: .NaN}\n", ["athlete.strength_scale", "nan"]),
    "1e400": (N + "chair: {mass_kg: 1e400}\n", ["chair.mass_kg", "inf", "finite"]),
    "-1e400": (N + "seat: {torso_deg: -1e400}\n", ["seat.torso_deg", "-inf", "finite"]),
    "1e-400": (N + "athlete: {arm_length_mm: 1e-400}\n", ["athlete.arm_length_mm", "= 0",
                                                           "100 to 600 mm"]),
    "400 digits": (N + f"athlete: {{body_mass_kg: {BIG_INT}}}\n",
                   ["athlete.body_mass_kg", "an integer of about 400 digits", "20 to 200 kg"]),
    "-400 digits": (N + f"chair: {{mass_kg: -{BIG_INT}}}\n", ["chair.mass_kg", "400 digits"]),
    "5000 digits": (N + f"chair: {{mass_kg: {HUGE_INT}}}\n", ["chair.mass_kg", "finite"]),
    "400 digit float": (N + f"chair: {{mass_kg: {BIG_INT}.5}}\n", ["chair.mass_kg", "inf"]),
    "400 digits in pair": (N + f"seat: {{shoulder_mm: [{BIG_INT}, 1]}}\n", ["seat.shoulder_mm",
                                                                          "400 digits"]),
    "hex out of range": (N + "chair: {mass_kg: 0xFFFF}\n", ["chair.mass_kg", "65535"]),
    "octal out of range": (N + "chair: {mass_kg: 0o777}\n", ["chair.mass_kg", "511"]),
    "bad explicit int": (N + "chair: {mass_kg: !!int 09x}\n", ["not valid YAML", "!!int", "line 2"]),
    "bad explicit float": (N + "chair: {mass_kg: !!float abc}\n", ["not valid YAML", "!!float"]),
    "bad explicit bool": (N + "chair: {mass_kg: !!bool maybe}\n", ["not valid YAML", "!!bool"]),
    # bounded time and memory: nesting, aliases
    "deep flow": (N + "source: " + _deep(1000) + "\n", ["nested deeper than 20 levels"]),
    "deep flow 30000": (N + "source: " + _deep(30000) + "\n", ["nested deeper than 20 levels"]),
    "deep block": (N + "".join("  " * i + f"k{i}:\n" for i in range(40)),
                   ["nested deeper than 20 levels"]),
    "deep in section": (N + "athlete: {arm_length_mm: " + _deep(50) + "}\n", ["nested deeper"]),
    "billion laughs": (N + "source: " + _laughs() + "\n", ["more than 10000 values"]),
    "laughs in a field": (N + "x: &x " + _laughs(6, 10) + "\nathlete: {arm_length_mm: *x}\n",
                          ["more than 10000 values"]),
    "laughs of text": (N + f"source: [&s '{'y' * 5000}', " + ", ".join(["*s"] * 200) + "]\n",
                       ["field 'source'", "must be a text"]),
    "alias chain": (N + "source: [&a0 [x], " + ", ".join(f"&a{i} [*a{i - 1}]" for i in range(1, 60))
                    + "]\n", ["nest deeper than 20"]),
    "recursive alias": (N + "source: &a [*a]\n", ["recursive alias"]),
    "undefined alias": (N + "source: *nope\n", ["not valid YAML", "undefined alias"]),
    "duplicate anchor": (N + "a: &x 1\nb: &x 2\n", ["not valid YAML", "duplicate anchor"]),
    # tags: plain data only
    "python tag": ("name: !!python/object/apply:os.system ['true']\n",
                   ["not valid YAML", "!!python/object/apply:os.system"]),
    "python name tag": ("name: !!python/name:os.system ''\n", ["not valid YAML", "not allowed"]),
    "timestamp": (N + "source: !!timestamp 2020-99-99\n", ["!!timestamp", "not allowed"]),
    "binary": (N + "source: !!binary AAAA\n", ["!!binary", "not allowed"]),
    "set": (N + "source: !!set {a, b}\n", ["!!set", "not allowed"]),
    "omap": (N + "source: !!omap [a: 1]\n", ["!!omap", "not allowed"]),
    "local tag": (N + "source: !foo bar\n", ["'!foo'", "not allowed"]),
    "merge tag": (N + "athlete: {!!merge <<: {arm_length_mm: 250}}\n", ["!!merge", "not allowed"]),
    "merge key": (N + "athlete: {<<: {arm_length_mm: 250}}\n", ["unknown field 'athlete.<<'"]),
    # keys
    "int key": (N + "athlete: {1: 2}\n", ["field name athlete.1 is not a text"]),
    "null key": ("null: 1\n" + N, ["field name None is not a text"]),
    "bool key": (N + "chair: {true: 1}\n", ["field name chair.True is not a text"]),
    "float key": (N + "3.5: x\n", ["field name 3.5 is not a text"]),
    "list key": (N + "? [a, b]\n: 1\n", ["not valid YAML", "a key that is a list"]),
    "map key": (N + "? {a: 1}\n: 1\n", ["not valid YAML", "a key that is a list or mapping"]),
    "long unknown key": (N + "athlete: {" + "k" * 1000 + ": 1}\n", ["unknown field 'athlete.kkk",
                                                                   "k...k", "k'; allowed"]),
    "very long key": (N + "athlete: {" + "k" * 20_000 + ": 1}\n", ["not valid YAML", "line 2"]),
    "typo": (N + "athlete: {arm_lenght_mm: 250}\n", ["did you mean 'athlete.arm_length_mm'"]),
    "unknown section": (N + "wheels: {}\n", ["unknown field 'wheels'"]),
    # name and source
    "name number": ("name: 12\n", ["field 'name' = 12", "must be a text"]),
    "name float": ("name: 6e1\n", ["field 'name' = 60.0", "must be a text"]),
    "name list": ("name: [a, b]\n", ["field 'name' = ['a', 'b']", "must be a text"]),
    "name mapping": ("name: {a: 1}\n", ["field 'name'", "must be a text"]),
    "name bool": ("name: true\n", ["field 'name' = True"]),
    "name too long": ("name: " + "n" * 500 + "\n", ["field 'name'", "500 characters",
                                                    "at most 200"]),
    "name newline": ('name: "a\\nb"\n', ["field 'name'", "one line"]),
    "name escape": ('name: "a\\x1b[31mb"\n', ["field 'name'", "control characters"]),
    "name null": ("name: ~\n", ["'name' is missing"]),
    "name empty": ("name: ''\n", ["'name' is missing"]),
    "source number": (N + "source: 5\n", ["field 'source' = 5", "must be a text"]),
    # shapes
    "empty file": ("", ["got an empty file"]),
    "only a comment": ("# nothing\n", ["got an empty file"]),
    "scalar file": ("hello\n", ["must be a mapping", "got a str"]),
    "list file": ("- a\n- b\n", ["must be a mapping", "got a list"]),
    "two documents": (N + "---\nname: b\n", ["not valid YAML", "line 2"]),
    "section list": (N + "athlete: [1, 2]\n", ["section 'athlete'", "must be a mapping"]),
    "section long text": (N + f"athlete: '{LONG}'\n", ["section 'athlete'", "xxx..."]),
    "long text value": (N + f"athlete: {{arm_length_mm: '{LONG}'}}\n",
                        ["athlete.arm_length_mm", "xxx...", "must be a number"]),
    "long list value": (N + "chair: {mass_kg: [" + ", ".join(["1"] * 5000) + "]}\n",
                        ["chair.mass_kg", "must be a number"]),
    "pair of three": (N + "seat: {shoulder_mm: [1, 2, 3]}\n", ["seat.shoulder_mm", "a pair"]),
    "pair text": (N + "seat: {shoulder_mm: [a, 2]}\n", ["seat.shoulder_mm", "'a'"]),
    "pair nested": (N + "seat: {pelvis_mm: [[1], 2]}\n", ["seat.pelvis_mm", "must be a number"]),
    "pair nan": (N + "seat: {pelvis_mm: [.nan, 2]}\n", ["seat.pelvis_mm", "finite"]),
    "pair scalar": (N + "seat: {pelvis_mm: 5}\n", ["seat.pelvis_mm", "a pair"]),
    "limits reversed": (N + "limits: {elbow_deg: [175, 20]}\n", ["limits.elbow_deg", "min < max"]),
    "metres not mm": (N + "athlete: {arm_length_mm: 0.25}\n", ["athlete.arm_length_mm",
                                                             "unit is mm"]),
    "cm not m": (N + "athlete: {height_m: 175}\n", ["athlete.height_m", "looks like cm"]),
    "drag area text": (N + "environment: {drag_area_m2: samozinoX}\n",
                       ["environment.drag_area_m2", "'samozinoX'"]),
    "table not text": (N + "athlete: {strength_table: 5}\n", ["athlete.strength_table",
                                                            "must be a file path"]),
    # bytes
    "not utf-8": (b"name: \xff\xfe\n", ["not UTF-8", "line 1"]),
    "utf-16": ("name: a\n".encode("utf-16"), ["not UTF-8"]),
    "nul byte": ("name: a\x00b\n", ["not valid YAML"]),
    "tab indent": (N + "athlete:\n\tarm_length_mm: 250\n", ["not valid YAML", "line 3"]),
    "unclosed quote": (N + "source: 'abc\n", ["not valid YAML"]),
    "unclosed flow": (N + "athlete: {arm_length_mm: [250\n", ["not valid YAML"]),
    "over 64 KiB": (N + "#" * 70_000 + "\n", ["bytes; allowed at most 65536"]),
}


@pytest.fixture
def files(tmp_path):
    """Write a named file (text or bytes) in a fresh folder; returns its path."""
    def make(name, content):
        p = tmp_path / name
        p.write_bytes(content if isinstance(content, bytes) else content.encode("utf-8"))
        return p
    return make


@pytest.mark.parametrize("case", list(ATHLETE))
def test_bad_athlete_file(case, files, capsys):
    text, needles = ATHLETE[case]
    p = files("athlete.yaml", text)
    line = assert_one_line(*run([*CYCLE, "--athlete", str(p)], capsys), needles)
    assert str(p) in line


PARAMS = {
    "name number": ("name: 12\n", ["field 'name' = 12", "must be a text"]),
    "name list": ("name: [x]\n", ["field 'name'", "must be a text"]),
    "name null": ("name: ~\n", ["field 'name' = None", "must be a text"]),
    "name newline": ('name: "a\\nb"\n', ["field 'name'", "one line"]),
    "description number": ("description: 3\n", ["field 'description' = 3"]),
    "overrides int key": ("overrides: {1: 2}\n", ["'overrides' has the key 1", "dotted field"]),
    "overrides null key": ("overrides: {~: 2}\n", ["'overrides' has the key None"]),
    "overrides bool key": ("overrides: {true: 1}\n", ["'overrides' has the key True"]),
    "overrides unknown section": ("overrides: {foo.bar: 1}\n", ["unknown field 'overrides.foo.bar'"]),
    "overrides unknown field": ("overrides: {athlete.arm: 1}\n",
                                ["unknown field 'overrides.athlete.arm'"]),
    "overrides section only": ("overrides: {athlete: 1}\n", ["unknown field 'overrides.athlete'"]),
    "overrides metres": ("overrides: {athlete.arm_length_mm: 0.3}\n",
                         ["athlete.arm_length_mm", "unit is mm"]),
    "overrides 400 digits": (f"overrides: {{chair.mass_kg: {BIG_INT}}}\n",
                             ["chair.mass_kg", "400 digits"]),
    "overrides nan": ("overrides: {chair.mass_kg: .nan}\n", ["chair.mass_kg", "finite"]),
    "overrides list": ("overrides: [athlete.strength_scale]\n", ["field 'overrides'", "mapping"]),
    "overrides dup": ("overrides:\n  chair.mass_kg: 9\n  chair.mass_kg: 10\n",
                      ["duplicate key 'overrides.chair.mass_kg'"]),
    "overrides index on a number": ("overrides:\n  chair.mass_kg[0]: 3\n",
                                    ["overrides.chair.mass_kg[0]", "is a number, not a pair"]),
    "overrides index 2": ("overrides:\n  seat.shoulder_mm[2]: 3\n",
                          ["unknown field 'overrides.seat.shoulder_mm[2]'"]),
    "overrides index out of range": ("overrides:\n  seat.shoulder_mm[1]: 3400\n",
                                     ["seat.shoulder_mm", "3400", "-1500 to 1500 mm"]),
    "provenance text": ("provenance: done\n", ["field 'provenance'", "mapping"]),
    "provenance laughs": ("provenance: {x: " + _laughs() + "}\n", ["more than 10000 values"]),
    "provenance deep": ("provenance: " + _deep(100) + "\n", ["nested deeper than 20"]),
    "dup sign rule": ("sign_rule: push\nsign_rule: concentric\n", ["duplicate key 'sign_rule'"]),
    "sign rule long": (f"sign_rule: '{LONG}'\n", ["field 'sign_rule'", "xxx...",
                                                  "allowed concentric, push"]),
    "sign rule number": ("sign_rule: 1\n", ["field 'sign_rule' = 1", "allowed concentric"]),
    "velocity scale 6e1": ("velocity_scale: 6e1\n", ["velocity_scale", "= 60", "0.2 to 5"]),
    "velocity scale base 60": ("velocity_scale: 1:10\n", ["velocity_scale", "'1:10'"]),
    "velocity scale nan": ("velocity_scale: .nan\n", ["velocity_scale", "finite"]),
    "unknown field": ("sign_rul: push\n", ["did you mean 'sign_rule'"]),
    "list file": ("- a\n", ["must be a mapping"]),
    "python tag": ("name: !!python/object:os.system {}\n", ["not valid YAML", "not allowed"]),
}


@pytest.mark.parametrize("case", list(PARAMS))
def test_bad_parameter_set(case, files, capsys):
    text, needles = PARAMS[case]
    p = files("params.yaml", text)
    line = assert_one_line(*run([*CYCLE, "--params", str(p)], capsys), needles)
    assert str(p) in line


def _table(rows=None, *, header="joint,direction,angle_deg,velocity_deg_s,torque_Nm"):
    if rows is None:
        rows = [f"{j},{d},{a},{v},50" for j, d in strength.ACTUATORS for a in (0, 60, 120)
                for v in (0, 180, 360)]
    return "\n".join([header, *rows]) + "\n"


def _replace_row(i, row):
    rows = _table().splitlines()[1:]
    rows[i] = row
    return _table(rows)


FULL = _table().splitlines()[1:]
TABLES = {
    "duplicate in place of a missing row": (_replace_row(8, FULL[7]),
                                            ["row 10", "a duplicate of row 9", "shoulder flexion"]),
    "duplicate added": (_table([*FULL, FULL[0]]), ["a duplicate of row 2"]),
    "missing grid point": (_table(FULL[1:]), ["shoulder flexion lacks the grid point",
                                              "angle_deg 0, velocity_deg_s 0", "1 of 3 angles"]),
    "missing actuator": (_table([r for r in FULL if not r.startswith("elbow,extension")]),
                         ["no rows for elbow extension"]),
    "one angle": (_table([r for r in FULL if r.split(",")[2] == "0"]), [">= 2 angles"]),
    "nan torque": (_replace_row(3, "shoulder,flexion,60,0,nan"), ["row 5", "torque_Nm", "'nan'",
                                                                  "finite"]),
    "inf torque": (_replace_row(3, "shoulder,flexion,60,0,inf"), ["row 5", "'inf'", "finite"]),
    "empty cell": (_replace_row(3, "shoulder,flexion,60,0,"), ["row 5", "torque_Nm", "''"]),
    "text cell": (_replace_row(3, "shoulder,flexion,60,zero,50"), ["row 5", "velocity_deg_s",
                                                                   "'zero'"]),
    "400 digit cell": (_replace_row(3, f"shoulder,flexion,60,0,{BIG_INT}"),
                       ["row 5", "torque_Nm", "finite", "1111"]),
    "long text cell": (_replace_row(3, f"shoulder,flexion,60,0,{LONG}"), ["row 5", "xxx..."]),
    "negative velocity": (_replace_row(3, "shoulder,flexion,60,-5,50"),
                          ["row 5", "velocity_deg_s", "= -5", "0 to 3000 deg/s"]),
    "torque too large": (_replace_row(3, "shoulder,flexion,60,0,5000"),
                         ["row 5", "torque_Nm", "= 5000", "0 to 1000 N m"]),
    "angle out of range": (_replace_row(3, "shoulder,flexion,600,0,50"), ["angle_deg", "= 600"]),
    "unknown joint": (_replace_row(3, "knee,flexion,60,0,50"), ["row 5", "field 'joint' = 'knee'",
                                                               "allowed shoulder, elbow"]),
    "unknown direction": (_replace_row(3, "elbow,pronation,60,0,50"),
                          ["field 'direction' = 'pronation'"]),
    "velocities too close": (_table([r.replace(",180,", ",1e-300,") for r in FULL]),
                             ["shoulder flexion", "velocity_deg_s values 1e-300 apart",
                              "at least 0.01"]),
    "missing column": (_table([r.rsplit(",", 1)[0] for r in FULL],
                              header="joint,direction,angle_deg,velocity_deg_s"),
                       ["lacks column(s) torque_Nm"]),
    "ragged row": (_replace_row(3, "shoulder,flexion,60,0,50,7,8"), ["not a readable CSV"]),
    "only header": (_table([]), ["no rows for shoulder flexion"]),
    "empty file": ("", ["not a readable CSV"]),
    "binary": (b"\x89PNG\r\n\x1a\n\x00\x00", ["not UTF-8"]),
    "over 2 MiB": (_table() + "#" * (3 * 1024 * 1024), ["allowed at most 2097152"]),
}


@pytest.mark.parametrize("case", list(TABLES))
def test_bad_strength_table(case, files, capsys):
    text, needles = TABLES[case]
    table = files("torques.csv", text)
    p = files("athlete.yaml", athlete_yaml(extra="strength_table: torques.csv"))
    line = assert_one_line(*run([*CYCLE, "--athlete", str(p)], capsys), needles)
    assert str(table) in line


def test_full_table_is_accepted(files):
    """The table the corpus breaks is itself valid: 4 actuators x 3 angles x 3 velocities, 50 N m."""
    model = strength.from_table(files("torques.csv", _table()))
    assert model.torque(0, 1.0, 2.0) == pytest.approx(50.0)


# paths that are not files: in-process (the loader never blocks); FIFOs and /dev/zero also in a
# subprocess with a timeout, so that a regression would fail instead of hanging the suite
def _special(kind, tmp_path):
    if kind == "folder":
        return str(tmp_path)
    if kind == "missing":
        return str(tmp_path / "no" / "such.yaml")
    if kind == "fifo":
        os.mkfifo(tmp_path / "fifo")
        return str(tmp_path / "fifo")
    if kind == "symlink loop":
        os.symlink(tmp_path / "loop", tmp_path / "loop")
        return str(tmp_path / "loop")
    if kind == "long name":
        return str(tmp_path / ("n" * 5000))
    if kind == "nul":
        return "a\x00b.yaml"
    return kind  # a device or a /proc file


SPECIAL = {"folder": "is a folder", "missing": "not found", "fifo": "not a regular file",
           "/dev/zero": "not a regular file", "/dev/null": "not a regular file",
           "/proc/self/mem": "cannot read", "symlink loop": "cannot read",
           "long name": "cannot read", "nul": "cannot read"}


@pytest.mark.parametrize("option", ["--athlete", "--params", "table"])
@pytest.mark.parametrize("kind", list(SPECIAL))
def test_path_that_is_not_a_file(option, kind, tmp_path, files, capsys):
    path = _special(kind, tmp_path)
    if option == "table":
        if kind == "nul":
            path = "a\\0b.csv"  # the YAML escape of a NUL byte
        p = files("athlete.yaml", athlete_yaml(extra=f'strength_table: "{path}"'))
        argv = [*CYCLE, "--athlete", str(p)]
    else:
        argv = [*CYCLE, option, path]
    unknown_set = option == "--params" and kind in ("missing", "nul", "long name", "symlink loop")
    needles = ["no such parameter set" if unknown_set else SPECIAL[kind]]
    assert_one_line(*run(argv, capsys), needles)


@pytest.mark.parametrize("where", ["--athlete", "table"])
@pytest.mark.parametrize("kind", ["fifo", "/dev/zero"])
def test_blocking_paths_do_not_hang(kind, where, tmp_path, files):
    path = _special(kind, tmp_path)
    if where == "table":
        athlete = files("athlete.yaml", athlete_yaml(extra=f'strength_table: "{path}"'))
        argv = [*CYCLE, "--athlete", str(athlete)]
    else:
        argv = [*CYCLE, "--athlete", path]
    r = subprocess.run([sys.executable, "-m", "rcmodel.apps.cli", *argv], capture_output=True,
                       text=True, timeout=60)
    assert_one_line(r.returncode, r.stderr, ["not a regular file"])


OUTPUT_COMMANDS = {
    "map": ["map", "--x-mm", "0", "10", "--y-mm", "300", "310", "--step-mm", "10", "--csv"],
    "kinematics": ["kinematics", "--shoulder-mm", "80", "332", "--csv"],
    "cycle": ["cycle", "--shoulder-mm", "80", "332", "--speed-m-s", "5", "--csv"],
    "sprint": ["sprint", "--pelvis-mm", "100", "50", "--csv"],
    "calibrate": ["calibrate", "--out"],
}
OUTPUTS = {"/proc": "cannot write there", "folder": "is a folder", "no parent": "does not exist",
           "parent is a file": "is not a folder", "/dev/null": "not a regular file",
           "fifo": "not a regular file"}


@pytest.mark.parametrize("command", list(OUTPUT_COMMANDS))
@pytest.mark.parametrize("kind", list(OUTPUTS))
def test_unwritable_output(command, kind, tmp_path, capsys):
    dest = {"/proc": "/proc/rcmodel-test.csv", "folder": str(tmp_path),
            "no parent": str(tmp_path / "no" / "out.csv"),
            "parent is a file": str(tmp_path / "file.txt" / "out.csv"),
            "/dev/null": "/dev/null", "fifo": str(tmp_path / "fifo")}[kind]
    (tmp_path / "file.txt").write_text("keep\n")
    if kind == "fifo":
        os.mkfifo(dest)
    option = OUTPUT_COMMANDS[command][-1]
    assert_one_line(*run([*OUTPUT_COMMANDS[command], dest], capsys), [option, OUTPUTS[kind]])
    assert (tmp_path / "file.txt").read_text() == "keep\n"


def test_failed_write_keeps_the_previous_file(tmp_path, monkeypatch, capsys):
    """A rename that fails leaves the old file whole and no temporary file behind."""
    out = tmp_path / "k.csv"
    out.write_text("previous\n")
    argv = ["kinematics", "--shoulder-mm", "80", "332", "--csv", str(out)]

    def broken(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(io.os, "replace", broken)
    assert_one_line(*run(argv, capsys), ["k.csv", "No space left on device"])
    assert out.read_text() == "previous\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["k.csv"]
    monkeypatch.undo()
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: 12\n")
    assert_one_line(*run([*argv[:-2], "--athlete", str(bad), "--csv", str(out)], capsys))
    assert out.read_text() == "previous\n"
    assert cli.main(argv) == 0 and out.read_text().startswith("alpha_deg,")


GRIDS = {
    "map under the old position cap": (["map", "--x-mm", "-1500", "1500", "--y-mm", "0", "599",
                                        "--step-mm", "1"], ["--step-mm = 1", "1800600 positions",
                                                            "x 360 (alpha steps)", "1e+08"]),
    "map 0.5 mm": (["map", "--x-mm", "-100", "200", "--y-mm", "200", "500", "--step-mm", "0.5"],
                   ["361201 positions", "allowed at most 1e+08"]),
    "long search 0.5 mm": (["long", "--optimise", "--step-mm", "0.5", "0.5"], ["--step-mm = 0.5 0.5",
                                                                              "1e+08"]),
    "sprint search 2 mm": (["sprint", "--optimise", "--step-mm", "2", "2"],
                           ["--step-mm = 2 2", "26 torso angles", "4e+08"]),
    "sprint 10 km fine": (["sprint", "--optimise", "--step-mm", "20", "0.5", "--distance-m",
                           "10000"], ["4548 cycles", "4e+08"]),
}


@pytest.mark.parametrize("case", list(GRIDS))
def test_grid_bounded_by_its_work(case, capsys):
    argv, needles = GRIDS[case]
    assert_one_line(*run(argv, capsys), needles)


def test_default_searches_are_within_the_bound():
    """Independent count: box -100..200 at 20 mm is 16 x 16; the fine grid +-20 mm at 2 mm 21 x 21."""
    assert search.search_positions((-100, 200), (200, 500), (20, 2)) == 16 * 16 + 21 * 21
    search.check_work("--step-mm", "20 2", 16 * 16 + 21 * 21, 360, "alpha steps")
    search.check_work("--step-mm", "20 2", 26 * 26 + 21 * 21, 26 * (360 + 46), "sprint",
                      search.MAX_SPRINT_WORK)


OPTIONS = {"nan": "nan", "inf": "inf", "1e400": "1e400", "400 digits": BIG_INT,
           "base 60": "4:10", "empty": "", "long text": LONG}


@pytest.mark.parametrize("case", list(OPTIONS))
def test_bad_number_option(case, capsys):
    argv = ["cycle", "--shoulder-mm", "80", "332", "--speed-m-s", OPTIONS[case]]
    assert_one_line(*run(argv, capsys), ["--speed-m-s"])


# the readings the issue found silently wrong, checked for the right answer
def test_yaml_1_2_numbers_are_read_right(files):
    p = files("a.yaml", "name: a\nathlete: {body_mass_kg: 6e1, torso_length_mm: 5.5e2, "
                        "arm_length_mm: 250, forearm_length_mm: 300, height_m: 1.75}\n"
                        "chair: {mass_kg: 010, wheelbase_mm: 0x5DC}\nseat: {torso_deg: +2.e1}\n")
    s = Setup.from_yaml(p)
    assert s.athlete.body_mass_kg == 60.0 and s.athlete.torso_length_mm == 550.0
    assert s.chair.mass_kg == 10.0          # YAML 1.2: decimal 10 (YAML 1.1: octal 8)
    assert s.chair.wheelbase_mm == 1500.0   # 0x5DC = 5 * 256 + 13 * 16 + 12
    assert s.seat.torso_deg == 20.0


def test_base_60_is_not_250(files):
    p = files("a.yaml", "name: a\nathlete: {arm_length_mm: 4:10}\n")
    with pytest.raises(InputError, match=r"'4:10': must be a number"):
        Setup.from_yaml(p)


def test_duplicate_section_does_not_reset_measured_values(files):
    p = files("a.yaml", "name: a\nathlete: {arm_length_mm: 280}\nathlete: {body_mass_kg: 70}\n")
    with pytest.raises(InputError, match="duplicate key 'athlete'"):
        Setup.from_yaml(p)


def test_indexed_override_sets_one_coordinate(files):
    p = Params.load(files("p.yaml", "name: x\noverrides:\n  seat.shoulder_mm[1]: 340\n"))
    assert p.apply(Setup(name="a")).seat.shoulder_mm == (Setup(name="a").seat.shoulder_mm[0], 340)


def test_parameter_set_with_numeric_name_is_refused(files):
    with pytest.raises(InputError, match="field 'name' = 3"):
        Params.load(files("p.yaml", "name: 3\n"))


def test_shipped_files_still_load():
    from rcmodel.inputs.config import ATHLETES_DIR, PARAMETERS_DIR

    for p in sorted(ATHLETES_DIR.glob("*.yaml")):
        assert Setup.from_yaml(p).name
    for p in sorted(PARAMETERS_DIR.glob("*.yaml")):
        assert Params.load(p).name == p.stem


def test_show_is_bounded():
    nested = [[list(range(10_000))] * 1000] * 1000   # 1e10 leaves, shared
    assert len(safeyaml.show(nested)) < 100
    assert len(safeyaml.show("x" * 10**6)) < 100
    assert "digits" in safeyaml.show(10 ** 4000)


def test_corpus_size():
    """Issue 16 asks for at least 100 malformed inputs."""
    n = (len(ATHLETE) + len(PARAMS) + len(TABLES) + 3 * len(SPECIAL) + 4
         + len(OUTPUT_COMMANDS) * len(OUTPUTS) + 1 + len(GRIDS) + len(OPTIONS))
    assert n >= 100, n
