"""The live app's callbacks, without a browser: set a slider, check readout and figures."""

import base64

import numpy as np
import pytest

pytest.importorskip("ipywidgets")

from rcmodel.apps import widgets
from rcmodel.figures import interactive  # noqa: E402
from rcmodel.inputs import config  # noqa: E402
from rcmodel.model.paper import cycle, longdist, sprint
from rcmodel.studies import slider_grids  # noqa: E402


@pytest.fixture()
def app():
    return widgets.App(debounce_s=0)


def _expected_long(setup, **changes):
    s = setup.replace(**changes)
    x, y = (c / 1000 for c in s.seat.shoulder_mm)
    res = longdist.max_speed(s, config.Params.load("literature"), x, y)
    return s, float(res.v_max_m_s), str(res.reason)


def test_initial_state_is_the_paper_dataset(app, paper):
    setup, params = paper
    v = float(longdist.max_speed(setup, params, 0.080, 0.332).v_max_m_s)
    assert app.state()["arm_length_mm"] == setup.athlete.arm_length_mm
    assert app.state()["shoulder_x_mm"] == 80 and app.state()["shoulder_y_mm"] == 332
    assert app.last["ok"]
    assert f"v_max = {v:.3f} m/s" in app.readout_text
    assert f"{v:.3f}" in app.readout.value


@pytest.mark.parametrize("key,field,value", [
    ("arm_length_mm", "athlete.arm_length_mm", 265.0),
    ("forearm_length_mm", "athlete.forearm_length_mm", 280.0),
    ("strength_scale", "athlete.strength_scale", 1.3),
    ("body_mass_kg", "athlete.body_mass_kg", 75.0),
    ("drag_area_m2", "environment.drag_area_m2", 0.3),
    ("rolling_coefficient", "environment.rolling_coefficient", 0.012),
    ("wheel_diameter_mm", "chair.wheel_diameter_mm", 660.0),
    ("pushrim_diameter_mm", "chair.pushrim_diameter_mm", 380.0),
])
def test_slider_change_redraws_with_the_model_value(app, paper, key, field, value):
    setup, params = paper
    before = app.readout_text
    app.sliders[key].value = value
    s, v, reason = _expected_long(setup, **{field: value})
    assert reason == ""
    assert app.last["ok"] and app.last["v_max_m_s"] == pytest.approx(v, abs=1e-12)
    assert f"v_max = {v:.3f} m/s" in app.readout_text
    assert app.readout_text != before
    # energy figure: the cumulative energy at v_max of the changed setup
    expected = cycle.evaluate(s, params, 0.080, 0.332, v)
    drawn = app.fig_right.data[0]
    np.testing.assert_allclose(np.asarray(drawn.y, float), expected.cumulative_energy_J, rtol=1e-12)
    # workspace figure: the reachable arc of the changed setup
    arc = [t for t in app.fig_left.data if t.name == "hand can hold the rim"][0]
    np.testing.assert_array_equal(np.isfinite(np.asarray(arc.x, float)), expected.reachable)


def test_shoulder_sliders_move_the_shoulder(app, paper):
    setup, params = paper
    app.set(shoulder_x_mm=100, shoulder_y_mm=350)
    v = float(longdist.max_speed(setup, params, 0.100, 0.350).v_max_m_s)
    assert app.last["shoulder_mm"] == (100, 350)
    assert f"v_max = {v:.3f} m/s" in app.readout_text
    assert "shoulder (100, 350) mm" in app.fig_left.layout.title.text


def test_unreachable_combination_shows_the_message_not_an_exception(app, paper):
    app.set(arm_length_mm=150, forearm_length_mm=150, shoulder_y_mm=600)
    s, v, reason = _expected_long(paper[0], **{"athlete.arm_length_mm": 150,
                                               "athlete.forearm_length_mm": 150,
                                               "seat.shoulder_mm": [80, 600]})
    assert reason == "no_reach" and v == 0
    assert not app.last["ok"]
    assert app.readout_text.startswith("⚠")
    assert "cannot hold the rim" in app.readout_text
    assert "cannot hold the rim" in app.readout.value
    assert "Traceback" not in app.readout.value
    # the workspace says so too
    assert any("cannot hold the rim" in (a.text or "") for a in app.fig_left.layout.annotations)
    # and the app recovers
    app.set(shoulder_y_mm=332)
    assert app.last["ok"]


