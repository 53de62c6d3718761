"""Benchmark: the long-distance v_max map over the paper's 2 mm grid.

Map: X -100..200 mm, Y 200..500 mm at 2 mm (22,801 shoulder positions x 360 alpha), solved exactly
(`rcmodel.model.paper.longdist.max_speed`: lean float32 terms of `rcmodel.model.paper.speedroot`, threads).
References, in the same process:

* a paper-style scalar loop (pure Python: for each position raise v by 0.01 m/s while
  W(v) > E_n(v), recomputing the 360 points at every speed, joint speeds from a second point on
  the rim) timed on a sample of positions and scaled to the whole grid;
* a plain float64 vectorised bisection (40 halvings of [0, 15] m/s, `cycle.terms` + `cycle.work`)
  over the whole grid.

The whole ``rcmodel map`` command (a new process: start-up, imports, the map with W at 8.88 m/s
from the same terms, the CSV written) is timed on the same grid (median of 3 runs) against that
bisection, and its v_max column is checked against it. The machine is shared and its speed
drifts within a minute, so the two are interleaved: a third of the bisection, one map run,
three times (the bisection's time is the sum of its thirds).

Targets: map <= 1.0 s wall on this 2-core machine, >= 1000x faster than the scalar loop, peak
memory <= 2 GB (issue "Long-distance model"); the whole ``rcmodel map`` process >= 15x faster than
the bisection, with the same v_max to 1e-4 m/s (issue "Fast where users wait", item 1). Prints
the figures (with the load average, since the machine is shared); exits 1 if a target is missed.
"""

from __future__ import annotations

import math
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

from rcmodel.inputs.config import load
from rcmodel.model.body import resistance, strength
from rcmodel.model.paper import longdist
from rcmodel.model.search import grid_mm


def scalar_v_max(setup, x_m, y_m, step_m_s=0.01):
    """The paper's algorithm written as plain Python loops (sec. 2.1 and Annex)."""
    a, c, lim = setup.athlete, setup.chair, setup.limits
    la, lf, r, rw = a.arm_length_m, a.forearm_length_m, c.rim_radius_m, c.wheel_radius_m
    beta = math.radians(setup.seat.torso_deg)
    model = strength.anderson(a.body_mass_kg, a.height_m, a.strength_scale)
    tau, cpar = model.tau_iso_Nm.tolist(), model.angle_params.tolist()
    vb, vc = model.vf_b.tolist(), model.vf_c.tolist()
    inc, dist = math.atan2(y_m, x_m), math.hypot(x_m, y_m)
    s_lo, s_hi = (math.radians(v) for v in lim.shoulder_deg)
    e_lo, e_hi = (math.radians(v) for v in lim.elbow_deg)
    h = math.radians(0.01)

    def angles(alpha):
        nu = alpha + math.pi / 2 - inc
        L = math.sqrt(r * r + dist * dist - 2 * dist * r * math.cos(nu))
        cg = (la * la + lf * lf - L * L) / (2 * la * lf)
        ce = (L * L + la * la - lf * lf) / (2 * la * L)
        if abs(cg) > 1 or abs(ce) > 1:
            return None
        gamma = math.acos(cg)
        psi = -math.atan2(r * math.sin(nu), dist - r * math.cos(nu))
        delta = inc - math.acos(ce) + psi - beta
        if not (s_lo <= delta <= s_hi and e_lo <= gamma <= e_hi):
            return None
        return delta, math.pi - gamma

    def work(v):
        total = 0.0
        for k in range(360):
            alpha = math.radians(k)
            p, q = angles(alpha), angles(alpha + h)
            if p is None or q is None:
                continue
            for j in (0, 1):
                dq = (q[j] - p[j]) / h                 # dq/dalpha from a second point
                act = 2 * j + (0 if dq < 0 else 1)     # flexion when the joint flexes
                w = abs(dq) * v / rw
                f = max(0.0, (1 + vb[act] * w) / (1 + vc[act] * w))
                g = max(0.0, math.cos(cpar[act][0] * (p[j] - cpar[act][1])))
                total += tau[act] * g * f * abs(dq) * math.radians(1)
        return total

    v = 0.0
    while work(v) > resistance.energy_needed(setup, v):
        v += step_m_s
    return v


def bisection_map(setup, params, x_m, y_m, halvings=40):
    """Reference: bisection of W(v) - E_n(v) on [0, 15] m/s for all positions at once."""
    from rcmodel.model.paper import cycle

    e0, e2 = resistance.energy_needed_coefficients(setup)
    out = np.empty(x_m.size)
    fx, fy = x_m.reshape(-1), y_m.reshape(-1)
    for i in range(0, fx.size, 2048):
        t = cycle.terms(setup, params, fx[i:i + 2048], fy[i:i + 2048])
        lo, hi = np.zeros(t.shape), np.full(t.shape, 15.0)
        for _ in range(halvings):
            mid = 0.5 * (lo + hi)
            up = cycle.work(t, mid) > e0 + e2 * mid * mid
            lo, hi = np.where(up, mid, lo), np.where(up, hi, mid)
        out[i:i + 2048] = 0.5 * (lo + hi)
    return out.reshape(x_m.shape)


#: The whole ``rcmodel map`` process against the float64 bisection over the same grid.
CLI_RATIO_TARGET = 15.0
CLI_AGREE_M_S = 1e-4


