"""The studies behind the methods, workspace, energy, energy-map and sprint pages (issue 22).

Each page glues one study's texts; the texts are checked here against the paper's numbers, the
athlete file read as plain YAML and independent calculations (the cycle length pi D, the
resistance E_n(v) = (mu m g + 1/2 rho C_dA v^2) pi D, the hand's speed v r_rim / r_wheel, the
cycle count ceil(L / pi D), the inclination atan2(Y, X)), and against each other where two pages
or two models state the same quantity.
"""

from __future__ import annotations

import math

import pytest
import yaml

from rcmodel import paper
from rcmodel.inputs.config import DEFAULT_ATHLETE
from rcmodel.model.paper import longdist
from rcmodel.studies import energy, methods, races, shoulder, workspace

FILE = yaml.safe_load(DEFAULT_ATHLETE.read_text(encoding="utf-8"))
CHAIR, ENV, ATHLETE, LIMITS = FILE["chair"], FILE["environment"], FILE["athlete"], FILE["limits"]
CYCLE_M = math.pi * CHAIR["wheel_diameter_mm"] / 1000
MASS_KG = ATHLETE["body_mass_kg"] + CHAIR["mass_kg"]
E0_J = ENV["rolling_coefficient"] * MASS_KG * ENV["gravity_m_s2"] * CYCLE_M
E2_J_S2_M2 = 0.5 * ENV["air_density_kg_m3"] * ENV["drag_area_m2"] * CYCLE_M


def energy_needed_J(v_m_s):
    """E_n(v) of the athlete file (no speed-dependent rolling term in it)."""
    assert ENV["rolling_coefficient_v2_s2_m2"] == 0
    return E0_J + E2_J_S2_M2 * v_m_s**2


def _range(text):
    lo, hi = text.split("…")
    return float(lo), float(hi)


@pytest.fixture(scope="module")
def energy_study():
    return energy.study()


@pytest.fixture(scope="module")
def energy_texts(energy_study):
    return energy.texts(energy_study)


@pytest.fixture(scope="module")
def methods_texts(energy_study):
    return methods.texts(ref=energy_study.ref)


@pytest.fixture(scope="module")
def ws():
    return workspace.study()


# --------------------------------------------------------------------------------------------
# The numbers the methods and energy pages both quote
# --------------------------------------------------------------------------------------------

def test_shared_numbers_are_worded_once(energy_texts, methods_texts):
    shared = ("cycle_m", "hand_speed", "median_shoulder_speed", "median_elbow_speed", "En_888")
    assert {k: energy_texts[k] for k in shared} == {k: methods_texts[k] for k in shared}
    assert energy_texts["cycle_m"] == f"{CYCLE_M:.3f}" == "2.199"
    v = paper.LONG_FINE_V_MAX_M_S
    rim_over_wheel = CHAIR["pushrim_diameter_mm"] / CHAIR["wheel_diameter_mm"]
    assert energy_texts["hand_speed"] == f"{v * rim_over_wheel:.2f}"
    assert energy_texts["En_888"] == f"{energy_needed_J(v):.1f}"


def test_methods_resistance_and_athlete(methods_texts):
    t = methods_texts
    assert (t["e0"], t["e2"]) == (f"{E0_J:.2f}", f"{E2_J_S2_M2:.3f}")
    v = paper.LONG_FINE_V_MAX_M_S
    assert t["drag_share"] == f"{E2_J_S2_M2 * v**2 / energy_needed_J(v):.0%}"
    assert float(t["total_mass"]) == MASS_KG and float(t["body_mass"]) == ATHLETE["body_mass_kg"]
    assert float(t["cda"]) == ENV["drag_area_m2"] and float(t["rho"]) == ENV["air_density_kg_m3"]
    assert float(t["cda_ratio"]) == pytest.approx(float(t["cda_samozino"]) / ENV["drag_area_m2"], abs=0.06)
    for key, field in (("lim_torso", "torso_deg"), ("lim_shoulder", "shoulder_deg"),
                       ("lim_elbow", "elbow_deg")):
        assert _range(t[key]) == tuple(LIMITS[field]), key
    # the hand holds the rim only inside the joint limits
    assert LIMITS["shoulder_deg"][0] <= _range(t["qs_range"])[0] <= _range(t["qs_range"])[1] \
        <= LIMITS["shoulder_deg"][1]
    box = longdist.SEARCH_BOX_MM
    assert (_range(t["box_x"]), _range(t["box_y"])) == (tuple(box["x"]), tuple(box["y"]))