def test_input_error_is_a_one_line_message(app):
    app.set(pushrim_diameter_mm=500)
    assert app.last["ok"]
    before = np.asarray(app.fig_right.data[0].y, float)
    app.set(wheel_diameter_mm=480)
    assert not app.last["ok"]
    assert "must be smaller than the wheel diameter" in app.readout_text
    assert "\n" not in app.readout_text
    np.testing.assert_array_equal(app.fig_right.data[0].y, before)   # last valid figure kept


def test_out_of_range_value_is_reported_by_the_validator(app):
    app.set(body_mass_kg=10)        # the slider widens; the athlete-file range is 20-200 kg
    assert not app.last["ok"]
    assert "athlete.body_mass_kg" in app.readout_text and "allowed range" in app.readout_text
    assert "/" not in app.readout_text.split(":")[0]    # no machine folder in the message


def test_compute_is_a_plain_function(app, paper):
    state = app.state() | {"arm_length_mm": 270.0}
    result = app.compute(state)
    _, v, _ = _expected_long(paper[0], **{"athlete.arm_length_mm": 270.0})
    assert result["v_max_m_s"] == pytest.approx(v, abs=1e-12)
    assert result["model_ms"] < 1000
    assert app.state()["arm_length_mm"] == 250           # compute changed nothing in the app
    bad = app.compute(state | {"arm_length_mm": 5.0})
    assert not bad["ok"] and "athlete.arm_length_mm" in bad["message"]


def test_sprint_mode_shows_time_and_speed_curve(app, paper):
    setup, params = paper
    app.set(mode="sprint")
    assert app.sliders["shoulder_x_mm"].layout.display == "none"
    assert app.sliders["pelvis_x_mm"].layout.display is None
    app.set(pelvis_x_mm=200, pelvis_y_mm=100)
    res = sprint.simulate(setup, params, 0.200, 0.100, 100.0)
    t = res.summary["t_100m_s"]
    assert app.last["ok"] and app.last["t_100m_s"] == pytest.approx(t, abs=1e-12)
    assert f"t_100m = {t:.2f} s" in app.readout_text
    drawn = app.fig_right.data[0]
    np.testing.assert_allclose(np.asarray(drawn.y, float), res.trace()["v_m_s"], rtol=1e-12)
    # no race: a message
    app.set(pelvis_x_mm=-100, pelvis_y_mm=500)
    assert not app.last["ok"] and "cannot hold the rim" in app.readout_text


def test_sprint_fixed_torso_rule_uses_the_torso_slider(app, paper):
    setup, params = paper
    app.set(mode="sprint")
    assert app.sliders["torso_deg"].disabled
    app.set(torso_rule="fixed")
    assert not app.sliders["torso_deg"].disabled
    app.set(torso_deg=30)
    expected = sprint.simulate(setup.replace(**{"seat.torso_deg": 30}), params, 0.1, 0.05,
                               torso_rule="fixed").summary["t_100m_s"]
    assert app.last["t_100m_s"] == pytest.approx(expected, abs=1e-12)


def test_file_choice_resets_the_sliders(app):
    other = [f for f in widgets.athlete_files() if f != "paper.yaml"]
    if not other:
        pytest.skip("only one athlete file")
    app.set(arm_length_mm=300)
    app.athlete.value = other[0]
    setup, _ = config.load(config.ATHLETES_DIR / other[0], app.params.value)
    assert app.state()["arm_length_mm"] == setup.athlete.arm_length_mm
    assert app.debouncer.runs >= 2


def test_debouncer_coalesces_a_burst():
    runs = []
    d = widgets.Debouncer(lambda: runs.append(1), delay_s=0.05)
    for _ in range(10):
        d()
    assert d.pending
    d.flush()
    assert runs == [1] and not d.pending
    for _ in range(5):
        d()
    import time

    time.sleep(0.3)
    assert runs == [1, 1]


def test_app_debounces_keyboard_bursts(paper):
    app = widgets.App(debounce_s=10)
    runs = app.debouncer.runs
    for v in (255, 260, 265):
        app.sliders["arm_length_mm"].value = v
    assert app.debouncer.runs == runs and app.debouncer.pending
    app.debouncer.flush()
    assert app.debouncer.runs == runs + 1
    _, v, _ = _expected_long(paper[0], **{"athlete.arm_length_mm": 265.0})
    assert f"v_max = {v:.3f} m/s" in app.readout_text


