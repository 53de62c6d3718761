"""Live app: sliders for anthropometry, chair, seat and resistance over the two models.

``App()`` builds an ipywidgets dashboard (``App().show()`` or ``App().widget`` as a cell's last
expression). It needs a running kernel: JupyterLab, Binder, or Voilà (``make live`` serves
``book/interactive.ipynb`` on http://127.0.0.1:8866). The static book cannot run it; it shows the
precomputed Plotly sliders of :mod:`rcmodel.figures.interactive` instead.

Structure (testable without a browser)
--------------------------------------
``App.state()``
    the current control values as a plain dict (keys: ``athlete``, ``params``, ``mode``,
    ``torso_rule`` and the names in :data:`SLIDERS`).
``App.compute(state) -> dict``
    the model part of a slider change, no widgets involved: a validated ``Setup.replace`` copy of
    the chosen athlete file, then :func:`rcmodel.model.longdist.max_speed` and
    :func:`rcmodel.model.cycle.evaluate` (long distance) or :func:`rcmodel.model.sprint.simulate` (sprint).
    It never raises for bad input: an :class:`rcmodel.inputs.config.InputError`, or a hand that cannot
    hold the rim, comes back as ``{"ok": False, "message": ...}``. ``result["model_ms"]`` is the
    time it took: about 10 ms for either mode with the default rules (target <= 100 ms,
    ``benchmarks/bench_widgets.py``); the sprint ``step`` torso rule takes about 250 ms.
``App.figures(result) -> (go.Figure, go.Figure)``
    the workspace and energy-vs-alpha figures (or workspace and speed curve in sprint mode), from
    the figure builders of :mod:`rcmodel.figures`.
``App.update()``
    ``state() -> compute() -> figures()``, then the figures are pushed into the two
    ``go.FigureWidget`` s (``App.fig_left``, ``App.fig_right``) and the readout
    (``App.readout_text``) is set. Any exception ends up as a one-line message in the readout,
    never as a traceback.

Controls
--------
Athlete file (``data/athletes/*.yaml``) and parameter set (``data/parameters/*.yaml``): choosing
one resets every slider to that file's value (with the set's overrides applied). The sliders set
athlete-file fields through ``Setup.replace`` (validated like a file, so an out-of-range value is
a readout message). ``CdA`` always sets a number, also for a file that says ``samozino``.
Long-distance mode: shoulder X/Y with the trunk fixed at the torso angle. Sprint mode: pelvis X/Y,
the torso rule of :mod:`rcmodel.model.sprint` (default: the parameter set's), and the torso angle, which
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

Two FigureWidgets
-----------------
In a live session the right-hand ``FigureWidget`` is created only after the browser has drawn the
left one (see ``defer_figure``): created together, the second one sometimes ignored every update.
"""

from __future__ import annotations

import html
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rcmodel import figures as _figures
from rcmodel.inputs import config
from rcmodel.model import cycle, longdist, resistance

MODES = {"long": "Long distance", "sprint": "Sprint (100 m)"}


@dataclass(frozen=True)
class SliderSpec:
    """One slider: state key, label, athlete-file field (dotted; ``[i]`` for a pair), range, mode."""

    key: str
    label: str
    field: str
    lo: float
    hi: float
    step: float
    mode: str = "both"       # "both", "long" or "sprint"
    fmt: str = ".0f"


