"""Live app: sliders for anthropometry, chair, seat and resistance over the models.

``App()`` builds an ipywidgets dashboard (``App().show()`` or ``App().widget`` as a cell's last
expression). It needs a running kernel: JupyterLab, Binder, or Voilà (``make live`` serves
``book/interactive.ipynb`` on http://127.0.0.1:8866). The static book cannot run it; it shows the
precomputed Plotly sliders of :mod:`rcmodel.figures.interactive` instead.

Structure (testable without a browser)
--------------------------------------
``App.state()``
    the current control values as a plain dict (keys: ``athlete``, ``params``, ``mode``,
    ``model``, ``torso_rule`` and the names in :data:`SLIDERS`). The slider table and the model
    runs without widgets are in :mod:`rcmodel.apps.live`.
``App.compute(state) -> dict``
    the model part of a slider change, no widgets involved: a validated ``Setup.replace`` copy of
    the chosen athlete file, then :func:`rcmodel.model.paper.longdist.max_speed` and
    :func:`rcmodel.model.paper.cycle.evaluate` (long distance, paper model),
    :func:`rcmodel.model.push.cruise.cruise` (long distance, push model: the push + recovery
    cycle, about 0.3 s) or :func:`rcmodel.model.paper.sprint.simulate` (sprint). It never raises for
    bad input: an :class:`rcmodel.errors.InputError`, or a hand that cannot
    hold the rim, comes back as ``{"ok": False, "message": ...}``. ``result["model_ms"]`` is the
    time it took: about 10 ms for either mode with the default rules (target <= 100 ms,
    ``benchmarks/bench_widgets.py``); the sprint ``step`` torso rule takes about 250 ms.
``App.figures(result) -> (go.Figure, go.Figure)``
    the workspace and energy-vs-alpha figures (or workspace and speed curve in sprint mode), from
    the figure builders of :mod:`rcmodel.figures`.
``App.update()``
    ``state() -> compute() -> figures()``, then the two figures (``App.fig_left``,
    ``App.fig_right``, plain ``go.Figure`` s) are drawn into their output widgets (see "Figures"
    below) and the readout (``App.readout_text``) is set. Any exception ends up as a one-line
    message in the readout, never as a traceback.

Controls
--------
Athlete file (the ``*.yaml`` of :func:`rcmodel.inputs.config.athletes_dir`: ``$RCMODEL_ATHLETES``,
else the ``data/athletes`` of the current folder or a parent, else the package's copy) and
parameter set (``data/parameters/*.yaml``): choosing
one resets every slider to that file's value (with the set's overrides applied). The sliders set
athlete-file fields through ``Setup.replace`` (validated like a file, so an out-of-range value is
a readout message). ``CdA`` always sets a number, also for a file that says ``samozino``.
Long-distance mode: shoulder X/Y with the trunk fixed at the torso angle. Sprint mode: pelvis X/Y,
the torso rule of :mod:`rcmodel.model.paper.sprint` (default: the parameter set's), and the torso angle, which
is an input only with the ``fixed`` rule (otherwise the race picks the angle and the workspace is
drawn at the last cycle's angle).

Debouncing
----------
Sliders use ``continuous_update=False``: dragging sends one value when the handle is released,
while every arrow key press still sends one. The observers do not call ``update`` directly: they
call a :class:`Debouncer`, which (re)starts a timer of ``debounce_s`` (default 0.15 s) on every
change, so a burst of key presses or a file change that resets many sliders gives a single model
run with the last values. The timer is the kernel's asyncio loop, so the update runs in the thread
that handles the widget messages, never concurrently with them. ``App(debounce_s=0)`` updates
synchronously (tests); ``App.debouncer.flush()`` runs a pending update at once.

Figures
-------
Each figure is an ``ipywidgets.Output`` (``App.out_left``, ``App.out_right``) whose ``outputs``
state holds the whole figure as one Plotly MIME bundle (``application/vnd.plotly.v1+json``,
drawn by the ``jupyterlab-plotly`` renderer that ships with plotly, in JupyterLab, Notebook 7 and
Voila alike). Every update replaces that state. A view that renders late (Run All, a reload)
draws the current figure, whatever messages came before it.

The app used ``plotly.graph_objects.FigureWidget`` before. That widget is an anywidget, and two
things together made it lose figures: anywidget 0.11 drops *every* comm message of a model whose
JavaScript module has not loaded within 2 s (``_handle_comm_msg`` awaits a "ready" promise that a
2 s ``AbortSignal.timeout`` rejects for good), and a FigureWidget created in a running kernel
opens its comm with empty ``_widget_data`` / ``_widget_layout`` and sends the figure in the
first update right after. The module is plotly's 5 MB ``widgetbundle.js``, one copy per figure.
On a busy browser (JupyterLab running all cells, a slow Binder machine) it can take longer than
2 s to load, and the figure stayed empty axes that ignored every slider (JupyterLab Run All), or
a figure created after page load never showed its data (the Voila test's flaky second figure).
"""

