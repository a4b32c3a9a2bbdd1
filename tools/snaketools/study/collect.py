"""The metric collectors a study names ([metrics] collect = NAME): each maps
a run's CSV to a flat dict of scalars (nested dicts become dotted keys;
lists of dicts become NAME.K.key), from snaketools.analysis.metrics."""
from __future__ import annotations

import inspect

import numpy as np

COLLECTORS = ("analyze", "obstacle", "heading_goals", "none")


def _fn(name):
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
    ok = [p for p in inspect.signature(fn).parameters if p != "run"]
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
    from ..analysis import reading
    m = fn(reading.load_run(csv_path), **args)
    if isinstance(m, list):
        m = {"goal": m}
    m = flatten(m)
    m.pop("file", None)
    return m
