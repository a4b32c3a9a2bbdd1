# SPDX-License-Identifier: MIT
"""Metrics of snakesim3d (and snakesim) CSV runs.

Every function takes the structured array returned by load(); columns are
those of the CSV header (snakesim3d: t, px, py, pz, heading, x_i, y_i, z_i,
yaw_ref_i, pitch_ref_i, yaw_i, pitch_i, roll_mid; snakesim: t, px, py,
theta_bar, ...).
"""
import math

import io

import numpy as np


def load(path):
    """A snakesim3d CSV as a structured array; ToolError (one line, exit 2)
    for a missing, empty, binary or malformed file."""
    from snaketools.common.exits import ToolError
    import warnings
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except UnicodeDecodeError:
        raise ToolError(f"{path}: not a CSV (binary data)") from None
    if not text.strip():
        raise ToolError(f"{path}: empty file, not a snakesim3d CSV")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            run = np.genfromtxt(io.StringIO(text), delimiter=",", names=True)
        except ValueError as exc:
            raise ToolError(f"{path}: not a snakesim3d CSV ({exc})") from None
    if run.dtype.names is None or "t" not in run.dtype.names or run.ndim != 1 or run.size < 2:
        raise ToolError(f"{path}: not a snakesim3d CSV (a header with t and two rows at least)")
    return run


def heading_of(run):
    return run["heading"] if "heading" in run.dtype.names else run["theta_bar"]


def n_links(run):
    k = 0
    while "x_%d" % (k + 1) in run.dtype.names:
        k += 1
    return k


def window(run, t0, t1):
    t = run["t"]
    return int(np.searchsorted(t, t0)), int(np.searchsorted(t, t1, side="right") - 1)


def speed(run, t0, t1):
    """Mean speed of the centre of mass (m/s) and its direction (rad) over [t0, t1]."""
    i0, i1 = window(run, t0, t1)
    dx = run["px"][i1] - run["px"][i0]
    dy = run["py"][i1] - run["py"][i0]
    dt = run["t"][i1] - run["t"][i0]
    return math.hypot(dx, dy) / dt, math.atan2(dy, dx)


def mean_heading(run, t0, t1):
    i0, i1 = window(run, t0, t1)
    return float(np.mean(heading_of(run)[i0:i1 + 1]))


def displacement_body_frame(run, t0, t1):
    """CM displacement over [t0, t1] split along / across the mean heading."""
    i0, i1 = window(run, t0, t1)
    d = np.array([run["px"][i1] - run["px"][i0], run["py"][i1] - run["py"][i0]])
    h = mean_heading(run, t0, t1)
    along = d @ np.array([math.cos(h), math.sin(h)])
    across = d @ np.array([-math.sin(h), math.cos(h)])
    return along, across


def roll_turns(run):
    """Turns of the middle link about its own axis over the run."""
    r = np.unwrap(run["roll_mid"])
    return (r[-1] - r[0]) / (2.0 * math.pi)


def dominant_period(signal, dt):
    """The period (s) of the strongest non-zero frequency of a signal."""
    x = np.asarray(signal, dtype=float)
    x = x - x.mean()
    spec = np.abs(np.fft.rfft(x * np.hanning(len(x))))
    f = np.fft.rfftfreq(len(x), dt)
    k = 1 + int(np.argmax(spec[1:]))
    # refine the peak with a parabola through its neighbours
    if 1 < k < len(spec) - 1:
        a, b, c = spec[k - 1], spec[k], spec[k + 1]
        k = k + 0.5 * (a - c) / (a - 2 * b + c)
    return 1.0 / (k * (f[1] - f[0]))


def tread_perimeter(a, b):
    """Ramanujan's perimeter of an ellipse with semi-axes a, b: the distance a
    no-slip sidewinder moves per cycle in the virtual tread model (Hatton and
    Choset, 2010)."""
    return math.pi * (3 * (a + b) - math.sqrt((3 * a + b) * (a + 3 * b)))


def sidewinding_summary(run, t0, link_length=0.2):
    """Speed, period, distance per cycle (m and body lengths) after t0."""
    i0, _ = window(run, t0, run["t"][-1])
    dt = float(run["t"][1] - run["t"][0])
    n = n_links(run)
    j = max(1, n // 2)
    period = dominant_period(run["yaw_ref_%d" % j][i0:], dt)
    v, direction = speed(run, t0, run["t"][-1])
    body = n * link_length
    return {"speed": v, "direction": direction, "period": period,
            "per_cycle": v * period, "body_lengths_per_cycle": v * period / body}


def heading_at(run, t):
    """The heading (rad) of the row nearest to time t."""
    return float(heading_of(run)[int(np.argmin(np.abs(run["t"] - t)))])


def turn_rate(run, t0, t1):
    """Mean turning rate (rad/s) of the heading from t0 to t1."""
    return (heading_at(run, t1) - heading_at(run, t0)) / (t1 - t0)


def steer_linearity(inputs, rates):
    """Turning rates against a steering input: the rate at input 0 (the
    drift), each input's gain (rate - drift) / input, the mean gain and the
    largest relative deviation of a gain from it; monotone if the rates
    strictly grow (or strictly fall) with the input."""
    pairs = sorted(zip(inputs, rates))
    xs = [p[0] for p in pairs]
    ys = [p[1] for p in pairs]
    if 0.0 not in xs:
        raise ValueError("the inputs need 0 (the drift)")
    drift = ys[xs.index(0.0)]
    gains = [(y - drift) / x for x, y in pairs if x != 0.0]
    mean = sum(gains) / len(gains)
    dev = max(abs(g / mean - 1.0) for g in gains)
    steps = np.diff(ys)
    monotone = bool(np.all(steps > 0) or np.all(steps < 0))
    return {"drift": drift, "gains": gains, "gain": mean, "max_dev": dev, "monotone": monotone}


def schedule_errors(run, steps, settle):
    """For each (t_from, t_to, ref_rad) of a heading schedule: the mean and
    the largest |heading - ref| (rad) over the last `settle` s before t_to."""
    out = []
    for t_from, t_to, ref in steps:
        i0, i1 = window(run, max(t_from, t_to - settle), t_to)
        e = heading_of(run)[i0:i1 + 1] - ref
        e = (e + math.pi) % (2.0 * math.pi) - math.pi
        out.append({"from": t_from, "to": t_to, "ref": ref,
                    "mean": float(np.mean(e)), "max": float(np.max(np.abs(e)))})
    return out