def rcmodel_command() -> list[str]:
    """The installed ``rcmodel`` script beside this interpreter, else ``python -m``."""
    script = Path(sys.executable).with_name("rcmodel")
    return [str(script)] if script.is_file() else [sys.executable, "-m", "rcmodel.apps.cli"]


def time_cli_and_bisection(setup, params, xx_mm, yy_mm, rounds=3):
    """Interleaved, so that both see the same machine: ``rounds`` times, the bisection over one
    ``rounds``-th of the grid's rows, then one whole ``rcmodel map`` run.

    Returns (bisection v_max over the whole grid, its wall and CPU times [s] summed over the
    parts, the map runs' wall and CPU times [s], v_max (ny, nx) from the last CSV).
    """
    walls, cpus, parts = [], [], []
    t_bis = c_bis = 0.0
    with tempfile.TemporaryDirectory(prefix="bench_map.") as tmp:
        out = Path(tmp) / "map.csv"
        cmd = [*rcmodel_command(), "map", "--x-mm", "-100", "200", "--y-mm", "200", "500",
               "--step-mm", "2", "--csv", str(out)]
        for rows in np.array_split(np.arange(xx_mm.shape[0]), rounds):
            t0, c0 = time.perf_counter(), time.process_time()
            parts.append(bisection_map(setup, params, xx_mm[rows] / 1000, yy_mm[rows] / 1000))
            t_bis += time.perf_counter() - t0
            c_bis += time.process_time() - c0
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True)
            walls.append(time.perf_counter() - t0)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpus.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
        data = np.loadtxt(out, delimiter=",", skiprows=1)
    return (np.concatenate(parts), t_bis, c_bis, walls, cpus,
            data[:, 2].reshape(xx_mm.shape))


def main() -> int:
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    setup, params = load()
    xs, ys = grid_mm(-100, 200, 2), grid_mm(200, 500, 2)
    yy, xx = np.meshgrid(ys, xs, indexing="ij")
    n = xx.size
    # warm-up (imports, thread pool, allocator)
    longdist.max_speed(setup, params, xx[:20] / 1000, yy[:20] / 1000, dtype=np.float32)
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        res = longdist.max_speed(setup, params, xx / 1000, yy / 1000, dtype=np.float32)
        times.append(time.perf_counter() - t0)
    t_map = min(times)
    tracemalloc.start()
    longdist.max_speed(setup, params, xx / 1000, yy / 1000, dtype=np.float32)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024

    rng = np.random.default_rng(0)
    sample = rng.choice(n, 3, replace=False)
    t0 = time.perf_counter()
    ref = [scalar_v_max(setup, xx.flat[i] / 1000, yy.flat[i] / 1000) for i in sample]
    t_scalar = (time.perf_counter() - t0) / len(sample) * n
    got = res.v_max_m_s.flat[sample]
    agree = bool(np.all((np.array(ref) - got >= -2e-3) & (np.array(ref) - got <= 0.01 + 2e-3)))

    # a plain vectorised bisection over the whole grid (float64, 40 halvings of [0, 15] m/s),
    # in three parts, each followed by one whole rcmodel map run
    bis, t_bis, c_bis, cli_walls, cli_cpus, cli_v = time_cli_and_bisection(setup, params, xx, yy)
    bis_agree = float(np.max(np.abs(bis - res.v_max_m_s)))
    t_cli = statistics.median(cli_walls)
    cli_ratio = t_bis / t_cli
    cli_agree = float(np.max(np.abs(bis - cli_v)))

    ratio = t_scalar / t_map
    print(f"map: {n} positions x 360 alpha in {t_map:.3f} s (best of 3; runs {times})")
    print(f"scalar paper-style loop: {t_scalar:.0f} s for the grid (scaled from {len(sample)} "
          f"positions); speed-up {ratio:.0f}x")
    print(f"vectorised bisection (float64, 40 halvings; three interleaved parts): {t_bis:.2f} s; "
          f"exact solver is "
          f"{t_bis / t_map:.1f}x faster; max difference {bis_agree:.1e} m/s")
    print(f"rcmodel map (whole process, CSV with W at 8.88 m/s): {t_cli:.2f} s (median of "
          f"{len(cli_walls)}: {', '.join(f'{w:.2f}' for w in cli_walls)}); the bisection takes "
          f"{cli_ratio:.1f}x as long (target >= {CLI_RATIO_TARGET:g}x); max |v_max - bisection| "
          f"{cli_agree:.1e} m/s (target <= {CLI_AGREE_M_S:g})")
    print(f"  CPU time (for a loaded machine): rcmodel map {statistics.median(cli_cpus):.2f} s "
          f"(both cores), bisection {c_bis:.2f} s (one core): "
          f"{c_bis / statistics.median(cli_cpus):.1f}x")
    print(f"peak traced memory {peak / 2**20:.0f} MiB; max RSS {rss_mb:.0f} MiB")
    print(f"scalar loop agrees with the exact solver within its 0.01 m/s step: {agree}")
    best = np.unravel_index(np.argmax(res.v_max_m_s), res.v_max_m_s.shape)
    print(f"best of the map: X {xs[best[1]]:.0f} mm, Y {ys[best[0]]:.0f} mm, "
          f"v_max {res.v_max_m_s[best]:.3f} m/s")
    ok = t_map <= 1.0 and ratio >= 1000 and peak <= 2 * 2**30 and agree and bis_agree < 1e-3
    ok = ok and cli_ratio >= CLI_RATIO_TARGET and cli_agree <= CLI_AGREE_M_S
    print("targets met" if ok else "TARGET MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
