"""Figures of the seat question (book page ``book/seat.ipynb``).

Figure code only: every function takes results of :mod:`rcmodel.studies.seat` (its
:func:`~rcmodel.studies.seat.answer` rows, :func:`~rcmodel.studies.seat.edge_scan` tables and
:func:`~rcmodel.studies.seat.recovery_sensitivity` table) and returns a ``go.Figure``; none runs
a model.
"""

from __future__ import annotations

import plotly.graph_objects as go
from plotly.subplots import make_subplots

ATHLETE_COLOURS = ("#000000", "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b")
BAND_COLOUR = "rgba(44, 160, 44, 0.18)"


def _colour(i):
    return ATHLETE_COLOURS[i % len(ATHLETE_COLOURS)]


def seat_optima(free, wheel_top, scans, *, title=None) -> go.Figure:
    """The best shoulders in the shoulder plane: the search box, the top of the wheel, the paper
    model's and the push–recovery model's optimum (without and with the wheel-top constraint) per athlete,
    and the beyond-the-edge scan line (dotted, outside the box).

    ``free`` / ``wheel_top``: rows of :func:`rcmodel.studies.seat.answer`; ``scans``: the
    concatenated :func:`rcmodel.studies.seat.edge_scan` tables with an ``athlete`` column.
    """
    fig = go.Figure()
    box = free[0]["search_box_mm"]
    fig.add_shape(type="rect", x0=box["x"][0], x1=box["x"][1], y0=box["y"][0], y1=box["y"][1],
                  line={"color": "grey", "width": 1.5}, fillcolor="rgba(0,0,0,0.03)")
    fig.add_annotation(x=box["x"][1], y=box["y"][1], text="search box", showarrow=False,
                       xanchor="right", yanchor="bottom", font={"color": "grey"})
    for top in sorted({r["wheel_top_mm"] for r in free}):
        fig.add_hline(y=top, line={"color": "#ff7f0e", "dash": "dash"},
                      annotation_text=f"top of the wheel ({top:.0f} mm)",
                      annotation_position="top left")
    marks = (("paper model", "paper_shoulder_mm", "square-open"),
             ("push–recovery model", "push_shoulder_mm", "circle"),
             ("push–recovery, shoulder under the wheel top", "push_shoulder_mm", "diamond"))
    # the legend: one entry per athlete (its colour; a click hides all its marks), then one grey
    # key entry per mark (which model, which constraint), not athletes x marks entries
    for i, (f, w) in enumerate(zip(free, wheel_top, strict=True)):
        c = _colour(i)
        fig.add_trace(go.Scatter(x=[None], y=[None], mode="markers", legendgroup=f["athlete"],
                                 name=f["athlete"], marker={"symbol": "circle", "size": 11, "color": c}))
        for (label, key, symbol), row in zip(marks, (f, f, w), strict=True):
            x, y = row[key]
            fig.add_trace(go.Scatter(x=[x], y=[y], mode="markers", legendgroup=f["athlete"],
                                     name=f"{f['athlete']}: {label}", showlegend=False,
                                     hovertemplate=f"{f['athlete']}: {label}<br>"
                                                   "(%{x:.0f}, %{y:.0f}) mm<extra></extra>",
                                     marker={"symbol": symbol, "size": 11, "color": c,
                                             "line": {"width": 1.5, "color": c}}))
        s = scans[scans["athlete"] == f["athlete"]]
        if len(s):
            fig.add_trace(go.Scatter(x=s["x_mm"], y=s["y_mm"], mode="lines+markers",
                                     line={"color": c, "dash": "dot", "width": 1}, showlegend=False,
                                     marker={"size": 4, "color": c}, legendgroup=f["athlete"],
                                     name=f"{f['athlete']}: scan beyond the edge"))
    for label, _, symbol in marks:
        fig.add_trace(go.Scatter(x=[None], y=[None], mode="markers", name=label, legendgroup="key",
                                 marker={"symbol": symbol, "size": 11, "color": "grey",
                                         "line": {"width": 1.5, "color": "grey"}}))
    fig.add_trace(go.Scatter(x=[None], y=[None], mode="lines+markers", name="scan beyond the edge",
                             legendgroup="key", line={"color": "grey", "dash": "dot", "width": 1},
                             marker={"size": 4, "color": "grey"}))
    fig.update_layout(template="plotly_white", height=520,
                      title=title or "Best shoulder position: both models, with and without "
                                     "the wheel-top constraint",
                      xaxis_title="shoulder X from the rear-wheel centre [mm]",
                      yaxis_title="shoulder Y from the rear-wheel centre [mm]",
                      legend={"font": {"size": 10}}, margin={"t": 60})
    fig.update_yaxes(scaleanchor="x", scaleratio=1)
    return fig


