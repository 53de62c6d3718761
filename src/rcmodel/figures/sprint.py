"""Sprint speed curve (the paper's Fig. 5): model against time and distance, race data as points.

Figure code only: it draws what :func:`rcmodel.model.paper.sprint.simulate`,
:func:`rcmodel.model.body.wheelie.check` and
:func:`rcmodel.inputs.reference.race_data` return. Reference numbers are summary values (no published curve
was available), so each is drawn as what it is: a maximal speed at a known place as a diamond, a
split or race mean speed as a horizontal segment over its distance, a race time as a triangle on the
time axis, the place of a maximal speed as a triangle at the top; all in one legend entry, each
mark's source in its hover text.
"""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

#: Colour of the published race data (one legend entry; the source of each mark is in its hover).
RACE_COLOUR = "#d62728"
ACCEL_COLOUR = "#1f77b4"


def _mm(pair) -> str:
    """A position in whole millimetres: ``(500, 183)``."""
    return f"({pair[0]:.0f}, {pair[1]:.0f})"


def speed_curve(result, reference=None, wheelie=None, *, title=None, show_acceleration=True,
                height=None, label="model") -> go.Figure:
    """Speed against time (left) and against distance (right), model and race data.

    One message: how the model's race compares with published races. The model is one black
    line; every published number is one red mark in a single legend entry (its source and what it
    is are in its hover text). With ``wheelie``, a second row shows each push's mean acceleration
    against the wheelie threshold on its own axis (so no curve is read against another's ticks).

    Parameters
    ----------
    result : rcmodel.model.paper.sprint.SprintResult
        The race (its ``trace()`` breakpoints, ``table`` and ``summary``).
    reference : pandas.DataFrame, optional
        :func:`rcmodel.inputs.reference.race_data` (or a subset). Rows of another race length than the
        result's are left out, except maximal speeds and their places (drawn for any sprint).
    wheelie : rcmodel.model.body.wheelie.WheelieCheck, optional
        Adds the row of per-push mean accelerations and the critical acceleration g d / h.
    label : str
        The model's name in the legend and the hover texts.
    """
    tr = result.trace()
    s = result.summary
    L = result.distance_m
    accel = wheelie is not None and show_acceleration
    rows = 2 if accel else 1
    fig = make_subplots(
        rows=rows, cols=2, shared_xaxes=True, shared_yaxes=True, horizontal_spacing=0.04,
        vertical_spacing=0.1, row_heights=[0.68, 0.32] if accel else None,
        subplot_titles=("Speed against time", "Speed against distance")
        + (("Mean acceleration of each push",) if accel else ()))
    model_name = f"{label}: {L:g} m in {s['t_s']:.2f} s, pelvis {_mm(s['pelvis_mm'])} mm"
    line = {"color": "black", "width": 2.5}
    fig.add_trace(go.Scatter(x=tr["t_s"], y=tr["v_m_s"], mode="lines", name=model_name,
                             line=line, legendgroup="model",
                             hovertemplate="%{x:.2f} s: %{y:.2f} m/s<extra></extra>"),
                  row=1, col=1)
    fig.add_trace(go.Scatter(x=tr["distance_m"], y=tr["v_m_s"], mode="lines", name=model_name,
                             line=line, legendgroup="model", showlegend=False,
                             hovertemplate="%{x:.1f} m: %{y:.2f} m/s<extra></extra>"),
                  row=1, col=2)
    star = {"symbol": "star", "size": 12, "color": "black"}
    finish = (f"finish at {s['v_finish_m_s']:.2f} m/s (v_max {s['v_max_m_s']:.2f} m/s)"
              "<extra></extra>")
    for x, col in ((s["t_s"], 1), (L, 2)):
        fig.add_trace(go.Scatter(x=[x], y=[s["v_finish_m_s"]], mode="markers", marker=star,
                                 showlegend=False, legendgroup="model", name="model finish",
                                 hovertemplate=finish), row=1, col=col)
    y_top = float(np.nanmax(tr["v_m_s"]))
    t_right = float(s["t_s"])
    if reference is not None and len(reference):
        y_top, t_right = _reference(fig, reference, L, y_top, t_right)
    if accel:
        _wheelie(fig, result, wheelie)
        fig.update_yaxes(title_text="acceleration [m/s²]", row=2, col=1)
        fig.update_xaxes(title_text="time [s]", row=2, col=1)
        fig.update_xaxes(title_text="distance [m]", row=2, col=2)
    else:
        fig.update_xaxes(title_text="time [s]", row=1, col=1)
        fig.update_xaxes(title_text="distance [m]", row=1, col=2)
    fig.update_xaxes(range=[0, 1.05 * t_right], col=1)
    fig.update_xaxes(range=[0, 1.05 * L], col=2)
    fig.update_yaxes(title_text="speed [m/s]", range=[0, 1.12 * y_top], dtick=2, row=1, col=1)
    fig.update_yaxes(range=[0, 1.12 * y_top], row=1, col=2)
    fig.update_layout(
        title={"text": title or f"Sprint model: {L:g} m from rest",
               "x": 0.01, "xanchor": "left", "y": 0.98, "yanchor": "top", "font": {"size": 15}},
        template="plotly_white", height=height or (640 if accel else 470),
        legend={"orientation": "h", "yanchor": "top", "y": -0.1 if accel else -0.16, "x": 0,
                "font": {"size": 12}},
        margin={"l": 60, "r": 20, "t": 80, "b": 30})
    return fig


def _legend_once(fig, name, marker, mode="markers", line=None):
    """A legend-only entry (no data) for a group of traces hidden from the legend."""
    fig.add_trace(go.Scatter(x=[None], y=[None], mode=mode, name=name, marker=marker,
                             line=line or {}, legendgroup=name), row=1, col=1)


