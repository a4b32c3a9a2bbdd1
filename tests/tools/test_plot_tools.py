# SPDX-License-Identifier: MIT
"""`snaketools plot` and `snaketools analyze` (snaketools.analysis) on small
synthetic runs made here: figures are written, metrics are right on motions
whose answers are known, bad input gives exit status 2 and one line."""
import json
import math
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
from snaketools.analysis import metrics, reading

SNAKETOOLS = pathlib.Path(sys.executable).parent / "snaketools"   # the console command
PLOT = "plot"
ANALYZE = "analyze"
LINK = 0.2
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


# --------------------------------------------------------------------------
# Synthetic runs in snakesim's CSV layout
# --------------------------------------------------------------------------

def header(n):
    j = range(1, n)
    cols = ["t", "px", "py", "theta_bar", "theta_ref"]
    cols += [f"phi_ref_{k}" for k in j] + [f"phi_{k}" for k in j]
    cols += [f"x_{k}" for k in range(1, n + 1)] + [f"y_{k}" for k in range(1, n + 1)]
    cols += [f"theta_{k}" for k in range(1, n + 1)]
    cols += [f"vx_{k}" for k in range(n + 1)] + [f"vy_{k}" for k in range(n + 1)]
    return cols + ["s_head"]


def straight_run(n=4, duration=40.0, dt=0.01, v=0.1, heading_deg=30.0, err=0.02,
                 theta_bar=None, theta_ref=None, virtual="moving"):
    """A robot sliding straight along `heading` at speed v, joints tracking
    phi_ref with a constant error `err` (rad). Returns (header, rows)."""
    t = np.arange(int(round(duration / dt)) + 1) * dt
    h = math.radians(heading_deg)
    px, py = v * t * math.cos(h), v * t * math.sin(h)
    tb = np.full_like(t, h) if theta_bar is None else theta_bar(t)
    tr = np.full_like(t, h) if theta_ref is None else theta_ref(t)
    cols = [t, px, py, tb, tr]
    pref = [0.3 * np.sin(t + k) for k in range(1, n)]
    cols += pref + [p - err for p in pref]
    off = (np.arange(1, n + 1) - (n + 1) / 2) * LINK
    cols += [px + o * math.cos(h) for o in off] + [py + o * math.sin(h) for o in off]
    cols += [np.full_like(t, h)] * n
    if virtual == "none":            # serpenoid: no virtual snake
        cols += [np.full_like(t, np.nan)] * (2 * (n + 1)) + [np.full_like(t, np.nan)]
    else:
        s = v * t if virtual == "moving" else np.zeros_like(t)
        cols += [s + k * LINK for k in range(n + 1)] + [np.zeros_like(t)] * (n + 1)
        cols += [s / LINK if virtual == "moving" else np.full_like(t, 2.0)]
    return header(n), np.column_stack(cols)


def write_csv(path, names, rows):
    with open(path, "w") as fh:
        fh.write(",".join(names) + "\n")
        for r in rows:
            fh.write(",".join("nan" if not np.isfinite(x) else f"{x:.9g}" for x in r) + "\n")
    return path


def write_curve(path, segments):
    with open(path, "w") as fh:
        fh.write(",".join(reading.CURVE_COLUMNS) + "\n")
        for k, (t, p) in enumerate(segments):
            fh.write(",".join(f"{x:.9g}" for x in [t, k, *np.ravel(p)]) + "\n")
    return path


def growing_curve(duration, v=0.1, n=4):
    """Straight segments of 0.2 m made as the virtual head reaches them."""
    segs = []
    x = 0.0
    while x < v * duration + n * LINK + LINK:
        segs.append((max(0.0, (x - n * LINK) / v), [[x, 0], [x + 0.1, 0.05], [x + 0.2, 0]]))
        x += 0.2
    return segs


def run_tool(tool, *args, tmp=None):
    """`snaketools TOOL ARGS...`."""
    env = dict(os.environ, MPLBACKEND="Agg")
    if tmp is not None:
        env["MPLCONFIGDIR"] = str(tmp)
    return subprocess.run([str(SNAKETOOLS), tool, *map(str, args)],
                          capture_output=True, text=True, env=env, timeout=120)


def assert_png(path):
    p = pathlib.Path(path)
    assert p.is_file(), p
    data = p.read_bytes()
    assert data[:8] == PNG_MAGIC, p
    assert len(data) > 5000, (p, len(data))


# --------------------------------------------------------------------------
# Metrics
# --------------------------------------------------------------------------

