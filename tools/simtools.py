"""Reading, analysing and plotting snakesim runs.

One module behind three thin command-line tools:
  tools/plot_sim.py      figures of a run (Fig. 7-9 of the paper, heading, joints)
  tools/analyze_sim.py   metrics of a run (displacement, speed, heading, tracking)
  tools/compare_gaits.py shape-curve lateral undulation vs the serpenoid baseline

Input is the CSV written by `snakesim --csv` (one row per 10 ms control tick;
columns t, px, py, theta_bar, theta_ref, phi_ref_i, phi_i, x_i, y_i, theta_i,
vx_k, vy_k, s_head) and optionally the `--curve-csv` file (quadratic Bezier
segments t, seg, p0x, p0y, p1x, p1y, p2x, p2y).

Errors in the input raise SimDataError; the CLIs print it as one line on
stderr and exit with status 2.
"""
import csv
import math
import pathlib
import re
import warnings

import numpy as np

EXIT_DATA_ERROR = 2

SCENARIOS = ("lateral-undulation", "concertina", "lateral-rolling", "serpenoid")

# Windows used by the heading metrics (seconds) and the settling band (deg).
FINAL_WINDOW = 10.0
BEFORE_WINDOW = 10.0
MOVING_MEAN = 5.0
SETTLE_BAND_DEG = 5.0

CURVE_COLUMNS = ("t", "seg", "p0x", "p0y", "p1x", "p1y", "p2x", "p2y")


class SimDataError(Exception):
    """Unusable input (missing file, malformed CSV, missing columns)."""


# --------------------------------------------------------------------------
# Reading
# --------------------------------------------------------------------------

def _read_numeric_csv(path, what):
    p = pathlib.Path(path)
    if not p.exists():
        raise SimDataError(f"{path}: no such file")
    if not p.is_file():
        raise SimDataError(f"{path}: not a regular file")
    try:
        with open(p, newline="", encoding="ascii") as fh:
            header = next(csv.reader(fh), None)
    except (OSError, UnicodeDecodeError) as exc:
        raise SimDataError(f"{path}: cannot read {what}: {exc}") from None
    if not header or not any(h.strip() for h in header):
        raise SimDataError(f"{path}: empty file (no CSV header)")
    names = [h.strip() for h in header]
    bad = [n for n in names if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", n)]
    if bad:
        raise SimDataError(f"{path}: malformed CSV header (bad column name {bad[0]!r})")
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})[0]
        raise SimDataError(f"{path}: malformed CSV header (duplicate column {dup!r})")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            data = np.loadtxt(p, delimiter=",", skiprows=1, ndmin=2, dtype=float)
    except ValueError as exc:
        raise SimDataError(f"{path}: malformed CSV: {_first_bad_line(p, names, exc)}") from None
    if data.size == 0:
        data = np.empty((0, len(names)))
    if data.shape[1] != len(names):
        raise SimDataError(f"{path}: malformed CSV: {data.shape[1]} values per row "
                           f"but {len(names)} header columns")
    return names, data


def _first_bad_line(p, names, exc):
    """Say where a CSV that numpy refused goes wrong, by file line number."""
    with open(p, newline="", encoding="ascii", errors="replace") as fh:
        for lineno, row in enumerate(csv.reader(fh), start=1):
            if lineno == 1 or not row:
                continue
            if len(row) != len(names):
                return f"line {lineno}: {len(row)} values, header has {len(names)} columns"
            for name, cell in zip(names, row):
                try:
                    float(cell)
                except ValueError:
                    return f"line {lineno}, column {name}: {cell.strip()!r} is not a number"
    return " ".join(str(exc).split())


class Run:
    """One snakesim run: the columns of its CSV as float arrays."""

    def __init__(self, path, names, data):
        self.path = str(path)
        self.names = names
        self.cols = {n: data[:, i] for i, n in enumerate(names)}
        self.n = data.shape[0]

    def __contains__(self, name):
        return name in self.cols

    def __getitem__(self, name):
        return self.cols[name]

    @property
    def t(self):
        return self.cols["t"]

    @property
    def links(self):
        return self.n_joints + 1

    def series(self, prefix, first, last):
        return np.column_stack([self.cols[f"{prefix}{k}"] for k in range(first, last + 1)])

    def phi_ref(self):
        return self.series("phi_ref_", 1, self.n_joints)

    def phi(self):
        return self.series("phi_", 1, self.n_joints)

    def link_xy(self):
        n = self.links
        return self.series("x_", 1, n), self.series("y_", 1, n)

    def has_virtual(self):
        return all(f"v{c}_{k}" in self.cols for c in "xy" for k in range(self.links + 1))

    def virtual_xy(self):
        n = self.links
        return self.series("vx_", 0, n), self.series("vy_", 0, n)

    def index_at(self, time):
        """Index of the row nearest to `time`."""
        i = int(np.searchsorted(self.t, time))
        if i >= self.n:
            return self.n - 1
        if i > 0 and abs(self.t[i - 1] - time) <= abs(self.t[i] - time):
            return i - 1
        return i


