"""The seat question (issue 13, item 8): rcmodel.studies.seat and rcmodel.figures.seat.

References are independent of the code under test: the search box and the wheel radius are read
from the model's constants and the athlete files, the measured numbers from the CSV with the
csv module, and the physical relations (frequency = 1 / cycle time, a constrained optimum no
better than the free one, a recovery no shorter than its floor) are checked directly.
"""

from __future__ import annotations

import csv

import numpy as np
import pytest

from rcmodel.inputs.config import load
from rcmodel.model.paper.longdist import SEARCH_BOX_MM
from rcmodel.model.push import cruise
from rcmodel.studies import seat
from rcmodel.studies.push_validation import PROPULSION_CYCLE

COARSE = (50.0, 10.0)


def _on_edge(p):
    """Independent edge test: a coordinate equal to one of the box's bounds."""
    return bool(np.isclose(p[0], SEARCH_BOX_MM["x"]).any() or np.isclose(p[1], SEARCH_BOX_MM["y"]).any())


def _inside_closed_box(p):
    return (SEARCH_BOX_MM["x"][0] - 1e-9 <= p[0] <= SEARCH_BOX_MM["x"][1] + 1e-9
            and SEARCH_BOX_MM["y"][0] - 1e-9 <= p[1] <= SEARCH_BOX_MM["y"][1] + 1e-9)


def _measured(quantity):
    with open(PROPULSION_CYCLE, newline="", encoding="utf-8") as fh:
        return [float(r["value"]) for r in csv.DictReader(fh) if r["quantity"] == quantity]


@pytest.fixture(scope="module")
def paper_study():
    """The page's study for the paper's dataset only, on coarse grids."""
    return seat.study(seat.athlete_files()[:1], steps_mm=COARSE)


def test_paper_dataset_comes_first():
    files = seat.athlete_files()
    assert files[0].stem == "paper" and len(files) >= 2


def test_outward_direction_of_corner_edge_and_interior():
    (x0, x1), (y0, y1) = SEARCH_BOX_MM["x"], SEARCH_BOX_MM["y"]
    assert seat.outward_mm((x0, y0)) == (-1.0, -1.0)
    assert seat.outward_mm((x1, (y0 + y1) / 2)) == (1.0, 0.0)
    assert seat.outward_mm(((x0 + x1) / 2, (y0 + y1) / 2)) == (0.0, 0.0)


def test_edge_flags_agree_with_the_coordinates(paper_study):
    for rows in (paper_study.free, paper_study.wheel_top):
        for r in rows:
            for key, flag in (("paper_shoulder_mm", "paper_at_box_edge"),
                              ("push_shoulder_mm", "push_at_edge")):
                assert _inside_closed_box(r[key])
                assert r[flag] == _on_edge(r[key]), (r["athlete"], key, r[key])


@pytest.mark.slow
def test_edge_flags_agree_for_every_athlete():
    for seat_constraint in ("none", "wheel_top"):
        for r in seat.answer(steps_mm=COARSE, refine=False, seat_constraint=seat_constraint):
            for key, flag in (("paper_shoulder_mm", "paper_at_box_edge"),
                              ("push_shoulder_mm", "push_at_edge")):
                assert r[flag] == _on_edge(r[key]), (r["athlete"], seat_constraint, key)


def test_wheel_top_optimum_satisfies_its_constraint(paper_study):
    setup, params = load(seat.athlete_files()[0])
    r_wheel_mm = setup.chair.wheel_diameter_mm / 2
    free, wt = paper_study.free[0], paper_study.wheel_top[0]
    assert wt["seat_constraint"] == "wheel_top"
    assert wt["push_shoulder_mm"][1] >= r_wheel_mm - 1e-9
    # a constraint can only cost speed
    assert wt["push_v_mean_m_s"] <= free["push_v_mean_m_s"] + 1e-9
    # the flag agrees with the coordinates
    assert wt["push_on_seat_constraint"] == bool(np.isclose(wt["push_shoulder_mm"][1], r_wheel_mm))
    # below the wheel top the switch forbids the position, above it the model runs as usual
    p = params.replace(seat_constraint="wheel_top")
    x = wt["push_shoulder_mm"][0] / 1000
    below = seat.push_seat.cruise_positions(setup, p, [x], [(r_wheel_mm - 20) / 1000])
    assert below["reason"][0] == "seat" and below["v_mean_m_s"][0] == 0.0


def test_the_switch_is_off_by_default():
    _, params = load(seat.athlete_files()[0])
    assert params.seat_constraint == "none"