SLIDERS: tuple[SliderSpec, ...] = (
    SliderSpec("arm_length_mm", "arm [mm]", "athlete.arm_length_mm", 150, 400, 5),
    SliderSpec("forearm_length_mm", "forearm [mm]", "athlete.forearm_length_mm", 150, 450, 5),
    SliderSpec("torso_length_mm", "torso [mm]", "athlete.torso_length_mm", 300, 800, 10),
    SliderSpec("wheel_diameter_mm", "wheel Ø [mm]", "chair.wheel_diameter_mm", 400, 720, 10),
    SliderSpec("pushrim_diameter_mm", "pushrim Ø [mm]", "chair.pushrim_diameter_mm", 200, 500, 5),
    SliderSpec("shoulder_x_mm", "shoulder X [mm]", "seat.shoulder_mm[0]", -200, 300, 2, "long"),
    SliderSpec("shoulder_y_mm", "shoulder Y [mm]", "seat.shoulder_mm[1]", 100, 600, 2, "long"),
    SliderSpec("pelvis_x_mm", "pelvis X [mm]", "seat.pelvis_mm[0]", -100, 500, 5, "sprint"),
    SliderSpec("pelvis_y_mm", "pelvis Y [mm]", "seat.pelvis_mm[1]", -100, 500, 5, "sprint"),
    SliderSpec("torso_deg", "torso angle [deg]", "seat.torso_deg", 0, 60, 1),
    SliderSpec("strength_scale", "strength ×", "athlete.strength_scale", 0.2, 3.0, 0.05,
               fmt=".2f"),
    SliderSpec("body_mass_kg", "body mass [kg]", "athlete.body_mass_kg", 30, 120, 1),
    SliderSpec("drag_area_m2", "CdA [m²]", "environment.drag_area_m2", 0.05, 0.6, 0.005,
               fmt=".3f"),
    SliderSpec("rolling_coefficient", "μ rolling", "environment.rolling_coefficient", 0.0, 0.03,
               0.0005, fmt=".4f"),
)
SLIDER_BY_KEY = {s.key: s for s in SLIDERS}


def athlete_files() -> list[str]:
    """Athlete file names in ``data/athletes/`` (``paper.yaml`` first)."""
    names = sorted(p.name for p in config.ATHLETES_DIR.glob("*.yaml"))
    return sorted(names, key=lambda n: n != config.DEFAULT_ATHLETE.name)


def parameter_sets() -> list[str]:
    """Parameter-set names in ``data/parameters/`` (``literature`` first)."""
    names = sorted(p.stem for p in config.PARAMETERS_DIR.glob("*.yaml"))
    return sorted(names, key=lambda n: n != "literature")


def sprint_module():
    """:mod:`rcmodel.model.sprint`, or ``None`` while it is not available."""
    try:
        from rcmodel.model import sprint
    except ImportError:
        return None
    return sprint if hasattr(sprint, "simulate") else None


def in_voila() -> bool:
    """True inside a Voilà kernel (Voilà sets ``SERVER_SOFTWARE=voila/...`` in the kernel env)."""
    import os

    return os.environ.get("SERVER_SOFTWARE", "").startswith("voila")


def live_session() -> bool:
    """True when a widget frontend is (very likely) attached to this kernel.

    Voilà, or a kernel started by a Jupyter server (JupyterLab, Binder, Notebook 7: the server sets
    ``JPY_SESSION_NAME``). A book build (jupyter-cache / nbclient) or papermill sets neither, so
    the book notebook does not create widgets there: their state would be embedded in the page
    together with widget JavaScript from a CDN. ``RCMODEL_LIVE=1`` forces True, ``0`` False.
    """
    import os

    forced = os.environ.get("RCMODEL_LIVE")
    if forced in ("0", "1"):
        return forced == "1"
    return in_voila() or bool(os.environ.get("JPY_SESSION_NAME"))


def _field_value(setup: config.Setup, spec: SliderSpec) -> float:
    if spec.key == "drag_area_m2":
        return resistance.drag_area(setup)       # a number also for ``samozino``
    section, _, name = spec.field.partition(".")
    index = None
    if name.endswith("]"):
        name, _, idx = name[:-1].partition("[")
        index = int(idx)
    value = getattr(getattr(setup, section), name)
    return float(value[index] if index is not None else value)


def state_from_setup(setup: config.Setup) -> dict:
    """Slider values that reproduce ``setup`` (every key of :data:`SLIDERS`)."""
    return {s.key: _field_value(setup, s) for s in SLIDERS}


def changes_from_state(state: dict) -> dict:
    """``Setup.replace`` keyword arguments (dotted names) for the slider values in ``state``."""
    out: dict = {}
    pairs: dict[str, list] = {}
    for spec in SLIDERS:
        if spec.key not in state:
            continue
        value = float(state[spec.key])
        if spec.field.endswith("]"):
            name, _, idx = spec.field[:-1].partition("[")
            pairs.setdefault(name, [None, None])[int(idx)] = value
        else:
            out[spec.field] = value
    for name, pair in pairs.items():
        if None in pair:
            raise KeyError(f"state needs both coordinates of {name}")
        out[name] = pair
    return out