def load_run(path, need_body=False):
    """Read a snakesim CSV; check the columns the tools need."""
    names, data = _read_numeric_csv(path, "run CSV")
    base = ["t", "px", "py", "theta_bar", "theta_ref"]
    missing = [c for c in base if c not in names]
    if missing:
        raise SimDataError(f"{path}: missing column(s): {', '.join(missing)}")
    nj = 0
    while f"phi_ref_{nj + 1}" in names:
        nj += 1
    if nj == 0:
        raise SimDataError(f"{path}: missing column(s): phi_ref_1 ... (joint references)")
    need = [f"phi_{k}" for k in range(1, nj + 1)]
    if need_body:
        need += [f"{c}_{k}" for c in "xy" for k in range(1, nj + 2)]
    missing = [c for c in need if c not in names]
    if missing:
        more = f" (+{len(missing) - 3} more)" if len(missing) > 3 else ""
        raise SimDataError(f"{path}: missing column(s): {', '.join(missing[:3])}{more}")
    if data.shape[0] < 2:
        raise SimDataError(f"{path}: malformed CSV: need at least 2 data rows, got {data.shape[0]}")
    run = Run(path, names, data)
    run.n_joints = nj
    required = base + [f"phi_ref_{k}" for k in range(1, nj + 1)] + need
    for c in required:
        if not np.all(np.isfinite(run[c])):
            row = int(np.argmax(~np.isfinite(run[c]))) + 2
            raise SimDataError(f"{path}: malformed CSV: non-finite {c} at line {row}")
    if np.any(np.diff(run.t) <= 0):
        row = int(np.argmax(np.diff(run.t) <= 0)) + 3
        raise SimDataError(f"{path}: malformed CSV: time t not increasing at line {row}")
    return run


class Curve:
    """Quadratic Bezier segments of the shape curve, as --curve-csv writes them."""

    def __init__(self, path, data):
        self.path = str(path)
        self.t = data[:, 0]
        self.seg = data[:, 1]
        self.p = data[:, 2:8].reshape(-1, 3, 2)   # [row, control point, xy]

    def __len__(self):
        return len(self.t)

    def times(self):
        return np.unique(self.t)

    def made_by(self, time):
        """Rows of segments made at or before `time` (growing curve)."""
        return np.nonzero(self.t <= time + 1e-9)[0]

    def frame_at(self, time):
        """Rows of the time-varying curve stored at the stored time nearest `time`."""
        ts = self.times()
        tt = ts[np.argmin(np.abs(ts - time))]
        return np.nonzero(np.abs(self.t - tt) < 1e-9)[0], tt

    def points(self, rows, samples=40):
        """Polyline through the Bezier segments `rows` (NaN between segments
        that do not join)."""
        u = np.linspace(0.0, 1.0, samples)[:, None]
        out = []
        prev_end = None
        for r in rows:
            p0, p1, p2 = self.p[r]
            if prev_end is not None and np.hypot(*(p0 - prev_end)) > 1e-6:
                out.append(np.full((1, 2), np.nan))
            out.append((1 - u) ** 2 * p0 + 2 * u * (1 - u) * p1 + u ** 2 * p2)
            prev_end = p2
        if not out:
            return np.empty((0, 2))
        return np.vstack(out)

    def degenerate_rows(self):
        """Rows of zero-length segments (P0 = P1 = P2)."""
        d = np.abs(self.p - self.p[:, :1, :]).max(axis=(1, 2))
        return np.nonzero(d < 1e-9)[0]


def load_curve(path):
    names, data = _read_numeric_csv(path, "curve CSV")
    missing = [c for c in CURVE_COLUMNS if c not in names]
    if missing:
        raise SimDataError(f"{path}: missing column(s): {', '.join(missing)}")
    idx = [names.index(c) for c in CURVE_COLUMNS]
    data = data[:, idx]
    if not np.all(np.isfinite(data)):
        row = int(np.argmax(~np.all(np.isfinite(data), axis=1))) + 2
        raise SimDataError(f"{path}: malformed CSV: non-finite value at line {row}")
    return Curve(path, data)


