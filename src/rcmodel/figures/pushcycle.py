"""Figures of the push-recovery model beside the paper's: cycle speed, timing, maps, sprint, validation.

Figure code only: every function takes results (DataFrames or dicts from :mod:`rcmodel.studies`
and :mod:`rcmodel.model`) and returns a ``go.Figure``; none runs a model.
"""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from rcmodel.figures.sprint import speed_curve
from rcmodel.studies import cycle_validation

PHASE_COLOURS = {"push": "#d62728", "recovery": "#1f77b4"}
MODEL_COLOURS = {"paper": "#7f7f7f", "push": "#000000"}


def stroke_speed(trace, *, v_paper_m_s=None, title=None) -> go.Figure:
    """Speed within one cruising cycle, coloured by phase (push, recovery).

    ``trace`` is a DataFrame with ``time_s``, ``speed_m_s`` and ``phase``; ``v_paper_m_s`` draws the
    paper model's constant cruising speed for comparison.
    """
    fig = go.Figure()
    _phase_lines(fig, trace["time_s"].to_numpy(), trace["speed_m_s"].to_numpy(),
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
    (:func:`rcmodel.studies.cycle_validation.propulsion_cycle`). The measurements do not give their
    speed, so each is a horizontal band (mean +- SD, its range, or a single value +-15 %,
    :func:`rcmodel.studies.cycle_validation.spread_bounds`) across the plot.
    """
    panels = (("catch_deg", "catch α [deg]"), ("release_deg", "release α [deg]"),
              ("push_frequency_hz", "push frequency [Hz]"))
    fig = make_subplots(rows=1, cols=3, subplot_titles=[p[1] for p in panels],
                        horizontal_spacing=0.08)
    for i, (q, _) in enumerate(panels, start=1):
        fig.add_trace(go.Scatter(x=pushes["v_mean_m_s"], y=pushes[q], mode="markers+lines",
                                 marker={"size": 5, "color": "black"}, line={"width": 1},
                                 name="cycle model, each push", showlegend=i == 1,
                                 legendgroup="model"), row=1, col=i)
        for _, r in measured[measured["quantity"] == q].iterrows():
            lo, hi = cycle_validation.spread_bounds(r)
            if not np.isfinite(lo):
                continue
            label = f"{r['source_key']} ({r['certainty']}): {r['condition']}"
            fig.add_hrect(y0=lo, y1=hi, fillcolor="#2ca02c", opacity=0.12, line_width=0,
                          row=1, col=i)
            fig.add_hline(y=r["value"] if np.isfinite(r["value"]) else 0.5 * (lo + hi),
                          line={"color": "#2ca02c", "dash": "dot"}, row=1, col=i)
            fig.add_trace(go.Scatter(x=[None], y=[None], mode="lines", name=label[:90],
                                     line={"color": "#2ca02c", "dash": "dot"}), row=1, col=i)
        fig.update_xaxes(title_text="mean speed of the push cycle [m/s]", row=1, col=i)
    fig.update_layout(template="plotly_white", height=520,
                      title=title or "Timing against speed (measured: speed not reported, bands)",
                      legend={"orientation": "h", "y": -0.3, "font": {"size": 10}},
                      margin={"t": 70, "b": 40})
    return fig


def seat_maps(paper_map, push_map, *, paper_best_mm=None, push_best_mm=None,
              title=None) -> go.Figure:
    """The two models' cruising-speed maps over the shoulder, side by side, one colour scale.

    Each map is an object with ``x_mm``, ``y_mm`` and ``v_max_m_s`` or ``v_mean_m_s`` (ny, nx)
    (the paper model's :class:`rcmodel.model.paper.longdist.SpeedMap`; the cycle model's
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
        f"{push_result.distance_m:g} m from rest: the push–recovery model (black, every sample) "
        "and the paper model (dashed)"))
    if paper_result is not None:
        tr = paper_result.trace()
        s = paper_result.summary
        name = f"paper model, pelvis ({s['pelvis_mm'][0]:g}, {s['pelvis_mm'][1]:g}) mm: " \
               f"{s['t_s']:.2f} s"
        line = {"color": MODEL_COLOURS["paper"], "dash": "dash", "width": 2}
        fig.add_trace(go.Scatter(x=tr["t_s"], y=tr["v_m_s"], mode="lines", name=name, line=line,
                                 legendgroup="paper"), row=1, col=1)
        fig.add_trace(go.Scatter(x=tr["distance_m"], y=tr["v_m_s"], mode="lines", name=name,
                                 line=line, legendgroup="paper", showlegend=False), row=1, col=2)
        t_end = max(float(s["t_s"]), float(push_result.summary["t_s"]))
        fig.update_xaxes(range=[0, 1.05 * t_end], row=1, col=1)
    return fig


def validation_ratios(table, *, title=None) -> go.Figure:
    """Model / measured for each measured value with a number, both models, log axis.

    ``table`` is :func:`rcmodel.studies.cycle_validation.push_table`. The green bar is the
    measured spread (mean +- SD or range) on the same scale; 1 is perfect agreement.
    """
    t = table[np.isfinite(table["measured_value"]) | np.isfinite(table["measured_low"])].copy()
    ref = np.where(np.isfinite(t["measured_value"]), t["measured_value"],
                   0.5 * (t["measured_low"] + t["measured_high"]))
    ref = np.where(ref == 0, np.nan, ref)
    labels = [f"{q} — {s} ({c}): {cond[:38]}" for q, s, c, cond in
              zip(t["quantity"], t["source"], t["certainty"], t["condition"], strict=True)]
    fig = go.Figure()
    lo, hi = t["measured_low"].to_numpy() / ref, t["measured_high"].to_numpy() / ref
    fig.add_trace(go.Bar(y=labels, x=np.where(np.isfinite(hi - lo), hi - lo, 0), base=lo,
                         orientation="h", marker_color="rgba(44,160,44,0.3)",
                         name="measured spread"))
    for name, sym in (("paper", "diamond"), ("push", "circle")):
        fig.add_trace(go.Scatter(y=labels, x=t[f"{name}_model"].to_numpy() / ref, mode="markers",
                                 marker={"symbol": sym, "size": 11, "color": MODEL_COLOURS[name]},
                                 name={"paper": "paper model", "push": "push-recovery model"}[
                                     name]))
    fig.add_vline(x=1, line={"color": "#2ca02c"})
    fig.update_layout(template="plotly_white", height=110 + 34 * len(labels),
                      title=title or "Model / measured (1 = agreement)",
                      xaxis={"type": "log", "title": "model / measured"},
                      legend={"orientation": "h", "y": -0.12}, margin={"l": 640, "t": 60})
    return fig
