#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""bench_model.py - `make bench-model`: speed of the C snake model against
its numpy twin, both measured in this one run.

Runs the C benchmark (bench/model/bench_model.c, -O2) and then the numpy twin
(snaketools.model.twin) on the same load: model (1) with default parameters
(Coulomb mu_t = 0.1, mu_n = 1), serpenoid references + joint PD, ode3 at
0.01 s, from the straight pose. Prints one table; --strict makes a missed
goal (>= 2000x real time at N = 10, >= 100x numpy) an error.
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import time

import numpy as np

from snaketools.model import twin as sm

NS = (10, 20, 50, 100)
DT = 0.01


def run_c(path: str, target: float) -> list[dict]:
    out = subprocess.run([path, str(target)], check=True, capture_output=True, text=True).stdout
    rows = []
    for line in out.splitlines():
        if line.startswith("RESULT "):
            d = dict(kv.split("=", 1) for kv in line.split()[1:])
            rows.append(d)
    return rows


def numpy_us_per_step(n: int, budget_s: float) -> tuple[float, float, int]:
    """Closed-loop ode3 periods of the numpy twin, best of 3: (CPU us/step,
    wall us/step of that repetition, steps). CPU time is the process's, as
    in the C benchmark (it includes any BLAS threads)."""
    mdl = sm.Model(sm.Params(n=n))
    x = np.zeros(2 * n + 4)
    t0 = time.process_time()
    for i in range(5):  # calibrate
        x = sm.step_ode3(mdl.rhs, i * DT, x, sm.serpenoid_pd(x, i * DT, n), DT)
    per = max((time.process_time() - t0) / 5, 1e-6)
    steps = max(10, int(budget_s / 3 / per))
    best, best_wall = float("inf"), float("inf")
    for _ in range(3):
        x = np.zeros(2 * n + 4)
        w0, t0 = time.perf_counter(), time.process_time()
        for i in range(steps):
            t = i * DT
            x = sm.step_ode3(mdl.rhs, t, x, sm.serpenoid_pd(x, t, n), DT)
        cpu, wall = time.process_time() - t0, time.perf_counter() - w0
        if cpu < best:
            best, best_wall = cpu, wall
    return 1e6 * best / steps, 1e6 * best_wall / steps, steps


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--c-bench", required=True, help="path of the bench_model binary")
    ap.add_argument("--target", type=float, default=0.3, help="C seconds per case")
    ap.add_argument("--numpy-budget", type=float, default=1.5, help="numpy seconds per N")
    ap.add_argument("--strict", action="store_true")
    a = ap.parse_args()

    t_start = time.perf_counter()
    rows = run_c(a.c_bench, a.target)

    def get(kind, n, solver="fast", substeps="1"):
        for r in rows:
            if r["kind"] == kind and int(r["n"]) == n and r["solver"] == solver \
                    and r["substeps"] == substeps:
                return r
        raise KeyError((kind, n, solver, substeps))

    sub_default = [r["substeps"] for r in rows if r["kind"] == "loop" and r["substeps"] != "1"][0]
    print("Snake model (1) benchmark: ode3, 0.01 s step, serpenoid + PD load, Coulomb friction.")
    print("C built -O2 (fast O(N) solver); numpy twin = dense solve, same model and integrator.")
    print("Times: best of 3, process CPU time (x rt wall: the same run on the wall clock).\n")
    hdr = (f"{'N':>4} {'C us/step':>10} {'ns/step/link':>13} {'C x rt':>8} {'C x rt wall':>12} "
           f"{'C rhs us':>9} {'dense rhs us':>13} {'numpy us/step':>14} {'numpy x rt':>11} "
           f"{'C/numpy':>8} {'C x rt @' + sub_default + ' substeps':>20}")
    print(hdr)
    print("-" * len(hdr))
    results = []
    for n in NS:
        lp = get("loop", n)
        rhs = get("rhs", n)
        dense = get("rhs", n, solver="dense")
        lsub = get("loop", n, substeps=sub_default)
        c_us = float(lp["us_per_step"])
        np_us, _np_wall_us, _np_steps = numpy_us_per_step(n, a.numpy_budget)
        ratio = np_us / c_us
        results.append((n, c_us, float(lp["rt"]), ratio, float(lp["ns_per_step_link"])))
        print(f"{n:>4} {c_us:>10.2f} {float(lp['ns_per_step_link']):>13.1f} {float(lp['rt']):>8.0f} "
              f"{float(lp['rt_wall']):>12.0f} "
              f"{float(rhs['us_per_step']):>9.3f} {float(dense['us_per_step']):>13.1f} "
              f"{np_us:>14.1f} {1e6 * DT / np_us:>11.1f} {ratio:>7.0f}x {float(lsub['rt']):>20.0f}")
    nsl = [r[4] for r in results]
    print(f"\nCost per step per link, N = {NS[0]}..{NS[-1]}: {min(nsl):.0f}..{max(nsl):.0f} ns "
          f"(max/min {max(nsl) / min(nsl):.2f}; O(N) growth means this stays flat)")
    rt10 = results[0][2]
    worst_ratio = min(r[3] for r in results)
    ok_rt = rt10 >= 2000
    ok_ratio = worst_ratio >= 100
    print(f"goal >= 2000x real time at N = 10: {'met' if ok_rt else 'MISSED'} ({rt10:.0f}x)")
    print(f"goal >= 100x faster than numpy:    {'met' if ok_ratio else 'MISSED'} "
          f"(smallest ratio {worst_ratio:.0f}x)")
    print(f"bench-model took {time.perf_counter() - t_start:.1f} s")
    if a.strict and not (ok_rt and ok_ratio):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
