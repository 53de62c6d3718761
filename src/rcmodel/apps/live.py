"""The model side of the live app (:mod:`rcmodel.apps.widgets`), with no widget involved.

The sliders (:data:`SLIDERS`: state key, label, athlete-file field path, range), the conversion
between an athlete file and slider values, the model run of each mode (:func:`compute_long`,
:func:`compute_sprint`), the one-line readout and the figures of the sprint mode. The Plotly
figures travel to the page as one MIME bundle each (:func:`figure_output`).
"""

from __future__ import annotations

import html
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rcmodel import figures as _figures
from rcmodel.errors import REASONS, InputError, reason_message
from rcmodel.figures.sprint import speed_curve
from rcmodel.inputs import config, fields
from rcmodel.model.body import resistance
from rcmodel.model.paper import cycle, longdist
from rcmodel.model.paper import sprint as sprint_model
from rcmodel.model.push import cruise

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


def athlete_files(folder: Path | None = None) -> list[str]:
    """Athlete file names in ``folder`` (default :func:`rcmodel.inputs.config.athletes_dir`).

    ``paper.yaml`` comes first.
    """
    folder = config.athletes_dir() if folder is None else Path(folder)
    names = sorted(p.name for p in folder.glob("*.yaml"))
    return sorted(names, key=lambda n: n != config.DEFAULT_ATHLETE.name)


def parameter_sets() -> list[str]:
    """Parameter-set names in ``data/parameters/`` (``literature`` first)."""
    names = sorted(p.stem for p in config.PARAMETERS_DIR.glob("*.yaml"))
    return sorted(names, key=lambda n: n != "literature")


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
    return float(fields.get(setup, spec.field))


def state_from_setup(setup: config.Setup) -> dict:
    """Slider values that reproduce ``setup`` (every key of :data:`SLIDERS`)."""
    return {s.key: _field_value(setup, s) for s in SLIDERS}


def changes_from_state(state: dict) -> dict:
    """``Setup.replace`` keyword arguments (field paths, ``[i]`` for one coordinate) for ``state``."""
    return {spec.field: float(state[spec.key]) for spec in SLIDERS if spec.key in state}


def short_message(message: str) -> str:
    """An InputError message without the machine-specific folder of the data files."""
    for folder in (config.athletes_dir(), config.ATHLETES_DIR, config.PARAMETERS_DIR,
                   config.DATA_DIR):
        for form in (str(folder), str(Path(folder).resolve())):
            message = message.replace(form + "/", "")
    return message.splitlines()[0] if message else message


#: MIME type of a Plotly figure (rendered by the ``jupyterlab-plotly`` extension of plotly).
PLOTLY_MIME = "application/vnd.plotly.v1+json"


def figure_output(fig) -> dict:
    """``fig`` as one ``display_data`` output (the content of an ``ipywidgets.Output``).

    The bundle holds the Plotly JSON (drawn by JupyterLab, Notebook 7, Voila) and a one-line
    ``text/plain`` fallback (the figure title) for a frontend without the Plotly renderer.
    """
    import json

    import plotly.io as pio

    spec = json.loads(pio.to_json(fig, validate=False))
    spec["config"] = {"displaylogo": False, "responsive": False}
    title = fig.layout.title.text or "Plotly figure"
    return {"output_type": "display_data", "metadata": {},
            "data": {PLOTLY_MIME: spec, "text/plain": f"<figure: {title}>"}}


# ---- the two modes -------------------------------------------------------------------------

#: Race length of the sprint mode [m].
SPRINT_DISTANCE_M = 100.0


def compute_long(setup, params, state) -> dict:
    """The long-distance part of ``App.compute``: v_max and the push cycle at the slider shoulder."""
    x_m, y_m = state["shoulder_x_mm"] / 1000.0, state["shoulder_y_mm"] / 1000.0
    res = longdist.max_speed(setup, params, x_m, y_m, workers=1)
    v, reason = float(res.v_max_m_s), str(res.reason)
    result = cycle.evaluate(setup, params, x_m, y_m, v)
    out = {"v_max_m_s": v, "reason": reason, "energy": result,
           "contact_deg": result.contact_deg, "shoulder_mm": (state["shoulder_x_mm"],
                                                               state["shoulder_y_mm"])}
    where = f"shoulder ({state['shoulder_x_mm']:.0f}, {state['shoulder_y_mm']:.0f}) mm"
    if reason:
        out.update(ok=False, message=f"{where}: {reason_message(reason)} (v_max = 0)")
    else:
        out["ok"] = True
    return out


#: The long-distance models of the app's model toggle.
MODELS = {"paper": "Paper model", "push": "Push–recovery model"}


