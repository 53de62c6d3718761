"""Sliders that work with no kernel: Plotly figures over a precomputed grid.

Each figure holds one trace per grid value, all hidden but one, and a ``layout.sliders`` whose
steps (``method="update"``) toggle ``visible`` and change the title. It is pure plotly.js, so the
slider works on the static book page, offline. The model runs while the notebook is executed
(the ``*_grid`` functions of :mod:`rcmodel.studies.slider_grids`); the builders here only draw.

Page weight: every trace is rounded to 4 significant decimals and has at most
:data:`MAX_POINTS` points; 21 shoulder heights x 181 points is about 40 kB of JSON.
"""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go

#: Points per trace at most (curves are down-sampled to this).
MAX_POINTS = 200
#: Decimals kept in the figure JSON.
DIGITS = 4


def _round(a, digits=DIGITS):
    a = np.asarray(a, float)
    return np.where(np.isfinite(a), np.round(a, digits), np.nan)


def downsample(n: int, max_points: int = MAX_POINTS) -> np.ndarray:
    """Indices into a curve of ``n`` points: every k-th point and always the last one."""
    if n <= max_points:
        return np.arange(n)
    k = int(np.ceil((n - 1) / (max_points - 1)))
    idx = np.arange(0, n, k)
    return idx if idx[-1] == n - 1 else np.append(idx, n - 1)


def _slider(labels, titles, n_fixed, active, prefix, suffix, n_traces_per_step=1):
    """``layout.sliders`` entry: step i shows its traces, plus the ``n_fixed`` leading ones."""
    n = len(labels)
    steps = []
    for i, (label, title) in enumerate(zip(labels, titles, strict=True)):
        vis = [True] * n_fixed + [False] * (n * n_traces_per_step)
        for j in range(n_traces_per_step):
            vis[n_fixed + i * n_traces_per_step + j] = True
        steps.append({"label": label, "method": "update",
                      "args": [{"visible": vis}, {"title.text": title}]})
    return [{"active": active, "steps": steps, "pad": {"t": 50, "b": 10},
             "currentvalue": {"prefix": prefix, "suffix": suffix, "font": {"size": 14}},
             "len": 1.0, "x": 0.0}]


# ---- shoulder height on the energy vs alpha curve (long-distance model) ------------------------

def shoulder_height_slider(grid, *, active_y_mm=None) -> go.Figure:
    """Energy vs alpha with a slider over the shoulder height (no kernel needed)."""
    idx = downsample(grid.alpha_deg.size)
    a = _round(grid.alpha_deg[idx], 1)
    if active_y_mm is None:
        active = int(np.argmax(grid.v_max_m_s))
    else:
        active = int(np.argmin(np.abs(grid.y_mm - active_y_mm)))
    fig = go.Figure()
    fig.add_trace(go.Scatter(
        x=[0, 360], y=[round(grid.energy_needed_J, 2)] * 2, mode="lines",
        name=f"E_n needed at {grid.speed_m_s:g} m/s", hoverinfo="skip",
        line={"color": "#d62728", "dash": "dash"}))
    ymax = float(np.nanmax(grid.cumulative_J, initial=grid.energy_needed_J))
    titles, labels = [], []
    for i, y in enumerate(grid.y_mm):
        runs = ", ".join(f"{s:.0f}-{e:.0f}" for s, e in grid.contact_deg[i]) or "none"
        v = float(grid.v_max_m_s[i])
        vtxt = f"v_max {v:.2f} m/s" if not grid.reason[i] else "no speed (" + str(grid.reason[i]) + ")"
        titles.append(f"Shoulder ({grid.x_mm:.0f}, {y:.0f}) mm: W({grid.speed_m_s:g} m/s) = "
                      f"{grid.energy_J[i]:.1f} J, {vtxt}, contact {runs} deg")
        labels.append(f"{y:.0f}")
        fig.add_trace(go.Scatter(
            x=a, y=_round(grid.cumulative_J[i, idx]), mode="lines", visible=(i == active),
            name=f"cumulative energy, Y = {y:.0f} mm", line={"color": "#1f77b4", "width": 3},
            hovertemplate="alpha %{x} deg: %{y:.2f} J<extra></extra>"))
    fig.update_layout(
        title={"text": titles[active], "font": {"size": 13}},
        sliders=_slider(labels, titles, 1, active, "shoulder Y = ", " mm"),
        xaxis={"title": "alpha, hand position on the rim [deg] (0 = top, 90 = rear)",
               "range": [0, 360], "dtick": 30},
        yaxis={"title": "cumulative energy [J]", "range": [0, 1.08 * ymax]},
        template="plotly_white", height=520, showlegend=True,
        legend={"orientation": "h", "y": 1.02, "yanchor": "bottom"},
        margin={"l": 60, "r": 20, "t": 90, "b": 40})
    return fig


# ---- pelvis position on the sprint speed curve --------------------------------------------------

def pelvis_speed_slider(grid, *, vary="x", active=None) -> go.Figure:
    """Sprint speed against time with a slider over the pelvis positions of ``grid``.

    ``vary`` ("x" or "y") names the coordinate the slider moves (for its labels); ``active`` is the
    index shown first (default: the fastest race).
    """
    k = 0 if vary == "x" else 1
    fixed = 1 - k
    finite = np.isfinite(grid.t_race_s)
    if active is None:
        active = int(np.argmin(np.where(finite, grid.t_race_s, np.inf))) if finite.any() else 0
    fig = go.Figure()
    titles, labels = [], []
    t_max = float(max((t[-1] for t in grid.t_s if t.size), default=30.0))
    v_top = float(np.nanmax(grid.v_max_m_s)) if finite.any() else 1.0
    for i, (px, py) in enumerate(grid.pelvis_mm):
        where = f"pelvis ({px:.0f}, {py:.0f}) mm"
        if grid.message[i]:
            titles.append(f"{where}: no race ({grid.message[i].split(': ', 1)[-1]})")
        else:
            titles.append(f"{where}: {grid.distance_m:g} m in {grid.t_race_s[i]:.2f} s, "
                          f"v_max {grid.v_max_m_s[i]:.2f} m/s (torso rule {grid.torso_rule})")
        labels.append(f"{grid.pelvis_mm[i, k]:.0f}")
        idx = downsample(grid.t_s[i].size)
        fig.add_trace(go.Scatter(
            x=_round(grid.t_s[i][idx]), y=_round(grid.v_m_s[i][idx]), mode="lines",
            visible=(i == active), name=f"speed, {where}", line={"color": "#1f77b4", "width": 3},
            hovertemplate="t %{x:.2f} s: %{y:.2f} m/s<extra></extra>"))
    coord = "X" if k == 0 else "Y"
    other = grid.pelvis_mm[0, fixed]
    fig.update_layout(
        title={"text": titles[active], "font": {"size": 13}},
        sliders=_slider(labels, titles, 0, active, f"pelvis {coord} = ",
                        f" mm ({'Y' if k == 0 else 'X'} = {other:.0f} mm)"),
        xaxis={"title": "time [s]", "range": [0, 1.03 * t_max]},
        yaxis={"title": "speed [m/s]", "range": [0, 1.08 * v_top]},
        template="plotly_white", height=500, showlegend=False,
        margin={"l": 60, "r": 20, "t": 60, "b": 40})
    return fig


def figure_json_bytes(fig: go.Figure) -> int:
    """Size of the figure's JSON [bytes] (what the page embeds)."""
    return len(fig.to_json().encode())
