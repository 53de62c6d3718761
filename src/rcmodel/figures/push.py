"""Figures of the push-recovery model beside the paper's: cycle speed, timing, maps, sprint, validation.

Figure code only: every function takes results (DataFrames or dicts from :mod:`rcmodel.studies`
and :mod:`rcmodel.model`) and returns a ``go.Figure``; none runs a model.
"""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from rcmodel.figures.sprint import speed_curve
from rcmodel.studies import push_validation

PHASE_COLOURS = {"push": "#d62728", "recovery": "#1f77b4"}
MODEL_COLOURS = {"paper": "#7f7f7f", "push": "#000000"}


def stroke_speed(trace, *, v_paper_m_s=None, title=None) -> go.Figure:
    """Speed within one cruising cycle, coloured by phase (push, recovery).

    ``trace`` is a DataFrame with ``t_s``, ``v_m_s`` and ``phase``; ``v_paper_m_s`` draws the
    paper model's constant cruising speed for comparison.
    """
    fig = go.Figure()
    _phase_lines(fig, trace["t_s"].to_numpy(), trace["v_m_s"].to_numpy(),
                 trace["phase"].to_numpy())
    if v_paper_m_s is not None:
        fig.add_hline(y=v_paper_m_s, line={"color": MODEL_COLOURS["paper"], "dash": "dash"},
                      annotation_text=f"paper model: constant {v_paper_m_s:.2f} m/s",
                      annotation_position="bottom right")
    fig.update_layout(template="plotly_white", height=420, title=title or "Speed within one cycle",
                      xaxis_title="time in the cycle [s]", yaxis_title="speed [m/s]",
                      legend={"orientation": "h", "y": -0.2}, margin={"t": 60, "b": 40})
    return fig


def _phase_lines(fig, t, v, phase, row=None, col=None, showlegend=True, x=None):
    """One line segment per run of equal phase (each run joined to the next sample)."""
    x = t if x is None else x
    shown = set()
    start = 0
    n = len(phase)
    while start < n:
        end = start
        while end + 1 < n and phase[end + 1] == phase[start]:
            end += 1
        ph = str(phase[start])
        stop = min(end + 2, n)
        kw = {} if row is None else {"row": row, "col": col}
        fig.add_trace(go.Scatter(x=x[start:stop], y=v[start:stop], mode="lines",
                                 line={"color": PHASE_COLOURS.get(ph, "black"), "width": 2},
                                 name=ph, legendgroup=ph,
                                 showlegend=bool(showlegend and ph not in shown)), **kw)
        shown.add(ph)
        start = end + 1


def timing_vs_speed(pushes, measured, *, title=None) -> go.Figure:
    """Catch, release and push frequency of each push against its mean speed, measured as bands.

    ``pushes`` has ``v_mean_m_s``, ``catch_deg``, ``release_deg``, ``push_frequency_hz`` (one row
    per push, e.g. the sprint's); ``measured`` is the measured table
    (:func:`rcmodel.studies.push_validation.propulsion_cycle`). The measurements do not give their
    speed, so each is a horizontal band (mean +- SD, its range, or a single value +-15 %,
    :func:`rcmodel.studies.push_validation.spread_bounds`) across the plot.
    """
    panels = (("catch_deg", "catch α [deg]"), ("release_deg", "release α [deg]"),
              ("push_frequency_hz", "push frequency [Hz]"))
    fig = make_subplots(rows=1, cols=3, subplot_titles=[p[1] for p in panels],
                        horizontal_spacing=0.08)
    v = pushes["v_mean_m_s"].to_numpy(float)
    span = [float(np.nanmin(v)), float(np.nanmax(v))] if v.size else [0.0, 1.0]
    measured_name = "measured: value (dotted) and spread (band); hover for the source"
    for i, (q, _) in enumerate(panels, start=1):
        fig.add_trace(go.Scatter(x=pushes["v_mean_m_s"], y=pushes[q], mode="markers+lines",
                                 marker={"size": 5, "color": "black"}, line={"width": 1},
                                 name="push–recovery model, each push", showlegend=i == 1,
                                 legendgroup="model"), row=1, col=i)
        for _, r in measured[measured["quantity"] == q].iterrows():
            lo, hi = push_validation.spread_bounds(r)
            if not np.isfinite(lo):
                continue
            label = f"{r['source_key']} ({r['certainty']}): {r['condition']}"
            fig.add_hrect(y0=lo, y1=hi, fillcolor="#2ca02c", opacity=0.12, line_width=0,
                          row=1, col=i)
            level = r["value"] if np.isfinite(r["value"]) else 0.5 * (lo + hi)
            # the measured level as a trace (a hover with its source), all in one legend entry
            fig.add_trace(go.Scatter(x=span, y=[level, level], mode="lines", name=measured_name,
                                     line={"color": "#2ca02c", "dash": "dot"},
                                     legendgroup="measured", showlegend=False,
                                     hovertemplate=f"{label[:120]}: %{{y:.3g}}<extra></extra>"),
                          row=1, col=i)
    fig.add_trace(go.Scatter(x=[None], y=[None], mode="lines", name=measured_name,
                             line={"color": "#2ca02c", "dash": "dot"}, legendgroup="measured"),
                  row=1, col=1)
    # one x-axis title under the middle panel: the three are the same quantity
    fig.update_xaxes(title_text="mean speed of the push cycle [m/s]", row=1, col=2)
    fig.update_layout(template="plotly_white", height=460,
                      title={"text": title or ("Timing against speed<br><sub>measured: the speed "
                                               "was not reported, so each value is a band</sub>"),
                             "x": 0.01, "xanchor": "left"},
                      legend={"orientation": "h", "y": -0.22, "yanchor": "top", "x": 0},
                      margin={"t": 90, "b": 40})
    return fig