def test_straight_line_metrics(tmp_path):
    names, rows = straight_run(v=0.1, heading_deg=30.0, err=0.02)
    path = write_csv(tmp_path / "line.csv", names, rows)
    m = metrics.analyze(reading.load_run(path))
    dur = rows[-1, 0]
    assert m["duration_s"] == pytest.approx(40.0)
    d = m["displacement"]
    assert d["dx_m"] == pytest.approx(0.1 * dur * math.cos(math.radians(30)), abs=1e-6)
    assert d["dy_m"] == pytest.approx(0.1 * dur * math.sin(math.radians(30)), abs=1e-6)
    assert d["distance_m"] == pytest.approx(4.0, abs=1e-6)
    assert d["direction_deg"] == pytest.approx(30.0, abs=1e-6)
    assert m["forward_speed_mps"] == pytest.approx(0.1, abs=1e-6)
    assert m["net_speed_mps"] == pytest.approx(0.1, abs=1e-6)
    assert m["final_heading"]["mean_theta_bar_deg"] == pytest.approx(30.0, abs=1e-6)
    assert m["final_heading"]["window_s"][0] == pytest.approx(30.0, abs=0.011)
    assert m["heading_steps"] == []
    assert m["heading_before_step_deg"] is None and m["settling_time_s"] is None
    assert m["rms_tracking_error_deg"] == pytest.approx(math.degrees(0.02), rel=1e-5)
    assert len(m["rms_tracking_error_per_joint_deg"]) == 3
    assert m["links"] == 4 and m["ticks"] == len(rows)


def test_backwards_motion_has_negative_forward_speed(tmp_path):
    # Heading 0 but moving towards -x (like the concertina gait).
    names, rows = straight_run(v=0.05, heading_deg=0.0)
    rows[:, 1] *= -1
    m = metrics.analyze(reading.load_run(write_csv(tmp_path / "back.csv", names, rows)))
    assert m["forward_speed_mps"] == pytest.approx(-0.05, abs=1e-6)
    assert m["net_speed_mps"] == pytest.approx(0.05, abs=1e-6)
    assert abs(m["displacement"]["direction_deg"]) == pytest.approx(180.0)


def test_heading_step_settling_time(tmp_path):
    # theta_ref 0 -> 45 deg at 30 s; theta_bar jumps to 45 deg at 33 s. The
    # trailing 5-s mean (500 samples) reaches 40 deg when 445 samples of the
    # window are past 33 s: at t = 37.44 s, 7.44 s after the step.
    step = lambda t: np.where(t >= 30.0 - 1e-9, math.radians(45), 0.0)  # noqa: E731
    late = lambda t: np.where(t >= 33.0 - 1e-9, math.radians(45), 0.0)  # noqa: E731
    names, rows = straight_run(duration=50.0, theta_bar=late, theta_ref=step)
    m = metrics.analyze(reading.load_run(write_csv(tmp_path / "step.csv", names, rows)))
    assert len(m["heading_steps"]) == 1
    s = m["heading_steps"][0]
    assert s["t_s"] == pytest.approx(30.0)
    assert (s["from_deg"], s["to_deg"]) == (pytest.approx(0.0), pytest.approx(45.0))
    assert m["heading_before_step_deg"] == pytest.approx(0.0, abs=1e-9)
    assert s["before_window_s"] == [pytest.approx(20.0), pytest.approx(30.0)]
    assert m["settling_time_s"] == pytest.approx(7.44, abs=0.011)
    assert m["final_heading"]["mean_theta_bar_deg"] == pytest.approx(45.0)
    # A 10-s window needs 889 of 1000 samples past 33 s: t = 41.88 s.
    m10 = metrics.analyze(reading.load_run(tmp_path / "step.csv"), settle_window=10.0)
    assert m10["settling_time_s"] == pytest.approx(11.88, abs=0.011)


def test_heading_that_never_settles(tmp_path):
    step = lambda t: np.where(t >= 30.0 - 1e-9, math.radians(45), 0.0)  # noqa: E731
    names, rows = straight_run(duration=50.0, theta_bar=lambda t: 0.0 * t, theta_ref=step)
    m = metrics.analyze(reading.load_run(write_csv(tmp_path / "never.csv", names, rows)))
    assert m["settling_time_s"] is None
    assert m["final_heading"]["error_deg"] == pytest.approx(-45.0)