def default_curve_path(csv_path):
    p = str(csv_path)
    if p.endswith(".csv"):
        cand = pathlib.Path(p[:-4] + ".curve.csv")
        if cand.is_file():
            return cand
    return None


def detect_scenario(run, curve=None):
    """Which of the four snakesim scenarios made this run.

    serpenoid: no virtual snake (vx/vy all NaN or absent);
    lateral-rolling: the virtual snake's head never advances along the curve
    (s_head spans less than half a segment: the curve moves, not the snake);
    concertina: the curve has a zero-length segment (gait segment (19));
    lateral-undulation otherwise (or 'shape-curve' with no curve CSV to tell
    concertina from it)."""
    if not run.has_virtual():
        return "serpenoid"
    vx, _ = run.virtual_xy()
    if not np.any(np.isfinite(vx)):
        return "serpenoid"
    if "s_head" in run:
        sh = run["s_head"][np.isfinite(run["s_head"])]
        if sh.size and np.ptp(sh) < 0.5:
            return "lateral-rolling"
    if curve is None:
        return "shape-curve"
    if len(curve.degenerate_rows()):
        return "concertina"
    return "lateral-undulation"


# --------------------------------------------------------------------------
# Metrics
# --------------------------------------------------------------------------

def wrap(a):
    """Angle(s) to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(a, dtype=float), 2 * np.pi)


def circ_mean_near(angles, ref):
    """Circular mean of `angles`, expressed in the branch nearest `ref` (rad)."""
    angles = np.asarray(angles, dtype=float)
    m = math.atan2(float(np.mean(np.sin(angles))), float(np.mean(np.cos(angles))))
    return ref + float(wrap(m - ref))


def trailing_mean(t, x, window):
    """Mean of x over the trailing window (t - window, t] at each sample
    (over what exists at the start of the run)."""
    c = np.concatenate([[0.0], np.cumsum(x)])
    lo = np.searchsorted(t, t - window, side="right")
    hi = np.arange(1, len(t) + 1)
    return (c[hi] - c[lo]) / (hi - lo)


def heading_steps(run):
    """Times at which theta_ref changes: list of (index, t, ref_before, ref_after)."""
    ref = run["theta_ref"]
    idx = np.nonzero(np.abs(np.diff(ref)) > 1e-9)[0] + 1
    return [(int(i), float(run.t[i]), float(ref[i - 1]), float(ref[i])) for i in idx]


def _deg(x):
    return None if x is None else math.degrees(x)


def analyze(run, settle_window=MOVING_MEAN, settle_band_deg=SETTLE_BAND_DEG):
    """Metrics of one run (a dict; angles in degrees, None where undefined).

    settle_window: length (s) of the trailing moving mean of theta_bar used
    for the settling time; settle_band_deg: the band around theta_ref."""
    t, px, py = run.t, run["px"], run["py"]
    tb, ref = run["theta_bar"], run["theta_ref"]
    duration = float(t[-1] - t[0])
    dx, dy = float(px[-1] - px[0]), float(py[-1] - py[0])
    dist = math.hypot(dx, dy)
    vx, vy = np.gradient(px, t), np.gradient(py, t)
    # Forward speed: CM velocity along the heading estimate theta_bar,
    # averaged over time (trapezoid rule).
    v_fwd = vx * np.cos(tb) + vy * np.sin(tb)
    fwd = float(np.sum(0.5 * (v_fwd[1:] + v_fwd[:-1]) * np.diff(t)) / duration)
    path_len = float(np.sum(np.hypot(np.diff(px), np.diff(py))))

    m = {
        "file": run.path,
        "links": run.links,
        "ticks": run.n,
        "duration_s": duration,
        "displacement": {
            "dx_m": dx, "dy_m": dy, "distance_m": dist,
            "direction_deg": math.degrees(math.atan2(dy, dx)) if dist > 0 else None,
        },
        "forward_speed_mps": fwd,
        "net_speed_mps": dist / duration,
        "cm_path_length_m": path_len,
    }

    w = t >= t[-1] - FINAL_WINDOW
    m["final_heading"] = {
        "window_s": [float(t[w][0]), float(t[-1])],
        "mean_theta_bar_deg": _deg(circ_mean_near(tb[w], float(ref[-1]))),
        "theta_ref_deg": _deg(float(ref[-1])),
    }
    m["final_heading"]["error_deg"] = (m["final_heading"]["mean_theta_bar_deg"]
                                       - m["final_heading"]["theta_ref_deg"])

    mm = trailing_mean(t, tb, settle_window)
    band = math.radians(settle_band_deg)
    steps = heading_steps(run)
    out_steps = []
    for k, (i, ts, r0, r1) in enumerate(steps):
        j_end = steps[k + 1][0] if k + 1 < len(steps) else run.n
        before = (t >= ts - BEFORE_WINDOW) & (t < ts)
        hb = circ_mean_near(tb[before], r0) if np.any(before) else None
        err = np.abs(wrap(mm[i:j_end] - ref[i:j_end]))
        outside = np.nonzero(err > band)[0]
        if len(outside) == 0:
            settle = 0.0
        elif outside[-1] == len(err) - 1:
            settle = None                      # not settled by the end of the interval
        else:
            settle = float(t[i + outside[-1] + 1] - ts)
        out_steps.append({
            "t_s": ts, "from_deg": _deg(r0), "to_deg": _deg(r1),
            "heading_before_deg": _deg(hb),
            "before_window_s": [max(float(t[0]), ts - BEFORE_WINDOW), ts],
            "settling_time_s": settle,
        })
    m["heading_steps"] = out_steps
    first = out_steps[0] if out_steps else {}
    m["heading_before_step_deg"] = first.get("heading_before_deg")
    m["settling_time_s"] = first.get("settling_time_s")
    m["settling_window_s"] = settle_window
    m["settling_band_deg"] = settle_band_deg
    m["settling_definition"] = (f"time from the step until the trailing {settle_window:g}-s "
                                f"moving mean of theta_bar stays within "
                                f"{settle_band_deg:g} deg of theta_ref")

    e = run.phi_ref() - run.phi()
    per = np.sqrt(np.mean(e ** 2, axis=0))
    m["rms_tracking_error_deg"] = math.degrees(float(np.sqrt(np.mean(e ** 2))))
    m["rms_tracking_error_per_joint_deg"] = [math.degrees(float(x)) for x in per]
    m["max_abs_phi_deg"] = math.degrees(float(np.max(np.abs(run.phi()))))
    return m


def _fmt(x, spec, unit=""):
    if x is None:
        return "n/a"
    return f"{x:{spec}}{unit}"


def format_metrics(m):
    d = m["displacement"]
    lines = [
        f"file                  {m['file']}",
        f"links, ticks          {m['links']}, {m['ticks']}",
        f"duration              {m['duration_s']:.2f} s",
        f"CM displacement       dx {d['dx_m']:+.3f} m, dy {d['dy_m']:+.3f} m, "
        f"distance {d['distance_m']:.3f} m, direction {_fmt(d['direction_deg'], '+.1f', ' deg')}",
        f"forward speed         {m['forward_speed_mps']:.4f} m/s "
        f"(CM velocity along theta_bar, mean over the run)",
        f"net speed             {m['net_speed_mps']:.4f} m/s (distance / duration)",
    ]
    fh = m["final_heading"]
    lines.append(f"final heading         {fh['mean_theta_bar_deg']:+.1f} deg "
                 f"(mean theta_bar over t = {fh['window_s'][0]:.1f}..{fh['window_s'][1]:.1f} s; "
                 f"theta_ref {fh['theta_ref_deg']:+.1f} deg)")
    if not m["heading_steps"]:
        lines.append("heading steps         none (constant theta_ref)")
    for s in m["heading_steps"]:
        lines.append(f"heading step          t = {s['t_s']:.2f} s: {s['from_deg']:+.1f} -> "
                     f"{s['to_deg']:+.1f} deg; before {_fmt(s['heading_before_deg'], '+.1f', ' deg')} "
                     f"(mean over {s['before_window_s'][0]:.1f}..{s['before_window_s'][1]:.1f} s); "
                     f"settling {_fmt(s['settling_time_s'], '.2f', ' s') if s['settling_time_s'] is not None else 'not settled'}"
                     f" ({m['settling_window_s']:g}-s mean within {m['settling_band_deg']:g} deg)")
    lines.append(f"RMS tracking error    {m['rms_tracking_error_deg']:.2f} deg "
                 f"(phi_ref - phi, all joints and ticks)")
    lines.append(f"max |phi|             {m['max_abs_phi_deg']:.1f} deg")
    return "\n".join(lines)


# --------------------------------------------------------------------------
# Figures
# --------------------------------------------------------------------------

def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _nice_step(x):
    for s in (0.5, 1, 2, 5, 10, 15, 20, 30, 60, 120, 300):
        if s >= x:
            return float(s)
    return float(math.ceil(x / 600.0) * 600.0)


def _spatial(ax, title):
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, alpha=0.3)
    ax.set_title(title)


def _body(run, i):
    x, y = run.link_xy()
    return x[i], y[i]


def _snapshot_times(run, every):
    t0, t1 = float(run.t[0]), float(run.t[-1])
    if every is None:
        every = _nice_step((t1 - t0) / 8.0)
    dt = float(run.t[1] - run.t[0])
    # Up to the end of the last tick (a 70-s run's last row is at 69.99 s).
    ts = np.arange(math.ceil(t0 / every) * every, t1 + dt + 1e-9, every)
    return ts, every


_FIG_REF = {"lateral-undulation": ("Fig. 7(b)", "Fig. 7(c)", "Fig. 7(d)"),
            "concertina": ("Fig. 8(a)", "Fig. 7(c)", "Fig. 8(b)"),
            "serpenoid": ("", "", "Remarks 1-2 baseline")}


def _cf(label_scenario, k):
    ref = _FIG_REF.get(label_scenario, ("Fig. 7(b)", "Fig. 7(c)", "Fig. 7(d), 8(b)"))[k]
    return f" (cf. {ref})" if ref.startswith("Fig") else (f" ({ref})" if ref else "")


def plot_shape_curve(run, curve, times, path, label, scenario=None):
    """Fig. 7(b): the shape curve made by the end of the run, with the virtual
    snake at the chosen times."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(9, 6.5))
    if curve is not None and len(curve):
        pts = curve.points(curve.made_by(run.t[-1]))
        ax.plot(pts[:, 0], pts[:, 1], "-", color="0.3", lw=1.2,
                label=f"shape curve at t = {run.t[-1]:.0f} s")
        scp = np.vstack([curve.p[:, 0, :], curve.p[-1:, 2, :]])
        ax.plot(scp[:, 0], scp[:, 1], "o", ms=3.5, color="0.3", mfc="white",
                label="shape control points")
    else:
        vx, vy = run.virtual_xy()
        ax.plot(vx[:, -1], vy[:, -1], "-", color="0.3", lw=1.2,
                label="path of the virtual head (no curve CSV)")
    vx, vy = run.virtual_xy()
    colors = plt.cm.plasma(np.linspace(0.05, 0.8, max(len(times), 1)))
    for c, tt in zip(colors, times):
        i = run.index_at(tt)
        ax.plot(vx[i], vy[i], "-o", color=c, lw=2.5, ms=3.5,
                label=f"virtual snake at t = {run.t[i]:.0f} s")
        ax.plot(vx[i, -1], vy[i, -1], "^", color=c, ms=9, mec="k")
    ax.plot([], [], "^", color="0.6", mec="k", ms=9, label="virtual head")
    _spatial(ax, f"{label}: shape curve and virtual snake{_cf(scenario, 0)}\n"
                 f"curve coordinates (the curve's own global frame)")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def plot_closeup(run, curve, time, path, label, scenario=None):
    """Fig. 7(c): the virtual snake at one time on the curve, with the
    SCPs and the Bezier intermediate points near it."""
    plt = _plt()
    vx, vy = run.virtual_xy()
    i = run.index_at(time)
    bx, by = vx[i], vy[i]
    ok = np.isfinite(bx) & np.isfinite(by)
    pad = 0.25
    lo = np.array([np.min(bx[ok]), np.min(by[ok])]) - pad
    hi = np.array([np.max(bx[ok]), np.max(by[ok])]) + pad
    w, h = hi - lo
    fig, ax = plt.subplots(figsize=(11.5, float(np.clip(8.5 * h / w + 1.2, 3.5, 9.0))))
    if curve is not None and len(curve):
        rows = curve.made_by(run.t[i])
        near = [r for r in rows if np.any(np.all((curve.p[r] >= lo - 1.0) & (curve.p[r] <= hi + 1.0), axis=1))]
        pts = curve.points(near, samples=80)
        ax.plot(pts[:, 0], pts[:, 1], "-", color="0.35", lw=1.5,
                label=f"shape curve at t = {run.t[i]:.0f} s")
        for k, r in enumerate(near):
            p = curve.p[r]
            ax.plot(p[:, 0], p[:, 1], ":", color="tab:green", lw=1,
                    label="Bezier control polygon" if k == 0 else None)
            ax.plot(p[1, 0], p[1, 1], "x", color="tab:green", ms=7,
                    label="intermediate point P(i,i+1)" if k == 0 else None)
            ax.plot(p[[0, 2], 0], p[[0, 2], 1], "s", color="tab:blue", ms=6, mfc="white",
                    label="shape control points" if k == 0 else None)
    ax.plot(bx, by, "-", color="tab:red", lw=4, alpha=0.8, solid_capstyle="round",
            label=f"virtual snake links ({run.links} x "
                  f"{np.nanmedian(np.hypot(np.diff(bx), np.diff(by))):.2f} m)")
    ax.plot(bx[1:-1], by[1:-1], "o", color="k", ms=5, label="virtual joints")
    ax.plot(bx[-1], by[-1], "^", color="tab:red", mec="k", ms=11, label="head end")
    ax.plot(bx[0], by[0], "v", color="tab:red", mec="k", ms=9, label="tail end")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    _spatial(ax, f"{label}: close-up of the virtual snake at t = {run.t[i]:.0f} s"
                 f"{_cf(scenario, 1)}")
    ax.set_aspect("equal", adjustable="box")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def plot_motion(run, path, label, every=None, scenario=None):
    """Fig. 7(d) / 8(b): CM trajectory and body snapshots."""
    plt = _plt()
    ts, every = _snapshot_times(run, every)
    fig, ax = plt.subplots(figsize=(10, 6.5))
    cmap = plt.cm.viridis
    norm = plt.Normalize(float(run.t[0]), float(run.t[-1]))
    for k, tt in enumerate(ts):
        i = run.index_at(tt)
        x, y = _body(run, i)
        c = cmap(norm(run.t[i]))
        ax.plot(x, y, "-", color=c, lw=2, marker="o", ms=2.5,
                label=f"body (link centres) every {every:g} s" if k == 0 else None)
        ax.plot(x[-1], y[-1], "o", color=c, mec="k", ms=7,
                label="head (link N)" if k == 0 else None)
        ax.annotate(f"{run.t[i]:.0f} s", (x[-1], y[-1]), textcoords="offset points",
                    xytext=(4, 4), fontsize=7, color="0.25")
    ax.plot(run["px"], run["py"], "-", color="tab:red", lw=1.2, label="centre of mass")
    ax.plot(run["px"][0], run["py"][0], "s", color="tab:red", ms=6, label="CM at start")
    for (i, tstep, r0, r1) in heading_steps(run):
        ax.plot(run["px"][i], run["py"][i], "*", color="tab:orange", ms=14, mec="k",
                label=f"theta_ref {math.degrees(r0):.0f} -> {math.degrees(r1):.0f} deg "
                      f"at t = {tstep:.0f} s")
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, label="t (s)", shrink=0.8)
    _spatial(ax, f"{label}: motion of the robot{_cf(scenario, 2)}\n"
                 f"world coordinates; link 1 = tail, link N = head")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def _joint_points(run, i):
    """Joint positions of the robot at row i: joint k (1..N-1) is the front end
    of link k (link centres are 2l apart, rigid)."""
    x, y = run.link_xy()
    th = run.series("theta_", 1, run.links)[i] if "theta_1" in run else None
    if th is None:
        return 0.5 * (x[i, :-1] + x[i, 1:]), 0.5 * (y[i, :-1] + y[i, 1:])
    half = 0.5 * float(np.hypot(x[0, 1] - x[0, 0], y[0, 1] - y[0, 0]))
    return x[i, :-1] + half * np.cos(th[:-1]), y[i, :-1] + half * np.sin(th[:-1])