def edge_scan(scans, *, title=None) -> go.Figure:
    """The push–recovery model's mean speed against the distance beyond the box edge, per athlete.

    ``scans``: concatenated :func:`rcmodel.studies.seat.edge_scan` tables (``athlete`` column);
    offset 0 is the optimum found inside the box, on its edge.
    """
    fig = go.Figure()
    for i, (name, s) in enumerate(scans.groupby("athlete", sort=False)):
        fig.add_trace(go.Scatter(x=s["offset_mm"], y=s["v_mean_m_s"], mode="lines+markers",
                                 name=name, line={"color": _colour(i)},
                                 customdata=s[["x_mm", "y_mm"]].to_numpy(),
                                 hovertemplate="shoulder (%{customdata[0]:.0f}, "
                                               "%{customdata[1]:.0f}) mm<br>"
                                               "v_mean %{y:.3f} m/s<extra>%{fullData.name}"
                                               "</extra>"))
    fig.add_vline(x=0, line={"color": "grey"}, annotation_text="box edge",
                  annotation_position="top right")
    fig.update_layout(template="plotly_white", height=400,
                      title=title or "Push–recovery model: mean speed beyond the edge of the search box",
                      xaxis_title="distance beyond each box edge the optimum touches [mm]",
                      yaxis_title="mean cruising speed [m/s]", margin={"t": 60})
    return fig


def recovery_sensitivity(table, band_hz, *, default_s=None, measured_s=None,
                         title=None) -> go.Figure:
    """Push frequency, relative push time, contact arc and mean speed against the minimum
    recovery time, with the measured push-frequency band (lowest to highest measured mean).

    ``table``: :func:`rcmodel.studies.seat.recovery_sensitivity`; ``band_hz``: (low, high) [Hz];
    ``default_s`` / ``measured_s`` mark the parameter set's value and the measured mean.
    """
    panels = (("push_frequency_hz", "push frequency [Hz]"),
              ("relative_push_time", "relative push time [-]"),
              ("contact_arc_deg", "contact arc [deg]"), ("v_mean_m_s", "mean speed [m/s]"))
    fig = make_subplots(rows=2, cols=2, subplot_titles=[p[1] for p in panels],
                        vertical_spacing=0.16, horizontal_spacing=0.1)
    for k, (q, _) in enumerate(panels):
        row, col = k // 2 + 1, k % 2 + 1
        fig.add_trace(go.Scatter(x=table["recovery_min_s"], y=table[q], mode="lines+markers",
                                 marker={"color": "black", "size": 7}, line={"color": "black"},
                                 name="push–recovery model", showlegend=k == 0, legendgroup="model"),
                      row=row, col=col)
        for x, label, dash in ((default_s, "default", "dash"), (measured_s, "measured", "dot")):
            if x is not None:
                # the label once, on the first panel: an annotation argument with no text would
                # make plotly.js draw its placeholder "new text" on the other panels
                note = {"annotation_text": label, "annotation_position": "top right"} if k == 0 else {}
                fig.add_vline(x=x, line={"color": "grey", "dash": dash}, row=row, col=col, **note)
    lo, hi = band_hz
    fig.add_hrect(y0=lo, y1=hi, fillcolor=BAND_COLOUR, line_width=0, row=1, col=1,
                  annotation_text="measured", annotation_position="top left")
    fig.update_xaxes(title_text="minimum recovery time [s]", row=2)
    fig.update_layout(template="plotly_white", height=620,
                      title=title or ("The minimum recovery time sets the push frequency"
                                      "<br><sub>shoulder of the paper's dataset</sub>"),
                      legend={"orientation": "h", "y": -0.15}, margin={"t": 80})
    return fig


def posture_seat_map(ans: dict, *, title=None) -> go.Figure:
    """The posture seat search's map (hip X, Y from the rear axle; per hip the best over the trunk),
    the 1 % and 0.5 % regions as contours and the best seat, from
    :func:`rcmodel.studies.seat_answer.answer` with ``with_map=True``."""
    m = ans["map"]
    key = "v_mean_m_s" if "v_mean_m_s" in ans else "t_100m_s"
    best = ans[key]
    fig = go.Figure(go.Heatmap(x=m["x_mm"], y=m["y_mm"], z=m["value"], colorscale="Viridis",
                               reversescale=key == "t_100m_s", colorbar={"title": key}))
    for level, dash in ((0.01, "solid"), (0.005, "dot")):
        limit = best * (1 - level) if key == "v_mean_m_s" else best * (1 + level)
        fig.add_trace(go.Contour(x=m["x_mm"], y=m["y_mm"], z=m["value"], showscale=False,
                                 contours={"start": limit, "end": limit, "size": 1,
                                           "coloring": "none"},
                                 line={"color": "white", "dash": dash, "width": 2},
                                 name=f"within {level:.1%}", showlegend=True))
    fig.add_trace(go.Scatter(x=[ans["seat_mm"][0]], y=[ans["seat_mm"][1]], mode="markers",
                             marker={"symbol": "x", "size": 12, "color": "red"},
                             name=f"best: {', '.join(ans['active_constraints'])}"))
    fig.update_layout(title=title or f"{ans['athlete']}: {ans['event']}, {ans['model']} model",
                      xaxis_title="hip X from the rear axle [mm] (forward)",
                      yaxis_title="hip Y from the rear axle [mm] (up)")
    return fig
