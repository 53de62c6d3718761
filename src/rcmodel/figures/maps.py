"""Heatmaps over shoulder positions (the paper's Fig. 3): cycle energy and maximal speed."""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go

from rcmodel import paper

#: Paper sec. 3.1: fine optimum, coarse (20 mm) best, and the good region.
PAPER_OPTIMUM_MM = paper.LONG_FINE_SHOULDER_MM
PAPER_COARSE_MM = paper.LONG_COARSE_SHOULDER_MM
PAPER_REGION_MM = {"x": paper.GOOD_REGION_X_MM, "y": paper.GOOD_REGION_Y_MM}


def _heatmap(x_mm, y_mm, z, *, colorbar_title, title, optimum_mm=None, zmin=None):
    fig = go.Figure(go.Heatmap(x=x_mm, y=y_mm, z=np.round(z, 4), colorscale="Viridis",
                               zmin=zmin, colorbar={"title": colorbar_title},
                               hovertemplate="X %{x} mm, Y %{y} mm: %{z}<extra></extra>"))
    rx, ry = PAPER_REGION_MM["x"], PAPER_REGION_MM["y"]
    fig.add_shape(type="rect", x0=rx[0], x1=rx[1], y0=ry[0], y1=ry[1],
                  line={"color": "white", "dash": "dash", "width": 2})
    fig.add_trace(go.Scatter(x=[rx[1]], y=[ry[1]], mode="text", text=["paper's good region"],
                             textposition="top left", textfont={"color": "white"},
                             showlegend=False, hoverinfo="skip"))
    fig.add_trace(go.Scatter(x=[PAPER_OPTIMUM_MM[0]], y=[PAPER_OPTIMUM_MM[1]], mode="markers",
                             name=f"paper optimum {paper.text()['paper_long_fine_shoulder_mm']} mm",
                             marker={"symbol": "star", "size": 16, "color": "#ff7f0e",
                                     "line": {"color": "black", "width": 1}}))
    fig.add_trace(go.Scatter(x=[PAPER_COARSE_MM[0]], y=[PAPER_COARSE_MM[1]], mode="markers",
                             name=f"paper coarse best {paper.text()['paper_long_coarse_shoulder_mm']} mm",
                             marker={"symbol": "diamond", "size": 12, "color": "#ffbb78",
                                     "line": {"color": "black", "width": 1}}))
    if optimum_mm is not None:
        fig.add_trace(go.Scatter(x=[optimum_mm[0]], y=[optimum_mm[1]], mode="markers",
                                 name=f"our optimum ({optimum_mm[0]:.0f}, {optimum_mm[1]:.0f}) mm",
                                 marker={"symbol": "x", "size": 14, "color": "#d62728",
                                         "line": {"color": "white", "width": 2}}))
    fig.update_layout(title=title, template="plotly_white", height=600,
                      xaxis={"title": "X shoulder, forward of the wheel centre [mm]",
                             "constrain": "domain"},
                      yaxis={"title": "Y shoulder, above the wheel centre [mm]",
                             "scaleanchor": "x", "scaleratio": 1},
                      legend={"orientation": "h", "y": -0.15},
                      margin={"l": 60, "r": 20, "t": 60, "b": 40})
    return fig


def energy_map(speed_map, *, optimum_mm=None, title=None) -> go.Figure:
    """Cycle energy W at ``speed_map.speed_m_s`` over the shoulder grid (paper Fig. 3)."""
    return _heatmap(speed_map.x_mm, speed_map.y_mm, speed_map.energy_J,
                    colorbar_title="W [J]", optimum_mm=optimum_mm, zmin=0,
                    title=title or f"Energy of one push cycle at {speed_map.speed_m_s:g} m/s")


def speed_map(speed_map, *, optimum_mm=None, title=None) -> go.Figure:
    """Maximal cruising speed v_max over the shoulder grid."""
    z = speed_map.v_max_m_s
    return _heatmap(speed_map.x_mm, speed_map.y_mm, z, colorbar_title="v_max [m/s]",
                    optimum_mm=optimum_mm, zmin=float(np.percentile(z, 5)),
                    title=title or "Maximal cruising speed of the long-distance model")


def speed_along_x(line: dict, *, box_mm: dict, title: str) -> go.Figure:
    """v_max along X for both inc forms, and the contact arc below
    (:func:`rcmodel.studies.shoulder.line_along_x`); grey: the search box; dotted: the paper's X."""
    from plotly.subplots import make_subplots

    x, v = line["x_mm"], line["v_max_m_s"]
    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, vertical_spacing=0.08,
                        row_heights=[0.6, 0.4])
    fig.add_trace(go.Scatter(x=x, y=np.round(v["atan2"], 4), name="v_max, inc = atan2(Y, X) (default)",
                             line={"color": "#1f77b4", "width": 3}), row=1, col=1)
    fig.add_trace(go.Scatter(x=x, y=np.round(np.where(v["literal"] > 0, v["literal"], np.nan), 4),
                             name="v_max, literal inc = arctan(Y/X)",
                             line={"color": "#ff7f0e", "width": 2, "dash": "dash"}), row=1, col=1)
    fig.add_trace(go.Scatter(x=x, y=line["contact_arc_deg"], name="contact arc (inc = atan2)",
                             line={"color": "#2ca02c", "width": 2}), row=2, col=1)
    for row in (1, 2):
        fig.add_vrect(x0=box_mm["x"][0], x1=box_mm["x"][1], fillcolor="#999", opacity=0.12,
                      line_width=0, row=row, col=1)
    fig.add_vline(x=PAPER_OPTIMUM_MM[0], line={"dash": "dot", "color": "#555"},
                  annotation_text=f"paper X = {PAPER_OPTIMUM_MM[0]:g} mm", row=1, col=1)
    fig.update_xaxes(title_text="X shoulder, forward of the wheel centre [mm]", row=2, col=1)
    fig.update_yaxes(title_text="v_max [m/s]", row=1, col=1)
    fig.update_yaxes(title_text="contact arc [deg]", range=[0, 370], row=2, col=1)
    fig.update_layout(title=title, template="plotly_white", height=600,
                      legend={"orientation": "h", "y": -0.15},
                      margin={"l": 60, "r": 20, "t": 60, "b": 40})
    return fig
