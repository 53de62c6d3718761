"""The arm on the pushrim (the paper's Fig. 2, drawn by the model)."""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go

from rcmodel.model.body import kinematics


def _circle(r, n=181):
    t = np.linspace(0, 2 * np.pi, n)
    return r * np.cos(t), r * np.sin(t)


def workspace(setup, shoulder_mm=None, *, beta_deg=None, inc_form="atan2", pelvis_mm=None,
              title=None) -> go.Figure:
    """Wheel, pushrim, trunk and arm at the first and last reachable alpha, reachable arc in colour.

    Parameters
    ----------
    setup : rcmodel.inputs.config.Setup
    shoulder_mm : (float, float), optional
        Shoulder centre [mm]; default the seat's ``shoulder_mm`` (or, with ``pelvis_mm``, the
        shoulder that the pelvis and torso angle give, Annex sprint mapping).
    beta_deg : float, optional
        Torso angle to the horizontal [deg]; default the seat's ``torso_deg``.
    pelvis_mm : (float, float), optional
        Draw the sprint configuration from this pelvis position [mm].
    """
    beta_deg = setup.seat.torso_deg if beta_deg is None else float(beta_deg)
    beta = np.deg2rad(beta_deg)
    lt = setup.athlete.torso_length_m
    if pelvis_mm is not None:
        sx, sy = kinematics.shoulder_from_pelvis(pelvis_mm[0] / 1000, pelvis_mm[1] / 1000, beta, lt)
        sx, sy = float(sx), float(sy)
        px, py = -pelvis_mm[0] / 1000, pelvis_mm[1] / 1000
    else:
        sx, sy = (np.asarray(shoulder_mm if shoulder_mm is not None else setup.seat.shoulder_mm)
                  / 1000.0)
        px, py = sx - lt * np.cos(beta), sy - lt * np.sin(beta)
    k = kinematics.for_setup(setup, sx, sy, beta_rad=beta, inc_form=inc_form)
    rw, rr = setup.chair.wheel_radius_m, setup.chair.rim_radius_m
    mm = 1000.0
    fig = go.Figure()
    wx, wy = _circle(rw)
    fig.add_trace(go.Scatter(x=wx * mm, y=wy * mm, mode="lines", name="wheel",
                             line={"color": "#888", "width": 2}, hoverinfo="skip"))
    cx, cy = _circle(rr)
    fig.add_trace(go.Scatter(x=cx * mm, y=cy * mm, mode="lines", name="pushrim",
                             line={"color": "#bbb", "width": 2, "dash": "dot"}, hoverinfo="skip"))
    a = kinematics.ALPHA_RAD + np.pi / 2
    hx, hy = rr * np.cos(a), rr * np.sin(a)
    reach = k.reachable
    fig.add_trace(go.Scatter(
        x=np.where(reach, hx, np.nan) * mm, y=np.where(reach, hy, np.nan) * mm, mode="lines",
        name="hand can hold the rim", line={"color": "#1f77b4", "width": 6},
        customdata=kinematics.ALPHA_DEG, hovertemplate="alpha = %{customdata:.0f} deg"))
    fig.add_trace(go.Scatter(x=[px * mm, sx * mm], y=[py * mm, sy * mm], mode="lines+markers",
                             name=f"trunk (beta = {beta_deg:g} deg)",
                             line={"color": "#444", "width": 5}, marker={"size": 9}))
    idx = np.flatnonzero(reach)
    if idx.size:
        runs = kinematics.contact_runs(kinematics.ALPHA_DEG, reach)
        picks = [(int(runs[0][0]), "first"), (int(runs[-1][1]), "last")]
        colours = {"first": "#2ca02c", "last": "#d62728"}
        for i, label in picks:
            elbow, hand = kinematics.forward(
                sx, sy, beta, k.delta[i], k.theta[i], arm_length_m=setup.athlete.arm_length_m,
                forearm_length_m=setup.athlete.forearm_length_m)
            fig.add_trace(go.Scatter(
                x=[sx * mm, elbow[0] * mm, hand[0] * mm], y=[sy * mm, elbow[1] * mm, hand[1] * mm],
                mode="lines+markers", name=f"arm at the {label} reachable alpha = {i} deg",
                line={"color": colours[label], "width": 4}, marker={"size": 8}))
    else:
        fig.add_annotation(x=sx * mm, y=sy * mm, text="the hand cannot hold the rim here",
                           showarrow=True)
    fig.add_trace(go.Scatter(x=[0], y=[0], mode="markers", name="wheel centre",
                             marker={"symbol": "x", "size": 10, "color": "#000"}))
    runs_txt = ", ".join(f"{a:.0f}-{b:.0f} deg" for a, b in
                         kinematics.contact_runs(kinematics.ALPHA_DEG, reach)) or "none"
    fig.update_layout(
        title=title or (f"Arm workspace, shoulder ({sx * mm:.0f}, {sy * mm:.0f}) mm: "
                        f"reachable alpha {runs_txt}"),
        xaxis={"title": "X, forward from the wheel centre [mm]", "scaleanchor": "y",
               "scaleratio": 1, "zeroline": False},
        yaxis={"title": "Y, up from the wheel centre [mm]", "zeroline": False},
        legend={"orientation": "h", "y": -0.18}, template="plotly_white", height=620,
        margin={"l": 60, "r": 20, "t": 60, "b": 20},
    )
    return fig


def joint_angles(kin, limits, *, paper_window_deg=None, title: str = "Joint angles") -> go.Figure:
    """delta and gamma around the revolution where the arm triangle closes, the reach band, the
    stated limits (dashed) and, shaded, a contact window [deg] to compare with (the paper's)."""
    a = kinematics.ALPHA_DEG
    on = kin.triangle
    delta_deg, gamma_deg = np.rad2deg(kin.delta), np.rad2deg(kin.gamma)
    fig = go.Figure()
    if paper_window_deg is not None:
        lo, hi = paper_window_deg
        fig.add_vrect(x0=lo, x1=hi, fillcolor="#ff7f0e", opacity=0.12, line_width=0,
                      annotation_text=f"paper's contact {lo:g}-{hi:g} deg",
                      annotation_position="top left")
    fig.add_trace(go.Scatter(x=a, y=np.where(on, np.round(delta_deg, 2), np.nan),
                             name="delta, shoulder", line={"color": "#2ca02c", "width": 3}))
    fig.add_trace(go.Scatter(x=a, y=np.where(on, np.round(gamma_deg, 2), np.nan),
                             name="gamma = -theta, interior elbow",
                             line={"color": "#9467bd", "width": 3}))
    fig.add_trace(go.Scatter(x=a, y=np.where(kin.reachable, -60, np.nan),
                             name="hand can hold the rim", mode="lines",
                             line={"color": "#1f77b4", "width": 8}))
    for y, text, colour in ((limits.shoulder_deg[0], "shoulder minimum", "#2ca02c"),
                            (limits.elbow_deg[0], "elbow minimum", "#9467bd"),
                            (limits.elbow_deg[1], "elbow maximum", "#9467bd")):
        fig.add_hline(y=y, line={"dash": "dash", "color": colour},
                      annotation_text=f"{text} {y:g} deg", annotation_position="bottom right")
    fig.update_layout(
        title=title,
        xaxis={"title": "alpha, hand position on the rim [deg] (0 = top, 90 = rear)",
               "range": [0, 360], "dtick": 30},
        yaxis={"title": "joint angle [deg]"}, template="plotly_white", height=480,
        legend={"orientation": "h", "y": -0.2}, margin={"l": 60, "r": 20, "t": 60, "b": 40})
    return fig