def test_methods_race_cycles_and_speed_solver(methods_texts):
    t = methods_texts
    assert t["n_cycles"] == str(math.ceil(paper.RACE_DISTANCE_M / CYCLE_M)) == "46"
    # the exact root and the paper's incremental search agree to within its speed step
    step = float(t["inc_step"])
    assert abs(float(t["v_exact"]) - float(t["v_incremental"])) <= step + 0.005
    assert t["d_sign_rule"] == "concentric" and t["d_velocity_scale"] == "1"


def test_methods_tables_have_one_row_per_actuator():
    for table in (methods.anderson_coefficients(), methods.separable_coefficients(),
                  methods.strength_table(), methods.strength_sources()):
        assert list(zip(table["joint"], table["direction"], strict=True))[:4] == [
            ("shoulder", "flexion"), ("shoulder", "extension"), ("elbow", "flexion"),
            ("elbow", "extension")]
    sets = methods.parameter_sets()
    assert {"literature", "calibrated", "paper-like"} <= set(sets.columns)


# --------------------------------------------------------------------------------------------
# Energy page
# --------------------------------------------------------------------------------------------

def test_energy_at_v_max_balances_the_resistance(energy_texts):
    """v_max is the root of W(v) = E_n(v): the cycle's work there is the resistance's energy."""
    t = energy_texts
    v_max = float(t["v_max"])
    assert float(t["W_vmax"]) == pytest.approx(energy_needed_J(v_max), abs=0.2)
    assert t["En_5"] == f"{energy_needed_J(5.0):.1f}"
    assert t["W_ratio_888"] == f"{float(t['W_888']) / float(t['En_888']):.0%}"
    assert float(t["W_888"]) < float(t["En_888"])      # too slow to hold the paper's speed
    assert float(t["W_5"]) > float(t["En_5"])          # fast enough to accelerate past 5 m/s
    assert t["push_freq_888"] == f"{paper.LONG_FINE_V_MAX_M_S / CYCLE_M:.1f}"
    assert float(t["push_freq_vmax"]) == pytest.approx(float(t["v_max"]) / CYCLE_M, abs=0.06)
    # the push sign rule credits fewer joint actions: less work, a lower cruising speed
    assert float(t["W_5_push"]) < float(t["W_5"]) and float(t["v_max_push"]) < v_max
    assert float(t["omega_max_lo"]) <= float(t["omega_max_hi"])
    assert float(t["peak_speed_888"]) >= float(t["median_elbow_speed"])


def test_energy_contact_window_is_the_workspace_window(energy_texts, ws):
    """The cycle's contact runs (model.paper.cycle) and the workspace's reach (model.body.kinematics)
    at the same shoulder and trunk: the same window, counted in 1 deg steps."""
    w = workspace.texts(ws)
    assert (energy_texts["contact_start"], energy_texts["contact_end"]) == (w["reach_start"], w["reach_end"])
    assert int(w["reach_arc"]) == int(w["reach_end"]) - int(w["reach_start"]) + 1


# --------------------------------------------------------------------------------------------
# Workspace page
# --------------------------------------------------------------------------------------------

def test_workspace_texts(ws):
    t = workspace.texts(ws)
    bx, by = workspace.BEHIND_X_MM, paper.LONG_FINE_SHOULDER_MM[1]
    assert t["inc_true"] == f"{math.degrees(math.atan2(by, bx)):.1f}"
    assert t["inc_literal"] == f"{math.degrees(math.atan(by / bx)):.1f}"
    # the literal arctan(Y/X) points the arm away from the rim behind the axle: no reach
    assert t["behind_arc_literal"] == "0" and int(t["behind_arc_atan2"]) > 0
    assert (float(t["elbow_min"]), float(t["elbow_max"])) == tuple(LIMITS["elbow_deg"])
    assert float(t["beta_deg"]) == FILE["seat"]["torso_deg"] == float(t["beta_lo"])
    # the unstated cut gamma >= 84 deg gives the paper's contact window within the 5 deg tolerance
    lo, hi = paper.CONTACT_DEG
    assert abs(float(t["cut84_start"]) - lo) <= 5 and abs(float(t["cut84_end"]) - hi) <= 5
    # the interior elbow angle at the paper's window ends is near that cut
    assert abs(float(t["gamma_at_paper_start"]) - workspace.PAPER_CUT_DEG) <= 5
    # a narrower window holds less speed
    assert float(t["cut84_v"]) < float(t["stated_v"])
    assert float(t["gamma_lo"]) >= LIMITS["elbow_deg"][0] and float(t["gamma_hi"]) <= LIMITS["elbow_deg"][1]


