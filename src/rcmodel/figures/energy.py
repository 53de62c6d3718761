"""Energy of one push cycle against alpha (the paper's Fig. 4), with torques and joint speeds."""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots


def _no_contact_spans(alpha_deg, reachable):
    """[start, end] spans of alpha (deg) where the hand cannot hold the rim."""
    spans, start = [], None
    for a, r in zip(alpha_deg, reachable, strict=True):
        if not r and start is None:
            start = a
        if r and start is not None:
            spans.append((start, a))
            start = None
    if start is not None:
        spans.append((start, alpha_deg[-1] + 1))
    return spans


def energy_vs_alpha(result, *, title=None) -> go.Figure:
    """Cumulative cycle energy vs alpha, no-contact range hatched; torques and joint speeds below.

    ``result`` is a :class:`rcmodel.model.paper.cycle.CycleResult` (``rcmodel.model.paper.cycle.evaluate``).
    """
    a = result.alpha_deg
    fig = make_subplots(rows=3, cols=1, shared_xaxes=True, vertical_spacing=0.06,
                        row_heights=[0.5, 0.25, 0.25],
                        subplot_titles=("Cumulative energy delivered to the rim",
                                        "Maximal joint torque in use", "Joint angular speed"))
    fig.add_trace(go.Scatter(x=a, y=result.cumulative_energy_J, name="cumulative energy",
                             line={"color": "#1f77b4", "width": 3},
                             hovertemplate="alpha %{x} deg: %{y:.2f} J"), row=1, col=1)
    fig.add_hline(y=result.energy_needed_J, line={"dash": "dash", "color": "#d62728"},
                  annotation_text=f"E_n = {result.energy_needed_J:.1f} J needed at "
                                  f"{result.v_m_s:.3g} m/s", row=1, col=1)
    names = ("shoulder", "elbow")
    colours = ("#2ca02c", "#9467bd")
    for j in range(2):
        fig.add_trace(go.Scatter(x=a, y=np.where(result.reachable, result.torque_Nm[:, j], np.nan),
                                 name=f"{names[j]} torque", line={"color": colours[j]}),
                      row=2, col=1)
        fig.add_trace(go.Scatter(
            x=a, y=np.where(result.reachable, np.rad2deg(result.joint_speed_rad_s[:, j]), np.nan),
            name=f"{names[j]} speed", line={"color": colours[j], "dash": "dot"}), row=3, col=1)
    for lo, hi in _no_contact_spans(a, result.reachable):
        for row in (1, 2, 3):
            fig.add_vrect(x0=lo, x1=hi, fillcolor="#999", opacity=0.25, line_width=0,
                          row=row, col=1)
    fig.add_annotation(xref="paper", yref="paper", x=0.0, y=1.08, showarrow=False,
                       text="grey bands: the hand cannot hold the rim", font={"size": 11})
    fig.update_xaxes(title_text="alpha, hand position on the rim [deg] (0 = top, 90 = rear)",
                     range=[0, 360], dtick=30, row=3, col=1)
    fig.update_yaxes(title_text="energy [J]", row=1, col=1)
    fig.update_yaxes(title_text="torque [N m]", row=2, col=1)
    fig.update_yaxes(title_text="speed [deg/s]", row=3, col=1)
    fig.update_layout(
        title=title or (f"Energy of one push cycle at {result.v_m_s:.3g} m/s: "
                        f"W = {result.energy_J:.1f} J"),
        template="plotly_white", height=760, legend={"orientation": "h", "y": -0.12},
        margin={"l": 60, "r": 20, "t": 90, "b": 40})
    return fig


def energy_vs_speed(curves: dict, *, mark_v_m_s: float | None = None, mark_text: str = "",
                    title: str = "Energy per push cycle against speed") -> go.Figure:
    """W(v) per sign rule, E_n(v), and each rule's v_max (:func:`rcmodel.studies.scans.energy_vs_speed`)."""
    speeds = curves["speed_m_s"]
    colours = ["#1f77b4", "#2ca02c", "#9467bd", "#8c564b"]
    fig = go.Figure()
    for colour, (rule, w) in zip(colours, curves["energy_J"].items(), strict=False):
        fig.add_trace(go.Scatter(x=speeds, y=np.round(w, 3), name=f"W(v), {rule} sign rule",
                                 line={"color": colour, "width": 3}))
    fig.add_trace(go.Scatter(x=speeds, y=np.round(curves["energy_needed_J"], 3),
                             name="E_n(v), rolling + drag", line={"color": "#d62728", "dash": "dash"}))
    e_n = curves["energy_at_v_max_J"].values()
    for colour, (rule, v), e in zip(colours, curves["v_max_m_s"].items(), e_n, strict=False):
        fig.add_trace(go.Scatter(x=[v], y=[round(float(e), 3)], mode="markers",
                                 name=f"v_max {v:.2f} m/s ({rule})",
                                 marker={"size": 12, "color": colour, "symbol": "circle-open",
                                         "line": {"width": 3}}))
    if mark_v_m_s is not None:
        fig.add_vline(x=mark_v_m_s, line={"dash": "dot", "color": "#555"}, annotation_text=mark_text)
    fig.update_layout(title=title, xaxis={"title": "wheelchair speed v [m/s]"},
                      yaxis={"title": "energy per cycle [J]", "rangemode": "tozero"},
                      template="plotly_white", height=480, legend={"orientation": "h", "y": -0.2},
                      margin={"l": 60, "r": 20, "t": 60, "b": 40})
    return fig
