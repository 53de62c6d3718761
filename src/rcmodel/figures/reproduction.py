"""Figures of the reproduction page: cuts through the long-distance map."""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go


def v_max_along_x(x_mm, curves: dict, *, mark_x_mm: float | None = None, mark_text: str = "",
                  title: str = "v_max along X") -> go.Figure:
    """v_max [m/s] against the shoulder's X [mm], one line per ``label -> v_max array``."""
    fig = go.Figure([go.Scatter(x=x_mm, y=np.round(v, 4), name=label) for label, v in curves.items()])
    if mark_x_mm is not None:
        fig.add_vline(x=mark_x_mm, line_dash="dash", annotation_text=mark_text)
    fig.update_layout(template="plotly_white", height=420, title=title,
                      xaxis_title="X shoulder [mm]", yaxis_title="v_max [m/s]",
                      legend={"orientation": "h", "y": -0.25})
    return fig
