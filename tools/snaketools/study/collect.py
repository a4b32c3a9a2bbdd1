# SPDX-License-Identifier: MIT
"""The metric collectors a study names ([metrics] collect = NAME): each maps
a run's CSV to a flat dict of scalars (nested dicts become dotted keys;
lists of dicts become NAME.K.key), from snaketools.analysis.metrics (and
snaketools.sim3d.analysis for snakesim3d's CSV: collect = "sim3d")."""
from __future__ import annotations

import inspect

import numpy as np

COLLECTORS = ("analyze", "obstacle", "heading_goals", "sim3d", "none")


def sim3d_metrics(path, t0=None, t1=None):
    """A snakesim3d (or snakesim) run over [t0, t1] (default: all of it): CM
    speed and its direction, displacement along / across the mean heading,
    mean heading, and the middle link's roll turns where the CSV has them."""
    import math
    from ..sim3d import analysis as a3
    run = a3.load(path)
    t = run["t"]
    t0 = float(t[0]) if t0 is None else t0
    t1 = float(t[-1]) if t1 is None else t1
    v, d = a3.speed(run, t0, t1)
    along, across = a3.displacement_body_frame(run, t0, t1)
    out = {"speed_mps": v, "direction_deg": math.degrees(d), "along_m": along,
           "across_m": across, "mean_heading_deg": math.degrees(a3.mean_heading(run, t0, t1))}
    if "roll_mid" in run.dtype.names:
        out["roll_turns"] = a3.roll_turns(run)
    return out


def _fn(name):
    if name == "sim3d":
        return sim3d_metrics
    from ..analysis import metrics
    return {"analyze": metrics.analyze, "obstacle": metrics.obstacle_metrics,
            "heading_goals": metrics.heading_goals}.get(name)


def check_args(name, args):
    """ValueError unless args are keyword arguments of the collector."""
    fn = _fn(name)
    if fn is None:
        if args:
            raise ValueError(f"collector {name!r} takes no arguments")
        return
    ok = [p for p in inspect.signature(fn).parameters if p not in ("run", "path")]
    for k in args:
        if k not in ok:
            raise ValueError(f"{name} has no argument {k!r} (it has {', '.join(ok)})")


def flatten(obj, prefix=""):
    out = {}
    if isinstance(obj, dict):
        for k, v in obj.items():
            out.update(flatten(v, f"{prefix}{k}."))
    elif isinstance(obj, list) and obj and all(isinstance(x, dict) for x in obj):
        for i, v in enumerate(obj):
            out.update(flatten(v, f"{prefix}{i}."))
    elif isinstance(obj, np.generic):
        out[prefix[:-1]] = obj.item()          # a numpy scalar
    elif obj is None or isinstance(obj, (bool, int, float, str)):
        out[prefix[:-1]] = obj
    return out


def collect(name, args, csv_path):
    """The metrics of one run (a flat dict)."""
    fn = _fn(name)
    if fn is None:
        return {}
    if name == "sim3d":
        m = fn(csv_path, **args)
    else:
        from ..analysis import reading
        m = fn(reading.load_run(csv_path), **args)
    if isinstance(m, list):
        m = {"goal": m}
    m = flatten(m)
    m.pop("file", None)
    return m
