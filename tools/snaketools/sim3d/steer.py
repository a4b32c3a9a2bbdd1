# SPDX-License-Identifier: MIT
"""Steering the 3-D gaits (docs/sim3d.md, "Steering"): runs snakesim3d and
prints, as markdown, (1) the rolling turn rate against the conical arc's
slope (--cone-slope) with its linearity and the steer-0 drift, (2) the
rolling robot under the heading PI following a heading schedule, (3)
sidewinding under the directional controller (18) following the same kind
of schedule. The runs and their CSVs go to --out; the figures are the ones
tests/system/test_sim3d.py asserts (the same constants, from this module).
"""
import math
import os
import subprocess
from concurrent.futures import ThreadPoolExecutor

from snaketools.cli import ToolParser, describe
from snaketools.common import args as T
from snaketools.sim3d import analysis as A

# (1) the sweep: N = 10, the free joint at the middle link (docs/sim3d.md:
# the tail root adds a 0.29 deg/s turn of its own); the rate over 8-40 s,
# four roll cycles of 8 s after a settling one.
CONES = (-1.0, -0.75, -0.5, -0.33, -0.17, 0.0, 0.17, 0.33, 0.5, 0.75, 1.0)
ROLL = ["--scenario", "lateral-rolling", "--rolling-arc", "conical", "--root", "middle"]
SWEEP_T = (8.0, 40.0)
LINEAR_TOL = 0.20        # each gain within +-20 % of the mean gain
DRIFT_TOL = 0.05         # deg/s at cone 0
# (2), (3): the heading schedules, (from, to, reference deg); the error is
# taken over the last SETTLE s of each step.
HDG_TOL = 5.0            # deg
ROLL_PI = ["--hdg-kp", "8", "--hdg-ki", "0.03"]
ROLL_STEPS = ((0.0, 60.0, 0.0), (60.0, 360.0, 45.0), (360.0, 720.0, -30.0))
ROLL_SETTLE = 40.0
SW = ["--scenario", "sidewinding", "--k-theta", "0.04"]
SW_STEPS = ((0.0, 30.0, 0.0), (30.0, 150.0, 45.0), (150.0, 270.0, -30.0))
SW_SETTLE = 30.0


def schedule_args(steps):
    """snakesim3d's --turn-at/--turn-to/--turn2-at/--turn2-to/--duration of
    a three-step schedule starting at 0 deg."""
    (_, t1, h0), (_, t2, h1), (_, t3, h2) = steps
    assert h0 == 0.0
    return ["--turn-at", "%g" % t1, "--turn-to", "%g" % h1, "--turn2-at", "%g" % t2,
            "--turn2-to", "%g" % h2, "--duration", "%g" % t3]


def sweep_args(cone):
    return ROLL + ["--cone-slope", "%g" % cone, "--duration", "%g" % SWEEP_T[1]]


def roll_pi_args():
    return ROLL + ROLL_PI + schedule_args(ROLL_STEPS)


def sw_args():
    return SW + schedule_args(SW_STEPS)


def run(sim, args, csv):
    p = subprocess.run([sim, *args, "--csv", csv, "--quiet"], capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("snakesim3d %s: exit %d: %s" % (" ".join(args), p.returncode, p.stderr.strip()))
    return A.load(csv)


def sweep_rates(runs):
    """deg/s per cone of the sweep's runs ({cone: run})."""
    return {c: math.degrees(A.turn_rate(r, *SWEEP_T)) for c, r in runs.items()}


def schedule_rows(run_, steps, settle):
    steps_rad = [(a, b, math.radians(h)) for a, b, h in steps]
    return A.schedule_errors(run_, steps_rad, settle)


def report(rates, roll_pi, sw):
    deg = math.degrees
    lin = A.steer_linearity(list(rates), list(rates.values()))
    out = ["| cone slope | turn rate (deg/s) | deg per roll turn | gain (deg/s per unit) |", "|---|---|---|---|"]
    gains = iter(lin["gains"])
    for c in sorted(rates):
        g = "" if c == 0.0 else "%.4f" % next(gains)
        out.append("| %+.2f | %+.4f | %+.3f | %s |" % (c, rates[c], rates[c] * 8.0, g))
    out.append("")
    out.append("monotone: %s; mean gain %.4f deg/s per unit slope; largest deviation %.1f %% (goal 20 %%); "
               "drift at 0: %+.4f deg/s (goal 0.05)" % ("yes" if lin["monotone"] else "NO", lin["gain"],
                                                         100 * lin["max_dev"], lin["drift"]))
    for name, r, steps, settle in (("rolling, heading PI", roll_pi, ROLL_STEPS, ROLL_SETTLE),
                                   ("sidewinding, (18)", sw, SW_STEPS, SW_SETTLE)):
        out.append("")
        out.append("| %s: step | reference (deg) | mean error, last %g s (deg) | largest (deg) |" % (name, settle))
        out.append("|---|---|---|---|")
        for e in schedule_rows(r, steps, settle):
            out.append("| %g-%g s | %+.0f | %+.2f | %.2f |" % (e["from"], e["to"], deg(e["ref"]),
                                                             deg(e["mean"]), deg(e["max"])))
    return "\n".join(out)


def build_parser(prog=None):
    ap = ToolParser(prog=prog, description=describe(__doc__))
    ap.add_argument("--sim", type=T.program, default="build/bin/snakesim3d",
                    help="the snakesim3d binary (default %(default)s).")
    ap.add_argument("--out", type=T.outdir, default="build/sim3d",
                    help="folder for the runs' CSVs (default %(default)s).")
    ap.add_argument("--jobs", type=T.integer(ge=1, le=64), default=2, help="runs at once (default %(default)s).")
    return ap


def main(argv=None, prog=None):
    a = build_parser(prog).parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    jobs = [("cone%+.2f" % c, sweep_args(c)) for c in CONES]
    jobs += [("roll-heading", roll_pi_args()), ("sw-heading", sw_args())]
    with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as ex:
        done = dict(zip([j[0] for j in jobs],
                        ex.map(lambda j: run(a.sim, j[1], os.path.join(a.out, "steer-%s.csv" % j[0])), jobs)))
    rates = sweep_rates({c: done["cone%+.2f" % c] for c in CONES})
    print(report(rates, done["roll-heading"], done["sw-heading"]))


if __name__ == "__main__":
    main()
