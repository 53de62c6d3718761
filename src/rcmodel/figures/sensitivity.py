"""Sensitivity figures: tornado chart of one-at-a-time changes, Monte-Carlo speed band."""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go


def tornado(table, output: str, *, unit: str, title=None) -> go.Figure:
    """Bars of ``output`` at -20 % and +20 % of each parameter around the base value.

    ``table`` is :func:`rcmodel.studies.sensitivity.one_at_a_time`'s DataFrame; ``output`` is
    ``"v_max_m_s"`` or ``"t_100m_s"``. Parameters are sorted by the size of their effect; a
    clipped change (outside the field's allowed range) is marked with an asterisk.
    """
    base = float(table[f"{output}_base"].iloc[0])
    low = table[f"{output}_low"].to_numpy(float) - base
    high = table[f"{output}_high"].to_numpy(float) - base
    order = np.argsort(np.maximum(np.abs(low), np.abs(high)))
    names = [p + (" *" if (lc or hc) else "") for p, lc, hc in
             zip(table["parameter"], table["low_clipped"], table["high_clipped"], strict=True)]
    names = [names[i] for i in order]
    fig = go.Figure([
        go.Bar(y=names, x=np.round(low[order], 4), base=base, orientation="h", name="-20 %",
               marker_color="#1f77b4"),
        go.Bar(y=names, x=np.round(high[order], 4), base=base, orientation="h", name="+20 %",
               marker_color="#d62728"),
    ])
    fig.add_vline(x=base, line={"color": "black", "width": 1})
    fig.update_layout(barmode="overlay", template="plotly_white", height=520,
                      title=title or f"One-at-a-time +-20 %: {output}",
                      xaxis_title=f"{output} [{unit}]", legend={"orientation": "h", "y": -0.15},
                      margin={"l": 230, "r": 20, "t": 60, "b": 40})
    return fig


def speed_band(time_s, curves, *, nominal=None, title=None) -> go.Figure:
    """5-95 % and 25-75 % bands and the median of Monte-Carlo speed curves against time."""
    q = np.nanpercentile(curves, [5, 25, 50, 75, 95], axis=0)
    t = np.asarray(time_s)
    fig = go.Figure()
    for lo, hi, name, alpha in ((q[0], q[4], "5-95 %", 0.2), (q[1], q[3], "25-75 %", 0.35)):
        fig.add_trace(go.Scatter(x=np.r_[t, t[::-1]], y=np.round(np.r_[hi, lo[::-1]], 4),
                                 fill="toself", fillcolor=f"rgba(31,119,180,{alpha})",
                                 line={"width": 0}, name=name, hoverinfo="skip"))
    fig.add_trace(go.Scatter(x=t, y=np.round(q[2], 4), name="median",
                             line={"color": "#1f77b4", "width": 2}))
    if nominal is not None:
        fig.add_trace(go.Scatter(x=nominal[0], y=np.round(nominal[1], 4), name="nominal",
                                 line={"color": "black", "dash": "dash"}))
    fig.update_layout(template="plotly_white", height=450,
                      title=title or "Sprint speed curve: spread of the literature values",
                      xaxis_title="time [s]", yaxis_title="speed [m/s]",
                      legend={"orientation": "h", "y": -0.2})
    return fig
