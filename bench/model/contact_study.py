# SPDX-License-Identifier: MIT
"""Physics-step convergence study with contacts (docs/obstacles.md).

Runs snakesim in obstacle scenarios for a short horizon (10 s: contact-rich
locomotion is chaotic, so long runs diverge whatever the step) at 5, 10, 20
and 40 physics substeps of the 10 ms control period (2, 1, 0.5, 0.25 ms),
and prints, against the finest step: the centre of mass at the end, the
largest penetration and the mean total contact force; then the
error-controlled step (--step adaptive, at most 1 ms) at three tolerances
against the same reference, with its accepted / rejected step counts. The
default is the one whose differences are within a few millimetres.

    python bench/model/contact_study.py --snakesim build/bin/snakesim
"""
import argparse
import pathlib
import re
import subprocess
import sys
import tempfile

import numpy as np

CASES = [
    ("lattice, plain LU", ["--scenario", "peg-field"]),
    ("random D=8 seed 1, adaptive", ["--scenario", "peg-field", "--seed", "1", "--density", "8",
                                     "--adapt", "on"]),
    ("corridor, concertina", ["--scenario", "corridor"]),
]
SUBSTEPS = (5, 10, 20, 40)
TOLS = (1e-2, 1e-3, 1e-4)
STEPS = re.compile(r"(\d+) steps accepted, (\d+) rejected")


def run(snakesim, args, substeps, k, out, tol=None):
    step = ["--step", "fixed"] if tol is None else ["--step", "adaptive", "--step-tol", f"{tol:g}"]
    cmd = [snakesim, *args, "--duration", "10", "--substeps", str(substeps), *step,
           "--contact-stiffness", f"{k:g}", "--csv", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        return None
    d = np.genfromtxt(out, delimiter=",", names=True)
    fc = np.array([d[n] for n in d.dtype.names if n.startswith("fc_")])
    m = STEPS.search(r.stderr)
    counts = f" ({m.group(1)} / {m.group(2)})" if m and tol is not None else ""
    return (float(d["px"][-1]), float(d["py"][-1]), float(d["pen"].max()), float(fc.sum(0).mean()),
            counts)


def row(name, k, label, r, ref):
    if r is None or ref is None:
        print(f"| {name} | {k:g} | {label} | diverged | | | |")
        return 1
    dev = 1e3 * float(np.hypot(r[0] - ref[0], r[1] - ref[1]))
    print(f"| {name} | {k:g} | {label}{r[4]} | ({r[0]:+.3f}, {r[1]:+.3f}) | "
          f"{dev:.1f} | {1e3 * r[2]:.2f} | {r[3]:.2f} |")
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--snakesim", default="build/bin/snakesim")
    ap.add_argument("--stiffness", type=float, nargs="*", default=[2e6])  # world.h
    a = ap.parse_args(argv)
    print("| case | k (N/m) | step (accepted / rejected) | CM end (m) | |CM - finest| (mm) | max penetration (mm) "
          "| mean total contact force (N) |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    bad = 0
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in CASES:
            for k in a.stiffness:
                res = {s: run(a.snakesim, args, s, k, pathlib.Path(tmp) / f"r{s}.csv") for s in SUBSTEPS}
                ref = res[SUBSTEPS[-1]]
                for s in SUBSTEPS:
                    row(name, k, f"fixed {s} ({10.0 / s:.2g} ms)", res[s], ref)
                for tol in TOLS:
                    r = run(a.snakesim, args, 10, k, pathlib.Path(tmp) / "a.csv", tol)
                    bad += row(name, k, f"adaptive tol {tol:g}", r, ref)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