def test_heading_metrics_are_wrap_aware(tmp_path):
    # theta_bar is unwrapped: a robot that has turned a full circle and more
    # (2 pi + 0.1 rad) heads 0.1 rad, i.e. on its reference of 0.1 rad.
    wob = lambda t: 2 * math.pi + 0.1 + 0.2 * np.sin(2 * math.pi * t / 2.5)  # noqa: E731
    names, rows = straight_run(duration=20.0, theta_bar=wob,
                               theta_ref=lambda t: np.full_like(t, 0.1))
    m = metrics.analyze(reading.load_run(write_csv(tmp_path / "wrap.csv", names, rows)))
    assert m["final_heading"]["mean_theta_bar_deg"] == pytest.approx(math.degrees(0.1), abs=0.5)
    # Around +-180 deg: the mean is given in the branch of the reference.
    near_pi = lambda t: math.pi + 0.1 * np.sin(2 * math.pi * t / 2.5)  # noqa: E731
    names, rows = straight_run(duration=20.0, theta_bar=near_pi,
                               theta_ref=lambda t: np.full_like(t, -math.pi))
    m = metrics.analyze(reading.load_run(write_csv(tmp_path / "pi.csv", names, rows)))
    assert m["final_heading"]["mean_theta_bar_deg"] == pytest.approx(-180.0, abs=0.5)
    assert m["final_heading"]["error_deg"] == pytest.approx(0.0, abs=0.5)


def test_analyze_cli_text_and_json(tmp_path):
    names, rows = straight_run(v=0.1, heading_deg=30.0, duration=20.0)
    path = write_csv(tmp_path / "line.csv", names, rows)
    r = run_tool(ANALYZE, path, "--json")
    assert r.returncode == 0, r.stderr
    m = json.loads(r.stdout)
    assert m["forward_speed_mps"] == pytest.approx(0.1, abs=1e-6)
    assert m["displacement"]["direction_deg"] == pytest.approx(30.0, abs=1e-6)
    assert m["settling_time_s"] is None
    r = run_tool(ANALYZE, path)
    assert r.returncode == 0, r.stderr
    assert "forward speed" in r.stdout and "0.1000 m/s" in r.stdout
    assert "RMS tracking error" in r.stdout


# --------------------------------------------------------------------------
# Figures
# --------------------------------------------------------------------------

def test_plot_shape_curve_gait(tmp_path):
    step = lambda t: np.where(t >= 30.0 - 1e-9, math.radians(45), 0.0)  # noqa: E731
    names, rows = straight_run(duration=40.0, theta_ref=step)
    csv_path = write_csv(tmp_path / "lateral-undulation.csv", names, rows)
    write_curve(tmp_path / "lateral-undulation.curve.csv", growing_curve(40.0))
    out = tmp_path / "figs"
    r = run_tool(PLOT, csv_path, "--out", out, "--times", "5,20,35", tmp=tmp_path)
    assert r.returncode == 0, r.stderr
    written = r.stdout.split()
    names_out = sorted(pathlib.Path(p).name for p in written)
    assert names_out == sorted(f"lateral-undulation_{f}.png" for f in
                               ("shape_curve", "closeup", "motion", "heading", "joints"))
    for p in written:
        assert pathlib.Path(p).parent == out
        assert_png(p)


def test_plot_rolling_and_serpenoid(tmp_path):
    # Rolling: the virtual head stays put (s_head constant), the curve moves.
    names, rows = straight_run(duration=8.0, v=0.0, virtual="fixed")
    csv_path = write_csv(tmp_path / "roll.csv", names, rows)
    frames = []
    for t in np.arange(0.0, 8.0, 0.1):
        a = 0.4 * math.sin(math.pi / 4 * t)
        frames += [(t, [[0, a], [0.4, 0], [1, 0]]), (t, [[1, 0], [1.6, 0], [2, a]])]
    curve = write_curve(tmp_path / "frames.csv", frames)
    r = run_tool(PLOT, csv_path, "--out", tmp_path, "--curve", curve, tmp=tmp_path)
    assert r.returncode == 0, r.stderr
    got = sorted(pathlib.Path(p).name for p in r.stdout.split())
    assert got == ["roll_joints.png", "roll_rolling.png"]
    for p in r.stdout.split():
        assert_png(p)
    # Serpenoid: no virtual snake ('nan'), no curve figures.
    names, rows = straight_run(duration=10.0, virtual="none")
    csv_path = write_csv(tmp_path / "serp.csv", names, rows)
    r = run_tool(PLOT, csv_path, "--out", tmp_path / "s", tmp=tmp_path)
    assert r.returncode == 0, r.stderr
    got = sorted(pathlib.Path(p).name for p in r.stdout.split())
    assert got == ["serp_heading.png", "serp_joints.png", "serp_motion.png"]
    for p in r.stdout.split():
        assert_png(p)


