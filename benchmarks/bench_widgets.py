"""Benchmark: the live app's model time per slider change (``rcmodel.apps.widgets.App.compute``).

30 slider changes in long-distance mode, cycling over every slider of that mode, and 15 in sprint
mode (pelvis, anthropometry, mass, resistance), each a fresh value. For each change the model part
of the callback (``App.compute``: validated ``Setup.replace`` copy, v_max and the cycle at v_max, or
the 100 m race) is timed; so is the whole ``App.update`` (model + Plotly figure building + pushing
the figures into their output widgets, no browser attached), for information.

Reference ("naive path"): the same long-distance changes with the paper's incremental speed search
(``longdist.max_speed(method="incremental", step_m_s=0.01)``) instead of the exact root.

Target (issue "Live interactivity"): model time <= 100 ms per slider change (median and max, in
either mode with the default rules). Prints the figures; exits 1 if the target is missed.
"""

from __future__ import annotations

import statistics
import sys
import time

from rcmodel.apps import widgets
from rcmodel.model.paper import cycle, longdist

TARGET_MS = 100.0

LONG_CHANGES = [
    ("arm_length_mm", 260), ("forearm_length_mm", 290), ("torso_length_mm", 560),
    ("wheel_diameter_mm", 690), ("pushrim_diameter_mm", 360), ("shoulder_x_mm", 60),
    ("shoulder_y_mm", 350), ("strength_scale", 1.1), ("body_mass_kg", 65), ("drag_area_m2", 0.2),
    ("rolling_coefficient", 0.007), ("torso_deg", 25),
    ("arm_length_mm", 240), ("forearm_length_mm", 310), ("torso_length_mm", 540),
    ("wheel_diameter_mm", 700), ("pushrim_diameter_mm", 340), ("shoulder_x_mm", 100),
    ("shoulder_y_mm", 320), ("strength_scale", 0.9), ("body_mass_kg", 55), ("drag_area_m2", 0.25),
    ("rolling_coefficient", 0.009), ("torso_deg", 20),
    ("arm_length_mm", 255), ("shoulder_x_mm", 80), ("shoulder_y_mm", 332), ("strength_scale", 1.0),
    ("body_mass_kg", 60), ("drag_area_m2", 0.22),
]
SPRINT_CHANGES = [
    ("pelvis_x_mm", 150), ("pelvis_y_mm", 100), ("pelvis_x_mm", 250), ("pelvis_y_mm", 200),
    ("arm_length_mm", 260), ("forearm_length_mm", 290), ("torso_length_mm", 560),
    ("body_mass_kg", 65), ("strength_scale", 1.1), ("drag_area_m2", 0.2),
    ("rolling_coefficient", 0.007), ("wheel_diameter_mm", 680), ("pushrim_diameter_mm", 360),
    ("pelvis_x_mm", 386), ("pelvis_y_mm", 386),
]


def _time_changes(app, changes, mode):
    state = app.state() | {"mode": mode}
    model_ms, update_ms = [], []
    app.compute(state)                      # warm-up: caches of the parameter set and torque model
    for key, value in changes:
        state = state | {key: float(value)}
        t0 = time.perf_counter()
        result = app.compute(state)
        model_ms.append((time.perf_counter() - t0) * 1000)
        if not result["ok"]:
            raise SystemExit(f"benchmark change {key} = {value} gave no result: {result['message']}")
        app.set(**{key: value})             # the real callback, synchronous (debounce_s=0)
        update_ms.append(app.debouncer_ms)
    return model_ms, update_ms


def _naive_ms(app, changes):
    """The long-distance changes with the paper's incremental search (the reference path)."""
    out = []
    base, params = app.base(app.athlete.value, app.params.value)
    state = app.state()
    for key, value in changes:
        state = state | {key: float(value)}
        t0 = time.perf_counter()
        setup = base.replace(**widgets.changes_from_state(state))
        x, y = state["shoulder_x_mm"] / 1000, state["shoulder_y_mm"] / 1000
        v = float(longdist.max_speed(setup, params, x, y, method="incremental",
                                     step_m_s=0.01, workers=1).v_max_m_s)
        cycle.evaluate(setup, params, x, y, v)
        out.append((time.perf_counter() - t0) * 1000)
    return out


class _TimedApp(widgets.App):
    """App whose ``update`` records its wall time (model + figures + widget push)."""

    debouncer_ms = float("nan")

    def update(self):
        t0 = time.perf_counter()
        out = super().update()
        self.debouncer_ms = (time.perf_counter() - t0) * 1000
        return out


def _fmt(xs):
    return f"median {statistics.median(xs):6.1f} ms, max {max(xs):6.1f} ms (n = {len(xs)})"


def main() -> int:
    app = _TimedApp(debounce_s=0)
    long_model, long_update = _time_changes(app, LONG_CHANGES, "long")
    app.set(mode="sprint")
    sprint_model, sprint_update = _time_changes(app, SPRINT_CHANGES, "sprint")
    app.set(mode="long")
    naive = _naive_ms(app, LONG_CHANGES)

    print("Live app, model time per slider change (App.compute), target <= 100 ms:")
    print(f"  long distance : {_fmt(long_model)}")
    print(f"  sprint (100 m): {_fmt(sprint_model)}")
    print("Whole callback (model + Plotly figures + figure output update, no browser):")
    print(f"  long distance : {_fmt(long_update)}")
    print(f"  sprint (100 m): {_fmt(sprint_update)}")
    ratio = statistics.median(naive) / statistics.median(long_model)
    print(f"Reference, long distance with the paper's incremental search (0.01 m/s steps): "
          f"{_fmt(naive)}; the app's exact root is {ratio:.1f}x faster (median)")
    worst = max(max(long_model), max(sprint_model))
    ok = worst <= TARGET_MS
    print(f"{'OK' if ok else 'MISSED'}: worst model time {worst:.1f} ms vs target {TARGET_MS:g} ms")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