def test_live_session_detection(monkeypatch):
    for name in ("SERVER_SOFTWARE", "JPY_SESSION_NAME", "RCMODEL_LIVE"):
        monkeypatch.delenv(name, raising=False)
    assert not widgets.live_session()        # a book build (nbclient) sets neither
    monkeypatch.setenv("SERVER_SOFTWARE", "voila/0.5.13")
    assert widgets.in_voila() and widgets.live_session()
    monkeypatch.setenv("RCMODEL_LIVE", "0")
    assert not widgets.live_session()


def test_static_slider_figures_are_small_and_consistent(paper):
    setup, params = paper
    grid = slider_grids.shoulder_height_grid(setup, params)
    fig = interactive.shoulder_height_slider(grid)
    assert len(fig.data) == 1 + len(grid.y_mm)
    assert all(len(t.x) <= interactive.MAX_POINTS for t in fig.data)
    assert sum(t.visible is not False for t in fig.data) == 2
    steps = fig.layout.sliders[0].steps
    assert len(steps) == len(grid.y_mm) and steps[0].label == "250"
    assert interactive.figure_json_bytes(fig) < 300_000
    i = int(np.flatnonzero(grid.y_mm == 330)[0])
    v = longdist.max_speed(setup, params, 0.080, 0.330).v_max_m_s
    assert grid.v_max_m_s[i] == pytest.approx(float(v))
    assert f"v_max {float(v):.2f} m/s" in steps[i].args[1]["title.text"]
    # the curve ends at W(8.88 m/s)
    w = cycle.work(cycle.terms(setup, params, 0.080, 0.330), 8.88)
    assert fig.data[1 + i].y[-1] == pytest.approx(float(w), abs=1e-4)


def test_static_pelvis_slider(paper):
    setup, params = paper
    races = slider_grids.pelvis_grid(setup, params, x_mm=[0, 100, 200], y_mm=50)
    fig = interactive.pelvis_speed_slider(races)
    t = sprint.simulate(setup, params, 0.1, 0.05).summary["t_100m_s"]
    assert races.t_race_s[1] == pytest.approx(t)
    assert [s.label for s in fig.layout.sliders[0].steps] == ["0", "100", "200"]
    assert interactive.figure_json_bytes(fig) < 100_000


def test_output_widgets_hold_the_whole_current_figure(paper):
    # the page draws each figure from the output widget's state alone (no delta messages), so a
    # view that renders late still draws the current figure: the state is the whole figure
    app = widgets.App(debounce_s=0)
    app.set(arm_length_mm=265)
    s, v, _ = _expected_long(paper[0], **{"athlete.arm_length_mm": 265.0})
    expected = cycle.evaluate(s, paper[1], 0.080, 0.332, v).cumulative_energy_J
    for out, fig in ((app.out_left, app.fig_left), (app.out_right, app.fig_right)):
        (output,) = out.outputs
        spec = output["data"][widgets.PLOTLY_MIME]
        assert len(spec["data"]) == len(fig.data) > 0
        assert spec["layout"]["title"]["text"] == fig.layout.title.text
    y = app.out_right.outputs[0]["data"][widgets.PLOTLY_MIME]["data"][0]["y"]
    if isinstance(y, dict):      # plotly >= 6 sends arrays as base64 ("bdata")
        y = np.frombuffer(base64.b64decode(y["bdata"]), dtype=y["dtype"])
    np.testing.assert_allclose(np.asarray(y, float), expected, rtol=1e-12)


def test_cycle_model_toggle_shows_the_push_recovery_cruise(app, paper):
    from rcmodel.model.push import cruise

    setup, params = paper
    app.set(model="push", shoulder_y_mm=340)
    expected = cruise.cruise(setup, params, 0.080, 0.340)
    assert app.last["ok"] and app.last["model"] == "push"
    assert f"v_mean = {float(expected.v_mean_m_s):.3f} m/s" in app.readout_text
    assert "Push–recovery model" in app.fig_right.layout.title.text and len(app.fig_right.data) > 0
    app.set(model="paper")
    assert app.readout_text.startswith("v_max = ")
