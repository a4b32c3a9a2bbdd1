# SPDX-License-Identifier: MIT
"""The summary of a study's rows: group-by tables (success counts, Wilson
intervals, means +- sd, extremes), pivot tables, plots and checks, as the
study file's [summary] and [[check]] say (docs/studies.md)."""
from __future__ import annotations

import math

import numpy as np

from ..common import out as atomic

Z95 = 1.959963984540054


def wilson(k, n, z=Z95):
    """The Wilson score interval (lo, hi) of k successes in n trials (95 %)."""
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def _values(rows, metric, scale=1.0):
    out = []
    for r in rows:
        v = r.get(metric)
        if isinstance(v, bool):
            v = float(v)
        out.append(None if v is None else float(v) * scale)
    return out


def _fmt(x, spec, none="n/a"):
    return none if x is None else format(x, spec)


def _circ(deg, spec, sd_spec, none):
    """Circular mean +- circular sd (sqrt(-2 ln R)) of angles in degrees, (n)."""
    if not deg:
        return f"{none} ({0})"
    a = np.radians(np.asarray(deg, float))
    c, s = float(np.mean(np.cos(a))), float(np.mean(np.sin(a)))
    r = min(1.0, math.hypot(c, s))
    sd = math.degrees(math.sqrt(-2.0 * math.log(r))) if r > 0 else float("inf")
    return f"{_fmt(math.degrees(math.atan2(s, c)), spec, none)} +- {_fmt(sd, sd_spec, none)} ({len(deg)})"


def aggregate(rows, col):
    """One table cell: col = {agg, metric, format, sd_format, scale}."""
    agg, spec, none = col["agg"], col.get("format", ".3g"), col.get("none", "n/a")
    if agg == "n":
        return str(len(rows))
    vals = _values(rows, col["metric"], col.get("scale", 1.0))
    if agg in ("count", "wilson"):
        k, n = sum(1 for v in vals if v), len(vals)
        if agg == "count":
            return f"{k}/{n}"
        lo, hi = wilson(k, n)
        return f"{k}/{n} [{lo:.2f}, {hi:.2f}]"
    got = [v for v in vals if v is not None]
    if agg == "max":
        return _fmt(max((v or 0.0) for v in vals) if vals else None, spec, none)
    if agg == "min":
        return _fmt(min(got) if got else None, spec, none)
    if agg == "max_abs":
        return _fmt(max(got, key=abs) if got else None, spec, none)
    if agg == "circ_mean_sd":
        return _circ(got, spec, col.get("sd_format", spec.replace("+", "")), none)
    if agg == "median":
        return _fmt(float(np.median(got)) if got else None, spec, none)
    mean = float(np.mean(got)) if got else None
    if agg == "mean":
        return _fmt(mean, spec, none)
    if agg == "mean_n":
        return f"{_fmt(mean, spec, none)} ({len(got)})"
    sd_spec = col.get("sd_format", spec.replace("+", ""))
    sd = float(np.std(got)) if got else None
    return f"{_fmt(mean, spec, none)} +- {_fmt(sd, sd_spec, none)}"


def _where(rows, where):
    if not where:
        return rows
    return [r for r in rows if all(r.get(k) == v for k, v in where.items())]


def _groups(rows, by):
    out = {}
    for r in rows:
        if all(b in r for b in by):
            out.setdefault(tuple(r[b] for b in by), []).append(r)
    return out


def _cell(v):
    return v if isinstance(v, str) else format(v, "g") if isinstance(v, float) else str(v)


def table(rows, t):
    by = t.get("group_by", ["case"])
    labels = t.get("group_labels", ["configuration" if b == "case" else b for b in by])
    cols = t["columns"]
    lines = ["| " + " | ".join(list(labels) + [c.get("label", c.get("metric", c["agg"])) for c in cols]) + " |",
             "|" + "---|" * len(by) + "---:|" * len(cols)]
    for g, rs in _groups(_where(rows, t.get("where")), by).items():
        lines.append("| " + " | ".join([_cell(x) for x in g] + [aggregate(rs, c) for c in cols])
                     + " |")
    body = "\n".join(lines)
    return f"{t['title']}\n\n{body}" if t.get("title") else body


class _Cells(dict):
    def __missing__(self, key):
        return None


def _format_cell(template, row):
    if row.get("status") != "ok":
        return f"{row.get('status')} (exit {row.get('rc')})"
    vals = _Cells({k: ("yes" if v else "no") if isinstance(v, bool) else v
                   for k, v in row.items()})
    try:
        return template.format_map(vals)
    except (TypeError, ValueError):
        return "n/a"


