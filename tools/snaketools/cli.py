# SPDX-License-Identifier: MIT
"""The one command of the snake robot's Python tools: `snaketools SUBCOMMAND`.

COMMANDS maps each subcommand to the module that does its job and a one-line
summary; `snaketools --help` lists them without importing any module, and
`snaketools SUB ARGS...` imports SUB's module and hands ARGS to its main().
Every such module has build_parser(prog) (its argparse parser; used by
`SUB --help` and by tests/tools/test_snaketools_help.py) and main(argv, prog).

`snake-monitor` is the one other console command: an alias of
`snaketools monitor` (tools/pyproject.toml).
"""
from __future__ import annotations

import argparse
import importlib
import sys

from .common import exits

# name: (module, one-line summary). Summaries are whole sentences.
COMMANDS = {
    "monitor": ("snaketools.can.monitor",
                "Bus monitor of the joint-reference protocol, live on SocketCAN or on a recording."),
    "bridge": ("snaketools.can.bridge",
               "Fault-injecting bridge between two SocketCAN interfaces (drop, duplicate, delay)."),
    "bus-budget": ("snaketools.can.budget",
                   "Frames/s and bus load of the closed-loop protocol, computed or from a candump log."),
    "plot": ("snaketools.analysis.figures",
             "Figures of a snakesim run (the paper's Fig. 7-9, heading and joint tracking)."),
    "analyze": ("snaketools.analysis.metrics",
                "Metrics of a snakesim run: displacement, speeds, final heading, settling, tracking."),
    "compare": ("snaketools.analysis.compare",
                "Shape-curve lateral undulation against the serpenoid baseline, as a markdown table."),
    "turning": ("snaketools.analysis.turning",
                "Directional-control tables and figure of docs/directional-control.md, from snakesim runs."),
    "env-plot": ("snaketools.analysis.envplot",
                 "Pictures of runs among obstacles: field, contacts, contact force, animated GIF."),
    "ref-step": ("snaketools.analysis.ref_step",
                 "Largest joint-reference step per tick of every scenario, lead-in and paper start."),
    "env-goals": ("snaketools.analysis.env_goals",
                  "The obstacle evaluation's goals, met or MISSED, from make compare-env's results files."),
    "pose-error": ("snaketools.analysis.pose_error",
                   "Body pose estimator against the simulator's truth, flat ground and peg fields."),
    "study": ("snaketools.study.cli",
              "Run a study file (a sweep of program runs) on Dask; rows in a store, summary tables and plots."),
    "tune": ("snaketools.study.tune",
             "Tune named options with Optuna over training seeds; report held-out seeds apart."),
    "m4f-budget": ("snaketools.target.budget",
                   "Flash, RAM, stack and per-tick cycles of the firmware on the emulated Cortex-M4F."),
    "m4f-stack": ("snaketools.target.stack",
                  "Worst-case stack depth of an M4F image from its call graph and -fstack-usage files."),
    "m4f-profile": ("snaketools.target.profile",
                    "Per-function instruction profile of an M4F image's tick under QEMU (the demo, the adaptive image)."),
    "fw-coverage": ("snaketools.fwcov",
                    "Branch-coverage gate of the firmware libraries: a figure, or every branch left named."),
    "sim3d-plot": ("snaketools.sim3d.plot",
                   "Figures (and an animated GIF) of a snakesim3d run."),
    "sim3d-render": ("snaketools.sim3d.render",
                     "An animated GIF of a snakesim3d run drawn by MuJoCo's offscreen renderer."),
    "sim3d-bench": ("snaketools.sim3d.bench",
                    "make bench-sim3d: snakesim3d's step cost beside a bare MuJoCo capsule chain."),
    "sim3d-settings": ("snaketools.sim3d.settings",
                       "The MuJoCo settings study of snakesim3d: the checks, gait speeds and step cost."),
    "sim3d-steer": ("snaketools.sim3d.steer",
                    "Steering the 3-D gaits: rolling turn rate vs the cone slope, heading schedules."),
    "sim3d-report": ("snaketools.sim3d.report",
                     "The 3-D checks as a markdown table, from the CSVs make sim3d wrote."),
}