def seat_maps(paper_map, push_map, *, paper_best_mm=None, push_best_mm=None,
              title=None) -> go.Figure:
    """The two models' cruising-speed maps over the shoulder, side by side, one colour scale.

    Each map is an object with ``x_mm``, ``y_mm`` and ``v_max_m_s`` or ``v_mean_m_s`` (ny, nx)
    (the paper model's :class:`rcmodel.model.paper.longdist.SpeedMap`; the push–recovery model's
    :class:`rcmodel.model.push.seat.CruiseMap`).
    """
    fig = make_subplots(rows=1, cols=2, horizontal_spacing=0.1,
                        subplot_titles=("paper model: v_max (constant speed)",
                                        "push-recovery model: mean cycle speed"))
    def speeds(m):
        return np.asarray(getattr(m, "v_max_m_s", None) if hasattr(m, "v_max_m_s")
                          else m.v_mean_m_s, float)

    z_all = np.concatenate([np.ravel(speeds(paper_map)), np.ravel(speeds(push_map))])
    z_all = z_all[np.isfinite(z_all) & (z_all > 0)]
    zmin = float(np.percentile(z_all, 5)) if z_all.size else None
    zmax = float(z_all.max()) if z_all.size else None
    for col, (m, best) in enumerate(((paper_map, paper_best_mm), (push_map, push_best_mm)), 1):
        fig.add_trace(go.Heatmap(x=m.x_mm, y=m.y_mm, z=np.round(speeds(m), 4),
                                 colorscale="Viridis", zmin=zmin, zmax=zmax,
                                 showscale=col == 2, colorbar={"title": "m/s"},
                                 hovertemplate="X %{x} mm, Y %{y} mm: %{z} m/s<extra></extra>"),
                      row=1, col=col)
        if best is not None:
            fig.add_trace(go.Scatter(x=[best[0]], y=[best[1]], mode="markers",
                                     marker={"symbol": "x", "size": 13, "color": "#d62728",
                                             "line": {"color": "white", "width": 2}},
                                     name=f"best ({best[0]:.0f}, {best[1]:.0f}) mm",
                                     showlegend=True), row=1, col=col)
        fig.update_xaxes(title_text="X shoulder [mm]", row=1, col=col)
        fig.update_yaxes(title_text="Y shoulder [mm]", row=1, col=col)
    fig.update_layout(template="plotly_white", height=500,
                      title=title or "Where to sit: the two models' speed maps",
                      legend={"orientation": "h", "y": -0.2}, margin={"t": 70, "b": 40})
    return fig


