"""Figures of the combined study (issue 14): which combination reproduces which number, and the
best combination's sprint optimum beside the paper's. Figure code only: the numbers come from the
committed search record (:func:`rcmodel.studies.combined.load_record`) and from the model maps the
caller passes in.
"""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go

from rcmodel import paper


def _cell(key: str, value: float) -> str:
    """A number at its unit's precision (positions and angles whole, speeds and times 0.01)."""
    if key.endswith(("_mm", "_deg")):
        return f"{value:.0f}"
    if key.endswith(("_m_s", "_s")):
        return f"{value:.2f}"
    return f"{value:.3g}"


def _lines(label: str, width: int = 40) -> str:
    lines, line = [], ""
    for part in label.split("; "):
        if line and len(line) + len(part) + 2 > width:
            lines.append(line + ";")
            line = part
        else:
            line = f"{line}; {part}" if line else part
    return "<br>".join(lines + [line])


def hits_grid(record: dict, labels: dict, *, title=None) -> go.Figure:
    """One row per recalibrated combination, one column per compared number: green where the
    number is within tolerance, grey where not; the model's value in each cell.

    ``labels`` maps the compared keys to column titles (``rcmodel.studies.variants.LABELS``).
    """
    keys = list(labels)
    finals = record["final"]
    z = [[1 if k in r["hits"] else 0 for k in keys] for r in finals]
    text = [[("" if r["numbers"].get(k) is None else _cell(k, r["numbers"][k])) for k in keys]
            for r in finals]
    # each combination's label on lines of ~40 characters (split at its "; "): one long line per
    # row took most of the width and left the cells unreadably narrow
    rows = [f"{r['score']}/{len(keys)}: " + _lines(r["label"]) for r in finals]
    fig = go.Figure(go.Heatmap(
        z=z, x=[labels[k] for k in keys], y=rows, text=text, texttemplate="%{text}",
        colorscale=[[0, "#e0e0e0"], [1, "#74c476"]], zmin=0, zmax=1, showscale=False,
        hovertemplate="%{y}<br>%{x}: %{text}<extra></extra>", xgap=2, ygap=2))
    fig.update_layout(title=title or "Recalibrated combinations: which numbers each reproduces "
                      "(green: within tolerance)", template="plotly_white",
                      height=160 + 60 * len(rows), margin={"l": 20, "r": 20, "t": 60, "b": 120},
                      yaxis={"autorange": "reversed", "automargin": True},
                      xaxis={"tickangle": -35, "automargin": True})
    return fig


def _marker(fig, xy, symbol, size, colour, name, edge="black"):
    fig.add_trace(go.Scatter(x=[xy[0]], y=[xy[1]], mode="markers", name=name,
                             marker={"symbol": symbol, "size": size, "color": colour,
                                     "line": {"color": edge, "width": 1 if edge == "black" else 2}}))


def pelvis_map(x_mm, y_mm, t_s, *, optimum_mm, title=None) -> go.Figure:
    """100 m time over the pelvis grid, the model's optimum and the paper's (386, 386) mm."""
    z = np.where(np.isfinite(t_s), t_s, np.nan)
    fig = go.Figure(go.Heatmap(x=x_mm, y=y_mm, z=np.round(z, 3), colorscale="Viridis_r",
                               colorbar={"title": "t_100m [s]"},
                               zmax=float(np.nanpercentile(z, 90)),
                               hovertemplate="X %{x} mm, Y %{y} mm: %{z} s<extra></extra>"))
    t = paper.text()
    _marker(fig, paper.SPRINT_OPT_PELVIS_MM, "star", 16, "#ff7f0e",
            f"paper optimum {t['paper_sprint_opt_pelvis_mm']} mm, {paper.SPRINT_OPT_T_100M_S:g} s")
    _marker(fig, paper.SPRINT_START_PELVIS_MM, "diamond", 12, "#ffbb78",
            f"paper first pelvis {t['paper_sprint_start_pelvis_mm']} mm, "
            f"{paper.SPRINT_START_T_100M_S:g} s")
    _marker(fig, optimum_mm, "x", 14, "#d62728",
            f"our optimum ({optimum_mm[0]:.0f}, {optimum_mm[1]:.0f}) mm", edge="white")
    fig.update_layout(title=title or "Sprint: 100 m time over the pelvis position",
                      template="plotly_white", height=600,
                      xaxis={"title": "X pelvis, behind the wheel centre [mm]", "constrain": "domain"},
                      yaxis={"title": "Y pelvis, above the wheel centre [mm]", "scaleanchor": "x",
                             "scaleratio": 1},
                      legend={"orientation": "h", "y": -0.15},
                      margin={"l": 60, "r": 20, "t": 60, "b": 40})
    return fig
