"""Calibration machinery, the calibrated set's targets, and the reproduction table."""

import json

import pytest
import yaml

from rcmodel.apps import cli
from rcmodel.inputs.config import Params, Setup
from rcmodel.model.paper import longdist
from rcmodel.studies import calibrate

# Paper sec. 3 (Loiseau et al. 2022) and the tolerances: 2 % on 8.88 m/s and 21.21 s,
# 3 % on 14.35 s at the model's own optimum.
PAPER_V_MAX = 8.88
PAPER_T_START = 21.21
PAPER_T_OPT = 14.35


def test_fit_recovers_a_known_strength_scale(paper, tmp_path):
    """Synthetic target: the v_max that strength_scale 1.3 gives; the fit must find 1.3."""
    setup, params = paper
    truth = float(longdist.max_speed(setup.replace(**{"athlete.strength_scale": 1.3}), params,
                                     0.08, 0.332).v_max_m_s)
    target = calibrate.Target("synthetic", truth, "m/s", calibrate._v_at_paper_optimum, "test")
    calibrate.TARGETS["synthetic"] = target
    try:
        cal = calibrate.fit(setup, params, targets=("synthetic",),
                            unknowns=("athlete.strength_scale",), command="rcmodel test",
                            stop_within=None)
    finally:
        del calibrate.TARGETS["synthetic"]
    assert cal.fitted["athlete.strength_scale"] == pytest.approx(1.3, rel=1e-4)
    path = calibrate.write(cal, tmp_path / "cal.yaml")
    data = yaml.safe_load(path.read_text())
    assert data["overrides"]["athlete.strength_scale"] == pytest.approx(1.3, rel=1e-4)
    prov = data["provenance"]
    assert prov["command"] == "rcmodel test"
    assert prov["fitted_to"]["synthetic"]["paper"] == pytest.approx(truth)
    assert abs(prov["fitted_to"]["synthetic"]["relative_residual"]) < 1e-4
    # the written file is a valid parameter set that reproduces the target
    p = Params.load(path)
    assert float(longdist.max_speed(p.apply(Setup.from_yaml()), p, 0.08, 0.332).v_max_m_s) == (
        pytest.approx(truth, rel=1e-4))


def test_fit_stops_once_every_target_is_within_tolerance(paper):
    """With stop_within, the fit ends at the first point inside 0.8 x the target's tolerance."""
    setup, params = paper
    truth = float(longdist.max_speed(setup.replace(**{"athlete.strength_scale": 1.3}), params,
                                     0.08, 0.332).v_max_m_s)
    calibrate.TARGETS["synthetic"] = calibrate.Target(
        "synthetic", truth, "m/s", calibrate._v_at_paper_optimum, "test", tolerance=0.05)
    try:
        cal = calibrate.fit(setup, params, targets=("synthetic",),
                            unknowns=("athlete.strength_scale",), stop_within=0.8)
    finally:
        del calibrate.TARGETS["synthetic"]
    assert abs(cal.residuals["synthetic"]) <= 0.8 * 0.05
    assert cal.message.startswith("stopped")


def test_unknown_names_are_rejected(paper):
    setup, params = paper
    with pytest.raises(Exception, match="unknown"):
        calibrate.fit(setup, params, targets=("nope",))
    with pytest.raises(Exception, match="unknown"):
        calibrate.fit(setup, params, unknowns=("athlete.nope",))


@pytest.fixture(scope="module")
def calibrated():
    p = Params.load("calibrated")
    return p.apply(Setup.from_yaml()), p


def test_calibrated_set_records_its_provenance(calibrated):
    _, p = calibrated
    assert p.name == "calibrated"
    prov = p.provenance
    assert prov["command"].startswith("rcmodel calibrate")
    assert set(prov["fitted_to"]) == {"v_max_at_80_332", "t_100m_at_100_50", "t_100m_at_optimum"}
    for u in prov["fitted"]:
        lo, hi = calibrate.UNKNOWNS[u]
        assert lo <= prov["fitted"][u] <= hi


def test_calibrated_v_max_at_the_paper_optimum(calibrated):
    setup, p = calibrated
    v = float(longdist.max_speed(setup, p, 0.080, 0.332).v_max_m_s)
    assert v == pytest.approx(PAPER_V_MAX, rel=0.02)


def test_calibrated_sprint_at_the_paper_first_pelvis(calibrated):
    from rcmodel.model.paper import sprint

    setup, p = calibrated
    t = sprint.simulate(setup, p, 0.100, 0.050).summary["t_100m_s"]
    assert t == pytest.approx(PAPER_T_START, rel=0.02)


@pytest.mark.slow
def test_calibrated_sprint_at_its_own_optimum(calibrated):
    from rcmodel.model.paper import sprint

    setup, p = calibrated
    t = sprint.optimise(setup, p).refined["t_100m_s"]
    assert t == pytest.approx(PAPER_T_OPT, rel=0.03)


def test_good_region_of_a_synthetic_map():
    import numpy as np

    class M:
        x_mm = np.array([0.0, 10, 20, 30])
        y_mm = np.array([100.0, 110, 120])
        v_max_m_s = np.array([[1.0, 5.0, 5.0, 1.0], [1.0, 4.96, 1.0, 1.0], [1.0, 1.0, 1.0, 1.0]])

    assert calibrate.good_region(M) == (10.0, 20.0, 100.0, 110.0)


@pytest.mark.slow
def test_reproduce_json_rows(capsys):
    assert cli.main(["reproduce", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    keys = {r["quantity"] for r in rows}
    assert "long-distance: fine (2 mm) best v_max" in keys
    for r in rows:
        assert {"quantity", "paper", "literature", "calibrated", "unit"} <= set(r)
    fine = next(r for r in rows if r["quantity"] == "long-distance: fine (2 mm) best v_max")
    assert fine["paper"] == 8.88
