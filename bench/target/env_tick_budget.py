# SPDX-License-Identifier: MIT
"""The environment-adaptive generator's figures on the emulated M4F (make
bench-fwenv; make test-fwenv-budget gates them): instructions per control
tick (SysTick counts x 40 under QEMU -icount shift=0, calibrated as
`snaketools m4f-budget` does) of bench/target/m4f_env_tick.c's measured part
(contacts, range-sensor scan every 10th tick, snake_env_step), overall and
on the scan ticks, and the painted-stack high-water mark of a tick.

    python bench/target/env_tick_budget.py --rows ROWS [--rows ROWS2] --report FILE
                                           [--gate-insn N] [--gate-stack B]

Exit status: 0; 1 if the calibration failed or (with a gate) a figure is over
it; 2 on unusable arguments or rows; 4 if the report cannot be written (an
existing one is left as it was; snaketools.common.out)."""
import argparse
import pathlib
import statistics
import sys

from snaketools.common import out
from snaketools.common.exits import ToolError


def load(path):
    calib, ticks = None, []
    for ln in pathlib.Path(path).read_text().splitlines():
        w = ln.split()
        if len(w) == 5 and w[0] == "calib":
            calib = (int(w[1]), int(w[2]))
        elif len(w) == 5 and w[0] == "tick":
            ticks.append(tuple(int(x) for x in w[1:]))
    return calib, ticks


def summary(name, ticks):
    insn = [40 * c for _, c, _, _ in ticks]
    scan = [40 * c for k, c, _, _ in ticks if k % 10 == 0]
    other = [40 * c for k, c, _, _ in ticks if k % 10 != 0]
    q = statistics.quantiles(insn, n=100)
    worst = max(ticks, key=lambda t: t[1])
    return insn, [
        f"{name}: {len(ticks)} ticks; instructions per tick median {statistics.median(insn):.0f}, "
        f"p99 {q[98]:.0f}, max {max(insn)} (tick {worst[0]}, {worst[2]} contacts)",
        f"  scan ticks (every 10th): median {statistics.median(scan):.0f}, max {max(scan)}; "
        f"the others: median {statistics.median(other):.0f}, max {max(other)}",
        f"  stack, painted high-water mark of a tick: max {max(t[3] for t in ticks)} B; "
        f"contacts per tick: mean {statistics.mean(t[2] for t in ticks):.2f}, "
        f"max {max(t[2] for t in ticks)}",
    ]


def main(argv=None):
    ap = argparse.ArgumentParser(prog="env_tick_budget")
    ap.add_argument("--rows", action="append", required=True, metavar="NAME=FILE")
    ap.add_argument("--report", required=True)
    ap.add_argument("--gate-insn", type=int)
    ap.add_argument("--gate-stack", type=int)
    a = ap.parse_args(argv)
    lines, worst_insn, worst_stack = [], 0, 0
    for spec in a.rows:
        name, _, path = spec.partition("=")
        if not path:
            sys.stderr.write(f"env_tick_budget: --rows {spec}: expected NAME=FILE\n")
            return 2
        calib, ticks = load(path)
        if not ticks:
            sys.stderr.write(f"env_tick_budget: {path}: no tick rows\n")
            return 2
        if calib is None or calib[1] * 40 != calib[0]:
            sys.stderr.write(f"env_tick_budget: {path}: calibration {calib}: expected 400000 "
                             "instructions = 10000 counts\n")
            return 1
        insn, text = summary(name, ticks)
        lines += text
        worst_insn = max(worst_insn, max(insn))
        worst_stack = max(worst_stack, max(t[3] for t in ticks))
    over = []
    if a.gate_insn is not None:
        ok = worst_insn <= a.gate_insn
        lines.append(f"instructions per tick, max {worst_insn} against {a.gate_insn}: "
                     f"{'ok' if ok else 'OVER'}")
        over += [] if ok else ["instructions"]
    if a.gate_stack is not None:
        ok = worst_stack <= a.gate_stack
        lines.append(f"stack per tick, max {worst_stack} B against {a.gate_stack} B: "
                     f"{'ok' if ok else 'OVER'}")
        over += [] if ok else ["stack"]
    text = "\n".join(lines) + "\n"
    try:
        out.write_text(a.report, text, "--report")
    except ToolError as e:
        sys.stderr.write(f"env_tick_budget: {e}\n")
        return e.code
    sys.stdout.write(text)
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
