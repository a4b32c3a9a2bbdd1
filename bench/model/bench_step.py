# SPDX-License-Identifier: MIT
"""Cost of the error-controlled physics step in peg fields (docs/obstacles.md).

Runs snakesim in random peg fields (tuning seeds 21..25, 8 pegs/m^2, LU and
adaptive, 20 s) with the defaults (the error-controlled step at most 1 ms,
k = 2e6 N/m) and with the former defaults, the fixed 0.5 ms step at the
former stiffness (--step fixed --substeps 20 --contact-stiffness 200000),
the two interleaved, best of 3 CPU times per run; prints the ratio new / old
of the summed CPU time, and the right-hand-side evaluations of the new step
against the old (3 per step and 1 per period against 60 per period), which do
not depend on the load.

    python bench/model/bench_step.py --snakesim build/bin/snakesim
"""
import argparse
import re
import resource
import subprocess
import sys

STEPS = re.compile(r"(\d+) steps accepted, (\d+) rejected")
RUNS = [["--scenario", "peg-field", "--seed", str(s), "--density", "8", "--duration", "20", *g]
        for s in range(21, 26) for g in (["--gait", "lu"], ["--adapt", "on"])]
NEW = []
OLD = ["--step", "fixed", "--substeps", "20", "--contact-stiffness", "200000"]


def cpu(cmd):
    """CPU seconds (user + system) of one run, and its stderr."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    r = subprocess.run(cmd, capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        sys.exit(f"bench_step: {' '.join(cmd)} exited {r.returncode}: {r.stderr.strip()}")
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), r.stderr


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--snakesim", default="build/bin/snakesim")
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args(argv)
    t_new = t_old = 0.0
    ev_new = ev_old = 0
    for args in RUNS:
        best = {"new": 1e30, "old": 1e30}
        for _ in range(a.repeat):
            for name, extra in (("new", NEW), ("old", OLD)):
                t, err = cpu([a.snakesim, *args, *extra, "--csv", "/dev/null"])
                best[name] = min(best[name], t)
                if name == "new":
                    m = STEPS.search(err)
                    acc, rej = int(m.group(1)), int(m.group(2))
        ticks = 2000
        ev_new += 3 * (acc + rej) + ticks
        ev_old += 60 * ticks
        t_new += best["new"]
        t_old += best["old"]
    print(f"peg fields, {len(RUNS)} runs of 20 s: CPU new {t_new:.2f} s, old (fixed 0.5 ms, k 2e5) "
          f"{t_old:.2f} s: ratio {t_new / t_old:.2f}x; right-hand sides {ev_new} vs {ev_old}: "
          f"{ev_new / ev_old:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
