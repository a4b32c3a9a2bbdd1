# SPDX-License-Identifier: MIT
"""The one definition of a run's reported heading, metrics.final_heading
(circular mean of theta_bar over the final 10 s, in the branch nearest the
final theta_ref): its value on runs whose answer is known, the tools that
print a heading going through it, and snakesim's own summary line agreeing
with it."""
import math
import os
import pathlib
import re
import subprocess

import numpy as np
import pytest

from snaketools.analysis import compare, envplot, metrics, reading

ROOT = pathlib.Path(__file__).resolve().parents[2]
SNAKESIM = os.environ.get("SNAKESIM", str(ROOT / "build" / "bin" / "snakesim"))


class Run:
    def __init__(self, t, theta_bar, theta_ref):
        self.t = np.asarray(t, float)
        self.cols = {"theta_bar": np.asarray(theta_bar, float),
                     "theta_ref": np.broadcast_to(np.asarray(theta_ref, float), self.t.shape)}

    def __getitem__(self, k):
        return self.cols[k]


T = np.arange(0.0, 30.0, 0.01)       # 3000 samples, the last at 29.99 s


def test_window_is_the_final_10_s():
    # 1 rad up to t = 19.99 s, then 0.2 rad: only the last 10 s count
    tb = np.where(T < T[-1] - 10.0 - 1e-9, 1.0, 0.2)
    assert metrics.final_heading(Run(T, tb, 0.0)) == pytest.approx(0.2, abs=1e-12)
    assert metrics.final_heading(Run(T, tb, 0.0), window=30.0) == pytest.approx(
        math.atan2(np.mean(np.sin(tb)), np.mean(np.cos(tb))), abs=1e-12)


def test_circular_mean_across_the_wrap_in_the_branch_of_theta_ref():
    # theta_bar oscillates about 180 deg, crossing +-pi: the circular mean is
    # 180 deg; the arithmetic mean of the wrapped values would be near 0
    tb = metrics.wrap(math.pi + 0.3 * np.sin(2 * np.pi * T / 2.5))   # 4 periods in 10 s
    for ref, want in ((math.pi - 0.1, math.pi), (-math.pi + 0.1, -math.pi), (3 * math.pi, 3 * math.pi)):
        assert metrics.final_heading(Run(T, tb, ref)) == pytest.approx(want, abs=1e-3), ref


def test_tools_print_the_one_definition(monkeypatch, tmp_path):
    """analyze (and so compare, which tabulates analyze()) and env-plot's
    summary line show what metrics.final_heading returns."""
    monkeypatch.setattr(metrics, "final_heading", lambda run, window=None: math.radians(12.345))
    n = 3
    t = np.arange(0.0, 12.0, 0.01)
    names = (["t", "px", "py", "theta_bar", "theta_ref"] + [f"phi_ref_{k}" for k in range(1, n)]
             + [f"phi_{k}" for k in range(1, n)] + [f"x_{k}" for k in range(1, n + 1)]
             + [f"y_{k}" for k in range(1, n + 1)] + [f"theta_{k}" for k in range(1, n + 1)]
             + [f"fc_{k}" for k in range(1, n + 1)] + [f"sc_{k}" for k in range(1, n + 1)])
    cols = {"t": t, "px": 0.01 * t, "py": 0 * t, "theta_bar": 0 * t + 0.5, "theta_ref": 0 * t}
    for k in range(1, n + 1):
        cols.update({f"x_{k}": 0.01 * t + 0.2 * k, f"y_{k}": 0 * t, f"theta_{k}": 0 * t,
                     f"fc_{k}": 0 * t, f"sc_{k}": 0 * t, f"phi_ref_{k}": 0 * t, f"phi_{k}": 0 * t})
    p = tmp_path / "run.csv"
    np.savetxt(p, np.column_stack([cols[c] for c in names]), delimiter=",",
               header=",".join(names), comments="", fmt="%.9g")
    run = reading.load_run(p, need_body=True)
    m = metrics.analyze(run)
    assert m["final_heading"]["mean_theta_bar_deg"] == pytest.approx(12.345)
    assert "final heading         +12.3 deg" in metrics.format_metrics(m)
    assert "| +12.3 |" in compare.table([(("g", "what"), (None, m, m))], 12.0)
    assert "final heading +12.3 deg" in envplot.summary_line(run, "run")


def test_only_metrics_defines_a_heading_mean():
    """No other module of the tools takes its own circular mean of theta_bar."""
    src = ROOT / "tools" / "snaketools"
    hits = [str(p.relative_to(src)) for p in src.rglob("*.py")
            if p.name != "metrics.py" and re.search(r"circ_mean_near\(|atan2\(.*sin\(.*theta_bar",
                                                    p.read_text(encoding="utf-8"))]
    assert hits == []


SUMMARY_DEF = "mean over the last 10 s"


def _sim_summary(tmp_path):
    if not (os.path.isfile(SNAKESIM) and os.access(SNAKESIM, os.X_OK)):
        pytest.skip(f"{SNAKESIM}: not built (make snakesim)")
    csv = tmp_path / "lu.csv"
    r = subprocess.run([SNAKESIM, "--scenario", "lateral-undulation", "--duration", "25",
                        "--heading", "0:0,5:30", "--csv", str(csv)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return csv, r.stderr


def test_snakesim_summary_heading_is_final_heading(tmp_path):
    """snakesim's stderr summary gives the same heading as final_heading on
    its CSV (to its 0.1-deg print). Skipped while the summary does not yet
    define its heading as the mean over the last 10 s."""
    csv, err = _sim_summary(tmp_path)
    line = next((ln for ln in err.splitlines() if " heading " in ln), "")
    if SUMMARY_DEF not in line:
        pytest.skip(f"snakesim's summary does not say {SUMMARY_DEF!r} yet: {line!r}")
    m = re.search(r"heading (?:\([^)]*\) )?([-+]?\d+(?:\.\d+)?) deg", line)
    assert m, line
    want = math.degrees(metrics.final_heading(reading.load_run(csv)))
    assert float(m.group(1)) == pytest.approx(want, abs=0.051), line
