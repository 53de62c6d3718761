"""Every output name the command line, the sweep's summary and the athlete result emit is in the
nomenclature (:mod:`rcmodel.nomenclature`), with a unit and a meaning; one edge flag, one finish
speed, catch/release as alpha."""

from __future__ import annotations

import csv
import io
import json

import pytest

from rcmodel import nomenclature
from rcmodel.apps import cli
from rcmodel.inputs import config

#: Commands whose JSON answers and CSV tables are collected (coarse grids: seconds each).
JSON_COMMANDS = [
    ["long", "--shoulder-mm", "80", "332", "--json"],
    ["long", "--optimise", "--step-mm", "50", "25", "--json"],
    ["long", "--model", "push", "--shoulder-mm", "80", "332", "--json"],
    ["long", "--model", "push", "--optimise", "--step-mm", "100", "50", "--json"],
    ["cycle", "--shoulder-mm", "80", "332", "--speed-m-s", "8", "--json"],
    ["sprint", "--json"],
    ["sprint", "--optimise", "--step-mm", "100", "50", "--json"],
    ["sprint", "--model", "push", "--json"],
    ["seat", "--quick", "--json"],
    ["seat", "--event", "sprint", "--quick", "--json"],
]
CSV_COMMANDS = [
    ["kinematics", "--shoulder-mm", "80", "332", "--csv", "-"],
    ["map", "--x-mm", "0", "40", "--y-mm", "300", "340", "--step-mm", "20", "--csv", "-"],
    ["map", "--model", "push", "--x-mm", "0", "40", "--y-mm", "300", "340", "--step-mm", "20",
     "--csv", "-"],
    ["sprint", "--csv", "-"],
    ["sprint", "--model", "push", "--csv", "-"],
]


def _keys(obj, skip=()) -> set[str]:
    """Every mapping key in a JSON-like object, not descending into the ``skip`` keys."""
    out = set()
    if isinstance(obj, dict):
        for k, v in obj.items():
            out.add(k)
            if k not in skip:
                out |= _keys(v, skip)
    elif isinstance(obj, list):
        for v in obj:
            out |= _keys(v, skip)
    return out


def _run(argv, capsys) -> str:
    assert cli.main(argv) == 0, argv
    return capsys.readouterr().out


def test_every_name_has_a_unit_and_a_meaning():
    """Guards the table itself: a unit (or a kind) and a sentence for every name, no duplicates
    of meaning under two names for the flags the issue settled."""
    for name, (unit, meaning) in nomenclature.NAMES.items():
        assert isinstance(unit, str) and len(meaning) > 10, name
        suffix_units = {"_mm": "mm", "_m_s": "m/s", "_deg": "deg", "_J": "J", "_hz": "Hz", "_N": "N"}
        for suffix, u in suffix_units.items():
            if name.endswith(suffix) and not name.endswith("_deg_s"):
                assert unit == u, f"{name}: unit {unit!r}, its suffix says {u!r}"
    assert [r["name"] for r in nomenclature.rows()] == sorted(nomenclature.NAMES)


@pytest.mark.slow
def test_every_cli_key_and_column_is_in_the_nomenclature(capsys):
    """Guards the contract: a new JSON key or CSV column cannot appear without its entry."""
    seen = set()
    for argv in JSON_COMMANDS:
        seen |= _keys(json.loads(_run(argv, capsys)))
    for argv in CSV_COMMANDS:
        seen |= set(next(csv.reader(io.StringIO(_run(argv, capsys)))))
    missing = sorted(seen - set(nomenclature.NAMES))
    assert not missing, f"names emitted but not in rcmodel.nomenclature: {missing}"


@pytest.mark.slow
def test_every_result_and_summary_name_is_in_the_nomenclature():
    """Guards the sweep's files: the athlete result's keys (its ``setup`` and ``params`` sections
    are the input fields, checked against their definitions) and the summary columns."""
    from rcmodel.report import tables
    from rcmodel.studies.athlete import athlete_result

    setup, params = config.load(None, None)
    result = athlete_result(setup, params, quick=True, model="both")
    names = _keys(result, skip=("setup", "params"))
    columns = set(tables.summary_row(result)) | set(tables.SUMMARY_COLUMNS
                                                      + tables.SPRINT_SUMMARY_COLUMNS
                                                      + tables.PUSH_SUMMARY_COLUMNS)
    missing = sorted((names | columns) - set(nomenclature.NAMES))
    assert not missing, f"names emitted but not in rcmodel.nomenclature: {missing}"
    import dataclasses

    sections = {"athlete": config.Athlete, "chair": config.Chair, "limits": config.Limits,
                "seat": config.Seat, "environment": config.Environment}
    for section, klass in sections.items():
        fields = {f.name for f in dataclasses.fields(klass)}
        assert set(result["setup"][section]) <= fields, section
    assert set(result["params"]) <= {f.name for f in dataclasses.fields(config.Params)}

def test_one_edge_flag_one_finish_speed_one_catch_convention():
    """Guards the names the issue settled: the old ones are not in the table as synonyms."""
    for old in ("at_box_edge", "cycle_best_at_box_edge", "cycle_at_box_edge", "v_end_finish_m_s",
                "catch_alpha_deg", "time_s", "speed_catch_deg"):
        assert old not in nomenclature.NAMES
    assert "alpha" in nomenclature.meaning("catch_deg")
    assert "finish line" in nomenclature.meaning("v_finish_m_s")
