"""Sprint speed curve (the paper's Fig. 5): model against time and distance, race data as points.

Figure code only: it draws what :func:`rcmodel.model.paper.sprint.simulate`,
:func:`rcmodel.model.body.wheelie.check` and
:func:`rcmodel.inputs.reference.race_data` return. Reference numbers are summary values (no published curve
was available), so each is drawn as what it is: a maximal speed at a known place as a marker, a
split or race mean speed as a horizontal segment over its distance, a race time or the place of a
maximal speed as a vertical line, each labelled with its source.
"""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

_PALETTE = ("#d62728", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22",
            "#ff7f0e", "#7f7f7f")


def _colours(labels):
    out = {}
    for lab in labels:
        if lab not in out:
            out[lab] = _PALETTE[len(out) % len(_PALETTE)]
    return out


def speed_curve(result, reference=None, wheelie=None, *, title=None, show_acceleration=True,
                height=820) -> go.Figure:
    """Speed against time (left) and against distance (right), model and race data.

    Parameters
    ----------
    result : rcmodel.model.paper.sprint.SprintResult
        The race (its ``trace()`` breakpoints, ``table`` and ``summary``).
    reference : pandas.DataFrame, optional
        :func:`rcmodel.inputs.reference.race_data` (or a subset). Rows of another race length than the
        result's are left out, except maximal speeds and their places (drawn for any sprint).
    wheelie : rcmodel.model.body.wheelie.WheelieCheck, optional
        Draws the per-cycle mean acceleration on a right-hand axis of the time plot, the
        critical acceleration g d / h as a dashed line, and the margin in an annotation.
    """
    tr = result.trace()
    s = result.summary
    L = result.distance_m
    specs = [[{"secondary_y": bool(wheelie is not None and show_acceleration)}, {}]]
    fig = make_subplots(rows=1, cols=2, specs=specs, horizontal_spacing=0.16,
                        subplot_titles=("Speed against time", "Speed against distance"))
    model_name = (f"model, pelvis ({s['pelvis_mm'][0]:g}, {s['pelvis_mm'][1]:g}) mm: "
                  f"{L:g} m in {s['t_s']:.2f} s")
    line = {"color": "black", "width": 2.5}
    fig.add_trace(go.Scatter(x=tr["t_s"], y=tr["v_m_s"], mode="lines", name=model_name,
                             line=line, legendgroup="model",
                             hovertemplate="%{x:.2f} s: %{y:.2f} m/s"), row=1, col=1)
    fig.add_trace(go.Scatter(x=tr["distance_m"], y=tr["v_m_s"], mode="lines", name=model_name,
                             line=line, legendgroup="model", showlegend=False,
                             hovertemplate="%{x:.1f} m: %{y:.2f} m/s"), row=1, col=2)
    fig.add_trace(go.Scatter(x=[s["t_s"]], y=[s["v_finish_m_s"]], mode="markers",
                             marker={"symbol": "star", "size": 12, "color": "black"},
                             name=f"model finish, v_max {s['v_max_m_s']:.2f} m/s",
                             legendgroup="model"), row=1, col=1)
    fig.add_trace(go.Scatter(x=[L], y=[s["v_finish_m_s"]], mode="markers", showlegend=False,
                             marker={"symbol": "star", "size": 12, "color": "black"},
                             legendgroup="model"), row=1, col=2)
    y_top = float(np.nanmax(tr["v_m_s"]))
    t_right = float(s["t_s"])
    if reference is not None and len(reference):
        y_top, t_right = _reference(fig, reference, L, y_top, t_right)
    if wheelie is not None:
        _wheelie(fig, result, wheelie, show_acceleration)
    fig.update_xaxes(title_text="time [s]", range=[0, 1.05 * t_right], row=1, col=1)
    fig.update_xaxes(title_text="distance [m]", range=[0, 1.05 * L], row=1, col=2)
    fig.update_yaxes(title_text="speed [m/s]", range=[0, 1.12 * y_top], row=1, col=1,
                     secondary_y=False)
    fig.update_yaxes(title_text="speed [m/s]", range=[0, 1.12 * y_top], row=1, col=2)
    fig.update_layout(
        title={"text": title or (f"Sprint model: {L:g} m from rest ({result.torso_rule} torso "
                                 f"rule, {result.start_rule} start)"),
               "y": 0.985, "yanchor": "top"},
        template="plotly_white", height=height,
        legend={"orientation": "h", "yanchor": "top", "y": 0.4, "x": 0, "font": {"size": 11}},
        margin={"l": 60, "r": 60, "t": 130, "b": 20})
    # plots in the upper part, the (long) legend of race data below them
    fig.update_yaxes(domain=[0.52, 1.0])
    return fig


