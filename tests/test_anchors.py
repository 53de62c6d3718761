"""Regression anchors: the literature set's headline numbers at the paper's positions.

The pinned values are in ``tests/data/anchors_literature.json``. They are NOT the paper's numbers
(those are in :mod:`rcmodel.paper`; the literature set does not reproduce them, see the book's
reproduction page): they are what this model computed when the file was written, so that a change
of any of them is a decision, not an accident. The file was produced by the documented command

    .venv/bin/python tests/test_anchors.py --write

which runs the three ``rcmodel`` commands named in the file's ``produced_by`` and stores their
JSON output. Rerun it (and say why in the commit) only when a change of the model is intended.
Next to each pin the tests check an independent relation by hand (the resistance formula, the
energy balance, the sprint's timing rule), so that the file cannot pin an inconsistent state.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from rcmodel import paper
from rcmodel.inputs.config import Params, Setup
from rcmodel.model.paper import cycle, longdist, sprint

REFERENCE = Path(__file__).resolve().parent / "data" / "anchors_literature.json"
X_MM, Y_MM = paper.LONG_FINE_SHOULDER_MM
PX_MM, PY_MM = paper.SPRINT_START_PELVIS_MM
V_PAPER = paper.LONG_FINE_V_MAX_M_S
COMMANDS = {
    "cycle": ["cycle", "--shoulder-mm", f"{X_MM:g}", f"{Y_MM:g}", "--speed-m-s", f"{V_PAPER:g}",
              "--params", "literature", "--json"],
    "long": ["long", "--shoulder-mm", f"{X_MM:g}", f"{Y_MM:g}", "--params", "literature", "--json"],
    "sprint": ["sprint", "--pelvis-mm", f"{PX_MM:g}", f"{PY_MM:g}", "--params", "literature",
               "--json"],
}
#: Relative tolerance of the pins: far below any modelling change, above float32 map noise.
REL = 1e-6


@pytest.fixture(scope="module")
def ref():
    return json.loads(REFERENCE.read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def literature():
    return Setup.from_yaml(), Params.load("literature")


def _e_n(v):
    """E_n(v) by hand for the paper's dataset (test_resistance.py derives each factor)."""
    m, g, mu, rho, cda, d_wheel = 69.0, 9.81, 0.008, 1.205, 0.22, 0.700
    return (mu * m * g + 0.5 * rho * cda * v * v) * math.pi * d_wheel


def test_reference_file_says_how_it_was_made(ref):
    """Guards the provenance of the pins: the commands that produced them are in the file."""
    assert ref["produced_by"]["command"] == "python tests/test_anchors.py --write"
    assert {k: v for k, v in ref["produced_by"]["rcmodel"].items()} == {
        k: " ".join(["rcmodel", *c]) for k, c in COMMANDS.items()}


def test_cycle_energy_at_the_paper_optimum_and_speed(literature, ref):
    """Guards W at shoulder (80, 332) mm and 8.88 m/s (the paper's Fig. 4 setting)."""
    setup, params = literature
    w = float(cycle.work(cycle.terms(setup, params, X_MM / 1000, Y_MM / 1000), V_PAPER))
    assert w == pytest.approx(ref["cycle"]["energy_J"], rel=REL)
    assert ref["cycle"]["energy_needed_J"] == pytest.approx(_e_n(V_PAPER), rel=1e-12)


def test_v_max_at_the_paper_optimum(literature, ref):
    """Guards the long-distance v_max at shoulder (80, 332) mm, where W(v) = E_n(v) by hand."""
    setup, params = literature
    v = float(longdist.max_speed(setup, params, X_MM / 1000, Y_MM / 1000).v_max_m_s)
    assert v == pytest.approx(ref["long"]["v_max_m_s"], rel=REL)
    w = float(cycle.work(cycle.terms(setup, params, X_MM / 1000, Y_MM / 1000), v))
    assert w == pytest.approx(_e_n(v), rel=1e-6)          # the definition of v_max, by hand


def test_t_100m_from_the_paper_first_pelvis(literature, ref):
    """Guards the sprint's 100 m time at pelvis (100, 50) mm, retimed by hand from its cycles."""
    setup, params = literature
    r = sprint.simulate(setup, params, PX_MM / 1000, PY_MM / 1000)
    assert r.summary["t_100m_s"] == pytest.approx(ref["sprint"]["t_100m_s"], rel=REL)
    assert r.summary["v_max_m_s"] == pytest.approx(ref["sprint"]["v_max_m_s"], rel=REL)
    # static start rule by hand: 2 d / v_1 for the first cycle, d / v_k after, the last one cut
    d, m = math.pi * 0.700, 69.0
    v = [0.0]
    for w, e in zip(r.table["energy_J"], r.table["energy_needed_J"], strict=True):
        v.append(math.sqrt(v[-1] ** 2 + 2 * (w - e) / m))
    n = len(v) - 1
    assert n == math.ceil(100.0 / d)
    t = 2 * d / v[1] + sum(d / vk for vk in v[1:n - 1])   # cycle k runs at v_k
    s = 100.0 - (n - 1) * d                     # distance left in the last cycle, at speed v_{n-1}
    t += s / v[n - 1] if n > 1 else 2 * s / v[1]
    assert t == pytest.approx(ref["sprint"]["t_100m_s"], rel=1e-9)


def _write():
    out = {"produced_by": {"command": "python tests/test_anchors.py --write",
                           "rcmodel": {k: " ".join(["rcmodel", *c]) for k, c in COMMANDS.items()},
                           "note": "the model's own numbers (literature set), not the paper's"}}
    for key, args in COMMANDS.items():
        run = subprocess.run([sys.executable, "-m", "rcmodel.apps.cli", *args], check=True,
                             capture_output=True, text=True)
        out[key] = json.loads(run.stdout)
    REFERENCE.write_text(json.dumps(out, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    print(f"wrote {REFERENCE}")


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: python tests/test_anchors.py --write")
    _write()