from __future__ import annotations

import html
import time

from rcmodel import figures as _figures
from rcmodel.apps.debounce import Debouncer
from rcmodel.apps.live import (
    MODELS,
    MODES,
    PLOTLY_MIME,
    SLIDER_BY_KEY,
    SLIDERS,
    SliderSpec,
    athlete_files,
    changes_from_state,
    compute_long,
    compute_push,
    compute_sprint,
    figure_output,
    figures_push,
    figures_sprint,
    in_voila,
    live_session,
    parameter_sets,
    readout,
    short_message,
    state_from_setup,
)
from rcmodel.errors import InputError
from rcmodel.inputs import config
from rcmodel.inputs.choices import CHOICES

#: The repository on GitHub and the Binder links of the interactive page.
REPOSITORY = "rcmodel/rcmodel"
BINDER_VOILA_URL = (f"https://mybinder.org/v2/gh/{REPOSITORY}/main"
                    "?urlpath=voila/render/book/interactive.ipynb")
BINDER_LAB_URL = (f"https://mybinder.org/v2/gh/{REPOSITORY}/main"
                  "?urlpath=lab/tree/book/interactive.ipynb")


def show_launch_note() -> None:
    """Display how to start the live app (the book build's output of the app cell).

    Shown where no widget frontend is attached (see :func:`live_session`), so the words "this
    page has no kernel" only ever appear on the static page, never in JupyterLab or Voila.
    """
    from IPython.display import HTML, display

    display(HTML(
        '<div class="admonition note"><p class="admonition-title">The live app needs a Python '
        'kernel</p><p>This static page has none. Open the page as a '
        f'<a href="{BINDER_VOILA_URL}">Voilà dashboard on Binder</a> (the app alone), or in '
        f'<a href="{BINDER_LAB_URL}">JupyterLab on Binder</a> and run all cells, or run '
        '<code>make live</code> in a clone of the repository: it serves this notebook as a Voilà '
        'dashboard on <code>http://127.0.0.1:8866</code>.</p></div>'))


