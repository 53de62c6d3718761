"""Benchmark: the push-recovery model, one cruising cycle, a 10 mm shoulder map, one 100 m race.

Targets (issue 13, "Fast enough to slide"), on this 2-core machine, each beside a plain reference
timed in the same run:

* one cruising cycle (:func:`rcmodel.model.push.cruise.cruise` at the paper's optimal shoulder
  (80, 332) mm) <= 50 ms; reference: the same periodic cycle (the model's catch and release)
  found by secant iteration on the catch speed, each push integrated with ``solve_ivp`` (RK45,
  rtol 1e-8) from the kinematics at every requested alpha, each recovery with ``solve_ivp``;
* a 10 mm shoulder map over the long-distance search box (-100..200, 200..500 mm, 961 positions,
  :func:`rcmodel.model.push.seat.cruise_map`) <= 10 s; reference: :func:`cruise` called position
  by position, timed on a sample and scaled;
* one 100 m race from rest (:func:`rcmodel.model.push.sprint.simulate` at the pelvis (100, 50) mm)
  <= 200 ms; reference: the same race re-integrated push by push with ``solve_ivp``
  (``tests/_push_reference.py``, given the model's decisions);
* ``rcmodel sprint --model push --optimise`` (issue 23: 45.7 s and 3.0 GB before) <= 10 s and
  <= 1 GB peak memory, timed as a child process (printed also as a multiple of one race).

Last figures (issue 23, 2026-12-22, second session; a shared 2-core machine whose speed varies by
about 1.5x from one minute to the next: the calibration line prints a tiny-array ufunc, 1.0-2.1
us): cycle 22-35 ms (17 ms before the recovery's peak joint speeds), map 2.7-3.8 s, race
178-210 ms (284 ms at the first session's end: the decisions' full search over the real pairs
only, exact bounds and lazy recovery lines, the refinement on lines, a one-pass recovery),
optimise 9.2-12.6 s on 2 processes (the same commit 9.5 s and 12.0 s an hour apart; 40-48 s
before; 17.7 s in one process), so the 10 s target is met only in the machine's faster hours;
peak memory 240 MB per process, 520-560 MB summed over the command's processes (302 MB in one
process before).

Each line prints the time, the reference's time and the ratio reference / model, and the
agreement of the two answers. Exits 1 if a target is missed or an answer disagrees.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from rcmodel.inputs.config import load
from rcmodel.model.push import cruise, recovery, stroke
from rcmodel.model.push import seat as push_seat
from rcmodel.model.push import sprint as push_sprint
from rcmodel.model.search import grid_mm

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import _push_reference  # noqa: E402  (the test-only reference race)

TARGETS_S = {"cycle": 0.050, "map": 10.0, "race": 0.200, "optimise": 10.0}
#: Peak memory of ``rcmodel sprint --model push --optimise`` (issue 23: 3.0 GB before) [bytes].
OPTIMISE_MEMORY_B = 1024 ** 3


CPU = {}


def best_of(fn, n, name=None):
    """Best wall time of n runs (and, in CPU[name], the CPU time of that run: on a shared,
    oversubscribed machine it shows what the wall time would be on an idle one)."""
    times, out = [], None
    for _ in range(n):
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        times.append((time.perf_counter() - t0, time.process_time() - c0))
    wall, cpu = min(times)
    if name:
        CPU[name] = cpu
    return wall, out


def reference_push(setup, params, x_m, y_m, catch_alpha_deg, arc_deg, v0_m_s, tol_m_s=1e-9):
    """Periodic cycle by secant on the catch speed; pushes and recoveries with solve_ivp."""
    from scipy.integrate import solve_ivp

    c = stroke.constants(setup, params)
    model = stroke.arm_torque_model(setup, params)
    beta = np.deg2rad(setup.seat.torso_deg)
    rw, m = c.wheel_radius_m, c.mass_kg
    a0, arc = np.deg2rad(catch_alpha_deg), np.deg2rad(arc_deg)
    t = stroke.terms(setup, params, x_m, y_m)
    rel = int(round(arc_deg))
    ci = int(np.argmin(np.abs(t.alpha_deg[0, ::2] - catch_alpha_deg)))

    def t_rec(v_release, v_catch):
        """The model's recovery time (the dynamics rule: speed-dependent, matched catch)."""
        return float(recovery.state_recovery(t, np.array([0]), np.array([ci]), np.array([ci + rel]),
                                           np.array([v_release]), np.array([v_catch]))[0])

    def resist(v):
        return c.f0_N + c.f2_N_s2_m2 * v * v

    def rhs(_t, y):
        f = _push_reference.force_at(setup, params, (x_m, y_m), beta, a0 - y[0], y[1], model)
        return [y[1] / rw, (c.arms * f * c.rim_radius_m / rw - resist(y[1])) / m]

    def released(_t, y):
        return y[0] - arc
    released.terminal, released.direction = True, 1

    def gap(v):
        s = solve_ivp(rhs, (0, 5), [0.0, v], events=released, rtol=1e-8, atol=1e-11)
        r = solve_ivp(lambda _t, y: [-resist(y[0]) / m], (0, t_rec(s.y[1, -1], v)), [s.y[1, -1]],
                      rtol=1e-10,
                      atol=1e-12)
        return r.y[0, -1] - v, s.t[-1]

    x0, x1 = v0_m_s, v0_m_s * 1.001
    g0, g1 = gap(x0)[0], gap(x1)[0]
    for _ in range(30):
        x0, x1 = x1, x1 - g1 * (x1 - x0) / (g1 - g0)
        g0, (g1, t_push) = g1, gap(x1)
        if abs(x1 - x0) < tol_m_s:
            break
    return x1, t_push


