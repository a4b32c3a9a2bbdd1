# SPDX-License-Identifier: MIT
"""A random-argument campaign against snakesim: hostile argument sets, each
run in a fresh folder, each outcome checked against the documented contract
(docs/simulator.md):

- the exit status is one of 0, 2, 3, 4, 5 (no signal, no hang);
- a failure (non-zero) prints exactly one line on stderr, "snakesim: ...";
- exit 2 writes nothing (the folder is as it was);
- exit 0 never hides a refused run: the summary's "refused R of T ticks"
  has R <= --max-refused * T (T > 0), and every --csv file has T rows;
- no temporary ".NAME.XXXXXX" file is left behind, and a file that existed
  before ("keep.csv") is either untouched or (exit 0, 3, 5 only) replaced by
  a complete CSV.

    python3 tests/host_sim/snakesim_random_args.py --cases 3000 --seed 1 \
        --snakesim build/bin/snakesim

Prints a one-line tally per exit status and every violation (exit 1 if any).
The pytest suite runs a short seeded campaign (test_snakesim_cli.py).
"""
import argparse
import collections
import multiprocessing
import os
import random
import re
import subprocess
import sys
import tempfile

KEEP = "precious\n"

NUM_OPTS = {
    "--links": ["2", "3", "10", "64", "010", "08", "1", "65", "0x0a", "-3", " 10", "+5", "1e1"],
    "--half-length": ["0.1", "0.05", "0.002", "1e-3", "10", "0", "-0.1", "0x1p-3", "1e400"],
    "--mass": ["1", "0.001", "1000", "0", "1e-9", "inf"],
    "--mu-t": ["0.1", "0", "10", "11", "nan"],
    "--mu-n": ["1", "0", "10", "-1", "NaN"],
    "--c-t": ["0.5", "0", "1e4", "1e5"],
    "--c-n": ["3", "0", "1e4"],
    "--coulomb-eps": ["1e-3", "0", "1", "2"],
    "--v-shape": ["0.15", "0", "10", "11", "-0.1"],
    "--duration": ["0.05", "0.3", "1", "2", "0", "0.004", "-1", "1e8", "inf"],
    "--dt": ["0.01", "0.05", "0.1", "1", "1e-4", "0", "2", "0.01s"],
    "--substeps": ["1", "10", "50", "0", "10001", "3.5", "010"],
    "--k-theta": ["0.2", "0", "10", "11"],
    "--kp": ["20", "0", "1e4", "1e5"],
    "--kd": ["0.15", "0", "5", "1e4"],
    "--u-max": ["20", "1e-6", "1e5", "0"],
    "--joint-limit": ["90", "20", "0.1", "180", "0", "181"],
    "--serp-amp": ["30", "0", "90", "91"],
    "--serp-omega": ["70", "0", "3600", "3601"],
    "--serp-delta": ["40", "-180", "180", "-40", "200"],
    "--serp-k-offset": ["0.5", "0", "10", "11"],
    "--roll-joint": ["0", "1", "5", "64", "65", "-1"],
    "--roll-s": ["1", "0", "2", "3"],
    "--max-refused": ["0", "0.5", "1", "1.5", "-0.1", "nan"],
    "--can-base-id": ["0x100", "256", "0x7FF", "0x800", "0x", "010", "-1"],
}
WORD_OPTS = {
    "--scenario": ["lateral-undulation", "concertina", "lateral-rolling", "serpenoid", "swim", ""],
    "--friction": ["coulomb", "viscous", "sand"],
    "--integrator": ["ode3", "rk4", "euler"],
    "--dir-mode": ["relative", "absolute", "up"],
    "--heading": ["0:0", "0:0,0.5:45", "0:10,1:-20,1.5:90", "1:0,0.5:0", "0", ":", ",,,",
                  "0:400", "0:nan", "0:0," * 20],
}
FILE_VALUES = ["out.csv", "out.csv", "curve.csv", "keep.csv", "d/../out.csv", "nodir/x.csv",
               "/dev/full", "/dev/null", "", "--help", "-h", "./--help", "sub"]
CAN_VALUES = ["can9", "vcan0", "", "x" * 40, "lo"]
FLAGS = ["--quiet", "--realtime", "--help", "-h", "--bogus", "-x", "", "--", "-"]
JUNK_CHARS = "abc-=:,.0123456789 \n\t\x7f\u00e9"


def junk(rng):
    return "".join(rng.choice(JUNK_CHARS) for _ in range(rng.randint(0, 12)))


def gen_case(rng):
    """One argument list: mostly plausible options with edge or bad values."""
    args = []
    if rng.random() < 0.08:  # runs the controller refuses (exit 5)
        args += rng.choice([["--half-length", "0.002", "--v-shape", "10", "--dt", "0.05",
                             "--substeps", "5"], ["--scenario", "lateral-rolling", "--links", "2"]])
    for _ in range(rng.randint(0, 7)):
        roll = rng.random()
        if roll < 0.45:
            opt = rng.choice(list(NUM_OPTS))
            args += [opt, rng.choice(NUM_OPTS[opt])]
        elif roll < 0.65:
            opt = rng.choice(list(WORD_OPTS))
            args += [opt, rng.choice(WORD_OPTS[opt])]
        elif roll < 0.82:
            args += [rng.choice(["--csv", "--curve-csv"]), rng.choice(FILE_VALUES)]
        elif roll < 0.86:
            args += ["--can", rng.choice(CAN_VALUES)]
        elif roll < 0.93:
            args.append(rng.choice(FLAGS))
        elif roll < 0.97:
            args.append(junk(rng))
        else:  # an option with its value missing (last) or taken by another option
            args.append(rng.choice(list(NUM_OPTS) + ["--csv", "--heading"]))
    if "--realtime" in args:
        args += ["--duration", "0.05"]            # keep paced runs short
    return args