def pivot(rows, t):
    rk, ck = t["rows"], t.get("columns", "case")
    rows = [r for r in _where(rows, t.get("where")) if rk in r and ck in r]
    row_vals, col_vals, cell = [], [], {}
    for r in rows:
        if r[rk] not in row_vals:
            row_vals.append(r[rk])
        if r[ck] not in col_vals:
            col_vals.append(r[ck])
        cell[(r[rk], r[ck])] = r
    head = t.get("header", "{column}")
    lines = ["| " + " | ".join([t.get("row_label", rk)]
                               + [head.format(column=c) for c in col_vals]) + " |",
             "|---:|" + "---:|" * len(col_vals)]
    for rv in row_vals:
        cells = [_format_cell(t["cell"], cell[(rv, c)]) if (rv, c) in cell else ""
                 for c in col_vals]
        lines.append(f"| {_cell(rv)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def header(study, runs):
    h = study.summary.get("header")
    if not h:
        return f"Study {study.name}: {len(runs)} runs."
    axes = {k: ax.get("values", [ax.get("low"), ax.get("high")]) for k, ax in study.axes.items()}
    return h.format(o=study.options, a=axes, n={k: len(v) for k, v in axes.items()},
                    last={k: v[-1] for k, v in axes.items()}, runs=len(runs))


def failures(rows, axes=()):
    """The runs that did not succeed (a non-zero exit, a time-out, an
    unreadable CSV) as a markdown list: case, axis values, status, exit
    code, last stderr line. They stay in every table as failed runs (false
    in counts, no value in means); this list names them."""
    bad = [r for r in rows if r.get("status") != "ok"]
    if not bad:
        return "Failed runs: none."
    lines = [f"Failed runs ({len(bad)}; counted as failures, not dropped):", ""]
    for r in bad:
        where = " ".join(f"{a}={r[a]}" for a in axes if a in r)
        lines.append(f"- {r.get('case')} {where}: {r.get('status')}, exit {r.get('rc')}: "
                     f"{r.get('error') or ''}".rstrip())
    return "\n".join(lines)


def report(study, runs, rows):
    """The markdown report: the header, then each table and pivot, then the
    failed runs ([summary] failures = true, or whenever a run failed)."""
    parts = [header(study, runs)]
    parts += [table(rows, t) for t in study.summary.get("table", [])]
    parts += [pivot(rows, t) for t in study.summary.get("pivot", [])]
    if not study.summary.get("table") and not study.summary.get("pivot"):
        parts.append(table(rows, {"group_by": ["case"], "columns": [
            {"label": "runs", "agg": "n"}, {"label": "ok", "agg": "count", "metric": "ok"}]}))
    if study.summary.get("failures") or any(r.get("status") != "ok" for r in rows):
        parts.append(failures(rows, list(study.axes)))
    return "\n\n".join(parts) + "\n"


def checks(study, rows):
    """The failed [[check]]s, one message each (all rows' values)."""
    out = []
    for c in study.checks:
        got = [v for v in _values(rows, c["metric"]) if v is not None]
        if not got:
            continue
        if "max" in c and max(got) > c["max"]:
            out.append(c.get("message", "{metric}: {value:g} exceeds {bound:g}").format(
                metric=c["metric"], value=max(got), bound=c["max"]))
        if "min" in c and min(got) < c["min"]:
            out.append(c.get("message", "{metric}: {value:g} below {bound:g}").format(
                metric=c["metric"], value=min(got), bound=c["min"]))
    return out


def plots(study, rows, out_dir):
    """The [[summary.plot]]s as PNGs in out_dir; returns their paths."""
    specs = study.summary.get("plot", [])
    if not specs:
        return []
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    paths = []
    for i, p in enumerate(specs):
        x, y, series, kind = p["x"], p["y"], p.get("series", "case"), p.get("kind", "rate")
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        groups = _groups([r for r in rows if x in r and _where([r], p.get("where"))], [series])
        n_series = len(groups)
        for j, (s, rs) in enumerate(groups.items()):
            pts = _groups(rs, [x])
            xs = sorted(k[0] for k in pts)
            mid, lo, hi = [], [], []
            for xv in xs:
                vals = _values(pts[(xv,)], y)
                if kind == "rate":
                    k, n = sum(1 for v in vals if v), len(vals)
                    a, b = wilson(k, n)
                    m = k / n if n else float("nan")
                else:
                    got = [v for v in vals if v is not None]
                    m = float(np.mean(got)) if got else float("nan")
                    sd = float(np.std(got)) if got else 0.0
                    a, b = m - sd, m + sd
                mid.append(m)
                lo.append(max(0.0, m - a))  # 0 for k = 0: a float residue above m
                hi.append(max(0.0, b - m))
            shift = p.get("dodge", 0.0) * (j - (n_series - 1) / 2.0)
            ax.errorbar([xv + shift for xv in xs], mid, yerr=[lo, hi], marker="o", capsize=3,
                        label=str(s[0]))
        ax.set_xlabel(x)
        ax.set_ylabel(p.get("ylabel", f"{y} (Wilson 95 %)" if kind == "rate" else f"{y}, mean +- sd"))
        ax.set_title(p.get("title", f"{study.name}: {y} against {x}"))
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small")
        fig.tight_layout()
        path = out_dir / f"{p.get('name', f'plot{i + 1}')}.png"
        atomic.savefig(fig, path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths
