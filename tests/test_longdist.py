"""Long-distance model: exact root vs the paper's incremental loop, monotonicity, search, CLI."""

import json

import numpy as np
import pytest

from rcmodel.apps import cli
from rcmodel.model import search
from rcmodel.model.body import resistance
from rcmodel.model.paper import cycle, longdist


def test_exact_agrees_with_incremental_within_its_step(paper):
    setup, params = paper
    rng = np.random.default_rng(7)
    xs, ys = rng.uniform(-0.1, 0.2, 30), rng.uniform(0.2, 0.5, 30)
    exact = longdist.max_speed(setup, params, xs, ys).v_max_m_s
    inc = longdist.max_speed(setup, params, xs, ys, method="incremental", step_m_s=0.01).v_max_m_s
    assert np.all(inc - exact >= -1e-9)
    assert np.all(inc - exact <= 0.01 + 1e-9)


def test_exact_root_balances_energy(paper):
    setup, params = paper
    v = float(longdist.max_speed(setup, params, 0.08, 0.332).v_max_m_s)
    w = cycle.work(cycle.terms(setup, params, 0.08, 0.332), v)
    assert w == pytest.approx(resistance.energy_needed(setup, v), rel=1e-9)


@pytest.mark.parametrize("field,lo,hi,direction", [
    ("athlete.strength_scale", 0.8, 1.2, +1),
    ("environment.drag_area_m2", 0.18, 0.26, -1),
    ("environment.rolling_coefficient", 0.005, 0.012, -1),
])
def test_v_max_moves_the_right_way(paper, field, lo, hi, direction):
    setup, params = paper
    v = [float(longdist.max_speed(setup.replace(**{field: x}), params, 0.08, 0.332).v_max_m_s)
         for x in (lo, hi)]
    assert (v[1] - v[0]) * direction > 0


def test_no_reach_and_too_weak_give_zero_with_reason(paper):
    setup, params = paper
    r = longdist.max_speed(setup, params, [1.4, 0.08], [1.4, 0.332])
    assert r.v_max_m_s[0] == 0 and r.reason[0] == "no_reach"
    assert r.v_max_m_s[1] > 0 and r.reason[1] == ""
    assert "cannot hold the rim" in r.message(0)
    weak = setup.replace(**{"athlete.strength_scale": 0.01})
    w = longdist.max_speed(weak, params, 0.08, 0.332)
    assert float(w.v_max_m_s) == 0 and str(w.reason) == "too_weak"
    assert not np.isnan(r.v_max_m_s).any()


def test_float32_map_matches_float64(paper):
    setup, params = paper
    xs, ys = np.meshgrid(np.linspace(-0.1, 0.2, 7), np.linspace(0.2, 0.5, 6))
    a = longdist.max_speed(setup, params, xs, ys).v_max_m_s
    b = longdist.max_speed(setup, params, xs, ys, dtype=np.float32).v_max_m_s
    np.testing.assert_allclose(b, a, atol=1e-3)


def test_coarse_to_fine_finds_a_synthetic_optimum():
    def bowl(x, y):
        return 9.0 - ((x - 37.3) / 100) ** 2 - ((y - 321.7) / 80) ** 2

    r = search.coarse_to_fine(bowl, (-100, 200), (200, 500), (20, 2))
    assert r.coarse[:2] == (40.0, 320.0)
    assert r.fine[:2] == (38.0, 322.0)
    assert r.refined[0] == pytest.approx(37.3, abs=0.05)
    assert r.refined[1] == pytest.approx(321.7, abs=0.05)
    m = search.coarse_to_fine(lambda x, y: -bowl(x, y), (-100, 200), (200, 500), maximise=False)
    assert m.refined[0] == pytest.approx(37.3, abs=0.05)


def test_map_axes_and_shape(paper):
    setup, params = paper
    m = longdist.speed_map(setup, params, [0, 20, 40, 60], [300, 320, 340])
    assert m.v_max_m_s.shape == (3, 4) and m.energy_J.shape == (3, 4)
    df = m.to_frame()
    assert list(df.columns[:4]) == ["x_mm", "y_mm", "v_max_m_s", "energy_J"]
    row = df[(df.x_mm == 40) & (df.y_mm == 320)].iloc[0]
    assert row.v_max_m_s == pytest.approx(float(
        longdist.max_speed(setup, params, 0.04, 0.32).v_max_m_s), rel=1e-9)
    assert search.grid_mm(-100, 200, 2).size == 151


def test_cli_long_and_optimise_json(capsys):
    assert cli.main(["long", "--shoulder-mm", "80", "332", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert {"shoulder_mm", "v_max_m_s", "energy_J", "contact_deg"} <= set(d)
    assert d["energy_J"] == pytest.approx(d["energy_needed_J"], rel=1e-9)
    assert cli.main(["long", "--optimise", "--step-mm", "50", "10", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    for key in ("coarse", "fine"):
        assert set(d[key]) == {"shoulder_mm", "v_max_m_s"}
    assert d["fine"]["v_max_m_s"] >= d["coarse"]["v_max_m_s"]


def test_cli_map_csv(tmp_path, capsys):
    out = tmp_path / "m.csv"
    assert cli.main(["map", "--x-mm", "0", "100", "--y-mm", "300", "400", "--step-mm", "50",
                     "--csv", str(out)]) == 0
    lines = out.read_text().splitlines()
    assert lines[0] == "x_mm,y_mm,v_max_m_s,energy_J" and len(lines) == 10
    rc = cli.main(["map", "--x-mm", "100", "0", "--y-mm", "300", "400", "--step-mm", "50"])
    assert rc == 2 and "needs A < B" in capsys.readouterr().err
