# SPDX-License-Identifier: MIT
"""Physics-step convergence study with contacts (docs/obstacles.md).

Runs snakesim in obstacle scenarios for a short horizon (10 s: contact-rich
locomotion is chaotic, so long runs diverge whatever the step) at 5, 10, 20
and 40 physics substeps of the 10 ms control period (2, 1, 0.5, 0.25 ms),
and prints, against the finest step: the centre of mass at the end, the
largest penetration and the mean total contact force. The default step is
the one whose differences are within a few millimetres and a few per cent.

    python bench/model/contact_study.py --snakesim build/bin/snakesim
"""
import argparse
import pathlib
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


def run(snakesim, args, substeps, k, out):
    cmd = [snakesim, *args, "--duration", "10", "--substeps", str(substeps), "--quiet",
           "--contact-stiffness", f"{k:g}", "--csv", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        return None
    d = np.genfromtxt(out, delimiter=",", names=True)
    fc = np.array([d[n] for n in d.dtype.names if n.startswith("fc_")])
    return float(d["px"][-1]), float(d["py"][-1]), float(d["pen"].max()), float(fc.sum(0).mean())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--snakesim", default="build/bin/snakesim")
    ap.add_argument("--stiffness", type=float, nargs="*", default=[2e5])
    a = ap.parse_args(argv)
    print("| case | k (N/m) | substeps (h) | CM end (m) | |CM - finest| (mm) | max penetration (mm) "
          "| mean total contact force (N) |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    bad = 0
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in CASES:
            for k in a.stiffness:
                res = {s: run(a.snakesim, args, s, k, pathlib.Path(tmp) / f"r{s}.csv") for s in SUBSTEPS}
                ref = res[SUBSTEPS[-1]]
                for s in SUBSTEPS:
                    r = res[s]
                    if r is None or ref is None:
                        print(f"| {name} | {k:g} | {s} ({10.0 / s:.2g} ms) | diverged | | | |")
                        bad += s == 10
                        continue
                    dev = 1e3 * float(np.hypot(r[0] - ref[0], r[1] - ref[1]))
                    print(f"| {name} | {k:g} | {s} ({10.0 / s:.2g} ms) | ({r[0]:+.3f}, {r[1]:+.3f}) | "
                          f"{dev:.1f} | {1e3 * r[2]:.2f} | {r[3]:.2f} |")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