def test_speed_rises_beyond_the_box_edge(paper_study):
    """A1's finding, as a relation: the push–recovery model's optimum is on the edge and the speed is
    higher 50 mm beyond it (the box, not the model, stops the search)."""
    free = paper_study.free[0]
    assert free["push_at_edge"]
    scan = paper_study.scans.set_index("offset_mm")
    v = scan["v_mean_m_s"]
    assert v.loc[50.0] > v.loc[0.0]
    # the probe points beyond 0 are outside the box, the first is the optimum itself
    for off, row in scan.iterrows():
        assert _inside_closed_box((row["x_mm"], row["y_mm"])) == (off == 0.0)
    setup, params = load(seat.athlete_files()[0])
    x, y = (c / 1000 for c in free["push_shoulder_mm"])
    direct = cruise.cruise(setup, params, x, y).at()["v_mean_m_s"]
    assert v.loc[0.0] == pytest.approx(direct, rel=1e-9)


def test_edge_scan_of_an_interior_point_is_empty():
    setup, params = load(seat.athlete_files()[0])
    mid = [sum(SEARCH_BOX_MM["x"]) / 2, sum(SEARCH_BOX_MM["y"]) / 2]
    assert seat.edge_scan(setup, params, mid).empty


def test_evidence_geometry_by_hand():
    setup, _ = load(seat.athlete_files()[0])
    beta = np.deg2rad(setup.seat.torso_deg)
    lt, r = setup.athlete.torso_length_mm, setup.chair.wheel_diameter_mm / 2
    e = seat.evidence(setup, (10.0, 300.0))
    assert e["pelvis_mm"] == pytest.approx([10.0 - lt * np.cos(beta), 300.0 - lt * np.sin(beta)])
    assert e["above_wheel_top_mm"] == pytest.approx(300.0 - r)
    assert e["pelvis_behind_wheel_mm"] == pytest.approx(-(10.0 - lt * np.cos(beta)) - r)


def test_recovery_sensitivity_is_monotone_and_physical(paper_study):
    rec = paper_study.recovery
    t = rec["recovery_min_s"].to_numpy()
    assert np.all(np.diff(t) > 0)
    # a longer floor: fewer pushes per second and a longer coast, so a lower mean speed, where
    # the floor binds (above the arm's own recovery time, rcmodel.model.push.recovery); a floor
    # below it changes nothing
    binds = t > rec["recovery_time_s"].to_numpy()[0] + 1e-12
    f, v = rec["push_frequency_hz"].to_numpy(), rec["v_mean_m_s"].to_numpy()
    assert np.all(np.diff(f) <= 1e-12) and np.all(np.diff(v) <= 1e-12)
    assert np.all(np.diff(f[binds]) < 0) and np.all(np.diff(v[binds]) < 0) and binds.sum() >= 2
    np.testing.assert_allclose(f[~binds], f[0], rtol=1e-12)
    assert np.all(rec["recovery_time_s"].to_numpy() >= t - 1e-12)
    # frequency = 1 / (push time + recovery time), from the cycle itself
    setup, params = load(seat.athlete_files()[0])
    c = cruise.cruise(setup, params.replace(recovery_min_s=float(t[0])), 0.0, 0.35)
    g = c.at()
    assert g["push_frequency_hz"] * (float(c.push_time_s) + float(c.recovery_time_s)) == \
        pytest.approx(1.0, rel=1e-9)


def test_recovery_values_and_band_come_from_the_measurements(paper_study):
    _, params = load(seat.athlete_files()[0])
    f = _measured("push_frequency_hz")
    assert paper_study.band_hz == (min(f), max(f))
    (rec_mean,) = _measured("recovery_time_s")
    assert paper_study.measured_recovery_s == rec_mean
    values = paper_study.recovery["recovery_min_s"].tolist()
    assert rec_mean in values and params.recovery_min_s in values


def test_texts_quote_the_results(paper_study):
    t = seat.texts(paper_study)
    free, wt = paper_study.free[0], paper_study.wheel_top[0]
    assert t["n_cycle_edge"] == str(int(free["push_at_edge"]))
    assert t["cyc_v"] == f"{free['push_v_mean_m_s']:.2f}"
    assert t["wt_v"] == f"{wt['push_v_mean_m_s']:.2f}"
    assert seat.table(paper_study).shape[0] == 1


def test_figures_take_results_only(paper_study):
    from rcmodel.figures import seat as figs

    s = paper_study
    f1 = figs.seat_optima(s.free, s.wheel_top, s.scans)
    drawn = [t for t in f1.data if list(t.x) != [None]]  # without the legend-only entries
    assert len(drawn) == 3 + (1 if len(s.scans) else 0)
    assert sum(t.showlegend is not False for t in f1.data) <= 8  # athletes + one key per mark
    f2 = figs.edge_scan(s.scans)
    assert list(f2.data[0].y) == list(s.scans["v_mean_m_s"])
    f3 = figs.recovery_sensitivity(s.recovery, s.band_hz, default_s=s.default_recovery_s,
                                   measured_s=s.measured_recovery_s)
    assert list(f3.data[0].y) == list(s.recovery["push_frequency_hz"])
