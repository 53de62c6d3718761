"""Figure of a parameter sweep (``rcmodel sweep --grid``): the race results against a grid field."""

from __future__ import annotations

import html

import plotly.graph_objects as go
from plotly.subplots import make_subplots

_PALETTE = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
            "#7f7f7f", "#bcbd22", "#17becf")


def grid_figure(rows: list[dict], labels: list[str], *, title: str | None = None) -> go.Figure:
    """v_max (and the 100 m time, when present) against the first grid field.

    One line per combination of the other grid fields; solid: best shoulder (pelvis), dotted: the
    athlete file's seat; the push-recovery model's v_mean, when present: dashed (best shoulder)
    and dash-dotted (seat). ``rows`` are the grid's table rows (one per point, keyed by the grid
    labels and the squad-summary columns). ``title`` is plain text (an athlete's name may be in
    it): it is HTML-escaped here, since Plotly reads titles as HTML.
    """
    x_label, others = labels[0], labels[1:]
    has_sprint = any(r.get("best_t_100m_s") is not None for r in rows)
    has_push = any(r.get("push_best_v_mean_m_s") is not None for r in rows)
    cols = 2 if has_sprint else 1
    fig = make_subplots(rows=1, cols=cols, subplot_titles=(
        ("Long distance: maximal cruising speed", "Sprint: 100 m time") if has_sprint else None))
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault(tuple(r[k] for k in others), []).append(r)
    has_paper = any(r.get("best_v_max_m_s") is not None for r in rows)
    # (column, legend label, dash, panel): solid/dotted the paper's, dashed/dash-dotted the cycle's
    series = [(f"{kind}_v_max_m_s", f"{kind} shoulder", dash, 1)
              for kind, dash in (("best", None), ("seat", "dot")) if has_paper or not has_push]
    series += [(f"cycle_{kind}_v_mean_m_s", f"push-recovery, {kind} shoulder", dash, 1)
               for kind, dash in (("best", "dash"), ("seat", "dashdot")) if has_push]
    series += [(f"{kind}_t_100m_s", f"{kind} pelvis", dash, 2)
               for kind, dash in (("best", None), ("seat", "dot")) if has_sprint]
    for i, (key, members) in enumerate(groups.items()):
        members = sorted(members, key=lambda r: r[x_label])
        xs = [r[x_label] for r in members]
        name = ", ".join(f"{k} = {v:g}" for k, v in zip(others, key, strict=True)) or "athlete"
        colour = _PALETTE[i % len(_PALETTE)]
        for column, label, dash, col in series:
            fig.add_trace(go.Scatter(
                x=xs, y=[r.get(column) for r in members], mode="lines+markers",
                name=f"{name}: {label}", legendgroup=name, showlegend=col == 1,
                line={"color": colour, "dash": dash}), row=1, col=col)
    for c in range(1, cols + 1):
        fig.update_xaxes(title_text=x_label, row=1, col=c)
    fig.update_yaxes(title_text="v_max, push-recovery v_mean [m/s]" if has_push and has_paper
                     else "v_mean [m/s]" if has_push else "v_max [m/s]", row=1, col=1)
    if has_sprint:
        fig.update_yaxes(title_text="100 m time [s]", row=1, col=2)
    fig.update_layout(title=html.escape(title or f"Parameter sweep over {', '.join(labels)}"),
                      template="plotly_white", height=520, legend={"orientation": "h", "y": -0.2},
                      margin={"l": 60, "r": 20, "t": 70, "b": 40})
    return fig