def ticks_bound(args):
    """A rough cost guard: the campaign skips runs far too long to be useful."""
    def last(opt, default):
        v = default
        for i, a in enumerate(args[:-1]):
            if a == opt:
                v = args[i + 1]
        try:
            return float(v)
        except ValueError:
            return float(default)
    dur, dt, sub = last("--duration", "70"), last("--dt", "0.01"), last("--substeps", "10")
    links = last("--links", "10")
    return max(dur, 0) / max(dt, 1e-4) * max(sub, 1) * max(links, 2) / 10.0


def snapshot(folder):
    out = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            p = os.path.join(root, name)
            rel = os.path.relpath(p, folder)
            out[rel] = None if os.path.isdir(p) else open(p, "rb").read()
    return out


def csv_rows(path):
    with open(path) as f:
        return sum(1 for _ in f) - 1


def check(args, rc, stdout, stderr, before, after, folder):
    """The violations of one outcome (empty list: fine)."""
    bad = []
    lines = stderr.strip("\n").split("\n") if stderr.strip() else []
    if rc not in (0, 2, 3, 4, 5):
        bad.append(f"exit {rc} not documented")
    if rc != 0 and (len(lines) != 1 or not lines[0].startswith("snakesim: ")):
        bad.append(f"exit {rc} with {len(lines)} stderr lines")
    helped = rc == 0 and stdout.startswith("usage: snakesim")
    if rc == 2 and after != before:
        bad.append("exit 2 but the folder changed")
    leftovers = [k for k in after if re.search(r"(^|/)\.[^/]+\.[A-Za-z0-9]{6}$", k)]
    if leftovers:
        bad.append(f"temporary files left: {leftovers}")
    if after.get("keep.csv") != before["keep.csv"]:
        if rc not in (0, 3, 5):
            bad.append(f"keep.csv changed on exit {rc}")
        elif after.get("keep.csv") is None or not after["keep.csv"].startswith(b"t,"):
            bad.append("keep.csv replaced by something that is not a CSV")
    if rc == 0 and not helped:
        m = re.search(r"refused (\d+) of (\d+) ticks", stderr)
        quiet = "--quiet" in args
        if m is None and not quiet:
            bad.append("exit 0 without a refused count in the summary")
        if m is not None:
            refused, ticks = int(m.group(1)), int(m.group(2))
            share = 0.0
            for i, a in enumerate(args[:-1]):
                if a == "--max-refused":
                    share = float(args[i + 1])
            if ticks == 0 or refused > share * ticks + 1e-9:
                bad.append(f"exit 0 with {refused} of {ticks} ticks refused")
            for i, a in enumerate(args[:-1]):
                if a == "--csv":
                    path = args[i + 1]
            if "--csv" in args[:-1]:
                p = os.path.join(folder, path)
                if os.path.isfile(p) and not path.startswith("/dev/") and csv_rows(p) != ticks:
                    bad.append(f"exit 0 but {path} has {csv_rows(p)} rows, not {ticks}")
    return bad


def run_case(job):
    snakesim, seed, idx = job
    rng = random.Random(f"{seed}-{idx}")
    args = gen_case(rng)
    if ticks_bound(args) > 3e5:
        return idx, args, "skipped", []
    with tempfile.TemporaryDirectory(prefix="snakesim-rand-") as folder:
        os.mkdir(os.path.join(folder, "d"))
        os.mkdir(os.path.join(folder, "sub"))
        with open(os.path.join(folder, "keep.csv"), "w") as f:
            f.write(KEEP)
        before = snapshot(folder)
        try:
            # a hang guard only: the longest run the cost guard lets through takes seconds
            r = subprocess.run([snakesim, *args], cwd=folder, capture_output=True, timeout=300,
                               errors="replace", text=True)
        except subprocess.TimeoutExpired:
            return idx, args, "timeout", ["no exit within 300 s"]
        after = snapshot(folder)
        return idx, args, r.returncode, check(args, r.returncode, r.stdout, r.stderr, before,
                                              after, folder)


def campaign(snakesim, cases, seed, jobs=2):
    tally = collections.Counter()
    problems = []
    with multiprocessing.Pool(jobs) as pool:
        for idx, args, rc, bad in pool.imap_unordered(
                run_case, [(snakesim, seed, i) for i in range(cases)], chunksize=8):
            tally[rc] += 1
            if bad:
                problems.append((idx, args, rc, bad))
    return tally, problems


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--snakesim", default="build/bin/snakesim")
    ap.add_argument("--cases", type=int, default=3000)
    ap.add_argument("--seed", default="1")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args(argv)
    tally, problems = campaign(os.path.abspath(a.snakesim), a.cases, a.seed, a.jobs)
    print("cases: %d; by exit status: %s" % (a.cases, ", ".join(
        f"{k}: {v}" for k, v in sorted(tally.items(), key=lambda kv: str(kv[0])))))
    for idx, args, rc, bad in sorted(problems)[:50]:
        print(f"case {idx}: exit {rc}: {'; '.join(bad)}: {args!r}")
    print(f"violations: {len(problems)}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