def _tree_rss_b(pid):
    """Resident memory [bytes] of process ``pid`` and all its descendants (Linux /proc: each
    task's ``children`` list, then each process's VmRSS)."""
    total, todo = 0, [pid]
    while todo:
        p = todo.pop()
        try:
            status = Path(f"/proc/{p}/status").read_text()
            for task in Path(f"/proc/{p}/task").iterdir():
                todo += [int(c) for c in (task / "children").read_text().split()]
        except OSError:
            continue
        for line in status.splitlines():
            if line.startswith("VmRSS:"):
                total += int(line.split()[1]) * 1024
    return total


def optimise_command():
    """Wall time [s], peak resident memory of the largest process and peak of the process tree's
    sum [bytes] of ``rcmodel sprint --model push --optimise --json`` in a child process (its
    worker processes included; progress lines on stderr discarded; the sum sampled every 0.1 s,
    a block of races lasting about 0.5 s)."""
    import resource
    import subprocess

    t0 = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "rcmodel.apps.cli", "sprint", "--model", "push",
                             "--optimise", "--json"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    tree = 0
    while proc.poll() is None:
        tree = max(tree, _tree_rss_b(proc.pid))
        time.sleep(0.1)
    wall = time.perf_counter() - t0
    if proc.returncode:
        raise SystemExit(f"rcmodel sprint --optimise failed (exit {proc.returncode})")
    return wall, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024, tree


def _calibration_us():
    """The machine's speed now: the best of 5 x 20000 ``np.maximum`` calls on a 2-element array
    [us each] (the push sprint's races are bound by such calls)."""
    x = np.ones(2)
    best = np.inf
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(20000):
            np.maximum(x, 0.5)
        best = min(best, (time.perf_counter() - t0) / 20000 * 1e6)
    return best