def _short(message: str) -> str:
    """An InputError message without the machine-specific folder of the data files."""
    for folder in (config.ATHLETES_DIR, config.PARAMETERS_DIR, config.DATA_DIR):
        for form in (str(folder), str(Path(folder).resolve())):
            message = message.replace(form + "/", "")
    return message.splitlines()[0] if message else message


class Debouncer:
    """Call ``fn`` once, ``delay_s`` after the last of a burst of calls (``delay_s <= 0``: at once).

    Inside a kernel the timer is the kernel's own asyncio loop (``loop.call_later``, the recipe of
    the ipywidgets documentation, "Debouncing"): ``fn`` then runs in the thread that handles the
    widget messages, never concurrently with them. Without a running loop (plain Python) a
    ``threading.Timer`` is used instead; a lock keeps two runs from overlapping either way.
    """

    def __init__(self, fn, delay_s: float = 0.15):
        self.fn = fn
        self.delay_s = float(delay_s)
        self._handle = None          # asyncio.TimerHandle or threading.Timer
        self._lock = threading.Lock()
        self._run_lock = threading.Lock()
        self.calls = 0        # requests received
        self.runs = 0         # times fn actually ran

    def __call__(self, *_ignored) -> None:
        import asyncio

        self.calls += 1
        if self.delay_s <= 0:
            self._run()
            return
        with self._lock:
            self._cancel()
            try:
                loop = asyncio.get_running_loop()
            except RuntimeError:
                loop = None
            if loop is not None:
                self._handle = loop.call_later(self.delay_s, self._fire)
            else:
                timer = threading.Timer(self.delay_s, self._fire)
                timer.daemon = True
                self._handle = timer
                timer.start()

    def _cancel(self) -> None:
        if self._handle is not None:
            self._handle.cancel()
            self._handle = None

    @property
    def pending(self) -> bool:
        return self._handle is not None

    def flush(self) -> None:
        """Run a pending call now (and cancel its timer)."""
        with self._lock:
            was_pending = self._handle is not None
            self._cancel()
        if was_pending:
            self._run()

    def _fire(self) -> None:
        with self._lock:
            if self._handle is None:          # cancelled or flushed meanwhile
                return
            self._handle = None
        self._run()

    def _run(self) -> None:
        with self._run_lock:
            self.runs += 1
            self.fn()


#: Layout properties that are arrays (emptied rather than unset when a new layout lacks them).
_LAYOUT_ARRAYS = ("shapes", "annotations", "images", "sliders", "updatemenus", "selections")