def test_scenario_detection(tmp_path):
    names, rows = straight_run(duration=5.0)
    run = reading.load_run(write_csv(tmp_path / "a.csv", names, rows))
    curve = reading.load_curve(write_curve(tmp_path / "a.curve.csv", growing_curve(5.0)))
    assert reading.detect_scenario(run, curve) == "lateral-undulation"
    assert reading.detect_scenario(run, None) == "shape-curve"
    segs = [(0.0, [[0, 0], [0, 0], [0, 0]])] + growing_curve(5.0)
    assert reading.detect_scenario(run, reading.load_curve(write_curve(tmp_path / "c.csv", segs))) \
        == "concertina"
    names, rows = straight_run(duration=5.0, virtual="fixed")
    assert reading.detect_scenario(reading.load_run(write_csv(tmp_path / "r.csv", names, rows))) \
        == "lateral-rolling"
    names, rows = straight_run(duration=5.0, virtual="none")
    assert reading.detect_scenario(reading.load_run(write_csv(tmp_path / "s.csv", names, rows))) \
        == "serpenoid"
    assert reading.default_curve_path(tmp_path / "a.csv") == tmp_path / "a.curve.csv"
    assert reading.default_curve_path(tmp_path / "r.csv") is None


# --------------------------------------------------------------------------
# Bad input: exit status 2, one line on stderr
# --------------------------------------------------------------------------

def _bad_inputs(tmp_path):
    names, rows = straight_run(duration=1.0)
    good = write_csv(tmp_path / "good.csv", names, rows)
    lines = good.read_text().splitlines()
    cases = {"missing": tmp_path / "nope.csv"}
    p = tmp_path / "text.csv"
    p.write_text("\n".join(lines[:5] + [lines[5].replace(lines[5].split(",")[2], "abc", 1)]
                           + lines[6:]) + "\n")
    cases["non-numeric"] = p
    p = tmp_path / "ragged.csv"
    p.write_text("\n".join(lines[:5] + [",".join(lines[5].split(",")[:-3])] + lines[6:]) + "\n")
    cases["ragged"] = p
    p = tmp_path / "nocol.csv"
    i = names.index("theta_ref")
    p.write_text("\n".join(",".join(c for k, c in enumerate(ln.split(",")) if k != i)
                           for ln in lines) + "\n")
    cases["missing column"] = p
    p = tmp_path / "empty.csv"
    p.write_text("")
    cases["empty"] = p
    p = tmp_path / "header.csv"
    p.write_text(lines[0] + "\n")
    cases["header only"] = p
    p = tmp_path / "binary.csv"
    p.write_bytes(b"\x00\xff\xfe garbage\n\x01\x02")
    cases["binary"] = p
    p = tmp_path / "badbyte.csv"
    p.write_bytes(good.read_bytes() + b"0.5,\xff\xfe\n")
    cases["bad byte in a row"] = p
    return cases


@pytest.mark.parametrize("tool", [ANALYZE, PLOT], ids=["analyze_sim", "plot_sim"])
def test_bad_input_exit_2_one_line(tmp_path, tool):
    for what, path in _bad_inputs(tmp_path).items():
        args = [path] + (["--out", tmp_path / "o"] if tool == PLOT else [])
        r = run_tool(tool, *args, tmp=tmp_path)
        assert r.returncode == 2, (what, r.returncode, r.stderr)
        err = r.stderr.strip().splitlines()
        assert len(err) == 1, (what, r.stderr)
        assert "error" in err[0] and str(path) in err[0], (what, err[0])
        assert "Traceback" not in r.stderr
        assert r.stdout == "", (what, r.stdout)
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").iterdir())


def test_bad_curve_and_times(tmp_path):
    names, rows = straight_run(duration=5.0)
    csv_path = write_csv(tmp_path / "a.csv", names, rows)
    bad_curve = tmp_path / "bad.curve.csv"
    bad_curve.write_text("t,seg,p0x\n0,0,1\n")
    r = run_tool(PLOT, csv_path, "--out", tmp_path, "--curve", bad_curve, tmp=tmp_path)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    assert "missing column" in r.stderr
    write_curve(tmp_path / "a.curve.csv", growing_curve(5.0))
    r = run_tool(PLOT, csv_path, "--out", tmp_path, "--times", "1,99", tmp=tmp_path)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    assert "99" in r.stderr