def main() -> int:
    setup, params = load()
    ok = True
    # --- one cruising cycle ---------------------------------------------------------------
    x, y = 0.080, 0.332
    cruise.cruise(setup, params, x, y)                        # warm-up
    t_cyc, cr = best_of(lambda: cruise.cruise(setup, params, x, y), 5, "cycle")
    r = cr.at()
    t0 = time.perf_counter()
    v_ref, _ = reference_push(setup, params, x, y, r["catch_deg"], r["contact_arc_deg"],
                               r["speed_catch_m_s"])
    t_ref = time.perf_counter() - t0
    agree = abs(v_ref - r["speed_catch_m_s"]) < 1e-4 * v_ref
    print(f"cruising cycle: {t_cyc * 1e3:.1f} ms (target {TARGETS_S['cycle'] * 1e3:.0f} ms); "
          f"solve_ivp reference {t_ref * 1e3:.0f} ms, ratio {t_ref / t_cyc:.0f}x; catch speed "
          f"{r['speed_catch_m_s']:.6f} vs {v_ref:.6f} m/s")
    ok &= t_cyc <= TARGETS_S["cycle"] and agree
    # --- 10 mm shoulder map ---------------------------------------------------------------
    xs, ys = grid_mm(-100, 200, 10), grid_mm(200, 500, 10)
    yy, xx = np.meshgrid(ys, xs, indexing="ij")
    t_map, mp = best_of(lambda: push_seat.cruise_map(setup, params, xs, ys), 1, "map")
    rng = np.random.default_rng(0)
    sample = rng.choice(xx.size, 4, replace=False)
    t0 = time.perf_counter()
    one = [cruise.cruise(setup, params, xx.flat[i] / 1000, yy.flat[i] / 1000).at()["v_mean_m_s"]
           for i in sample]
    t_loop = (time.perf_counter() - t0) / sample.size * xx.size
    diff = float(np.max(np.abs(np.array(one) - mp.v_mean_m_s.flat[sample])))
    print(f"10 mm shoulder map ({xx.size} positions): {t_map:.2f} s (target "
          f"{TARGETS_S['map']:.0f} s); one-by-one loop {t_loop:.1f} s (scaled from "
          f"{sample.size}), ratio {t_loop / t_map:.1f}x; max difference {diff:.1e} m/s")
    ok &= t_map <= TARGETS_S["map"] and diff < 1e-6
    # --- one 100 m race -------------------------------------------------------------------
    push_sprint.simulate(setup, params, 0.100, 0.050, distance_m=10.0)      # warm-up
    t_race, race = best_of(lambda: push_sprint.simulate(setup, params, 0.100, 0.050), 3, "race")
    t0 = time.perf_counter()
    ref = _push_reference.reference_race(setup, params, 0.100, 0.050, pushes=race.pushes)
    t_rref = time.perf_counter() - t0
    t_m, t_r = race.summary["t_100m_s"], ref["t_100m_s"]
    print(f"100 m race ({race.summary['pushes']} pushes): {t_race * 1e3:.0f} ms (target "
          f"{TARGETS_S['race'] * 1e3:.0f} ms); solve_ivp reference {t_rref:.1f} s, ratio "
          f"{t_rref / t_race:.0f}x; t_100m {t_m:.4f} vs {t_r:.4f} s")
    ok &= t_race <= TARGETS_S["race"] and abs(t_m - t_r) < 1e-3
    # --- the sprint's pelvis search, as a user runs it ---------------------------------------
    t_opt, rss, tree = optimise_command()
    print(f"rcmodel sprint --model push --optimise: {t_opt:.1f} s (target "
          f"{TARGETS_S['optimise']:.0f} s, {t_opt / t_race:.0f} single races), peak memory "
          f"{rss / 1024 ** 2:.0f} MB in its largest process, {tree / 1024 ** 2:.0f} MB summed over "
          f"its processes (target {OPTIMISE_MEMORY_B / 1024 ** 2:.0f} MB)")
    ok &= t_opt <= TARGETS_S["optimise"] and tree <= OPTIMISE_MEMORY_B
    print(f"load average {open('/proc/loadavg').read().split()[0]}; CPU time of the timed runs: "
          + ", ".join(f"{k} {v * 1e3:.0f} ms" for k, v in CPU.items())
          + " (the map runs on threads: its CPU time adds up the cores)")
    print(f"this machine now: {_calibration_us():.2f} us per ufunc on a 2-element array")
    print("targets met" if ok else "TARGET MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
