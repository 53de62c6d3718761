"""The torque model drawn: isometric torque against joint angle, velocity factor against speed."""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"]


def torque_curves(curves: dict) -> go.Figure:
    """T_iso g(q) and f(omega) per actuator (:func:`rcmodel.studies.scans.strength_curves`);
    the ``extra`` velocity factors are drawn dashed in the first actuator's colour."""
    fig = make_subplots(rows=1, cols=2, subplot_titles=("Isometric torque against joint angle",
                                                        "Velocity factor f against joint speed"))
    q_deg, w_deg = np.rad2deg(curves["q_rad"]), np.round(np.rad2deg(curves["w_rad_s"]), 2)
    for i, (name, torque) in enumerate(curves["torque_Nm"].items()):
        fig.add_trace(go.Scatter(x=q_deg, y=np.round(torque, 3), name=name,
                                 line={"color": COLOURS[i], "width": 3}, legendgroup=name),
                      row=1, col=1)
        fig.add_trace(go.Scatter(x=w_deg, y=np.round(curves["factor"][name], 4), name=name,
                                 showlegend=False, line={"color": COLOURS[i], "width": 3},
                                 legendgroup=name), row=1, col=2)
    for (label, f), dash in zip(curves["extra"].items(), ("dash", "dot", "dashdot"), strict=False):
        fig.add_trace(go.Scatter(x=w_deg, y=np.round(f, 4), name=label,
                                 line={"color": COLOURS[0], "dash": dash}), row=1, col=2)
    fig.update_xaxes(title_text="joint angle q [deg] (shoulder: delta; elbow: flexion, 0 = straight)",
                     row=1, col=1)
    fig.update_xaxes(title_text="joint angular speed [deg/s]", row=1, col=2)
    fig.update_yaxes(title_text="T_iso g(q) [N m]", rangemode="tozero", row=1, col=1)
    fig.update_yaxes(title_text="f [-]", range=[0, 1.05], row=1, col=2)
    fig.update_layout(template="plotly_white", height=460, legend={"orientation": "h", "y": -0.25},
                      margin={"l": 60, "r": 20, "t": 40, "b": 40})
    return fig