def compute_push(setup, params, state) -> dict:
    """Long distance with the push-recovery model (:func:`rcmodel.model.push.cruise.cruise`).

    The mean cruising speed of a periodic stroke (push + recovery) at the slider shoulder, with
    the speed trace of one stroke.
    """
    x_mm, y_mm = state["shoulder_x_mm"], state["shoulder_y_mm"]
    res = cruise.cruise(setup, params, x_mm / 1000.0, y_mm / 1000.0, trace=True)
    out = {"model": "push", "cruise": res, "v_max_m_s": float(res.v_mean_m_s),
           "shoulder_mm": (x_mm, y_mm)}
    reason = str(res.reason)
    if reason:
        message = REASONS.get(reason, reason)
        out.update(ok=False, message=f"shoulder ({x_mm:.0f}, {y_mm:.0f}) mm: {message} (push–recovery model)")
    else:
        out["ok"] = True
    return out


def _push_readout(result) -> str:
    c = result["cruise"]
    v = float(c.v_mean_m_s)
    return (f"push–recovery model: v_mean = {v:.3f} m/s ({v * 3.6:.1f} km/h) at shoulder "
            f"({result['shoulder_mm'][0]:.0f}, {result['shoulder_mm'][1]:.0f}) mm; "
            f"{float(c.push_frequency_hz):.2f} pushes/s (push {float(c.push_time_s) * 1000:.0f} ms"
            f" + recovery {float(c.recovery_time_s) * 1000:.0f} ms); catch "
            f"{float(c.catch_deg):.0f}°, release {float(c.release_deg):.0f}°; "
            f"W = {float(c.work_per_push_J):.2f} J per push")


def readout(result: dict) -> str:
    """One line of plain text for an ``App.compute`` result."""
    if not result.get("ok"):
        return f"⚠ {result.get('message') or 'no result'}"
    if result["mode"] == "sprint":
        return _sprint_readout(result)
    if result.get("model") == "push":
        return _push_readout(result)
    v = result["v_max_m_s"]
    runs = ", ".join(f"{a:.0f}–{b:.0f}°" for a, b in result["contact_deg"]) or "none"
    return (f"v_max = {v:.3f} m/s ({v * 3.6:.1f} km/h) at shoulder "
            f"({result['shoulder_mm'][0]:.0f}, {result['shoulder_mm'][1]:.0f}) mm; "
            f"W = {result['energy'].energy_J:.2f} J per push cycle; contact {runs}")


def compute_sprint(setup, params, state) -> dict:
    """The sprint part of ``App.compute``: one 100 m race at the slider pelvis.

    A seat with no race is a message, not an exception.
    """
    px, py = float(state["pelvis_x_mm"]), float(state["pelvis_y_mm"])
    rule = state.get("torso_rule") or params.torso_rule
    out = {"pelvis_mm": (px, py), "torso_rule": rule, "torso_deg": float(state["torso_deg"])}
    try:
        res = sprint_model.simulate(setup, params, px / 1000.0, py / 1000.0, SPRINT_DISTANCE_M,
                              torso_rule=rule)
    except InputError as exc:
        out.update(ok=False, message=short_message(str(exc)))
        return out
    if not res.ok:                       # a model outcome: no race at this seat
        out.update(ok=False, message=short_message(res.message))
        return out
    key = sprint_model.time_key(SPRINT_DISTANCE_M)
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


def _message_figure(text: str):
    import plotly.graph_objects as go

    fig = go.Figure()
    fig.add_annotation(text=html.escape(text), x=0.5, y=0.5, xref="paper", yref="paper",
                       showarrow=False, font={"size": 13, "color": "#b00020"})
    fig.update_layout(template="plotly_white", xaxis={"visible": False}, yaxis={"visible": False},
                      title="No race")
    return fig


def figures_push(result):
    """(workspace, speed within one stroke) for a push-model result (no figure: ``None``s)."""
    from rcmodel.figures.push import stroke_speed

    x, y = result["shoulder_mm"]
    left = _figures.workspace(result["setup"], shoulder_mm=(x, y),
                              inc_form=result["params"].inc_form)
    c = result["cruise"]
    if not result.get("ok") or c.trace is None or len(c.trace) == 0:
        return left, _message_figure(result.get("message", "no stroke"))
    right = stroke_speed(c.trace, title=(f"Push–recovery model: speed within one stroke (push + recovery), "
                                        f"v_mean = {float(c.v_mean_m_s):.2f} m/s"))
    return left, right


def figures_sprint(result):
    """(workspace, speed curve) for a sprint result (a message figure when there is no race)."""
    setup = result["setup"]
    if result.get("torso_rule") != "fixed" and result.get("beta_last_deg") is not None:
        beta = result["beta_last_deg"]     # the torso angle of the last (cruising) cycle
    else:
        beta = result["torso_deg"]
    left = _figures.workspace(setup, pelvis_mm=result["pelvis_mm"], beta_deg=beta,
                              inc_form=result["params"].inc_form)
    if result.get("sprint") is not None:
        right = speed_curve(result["sprint"])
    else:
        right = _message_figure(result.get("message", ""))
    return left, right
