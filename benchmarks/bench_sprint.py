"""Benchmark: the sprint model's 100 m race over a 10 mm pelvis grid.

Grid: X_pelvis 100..390 mm, Y_pelvis 50..340 mm at 10 mm (900 positions, from the paper's first
position (100, 50) mm), cycle torso rule (26 torso angles of 1 deg), static start, 46 cycles each,
with `rcmodel.model.paper.sprint.simulate_many`
(terms once per (pelvis, beta), float32, exact branch and bound
over beta, threads over blocks). Reference, in the same process: the simple per-position loop
(float64 terms for the 26 angles, then every cycle W(v) at all 26 angles and the best taken),
timed on a sample of positions and scaled to the grid.

Target (issue "Sprint model"): grid <= 2 s wall on this 2-core machine, and the fast path agrees
with the simple loop to 1e-3 s. The machine's speed drifts by up to 2x from one minute to the
next (the same grid took 1.0 s and 1.9 s within a minute), so the pass criterion is the speed-up
over the simple loop timed in the same run: the loop took about 15 s for the grid when the 2 s
target was set, hence :data:`SPEEDUP_TARGET` = 15 s / 2 s; the wall time is printed beside it.

Also times the ``step`` torso rule on the same grid (branch and bound per alpha step; reported
with its ratio to the cycle rule) and checks it against the plain sum over alpha of the best
beta's step energy on a few positions (float64, to 1e-9 s). Prints the figures (with the load
average and the CPU time, since the machine is shared); exits 1 if a target is missed.
"""

from __future__ import annotations

import math
import os
import sys
import time

import numpy as np

from rcmodel.inputs.config import load
from rcmodel.model.body import kinematics, resistance
from rcmodel.model.paper import cycle, sprint
from rcmodel.model.search import grid_mm

TARGET_S = 2.0
#: The 2 s target as a speed-up over the simple per-position loop (about 15 s for the grid).
SPEEDUP_TARGET = 7.5


def simple_loop(setup, params, px_m, py_m, distance_m=100.0, *, rule="cycle"):
    """One position, the plain way (static start): every beta at every cycle.

    ``rule="cycle"``: W = max over beta of the cycle's energy; ``"step"``: W = sum over alpha of
    the max over beta of each step's energy.
    """
    betas = np.deg2rad(sprint.torso_grid_deg(setup))
    sx, sy = kinematics.shoulder_from_pelvis(px_m, py_m, betas, setup.athlete.torso_length_m)
    t = cycle.terms(setup, params, sx, sy, beta_rad=betas)
    if not t.reach.any():
        return math.inf
    m = setup.total_mass_kg
    d = math.pi * setup.chair.wheel_diameter_mm / 1000
    n = math.ceil(distance_m / d)
    v, elapsed = 0.0, 0.0
    for k in range(n):
        if rule == "cycle":
            w = float(np.max(cycle.work(t, v)))
        else:
            w = float(cycle.step_energy(t, v).max(axis=0).sum())
        v2 = v * v + 2 * (w - resistance.energy_needed(setup, v)) / m
        if v2 <= 0:
            return math.inf
        v_next = math.sqrt(v2)
        if k == n - 1:
            elapsed += (distance_m - k * d) / v
        else:
            elapsed += 2 * d / v_next if k == 0 else d / v
        v = v_next
    return elapsed


def main() -> int:
    setup, params = load()
    xs, ys = grid_mm(100, 390, 10), grid_mm(50, 340, 10)
    yy, xx = np.meshgrid(ys, xs, indexing="ij")
    n = xx.size
    sprint.simulate_many(setup, params, xx[:1, :16] / 1000, yy[:1, :16] / 1000)   # warm-up
    times, cpu = [], []
    for _ in range(3):
        t0, c0 = time.perf_counter(), time.process_time()
        res = sprint.simulate_many(setup, params, xx / 1000, yy / 1000)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    t_grid = min(times)
    evals = res.evaluations / (n * res.cycles)

    sample = np.arange(0, n, 10)
    t0 = time.perf_counter()
    ref = np.array([simple_loop(setup, params, xx.flat[i] / 1000, yy.flat[i] / 1000)
                    for i in sample])
    t_simple = (time.perf_counter() - t0) / sample.size * n
    got = res.t_s.flat[sample]
    fin = np.isfinite(ref)
    same_fail = bool(np.array_equal(fin, np.isfinite(got)))
    dev = float(np.max(np.abs(got[fin] - ref[fin]))) if fin.any() else 0.0
    agree = same_fail and dev <= 1e-3

    step = params.replace(torso_rule="step")
    step_times, step_cpu = [], []
    for _ in range(3):
        t0, c0 = time.perf_counter(), time.process_time()
        res_step = sprint.simulate_many(setup, step, xx / 1000, yy / 1000)
        step_times.append(time.perf_counter() - t0)
        step_cpu.append(time.process_time() - c0)
    few = np.arange(0, n, 97)
    ref_step = np.array([simple_loop(setup, step, xx.flat[i] / 1000, yy.flat[i] / 1000, rule="step")
                         for i in few])
    got_step = sprint.simulate_many(setup, step, xx.flat[few] / 1000, yy.flat[few] / 1000,
                                    dtype=np.float64).t_s
    fin_s = np.isfinite(ref_step)
    step_ok = bool(np.array_equal(fin_s, np.isfinite(got_step))) and bool(
        np.all(np.abs(got_step[fin_s] - ref_step[fin_s]) <= 1e-9))

    best = np.unravel_index(np.argmin(res.t_s), res.t_s.shape)
    print(f"sprint grid: {n} pelvis positions x {sprint.torso_grid_deg(setup).size} torso angles "
          f"x {res.cycles} cycles in {t_grid:.3f} s wall (best of 3; runs "
          f"{', '.join(f'{t:.3f}' for t in times)}; load average {os.getloadavg()[0]:.1f} on "
          f"{os.cpu_count()} cores; CPU time {min(cpu):.3f} s over all threads)")
    print(f"W evaluations per position and cycle: {evals:.2f} of "
          f"{sprint.torso_grid_deg(setup).size} (branch and bound over beta)")
    speedup = t_simple / t_grid
    print(f"simple per-position loop: {t_simple:.1f} s for the grid (scaled from {sample.size} "
          f"positions); speed-up {speedup:.1f}x (target >= {SPEEDUP_TARGET:g}x, i.e. "
          f"{TARGET_S:g} s when the loop takes 15 s; wall {t_grid:.2f} s here: "
          f"{'within' if t_grid <= TARGET_S else 'above'} {TARGET_S:g} s)")
    print(f"fast path vs simple loop on the sample: max |dt| {dev:.2e} s, same failures "
          f"{same_fail}")
    print(f"best of the grid: pelvis ({xs[best[1]]:.0f}, {ys[best[0]]:.0f}) mm, "
          f"t_100m {res.t_s[best]:.3f} s, v_max {res.v_max_m_s[best]:.3f} m/s")
    print(f"step torso rule: grid in {min(step_times):.3f} s wall (best of 3), CPU time "
          f"{min(step_cpu):.3f} s; {min(step_times) / t_grid:.1f}x wall, "
          f"{min(step_cpu) / min(cpu):.1f}x CPU of the cycle rule; "
          f"{res_step.evaluations / (n * res_step.cycles):.0f} step energies per position and "
          f"cycle of {sprint.torso_grid_deg(setup).size * 360}; plain search on {few.size} "
          f"positions agrees to 1e-9 s: {step_ok}")
    ok = speedup >= SPEEDUP_TARGET and agree and step_ok
    print("targets met" if ok else "TARGET MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