def _replace_figure(widget, fig) -> None:
    """Make FigureWidget ``widget`` show ``fig``.

    When the traces have the same count and the same properties, each trace is updated in place
    inside one ``batch_update`` (one restyle message); otherwise the traces are replaced. The layout
    is always replaced as a whole: keys the new layout lacks are removed first, so the axes, shapes
    and annotations of the previous figure do not linger in the browser.
    """
    new = [t.to_plotly_json() for t in fig.data]
    old = [t.to_plotly_json() for t in widget.data]
    same = len(new) == len(old) and all(a.keys() == b.keys() for a, b in zip(old, new, strict=True))
    if same:
        with widget.batch_update():
            for trace, props in zip(widget.data, new, strict=True):
                trace.update(props, overwrite=True)
    else:
        widget.data = []
        widget.add_traces(list(fig.data))
    # plotly.js merges a relayout into the current layout: first remove what the new layout lacks
    # (e.g. the energy figure's yaxis3 and grey bands when the sprint curve replaces it)
    new_layout = fig.layout.to_plotly_json()
    stale = {}
    for key, old in widget.layout.to_plotly_json().items():
        if key == "template":
            continue
        if key not in new_layout:
            stale[key] = [] if key in _LAYOUT_ARRAYS else None
        elif isinstance(old, dict) and isinstance(new_layout[key], dict):
            # one level down too (axis properties such as range, matches, dtick)
            stale.update({f"{key}.{sub}": None for sub in old if sub not in new_layout[key]})
    if stale:
        widget.plotly_relayout(stale)
    widget.layout = fig.layout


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
    defer_figure : bool, optional
        Create the second ``FigureWidget`` only once the browser has drawn the first (default:
        when :func:`live_session`). anywidget 0.11 gives a model 2 s to load its JavaScript; two
        FigureWidgets (about 5 MB of JavaScript each) loading at once on a busy machine made the
        second miss that deadline, and such a model silently ignores every later update (seen
        in about one page load out of four in the Voilà test). One at a time, each loads alone.
    """

    #: Seconds after which the second figure is created even if the first never reported back.
    DEFER_FALLBACK_S = 15.0

    #: figure size inside the app [px]
    LEFT_SIZE = (480, 500)
    RIGHT_SIZE = (560, 620)

    def __init__(self, athlete: str | None = None, params: str | None = None, mode: str = "long",
                 *, debounce_s: float = 0.15, defer_figure: bool | None = None):
        import ipywidgets as w
        import plotly.graph_objects as go

        self._w = w
        self._cache: dict = {}
        self._muted = False
        self.last: dict = {}
        self.readout_text = ""
        self.debouncer = Debouncer(self.update, debounce_s)
        files, sets = athlete_files(), parameter_sets()
        athlete = athlete or (files[0] if files else config.DEFAULT_ATHLETE.name)
        params = params or (sets[0] if sets else "literature")
        if mode not in MODES:
            raise ValueError(f"mode = {mode!r}: allowed {', '.join(MODES)}")

        self.athlete = w.Dropdown(options=files, value=athlete, description="athlete file",
                                  style={"description_width": "initial"})
        self.params = w.Dropdown(options=sets, value=params, description="parameter set",
                                 style={"description_width": "initial"})
        self.mode = w.ToggleButtons(options=[(v, k) for k, v in MODES.items()], value=mode,
                                    style={"button_width": "140px"})
        self.torso_rule = w.Dropdown(options=["cycle", "step", "fixed"], description="torso rule",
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
        # The FigureWidgets are created from the first result's figures: replacing the traces of
        # a widget that the browser has not rendered yet confuses plotly's JS side.
        first = self.compute(self.state())
        left, right = self.figures(first)
        self.fig_left = go.FigureWidget(left)
        self.fig_right = None
        self._pending_right = right
        self._go = go

        for s in self.sliders.values():
            s.observe(self._changed, names="value")
        self.athlete.observe(self._file_changed, names="value")
        self.params.observe(self._file_changed, names="value")
        self.mode.observe(self._mode_changed, names="value")
        self.torso_rule.observe(self._rule_changed, names="value")

        head = w.HBox([self.athlete, self.params, self.mode],
                      layout={"flex_flow": "row wrap", "align_items": "center"})
        controls = w.VBox([self.torso_rule, *self.sliders.values()], layout={"width": "380px"})
        self._placeholder = w.HTML("<i>loading the second figure…</i>",
                                   layout={"width": f"{self.RIGHT_SIZE[0]}px"})
        self._figs = w.HBox([self.fig_left, self._placeholder], layout={"flex_flow": "row wrap"})
        self.widget = w.VBox([head, self.readout, w.HBox([controls, self._figs])])
        if live_session() if defer_figure is None else defer_figure:
            self._defer_right_figure()
        else:
            self._create_right_figure()
        self._show(first)

    # ---- the second FigureWidget ---------------------------------------------------------------
    def _defer_right_figure(self) -> None:
        """Create the right figure when the left one reports its first drawing (or after a while)."""
        import asyncio

        names = ["_js2py_layoutDelta", "_js2py_traceDeltas"]

        def drawn(change):
            if change["new"] is not None and self.fig_right is None:
                self.fig_left.unobserve(drawn, names=names)
                self._create_right_figure()

        self.fig_left.observe(drawn, names=names)
        try:
            asyncio.get_running_loop().call_later(self.DEFER_FALLBACK_S, self._create_right_figure)
        except RuntimeError:
            pass

    def _create_right_figure(self) -> None:
        if self.fig_right is not None:
            return
        self.fig_right = self._go.FigureWidget(self._pending_right)
        self._pending_right = None
        self._figs.children = (self.fig_left, self.fig_right)

    # ---- state -------------------------------------------------------------------------------
    def state(self) -> dict:
        """Current control values (a plain dict, the input of :meth:`compute`)."""
        out = {"athlete": self.athlete.value, "params": self.params.value, "mode": self.mode.value,
               "torso_rule": self.torso_rule.value}
        out.update({k: float(s.value) for k, s in self.sliders.items()})
        return out

    def set(self, **values) -> None:
        """Set sliders by state key (``app.set(arm_length_mm=260)``); the observers fire as usual."""
        for key, value in values.items():
            if key in ("athlete", "params", "mode", "torso_rule"):
                getattr(self, key).value = value
            else:
                slider = self.sliders[key]
                slider.min, slider.max = min(slider.min, value), max(slider.max, value)
                slider.value = value

    def base(self, athlete: str, params: str):
        """``config.load`` of the chosen files (cached)."""
        key = (athlete, params)
        if key not in self._cache:
            self._cache[key] = config.load(config.ATHLETES_DIR / athlete, params)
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
                raise config.InputError(
                    f"pushrim diameter {setup.chair.pushrim_diameter_mm:g} mm: must be smaller than "
                    f"the wheel diameter {setup.chair.wheel_diameter_mm:g} mm")
            out.update(setup=setup, params=params)
            if mode == "sprint":
                if state.get("torso_rule") is None:
                    state = {**state, "torso_rule": params.torso_rule}
                out.update(self._compute_sprint(setup, params, state))
            else:
                out.update(self._compute_long(setup, params, state))
        except config.InputError as exc:
            out["message"] = _short(str(exc))
        out["model_ms"] = (time.perf_counter() - t0) * 1000.0
        return out

    @staticmethod
    def _compute_long(setup, params, state) -> dict:
        x_m, y_m = state["shoulder_x_mm"] / 1000.0, state["shoulder_y_mm"] / 1000.0
        res = longdist.max_speed(setup, params, x_m, y_m, workers=1)
        v, reason = float(res.v_max_m_s), str(res.reason)
        result = cycle.evaluate(setup, params, x_m, y_m, v)
        out = {"v_max_m_s": v, "reason": reason, "cycle": result,
               "contact_deg": result.contact_deg, "shoulder_mm": (state["shoulder_x_mm"],
                                                                   state["shoulder_y_mm"])}
        where = f"shoulder ({state['shoulder_x_mm']:.0f}, {state['shoulder_y_mm']:.0f}) mm"
        if reason:
            out.update(ok=False, message=f"{where}: {longdist.REASONS[reason]} (v_max = 0)")
        else:
            out["ok"] = True
        return out

    @staticmethod
    def _compute_sprint(setup, params, state) -> dict:
        sprint = sprint_module()
        if sprint is None:
            raise config.InputError("the sprint model (rcmodel.model.sprint) is not available yet")
        return _sprint_compute(sprint, setup, params, state)

    def readout_for(self, result: dict) -> str:
        """One line of plain text for a :meth:`compute` result."""
        if not result.get("ok"):
            return f"⚠ {result.get('message') or 'no result'}"
        if result["mode"] == "sprint":
            return _sprint_readout(result)
        v = result["v_max_m_s"]
        runs = ", ".join(f"{a:.0f}–{b:.0f}°" for a, b in result["contact_deg"]) or "none"
        return (f"v_max = {v:.3f} m/s ({v * 3.6:.1f} km/h) at shoulder "
                f"({result['shoulder_mm'][0]:.0f}, {result['shoulder_mm'][1]:.0f}) mm; "
                f"W = {result['cycle'].energy_J:.2f} J per push cycle; contact {runs}")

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
            left, right = _sprint_figures(result)
        else:
            x, y = result["shoulder_mm"]
            left = _figures.workspace(setup, shoulder_mm=(x, y),
                                      inc_form=result["params"].inc_form)
            c = result["cycle"]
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
                _replace_figure(self.fig_left, left)
            if right is not None:
                if self.fig_right is None:      # not created yet (see ``defer_figure``)
                    self._pending_right = right
                else:
                    _replace_figure(self.fig_right, right)
        except Exception as exc:  # noqa: BLE001 - the app shows every failure as one line
            result = {"ok": False, "message": f"{type(exc).__name__}: {exc}"}
            text = f"⚠ unexpected error, {_short(result['message'])}"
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
        except config.InputError as exc:
            self.readout.value = f"<b style='color:#b00020'>⚠ {html.escape(_short(str(exc)))}</b>"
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
        # long distance: the fixed trunk's angle. Sprint: an input only with the ``fixed`` rule;
        # the other rules pick the best angle inside limits.torso_deg (rcmodel.model.sprint)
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
        right = self.fig_right if self.fig_right is not None else self._pending_right
        return {"left": [t.to_plotly_json() for t in self.fig_left.data],
                "right": [t.to_plotly_json() for t in right.data]}


# ---- sprint mode (rcmodel.model.sprint) ------------------------------------------------------------

#: Race length of the sprint mode [m].
SPRINT_DISTANCE_M = 100.0


def _sprint_compute(sprint, setup, params, state) -> dict:
    """One 100 m race at the slider pelvis; a seat with no race is a message, not an exception."""
    px, py = float(state["pelvis_x_mm"]), float(state["pelvis_y_mm"])
    rule = state.get("torso_rule") or params.torso_rule
    out = {"pelvis_mm": (px, py), "torso_rule": rule, "torso_deg": float(state["torso_deg"])}
    try:
        res = sprint.simulate(setup, params, px / 1000.0, py / 1000.0, SPRINT_DISTANCE_M,
                              torso_rule=rule)
    except config.InputError as exc:
        out.update(ok=False, message=_short(str(exc)))
        return out
    key = sprint.time_key(SPRINT_DISTANCE_M)
    betas = res.table["beta_deg"].to_numpy(float)
    out.update(ok=True, sprint=res, t_100m_s=float(res.summary[key]),
               v_max_m_s=float(res.summary["v_max_m_s"]), cycles=int(res.summary["cycles"]),
               beta_deg_range=res.summary["beta_deg_range"],
               beta_last_deg=float(betas[-1]) if betas.size and np.isfinite(betas[-1]) else None)
    return out


def _sprint_readout(result) -> str:
    lo, hi = result["beta_deg_range"]
    torso = f"{lo:.0f}°" if abs(hi - lo) < 0.5 else f"{lo:.0f}–{hi:.0f}°"
    v = result["v_max_m_s"]
    return (f"t_100m = {result['t_100m_s']:.2f} s, v_max = {v:.3f} m/s ({v * 3.6:.1f} km/h) at "
            f"pelvis ({result['pelvis_mm'][0]:.0f}, {result['pelvis_mm'][1]:.0f}) mm; "
            f"{result['cycles']} push cycles; torso {torso} (rule {result['torso_rule']})")


def speed_curve_figure(result):
    """Speed against time of a sprint race (``figures.sprint.speed_curve`` when it exists)."""
    import plotly.graph_objects as go

    try:
        from rcmodel.figures.sprint import speed_curve
    except ImportError:
        speed_curve = None
    if speed_curve is not None:
        return speed_curve(result)
    tr = result.trace()
    t_key = [k for k in result.summary if k.startswith("t_") and k != "t_s"][0]
    fig = go.Figure(go.Scatter(x=tr["t_s"], y=tr["v_m_s"], mode="lines", name="speed",
                               line={"color": "#1f77b4", "width": 3},
                               hovertemplate="t %{x:.2f} s: %{y:.2f} m/s<extra></extra>"))
    fig.update_layout(
        title=f"Sprint from rest: {t_key} = {result.summary[t_key]:.2f} s",
        xaxis={"title": "time [s]", "rangemode": "tozero"},
        yaxis={"title": "speed [m/s]", "rangemode": "tozero"}, template="plotly_white")
    return fig


def _message_figure(text: str):
    import plotly.graph_objects as go

    fig = go.Figure()
    fig.add_annotation(text=html.escape(text), x=0.5, y=0.5, xref="paper", yref="paper",
                       showarrow=False, font={"size": 13, "color": "#b00020"})
    fig.update_layout(template="plotly_white", xaxis={"visible": False}, yaxis={"visible": False},
                      title="No race")
    return fig


def _sprint_figures(result):
    setup = result["setup"]
    if result.get("torso_rule") != "fixed" and result.get("beta_last_deg") is not None:
        beta = result["beta_last_deg"]     # the torso angle of the last (cruising) cycle
    else:
        beta = result["torso_deg"]
    left = _figures.workspace(setup, pelvis_mm=result["pelvis_mm"], beta_deg=beta,
                              inc_form=result["params"].inc_form)
    if result.get("sprint") is not None:
        right = speed_curve_figure(result["sprint"])
    else:
        right = _message_figure(result.get("message", ""))
    return left, right


__all__ = ["App", "Debouncer", "SLIDERS", "SliderSpec", "athlete_files", "changes_from_state",
           "in_voila", "live_session", "parameter_sets", "speed_curve_figure", "state_from_setup"]