def test_workspace_tables(ws):
    angles = workspace.angle_table(ws)
    t = workspace.texts(ws)
    start, end = int(t["reach_start"]), int(t["reach_end"])
    holds = dict(zip(angles["alpha [deg]"], angles["hand can hold the rim"], strict=True))
    assert holds[start] and holds[end] and not holds[start - 1] and not holds[(end + 1) % 360]
    cuts = workspace.cut_table(ws)
    assert list(cuts["lowest elbow angle gamma [deg]"])[0] == LIMITS["elbow_deg"][0]
    assert cuts["contact arc [deg]"].is_monotonic_decreasing   # a higher cut, a shorter arc
    torso = workspace.torso_table(ws)
    assert list(torso["beta [deg]"]) == list(range(LIMITS["torso_deg"][0], LIMITS["torso_deg"][1] + 1, 5))


# --------------------------------------------------------------------------------------------
# Energy-map and sprint pages (each runs the coarse-to-fine searches)
# --------------------------------------------------------------------------------------------

@pytest.mark.slow
def test_energy_map_texts_and_comparison_table():
    s = shoulder.study()
    t = shoulder.texts(s)
    v = {k: float(t[f"{k}_v"]) for k in ("coarse", "fine", "refined")}
    # each stage starts from the last one's best: never worse
    assert v["coarse"] <= v["fine"] <= v["refined"]
    # the optimum is the best in the box: at least the speed at the paper's positions and region
    assert float(t["v_at_paper_opt"]) <= v["refined"] and float(t["region_hi"]) <= v["refined"]
    assert float(t["region_lo"]) <= float(t["region_hi"])
    assert t["map_speed"] == f"{paper.LONG_FINE_V_MAX_M_S:g}"
    assert t["near_distance_mm"] == f"{math.dist(paper.LONG_FINE_SHOULDER_MM, (80, 330)):.0f}"
    table = shoulder.comparison_table(s).set_index("search stage")
    p = paper.text()
    assert table.loc["20 mm grid", "paper (sec. 3.1)"] == (
        f"{paper.LONG_COARSE_V_MAX_M_S:g} m/s at {p['paper_long_coarse_shoulder_mm']} mm")
    assert table.loc["2 mm grid", "this model"] == f"{t['fine_v']} m/s at ({t['fine_x']}, {t['fine_y']}) mm"
    assert table.loc[f"at the paper's optimum {p['paper_long_fine_shoulder_mm']} mm", "this model"] == (
        f"{t['v_at_paper_opt']} m/s")
    assert len(table) == 6
    vt = shoulder.variant_table(s).set_index("variant")
    assert f"{vt.loc['literal arctan', 'optimum X [mm]']:.0f}" == t["lit_x"] == "0"   # the new edge


@pytest.mark.slow
def test_sprint_texts():
    s = races.study()
    t = races.texts(s)
    assert t["cycles"] == str(math.ceil(paper.RACE_DISTANCE_M / CYCLE_M))
    # from rest, the mean speed over the race is below its top speed
    assert paper.RACE_DISTANCE_M / float(t["t_start"]) < float(t["v_start"])
    # the optimum is no slower than the paper's first pelvis (inside the same box)
    assert float(t["t_opt"]) <= float(t["t_start"])
    box = races.sprint.SEARCH_BOX_MM
    on_edge = float(t["opt_x"]) in box["x"] or float(t["opt_y"]) in box["y"]
    assert t["edge"].startswith("on the edge") == on_edge == s.optimum.at_edge
    assert t["at_paper_opt"].endswith("m/s at the end")
    assert len(races.wheelies(s)) == 2 and list(races.longer(s)["distance [m]"]) == [100.0, 200.0, 400.0]