def _reference(fig, ref, L, y_top, t_right):
    """Race data as red marks in one legend group: a maximal speed as a diamond (at its place),
    a mean speed as a segment over its distance, a race time as a triangle on the time axis, the
    place of a maximal speed as a triangle at the top. No line crosses the plot."""
    sprint_max = ref["kind"].isin(["max_speed", "max_speed_location"]) & (ref["event_m"] <= 400)
    rows = ref[(ref["event_m"] == L) | sprint_max]
    group = "published race data (hover for the source)"
    col = RACE_COLOUR
    marks = []  # (col, x, y, symbol, label, hover): drawn after y_top is known
    for _, r in rows.iterrows():
        lab, kind = r["label"], r["kind"]
        same = r["event_m"] == L
        note = r["note"] if isinstance(r["note"], str) else ""
        hover = (f"<b>{lab}</b><br>{kind.replace('_', ' ')}: {r['value']:g} m/s<br>{note}"
                 "<extra></extra>")
        at_t, at_x = r["at_time_s"], r["at_distance_m"]
        if kind == "max_speed":
            y = r["value"]
            y_top = max(y_top, y)
            if np.isfinite(at_t):
                t_right = max(t_right, at_t)
                marks.append((1, at_t, y, "diamond", lab, hover))
            if np.isfinite(at_x):
                marks.append((2, at_x, y, "diamond", lab, hover))
            if not (np.isfinite(at_t) or np.isfinite(at_x)):
                # a maximal speed at an unknown place: a short dotted level at the end of the race
                fig.add_trace(go.Scatter(x=[0.7 * L, L], y=[y, y], mode="lines", showlegend=False,
                                         legendgroup=group, name=lab,
                                         line={"dash": "dot", "color": col, "width": 2},
                                         hovertemplate=hover.replace("<br>", " (place not given)<br>",
                                                                     1)), row=1, col=2)
        elif kind == "max_speed_location":
            hover = f"<b>{lab}</b><br>where the maximal speed was reached<br>{note}<extra></extra>"
            for x, c in ((at_t, 1), (at_x, 2)):
                if np.isfinite(x):
                    marks.append((c, x, None, "triangle-down", lab, hover))
        elif kind in ("split_mean_speed", "mean_speed") and same:
            y = r["value"]
            y_top = max(y_top, y)
            fig.add_trace(go.Scatter(x=[r["from_m"], r["to_m"]], y=[y, y], mode="lines+markers",
                                     line={"color": col, "width": 4}, marker={"size": 6},
                                     name=lab, hovertemplate=hover, showlegend=False,
                                     legendgroup=group), row=1, col=2)
        elif kind == "race_time" and same:
            t = r["value"]
            t_right = max(t_right, t)
            marks.append((1, t, 0.0, "triangle-up", lab,
                          f"<b>{lab}</b><br>{L:g} m in {t:g} s (mean {r['mean_speed_m_s']:.2f} m/s)"
                          f"<br>{note}<extra></extra>"))
    for c, x, y, symbol, label, hover in marks:
        fig.add_trace(go.Scatter(x=[x], y=[1.08 * y_top if y is None else y], mode="markers",
                                 marker={"symbol": symbol, "size": 11, "color": col,
                                         "line": {"color": "white", "width": 1}},
                                 showlegend=False, legendgroup=group, name=label, cliponaxis=False,
                                 hovertemplate=hover), row=1, col=c)
    if len(rows):
        _legend_once(fig, group, {"symbol": "diamond", "size": 11, "color": col})
    return y_top, t_right


def _wheelie(fig, result, w):
    """Per-push mean acceleration against time and distance (second row), and the threshold."""
    status = "lifts" if w.lifts else "stays down"
    t = result.table
    t_start = np.r_[0.0, t["t_s"].to_numpy()[:-1]]
    d_start = np.r_[0.0, t["distance_m"].to_numpy()[:-1]]
    a = np.repeat(t["acceleration_m_s2"].to_numpy(), 2)
    name = "mean acceleration of each push"
    for c, (x0, x1) in enumerate(((t_start, t["t_s"]), (d_start, t["distance_m"])), start=1):
        fig.add_trace(go.Scatter(x=np.column_stack([x0, x1]).reshape(-1), y=a, mode="lines",
                                 line={"color": ACCEL_COLOUR, "width": 1.5}, name=name,
                                 legendgroup=name, showlegend=c == 1,
                                 hovertemplate="%{y:.2f} m/s²<extra></extra>"), row=2, col=c)
    threshold = (f"wheelie threshold g·d/h = {w.a_critical_m_s2:.1f} m/s² (front wheel {status}, "
                 f"margin {w.margin_m_s2:.1f} m/s²)")
    ends = (float(t["t_s"].iloc[-1]), float(t["distance_m"].iloc[-1]))
    for c, end in enumerate(ends, start=1):
        fig.add_trace(go.Scatter(x=[0, end], y=[w.a_critical_m_s2] * 2, mode="lines",
                                 line={"color": ACCEL_COLOUR, "dash": "dash", "width": 1.5},
                                 name=threshold, legendgroup="threshold", showlegend=c == 1,
                                 hovertemplate=threshold + "<extra></extra>"), row=2, col=c)
    fig.update_yaxes(range=[0, 1.15 * max(w.a_critical_m_s2, w.a_max_m_s2)], row=2, col=1)
    fig.update_yaxes(range=[0, 1.15 * max(w.a_critical_m_s2, w.a_max_m_s2)], row=2, col=2)