# The optional groups of tools/pyproject.toml by the modules they provide.
GROUP_OF_MODULE = {"can": ("can", "cantools"), "sim3d": ("mujoco",),
                   "study": ("dask", "distributed", "optuna", "rich")}


class ToolParser(argparse.ArgumentParser):
    """The parser of every subcommand: the description keeps its layout
    (lists, usage examples) and a usage error is one line on stderr with
    exit status 2."""

    def __init__(self, *args, **kw):
        kw.setdefault("formatter_class", argparse.RawDescriptionHelpFormatter)
        super().__init__(*args, **kw)

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message} (see --help)\n")
        sys.exit(exits.ARGS)


def describe(doc):
    """A module docstring as a parser description: the whole text, without
    the trailing blank lines (argparse prints the usage line itself)."""
    return (doc or "").strip()


def _top_parser():
    width = max(len(n) for n in COMMANDS)
    lines = [f"  {n:<{width}}  {s}" for n, (_, s) in COMMANDS.items()]
    ap = argparse.ArgumentParser(
        prog="snaketools", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="The snake robot's Python tools: one subcommand per job.",
        epilog="subcommands:\n" + "\n".join(lines) + "\n\n"
               "`snaketools SUBCOMMAND --help` describes a subcommand and its options. "
               "`snake-monitor` is an alias of `snaketools monitor`.")
    ap.add_argument("command", metavar="SUBCOMMAND", choices=list(COMMANDS),
                    help="one of the subcommands listed below.")
    ap.add_argument("args", nargs=argparse.REMAINDER, metavar="ARGS",
                    help="the subcommand's own arguments.")
    return ap


def load(name):
    """The module of subcommand `name`."""
    return importlib.import_module(COMMANDS[name][0])


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    ap = _top_parser()
    if not argv:
        ap.print_help(sys.stderr)
        return exits.ARGS
    a = ap.parse_args(argv)
    prog = f"snaketools {a.command}"
    try:
        module = load(a.command)
    except ModuleNotFoundError as exc:      # an optional group not installed
        group = next((g for g, mods in GROUP_OF_MODULE.items() if exc.name in mods), None)
        hint = f" (the {group} group: make build/venv/.stamp-{group})" if group else ""
        sys.stderr.write(f"{prog}: error: Python module {exc.name} is not installed{hint}\n")
        return exits.ARGS
    return run(module.main, a.args, prog)


def run(entry, args, prog):
    """entry(args, prog=prog) under the one error convention of the tools:
    an expected failure is one line `PROG: what went wrong` on stderr and
    the exit code of docs/exit-codes.md (common/exits.py): a ToolError its
    own code, an input file that cannot be read (missing, a folder, not
    readable: an OSError naming the file) or is binary (not UTF-8 text)
    ARGS, an interruption INTERRUPTED. Any other exception is a bug and
    surfaces with its traceback."""
    try:
        rc = entry(args, prog=prog)
    except exits.ToolError as exc:
        return _fail(prog, str(exc), exc.code)
    except UnicodeDecodeError as exc:
        return _fail(prog, f"an input is not text ({exc.reason} at byte {exc.start})", exits.ARGS)
    except OSError as exc:
        if exc.filename is None:
            raise
        return _fail(prog, f"{exc.filename}: {exc.strerror or exc}", exits.ARGS)
    except KeyboardInterrupt:
        return _fail(prog, "interrupted", exits.INTERRUPTED)
    return rc if rc is not None else exits.DONE


def _fail(prog, message, code):
    try:
        sys.stdout.flush()
    except OSError:
        pass
    sys.stderr.write(f"{prog}: {' '.join(message.split())}\n")
    return code


if __name__ == "__main__":
    sys.exit(main())