class App:
    """The live dashboard. See the module docstring for the structure.

    Parameters
    ----------
    athlete : str
        File name in ``data/athletes/`` (default ``paper.yaml``).
    params : str
        Parameter-set name in ``data/parameters/`` (default ``literature``).
    mode : {"long", "sprint"}
    debounce_s : float
        Quiet time before a model run after a change [s]; 0 = synchronous.
    """

    #: figure size inside the app [px]
    LEFT_SIZE = (480, 500)
    RIGHT_SIZE = (560, 620)
    #: width of the slider column [px] (a slider is 360 px: label 120 px, track, value)
    CONTROLS_PX = 380

    def __init__(self, athlete: str | None = None, params: str | None = None, mode: str = "long",
                 *, debounce_s: float = 0.15):
        import ipywidgets as w

        self._w = w
        self._cache: dict = {}
        self._muted = False
        self.last: dict = {}
        self.readout_text = ""
        self.debouncer = Debouncer(self.update, debounce_s)
        #: the folder of the athlete menu (search order: rcmodel.inputs.config.athletes_dir)
        self.athletes_dir = config.athletes_dir()
        files, sets = athlete_files(self.athletes_dir), parameter_sets()
        athlete = athlete or (files[0] if files else config.DEFAULT_ATHLETE.name)
        params = params or (sets[0] if sets else "literature")
        if mode not in MODES:
            raise ValueError(f"mode = {mode!r}: allowed {', '.join(MODES)}")

        self.athlete = w.Dropdown(options=files, value=athlete, description="athlete file",
                                  style={"description_width": "initial"})
        self.params = w.Dropdown(options=sets, value=params, description="parameter set",
                                 style={"description_width": "initial"})
        self.model = w.ToggleButtons(options=[(v, k) for k, v in MODELS.items()], value="paper",
                                     style={"button_width": "140px"},
                                     tooltips=["the paper's model: energy of one push at v_max",
                                               "push + recovery cycle (rcmodel.model.push.cruise)"])
        self.mode = w.ToggleButtons(options=[(v, k) for k, v in MODES.items()], value=mode,
                                    style={"button_width": "140px"})
        self.torso_rule = w.Dropdown(options=list(CHOICES["torso_rule"]), description="torso rule",
                                     style={"description_width": "120px"},
                                     layout={"width": "360px"})
        self.sliders: dict[str, w.FloatSlider] = {}
        for spec in SLIDERS:
            self.sliders[spec.key] = w.FloatSlider(
                value=spec.lo, min=spec.lo, max=spec.hi, step=spec.step, description=spec.label,
                readout_format=spec.fmt, continuous_update=False,
                style={"description_width": "120px"}, layout={"width": "360px"})
        self.readout = w.HTML(layout={"min_height": "3em"})
        self._set_sliders_from_file()
        self._show_mode_sliders()
        # the output widgets hold the first result's figures from the start (see "Figures")
        first = self.compute(self.state())
        self.fig_left, self.fig_right = self.figures(first)
        self.out_left, self.out_right = (
            w.Output(layout={"width": f"{wd}px", "min_height": f"{ht}px", "flex": "0 0 auto"})
            for wd, ht in (self.LEFT_SIZE, self.RIGHT_SIZE))
        self._draw()

        for s in self.sliders.values():
            s.observe(self._changed, names="value")
        self.athlete.observe(self._file_changed, names="value")
        self.params.observe(self._file_changed, names="value")
        self.mode.observe(self._mode_changed, names="value")
        self.model.observe(self._mode_changed, names="value")
        self.torso_rule.observe(self._rule_changed, names="value")

        head = w.HBox([self.athlete, self.params, self.mode, self.model],
                      layout={"flex_flow": "row wrap", "align_items": "center"})
        # Neither the controls nor the figures shrink (a shrunk column let the figures cover the
        # slider values); on a narrow page the figures wrap below instead.
        controls = w.VBox([self.torso_rule, *self.sliders.values()],
                          layout={"width": f"{self.CONTROLS_PX}px", "flex": "0 0 auto"})
        body = w.HBox([controls, self.out_left, self.out_right],
                      layout={"flex_flow": "row wrap", "align_items": "flex-start"})
        self.widget = w.VBox([head, self.readout, body])
        self.widget.add_class("rcmodel-app")
        self._show(first)

    # ---- figures in the page -----------------------------------------------------------------
    def _draw(self) -> None:
        """Put ``fig_left`` / ``fig_right`` into their output widgets (one state change each)."""
        self.out_left.outputs = (figure_output(self.fig_left),)
        self.out_right.outputs = (figure_output(self.fig_right),)

    # ---- state -------------------------------------------------------------------------------
    def state(self) -> dict:
        """Current control values (a plain dict, the input of :meth:`compute`)."""
        out = {"athlete": self.athlete.value, "params": self.params.value, "mode": self.mode.value,
               "model": self.model.value,
               "torso_rule": self.torso_rule.value}
        out.update({k: float(s.value) for k, s in self.sliders.items()})
        return out

    def set(self, **values) -> None:
        """Set sliders by state key (``app.set(arm_length_mm=260)``); the observers fire as usual."""
        for key, value in values.items():
            if key in ("athlete", "params", "mode", "model", "torso_rule"):
                getattr(self, key).value = value
            else:
                slider = self.sliders[key]
                slider.min, slider.max = min(slider.min, value), max(slider.max, value)
                slider.value = value

    def base(self, athlete: str, params: str):
        """``config.load`` of the chosen files (cached)."""
        key = (athlete, params)
        if key not in self._cache:
            self._cache[key] = config.load(self.athletes_dir / athlete, params)
        return self._cache[key]

    # ---- model part --------------------------------------------------------------------------
    def compute(self, state: dict) -> dict:
        """The model for one control state; never raises for bad input (see module docstring)."""
        t0 = time.perf_counter()
        mode = state.get("mode", "long")
        out: dict = {"ok": False, "mode": mode, "message": "", "setup": None}
        try:
            base, params = self.base(state["athlete"], state["params"])
            setup = base.replace(**changes_from_state(state))
            if setup.chair.pushrim_diameter_mm >= setup.chair.wheel_diameter_mm:
                raise InputError(
                    f"pushrim diameter {setup.chair.pushrim_diameter_mm:g} mm: must be smaller than "
                    f"the wheel diameter {setup.chair.wheel_diameter_mm:g} mm")
            out.update(setup=setup, params=params)
            if mode == "sprint":
                if state.get("torso_rule") is None:
                    state = {**state, "torso_rule": params.torso_rule}
                out.update(compute_sprint(setup, params, state))
            elif state.get("model") == "push":
                out.update(compute_push(setup, params, state))
            else:
                out.update(compute_long(setup, params, state))
        except InputError as exc:
            out["message"] = short_message(str(exc))
        out["model_ms"] = (time.perf_counter() - t0) * 1000.0
        return out

    def readout_for(self, result: dict) -> str:
        """One line of plain text for a :meth:`compute` result."""
        return readout(result)

    # ---- figures -----------------------------------------------------------------------------
    def figures(self, result: dict):
        """(left, right) ``go.Figure`` for a :meth:`compute` result.

        ``(None, None)`` when the result has no valid setup (an input error): the figures then
        keep showing the last valid state, and the readout says what is wrong.
        """
        import plotly.graph_objects as go

        setup = result.get("setup")
        if setup is None:
            if not hasattr(self, "fig_left"):      # first draw: empty figures
                return go.Figure(), go.Figure()
            return None, None
        if result["mode"] == "sprint":
            left, right = figures_sprint(result)
        elif result.get("model") == "push":
            left, right = figures_push(result)
        else:
            x, y = result["shoulder_mm"]
            left = _figures.workspace(setup, shoulder_mm=(x, y),
                                      inc_form=result["params"].inc_form)
            c = result["energy"]
            right = _figures.energy_vs_alpha(c, title=(
                f"Energy of one push cycle at v_max = {c.v_m_s:.2f} m/s: W = {c.energy_J:.1f} J"))
        for fig, (wd, ht) in ((left, self.LEFT_SIZE), (right, self.RIGHT_SIZE)):
            if fig is not None:
                fig.update_layout(width=wd, height=ht, title_font_size=13)
        return left, right

    # ---- callbacks ---------------------------------------------------------------------------
    def update(self) -> dict:
        """Recompute and redraw for the current controls; returns the :meth:`compute` result."""
        try:
            result = self.compute(self.state())
            text = self.readout_for(result)
            left, right = self.figures(result)
            if left is not None:
                self.fig_left, self.fig_right = left, right
                self._draw()
        except Exception as exc:  # noqa: BLE001 - the app shows every failure as one line
            result = {"ok": False, "message": f"{type(exc).__name__}: {exc}"}
            text = f"⚠ unexpected error, {short_message(result['message'])}"
        self._show(result, text)
        return result

    def _show(self, result: dict, text: str | None = None) -> None:
        """Set the readout for ``result`` (and remember it as :attr:`last`)."""
        text = self.readout_for(result) if text is None else text
        self.last = result
        self.readout_text = text
        colour = "#0b6e0b" if result.get("ok") else "#b00020"
        ms = result.get("model_ms")
        timing = f" <span style='color:#777'>(model {ms:.0f} ms)</span>" if ms is not None else ""
        self.readout.value = (f"<div class='rcmodel-readout' style='font-size:1.1em;color:{colour}'>"
                              f"{html.escape(text)}{timing}</div>")

    def _changed(self, _change) -> None:
        if not self._muted:
            self.debouncer()

    def _file_changed(self, _change) -> None:
        self._set_sliders_from_file()
        self.debouncer()

    def _mode_changed(self, _change) -> None:
        self._show_mode_sliders()
        self.debouncer()

    def _rule_changed(self, _change) -> None:
        self._show_mode_sliders()
        if not self._muted:
            self.debouncer()

    def _set_sliders_from_file(self) -> None:
        """Move every slider to the chosen athlete file's value (one model run afterwards)."""
        try:
            setup, params = self.base(self.athlete.value, self.params.value)
        except InputError as exc:
            self.readout.value = f"<b style='color:#b00020'>⚠ {html.escape(short_message(str(exc)))}</b>"
            return
        self._muted = True
        try:
            for key, value in state_from_setup(setup).items():
                s = self.sliders[key]
                s.min, s.max = min(s.min, value), max(s.max, value)
                s.value = value
            if params.torso_rule in self.torso_rule.options:
                self.torso_rule.value = params.torso_rule
        finally:
            self._muted = False

    def _show_mode_sliders(self) -> None:
        mode = self.mode.value
        for spec in SLIDERS:
            show = spec.mode in ("both", mode)
            self.sliders[spec.key].layout.display = None if show else "none"
        self.torso_rule.layout.display = None if mode == "sprint" else "none"
        # the model toggle is for long distance (the push–recovery model's sprint: rcmodel sprint --model)
        self.model.layout.display = None if mode == "long" else "none"
        # long distance: the fixed trunk's angle. Sprint: an input only with the ``fixed`` rule;
        # the other rules pick the best angle inside limits.torso_deg (rcmodel.model.paper.sprint)
        self.sliders["torso_deg"].disabled = mode == "sprint" and self.torso_rule.value != "fixed"

    # ---- display -----------------------------------------------------------------------------
    def show(self):
        """Display the app in the current notebook output."""
        from IPython.display import display

        display(self.widget)
        return self

    def _ipython_display_(self):
        self.show()

    def figure_data(self) -> dict:
        """Plain data of what is drawn now: ``{"left": [trace dicts], "right": [...]}``."""
        return {"left": [t.to_plotly_json() for t in self.fig_left.data],
                "right": [t.to_plotly_json() for t in self.fig_right.data]}


__all__ = ["App", "BINDER_LAB_URL", "BINDER_VOILA_URL", "Debouncer", "MODES", "PLOTLY_MIME",
           "SLIDERS", "SLIDER_BY_KEY", "SliderSpec", "athlete_files", "changes_from_state",
           "figure_output", "in_voila", "live_session", "parameter_sets", "show_launch_note",
           "state_from_setup"]