def _reference(fig, ref, L, y_top, t_right):
    """Race data as points, segments and lines (see module docstring)."""
    sprint_max = ref["kind"].isin(["max_speed", "max_speed_location"]) & (ref["event_m"] <= 400)
    rows = ref[(ref["event_m"] == L) | sprint_max]
    colours = _colours(rows["label"])
    shown = set()

    def legend(key):
        first = key not in shown
        shown.add(key)
        return first

    for _, r in rows.iterrows():
        lab, col, kind = r["label"], colours[r["label"]], r["kind"]
        same = r["event_m"] == L
        note = r["note"] if isinstance(r["note"], str) else ""
        hover = f"{lab}: {kind.replace('_', ' ')}<br>{note}<extra></extra>"
        at_t, at_x = r["at_time_s"], r["at_distance_m"]
        if kind == "max_speed":
            y = r["value"]
            y_top = max(y_top, y)
            sym = {"symbol": "diamond", "size": 11, "color": col,
                   "line": {"color": "white", "width": 1}}
            name = f"{lab}: v_max {y:g} m/s"
            if np.isfinite(at_t):
                t_right = max(t_right, at_t)
                fig.add_trace(go.Scatter(x=[at_t], y=[y], mode="markers", marker=sym, name=name,
                                         legendgroup=name, showlegend=legend(name),
                                         hovertemplate=hover), row=1, col=1)
            if np.isfinite(at_x):
                fig.add_trace(go.Scatter(x=[at_x], y=[y], mode="markers", marker=sym, name=name,
                                         legendgroup=name, showlegend=legend(name),
                                         hovertemplate=hover), row=1, col=2)
            if not (np.isfinite(at_t) or np.isfinite(at_x)):
                # a maximal speed reached at an unknown place: a dotted level on both plots
                name += " (place not given)"
                for c in (1, 2):
                    fig.add_hline(y=y, line={"dash": "dot", "color": col, "width": 1.5},
                                  row=1, col=c)
                fig.add_trace(go.Scatter(x=[None], y=[None], mode="lines", name=name,
                                         line={"dash": "dot", "color": col},
                                         showlegend=legend(name)), row=1, col=1)
        elif kind == "max_speed_location":
            name = f"{lab}: where v_max was reached"
            for x, c in ((at_t, 1), (at_x, 2)):
                if np.isfinite(x):
                    fig.add_vline(x=x, line={"dash": "dashdot", "color": col, "width": 1.2},
                                  row=1, col=c)
            fig.add_trace(go.Scatter(x=[None], y=[None], mode="lines", name=name,
                                     line={"dash": "dashdot", "color": col},
                                     showlegend=legend(name)), row=1, col=1)
        elif kind in ("split_mean_speed", "mean_speed") and same:
            y = r["value"]
            y_top = max(y_top, y)
            name = f"{lab}: mean {y:g} m/s over {r['from_m']:g}-{r['to_m']:g} m"
            fig.add_trace(go.Scatter(x=[r["from_m"], r["to_m"]], y=[y, y], mode="lines+markers",
                                     line={"color": col, "width": 4}, marker={"size": 6},
                                     name=name, hovertemplate=hover, showlegend=legend(name)),
                          row=1, col=2)
        elif kind == "race_time" and same:
            t = r["value"]
            t_right = max(t_right, t)
            name = f"{lab}: {L:g} m in {t:g} s"
            fig.add_vline(x=t, line={"dash": "dot", "color": col, "width": 1.2}, row=1, col=1)
            fig.add_trace(go.Scatter(x=[t], y=[0], mode="markers", name=name,
                                     marker={"symbol": "triangle-up", "size": 10, "color": col},
                                     hovertemplate=f"mean speed {r['mean_speed_m_s']:.2f} m/s"
                                                   f"<br>{hover}", showlegend=legend(name)),
                          row=1, col=1)
    return y_top, t_right


def _wheelie(fig, result, w, show_acceleration):
    """Per-cycle mean acceleration (right axis of the time plot) and the wheelie margin."""
    status = "LIFTS" if w.lifts else "stays down"
    text = (f"front wheel {status}: a_max {w.a_max_m_s2:.2f} m/s² (cycle {w.cycle_of_max}) vs "
            f"g·d/h = {w.a_critical_m_s2:.2f} m/s²; margin {w.margin_m_s2:.2f} m/s²<br>"
            f"d_min {w.d_min_mm:.0f} mm (centre of mass {w.centre_of_mass_ahead_mm:g} mm ahead)")
    if show_acceleration:
        t = result.table
        t_start = np.r_[0.0, t["t_s"].to_numpy()[:-1]]
        fig.add_trace(go.Scatter(
            x=np.column_stack([t_start, t["t_s"]]).reshape(-1),
            y=np.repeat(t["acceleration_m_s2"].to_numpy(), 2), mode="lines",
            line={"color": "#1f77b4", "width": 1.5}, name="mean acceleration per cycle (right axis)",
            hovertemplate="%{y:.2f} m/s²"), row=1, col=1, secondary_y=True)
        fig.add_trace(go.Scatter(
            x=[0, t["t_s"].iloc[-1]], y=[w.a_critical_m_s2] * 2, mode="lines",
            line={"color": "#1f77b4", "dash": "dash", "width": 1.5},
            name="wheelie threshold g·d/h (right axis)"), row=1, col=1, secondary_y=True)
        fig.update_yaxes(title_text="acceleration [m/s²]", row=1, col=1, secondary_y=True,
                         range=[0, 1.1 * max(w.a_critical_m_s2, w.a_max_m_s2)], showgrid=False,
                         tickformat=".0f")
    fig.add_annotation(xref="paper", yref="paper", x=0, y=1.11, showarrow=False, xanchor="left",
                       text=text, font={"size": 11, "color": "#1f77b4"})