def sprint_curves(push_result, paper_result=None, reference=None, *, title=None) -> go.Figure:
    """The push-recovery model's continuous sprint curve, the paper model's and the race data.

    ``push_result`` is :class:`rcmodel.model.push.sprint.PushSprintResult` (drawn by
    :func:`rcmodel.figures.sprint.speed_curve` with the race data); ``paper_result`` a
    :class:`rcmodel.model.paper.sprint.SprintResult` added as a dashed grey line.
    """
    fig = speed_curve(push_result, reference=reference, title=title or (
        f"{push_result.distance_m:g} m from rest: the push–recovery model (black)<br>"
        "<sub>and the paper model (dashed grey), against published races</sub>"),
        label="push–recovery model")
    if paper_result is not None:
        tr = paper_result.trace()
        s = paper_result.summary
        name = f"paper model: {s['t_s']:.2f} s, pelvis ({s['pelvis_mm'][0]:.0f}, {s['pelvis_mm'][1]:.0f}) mm"
        line = {"color": MODEL_COLOURS["paper"], "dash": "dash", "width": 2}
        fig.add_trace(go.Scatter(x=tr["t_s"], y=tr["v_m_s"], mode="lines", name=name, line=line,
                                 legendgroup="paper"), row=1, col=1)
        fig.add_trace(go.Scatter(x=tr["distance_m"], y=tr["v_m_s"], mode="lines", name=name,
                                 line=line, legendgroup="paper", showlegend=False), row=1, col=2)
        t_end = max(float(s["t_s"]), float(push_result.summary["t_s"]))
        fig.update_xaxes(range=[0, 1.05 * t_end], row=1, col=1)
    return fig


def _short(text, n: int) -> str:
    text = str(text)
    return text if len(text) <= n else text[: n - 1].rstrip() + "…"


def validation_ratios(table, *, title=None) -> go.Figure:
    """Model / measured for each measured value with a number, both models, log axis.

    ``table`` is :func:`rcmodel.studies.push_validation.push_table`. The green bar is the
    measured spread (mean +- SD or range) on the same scale; 1 is perfect agreement.
    """
    t = table[np.isfinite(table["measured_value"]) | np.isfinite(table["measured_low"])].copy()
    ref = np.where(np.isfinite(t["measured_value"]), t["measured_value"],
                   0.5 * (t["measured_low"] + t["measured_high"]))
    ref = np.where(ref == 0, np.nan, ref)
    # two short lines per row (the quantity; its source and certainty code, small): a label of
    # one long line took the whole width and left the plot a few pixels (the condition is in
    # the hover text and in the table beside the figure)
    labels = [f"{_short(q, 34)}<br><span style='font-size:10px'>{_short(f'{s} ({c}): {cond}', 40)}"
              "</span>" for q, s, c, cond in
              zip(t["quantity"], t["source"], t["certainty"], t["condition"], strict=True)]
    hover = [f"{q}<br>{s} ({c}): {cond}" for q, s, c, cond in
             zip(t["quantity"], t["source"], t["certainty"], t["condition"], strict=True)]
    fig = go.Figure()
    lo, hi = t["measured_low"].to_numpy() / ref, t["measured_high"].to_numpy() / ref
    fig.add_trace(go.Bar(y=labels, x=np.where(np.isfinite(hi - lo), hi - lo, 0), base=lo,
                         orientation="h", marker_color="rgba(44,160,44,0.3)",
                         name="measured spread"))
    for name, sym in (("paper", "diamond"), ("push", "circle")):
        fig.add_trace(go.Scatter(y=labels, x=t[f"{name}_model"].to_numpy() / ref, mode="markers",
                                 marker={"symbol": sym, "size": 11, "color": MODEL_COLOURS[name]},
                                 customdata=hover,
                                 hovertemplate="%{customdata}<br>model / measured %{x:.2f}<extra></extra>",
                                 name={"paper": "paper model", "push": "push-recovery model"}[
                                     name]))
    fig.add_vline(x=1, line={"color": "#2ca02c"})
    fig.update_layout(template="plotly_white", height=150 + 44 * len(labels),
                      title=title or "Model / measured (1 = agreement)",
                      xaxis={"type": "log", "title": "model / measured (log scale)",
                             "tickvals": [0.1, 0.2, 0.5, 1, 2, 5, 10],
                             "ticktext": ["0.1", "0.2", "0.5", "1", "2", "5", "10"]},
                      yaxis={"automargin": True, "autorange": "reversed"},
                      legend={"orientation": "h", "y": -60 / (150 + 44 * len(labels)),
                              "yanchor": "top"},
                      margin={"l": 10, "r": 20, "t": 60, "b": 50})
    return fig