def plot_rolling(run, curve, path, label, count=8):
    """Fig. 9: the time-varying curve at several times over the last 8 s
    (left) and the robot's body at the same times, with the reference shape
    (the virtual snake, placed on the robot's middle joint) (right)."""
    plt = _plt()
    t1 = float(run.t[-1]) + float(run.t[1] - run.t[0])
    span = min(8.0, t1 - float(run.t[0]))
    ts = t1 - span + span * np.arange(1, count + 1) / count
    cmap = plt.cm.coolwarm
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(14, 6))
    colors = cmap(np.linspace(0, 1, count))
    vx, vy = run.virtual_xy()
    mid = run.n_joints // 2 + (run.n_joints % 2)     # joint 5 of 9
    for c, tt in zip(colors, ts):
        i = run.index_at(tt)
        if curve is not None and len(curve):
            rows, tc = curve.frame_at(run.t[i])
            pts = curve.points(rows)
            a0.plot(pts[:, 0], pts[:, 1], "-", color=c, lw=1.8, label=f"t = {tc:.1f} s")
            scp = np.vstack([curve.p[rows, 0, :], curve.p[rows[-1:], 2, :]])
            a0.plot(scp[:, 0], scp[:, 1], "o", color=c, ms=5, mec="k")
        else:
            a0.plot(vx[i], vy[i], "-", color=c, lw=1.8, label=f"t = {run.t[i]:.1f} s")
        x, y = _body(run, i)
        a1.plot(x, y, "-o", color=c, lw=2.2, ms=3)
        a1.plot(x[-1], y[-1], "^", color=c, mec="k", ms=9)
        jx, jy = _joint_points(run, i)
        if np.all(np.isfinite(vx[i])):
            a1.plot(vx[i] - vx[i, mid] + jx[mid - 1], vy[i] - vy[i, mid] + jy[mid - 1],
                    ":", color=c, lw=1.3)
    a0.plot([], [], "o", color="0.6", mec="k", label="shape control points")
    a1.plot([], [], "-o", color="0.5", lw=2.2, ms=3, label="robot body (link centres)")
    a1.plot([], [], ":", color="0.5", lw=1.3,
            label=f"reference shape (virtual snake, placed at joint {mid})")
    a1.plot([], [], "^", color="0.6", mec="k", ms=9, label="head (link N)")
    a1.plot(run["px"], run["py"], "-", color="k", lw=1.5, label="centre of mass (whole run)")
    _spatial(a0, f"{label}: time-varying shape curve (21)-(22)\ncurve coordinates")
    _spatial(a1, "robot body at the same times (colours as left)\nworld coordinates")
    a0.legend(fontsize=7, loc="upper center", ncol=3)
    a1.legend(fontsize=7, loc="upper center", ncol=2)
    fig.tight_layout()
    # Same y scale in both panels, from the data, with room for the legends.
    ys = np.concatenate([np.concatenate([ln.get_ydata() for ln in a.get_lines()
                                         if len(ln.get_ydata())]) for a in (a0, a1)])
    ys = ys[np.isfinite(ys)]
    lo, hi = float(ys.min()), float(ys.max())
    pad = 0.1 * (hi - lo) + 0.02
    for a in (a0, a1):
        xs = np.concatenate([ln.get_xdata() for ln in a.get_lines() if len(ln.get_xdata())])
        xs = xs[np.isfinite(xs)]
        a.set_xlim(xs.min() - 0.05, xs.max() + 0.05)
        a.set_ylim(lo - pad, hi + pad + 0.45 * (hi - lo))
        a.set_aspect("equal", adjustable="box")
    fig.suptitle("Planar lateral rolling (cf. Fig. 9)")
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def plot_heading(run, path, label, metrics=None):
    plt = _plt()
    t = run.t
    tb, ref = np.degrees(run["theta_bar"]), np.degrees(run["theta_ref"])
    mm = np.degrees(trailing_mean(t, run["theta_bar"], MOVING_MEAN))
    fig, ax = plt.subplots(figsize=(10, 4.5))
    ax.plot(t, tb, "-", color="tab:blue", lw=0.7, alpha=0.6, label="theta_bar (mean link angle)")
    ax.plot(t, mm, "-", color="tab:blue", lw=2, label=f"theta_bar, trailing {MOVING_MEAN:g}-s mean")
    ax.plot(t, ref, "--", color="k", lw=1.5, label="theta_ref")
    ax.fill_between(t, ref - SETTLE_BAND_DEG, ref + SETTLE_BAND_DEG, color="0.5", alpha=0.15,
                    label=f"theta_ref +/- {SETTLE_BAND_DEG:g} deg")
    if metrics:
        for s in metrics["heading_steps"]:
            if s["settling_time_s"] is not None:
                ts = s["t_s"] + s["settling_time_s"]
                ax.axvline(ts, color="tab:green", lw=1, ls=":")
                right = ts > t[0] + 0.7 * (t[-1] - t[0])
                ax.annotate(f"settled {s['settling_time_s']:.1f} s after the step",
                            (ts, s["to_deg"]), textcoords="offset points",
                            xytext=(-5 if right else 5, -25), ha="right" if right else "left",
                            fontsize=8, color="tab:green")
            else:
                ax.annotate(f"not settled after the step at {s['t_s']:.0f} s",
                            (s["t_s"], s["to_deg"]), textcoords="offset points",
                            xytext=(5, 8), fontsize=8, color="tab:red")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("heading (deg)")
    ax.set_title(f"{label}: heading theta_bar and reference")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def plot_joints(run, path, label, joints=None, zoom=10.0):
    """phi_ref_i and phi_i for a few joints: the whole run (left) and a
    close-up (right)."""
    plt = _plt()
    nj = run.n_joints
    if joints is None:
        joints = sorted({1, (nj + 1) // 2, nj})
    t = run.t
    pr, ph = np.degrees(run.phi_ref()), np.degrees(run.phi())
    t1 = float(t[-1])
    z0 = max(float(t[0]), t1 - zoom)
    fig, axes = plt.subplots(len(joints), 2, figsize=(12, 2.3 * len(joints) + 0.8),
                             sharex="col", squeeze=False,
                             gridspec_kw={"width_ratios": [2, 1]})
    zm = t >= z0
    for r, j in enumerate(joints):
        for c, sel in enumerate((slice(None), zm)):
            ax = axes[r, c]
            ax.plot(t[sel], pr[sel, j - 1], "--", color="k", lw=1, label="phi_ref")
            ax.plot(t[sel], ph[sel, j - 1], "-", color="tab:red", lw=1, alpha=0.8, label="phi")
            ax.grid(True, alpha=0.3)
            if c == 0:
                where = " (tail)" if j == 1 else (" (head)" if j == nj else "")
                ax.set_ylabel(f"joint {j}{where}\n(deg)")
        rms = math.degrees(float(np.sqrt(np.mean(np.radians(pr[:, j - 1] - ph[:, j - 1]) ** 2))))
        axes[r, 0].text(0.01, 0.92, f"RMS error {rms:.2f} deg", transform=axes[r, 0].transAxes,
                        fontsize=8, va="top", bbox=dict(fc="white", alpha=0.7, lw=0))
    axes[0, 0].legend(loc="upper right", fontsize=8)
    axes[0, 0].set_title(f"{label}: joint references and measured angles")
    axes[0, 1].set_title(f"last {t1 - z0:.0f} s")
    axes[-1, 0].set_xlabel("t (s)")
    axes[-1, 1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def figures_for(scenario):
    if scenario == "serpenoid":
        return ["motion", "heading", "joints"]
    if scenario == "lateral-rolling":
        return ["rolling", "joints"]
    return ["shape_curve", "closeup", "motion", "heading", "joints"]


def make_figures(run, curve, out_dir, scenario, times=None, closeup=None, every=None,
                 stem=None):
    """Write the scenario's figures under out_dir; return their paths."""
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    stem = stem or pathlib.Path(run.path).name.removesuffix(".csv")
    label = stem if scenario in stem else f"{stem} ({scenario})"
    t0, t1 = float(run.t[0]), float(run.t[-1])
    if times is None:
        times = [x for x in (10.0, 30.0, 65.0) if t0 <= x <= t1] or \
                [t0 + f * (t1 - t0) for f in (1 / 7, 3 / 7, 6.5 / 7)]
    for x in times:
        if not t0 - 1e-9 <= x <= t1 + 1e-9:
            raise SimDataError(f"--times: {x:g} s is outside the run ({t0:g}..{t1:g} s)")
    if closeup is None:
        closeup = times[1] if len(times) > 1 else times[0]
    elif not t0 - 1e-9 <= closeup <= t1 + 1e-9:
        raise SimDataError(f"--closeup: {closeup:g} s is outside the run ({t0:g}..{t1:g} s)")
    metrics = analyze(run)
    written = []
    for fig in figures_for(scenario):
        p = out / f"{stem}_{fig}.png"
        if fig == "shape_curve":
            plot_shape_curve(run, curve, times, p, label, scenario)
        elif fig == "closeup":
            plot_closeup(run, curve, closeup, p, label, scenario)
        elif fig == "motion":
            plot_motion(run, p, label, every, scenario)
        elif fig == "rolling":
            plot_rolling(run, curve, p, label)
        elif fig == "heading":
            plot_heading(run, p, label, metrics)
        elif fig == "joints":
            plot_joints(run, p, label)
        written.append(p)
    return written
