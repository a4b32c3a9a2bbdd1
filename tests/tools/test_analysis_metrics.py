# SPDX-License-Identifier: MIT
"""snaketools.analysis.metrics on synthetic data: the angle helpers, the
trailing mean, the heading steps, analyze() and the directional-control
goal and energy metrics on runs whose answers are known in closed form."""
import math

import numpy as np
import pytest

from snaketools.analysis import metrics, reading

DT = 0.01


def test_wrap_maps_into_half_open_interval():
    a = np.array([0.0, math.pi, -math.pi, 1.5 * math.pi, -1.5 * math.pi, 7.0, -7.0, 4 * math.pi])
    w = metrics.wrap(a)
    assert np.all(w > -math.pi) and np.all(w <= math.pi)
    assert w[1] == pytest.approx(math.pi) and w[2] == pytest.approx(math.pi)
    assert w[3] == pytest.approx(-0.5 * math.pi) and w[4] == pytest.approx(0.5 * math.pi)
    assert w[7] == pytest.approx(0.0, abs=1e-12)
    assert np.allclose(np.cos(w), np.cos(a)) and np.allclose(np.sin(w), np.sin(a))


def test_circ_mean_near_takes_the_branch_of_ref():
    angles = [math.pi - 0.1, -math.pi + 0.1]          # straddle the cut at +-pi
    assert metrics.circ_mean_near(angles, math.pi) == pytest.approx(math.pi)
    assert metrics.circ_mean_near(angles, -math.pi) == pytest.approx(-math.pi)
    assert metrics.circ_mean_near(angles, 3 * math.pi) == pytest.approx(3 * math.pi)
    assert metrics.circ_mean_near([0.2, 0.4], 0.0) == pytest.approx(0.3, abs=1e-3)


def test_trailing_mean_matches_brute_force():
    rng = np.random.default_rng(3)
    t = np.arange(500) * DT
    x = rng.normal(size=t.size)
    window = 0.37
    got = metrics.trailing_mean(t, x, window)
    want = [np.mean(x[(t > ti - window) & (t <= ti)]) for ti in t]
    assert np.allclose(got, want)
    # a constant stays itself, from the first sample on
    assert np.allclose(metrics.trailing_mean(t, np.full(t.size, 2.5), 1.0), 2.5)


def _run(tmp_path, cols):
    """A minimal run CSV (t, px, py, theta_bar, theta_ref, one joint) read back."""
    names = ["t", "px", "py", "theta_bar", "theta_ref", "phi_ref_1", "phi_1"]
    data = np.column_stack([cols[n] for n in names])
    p = tmp_path / "run.csv"
    with open(p, "w") as fh:
        fh.write(",".join(names) + "\n")
        for r in data:
            fh.write(",".join(f"{x:.12g}" for x in r) + "\n")
    return reading.load_run(p)


def _cols(duration=40.0, v=0.1, heading=0.0, err=0.0):
    t = np.arange(int(round(duration / DT)) + 1) * DT
    ref = 0.3 * np.sin(t)
    return {"t": t, "px": v * t * math.cos(heading), "py": v * t * math.sin(heading),
            "theta_bar": np.full_like(t, heading), "theta_ref": np.full_like(t, heading),
            "phi_ref_1": ref, "phi_1": ref - err}


def test_heading_steps_lists_every_change(tmp_path):
    c = _cols()
    c["theta_ref"] = np.where(c["t"] >= 10.0, 0.5, 0.0) + np.where(c["t"] >= 25.0, -1.0, 0.0)
    steps = metrics.heading_steps(_run(tmp_path, c))
    assert [(round(ts, 6), r0, r1) for _, ts, r0, r1 in steps] == [(10.0, 0.0, 0.5), (25.0, 0.5, -0.5)]
    assert [i for i, *_ in steps] == [1000, 2500]


def test_analyze_straight_run(tmp_path):
    v, h, err = 0.12, math.radians(30.0), 0.02
    m = metrics.analyze(_run(tmp_path, _cols(v=v, heading=h, err=err)))
    assert m["duration_s"] == pytest.approx(40.0)
    assert m["displacement"]["distance_m"] == pytest.approx(v * 40.0, rel=1e-6)
    assert m["displacement"]["direction_deg"] == pytest.approx(30.0, abs=1e-6)
    assert m["forward_speed_mps"] == pytest.approx(v, rel=1e-6)
    assert m["net_speed_mps"] == pytest.approx(v, rel=1e-6)
    assert m["cm_path_length_m"] == pytest.approx(v * 40.0, rel=1e-6)
    assert m["rms_tracking_error_deg"] == pytest.approx(math.degrees(err), rel=1e-6)
    assert m["final_heading"]["error_deg"] == pytest.approx(0.0, abs=1e-9)
    assert m["heading_steps"] == [] and m["settling_time_s"] is None
    assert "heading steps         none" in metrics.format_metrics(m)


def test_analyze_settling_time_of_a_delayed_step(tmp_path):
    """theta_ref steps 0 -> 45 deg at 10 s, theta_bar follows 2 s later: the
    trailing 5-s mean comes within 5 deg once 40/45 of the window has passed
    the jump, i.e. at 10 + 2 + 5 * 40/45 s."""
    c = _cols()
    step = math.radians(45.0)
    c["theta_ref"] = np.where(c["t"] >= 10.0, step, 0.0)
    c["theta_bar"] = np.where(c["t"] >= 12.0, step, 0.0)
    m = metrics.analyze(_run(tmp_path, c))
    assert m["settling_time_s"] == pytest.approx(2.0 + 5.0 * 40.0 / 45.0, abs=0.02)
    assert m["heading_before_step_deg"] == pytest.approx(0.0, abs=1e-9)
    # a wider band settles sooner, a longer window later
    wide = metrics.analyze(_run(tmp_path, c), settle_band_deg=20.0)
    long_ = metrics.analyze(_run(tmp_path, c), settle_window=10.0)
    assert wide["settling_time_s"] == pytest.approx(2.0 + 5.0 * 25.0 / 45.0, abs=0.02)
    assert long_["settling_time_s"] == pytest.approx(2.0 + 10.0 * 40.0 / 45.0, abs=0.02)


def test_analyze_reports_not_settled(tmp_path):
    c = _cols()
    c["theta_ref"] = np.where(c["t"] >= 10.0, math.radians(45.0), 0.0)   # theta_bar never follows
    m = metrics.analyze(_run(tmp_path, c))
    assert m["settling_time_s"] is None
    assert "not settled" in metrics.format_metrics(m)


# --- the directional-control goals and the energy metrics -------------------

def _run_with(tmp_path, cols, extra):
    """As _run, plus extra columns (e.g. u_1) after the standard ones."""
    names = ["t", "px", "py", "theta_bar", "theta_ref", "phi_ref_1", "phi_1"] + list(extra)
    cols = dict(cols, **extra)
    data = np.column_stack([cols[n] for n in names])
    p = tmp_path / "run_u.csv"
    with open(p, "w") as fh:
        fh.write(",".join(names) + "\n")
        for r in data:
            fh.write(",".join(f"{x:.12g}" for x in r) + "\n")
    return reading.load_run(p)


def test_mechanical_energy_and_cost_of_transport(tmp_path):
    c = _cols(duration=10.0, v=0.1)
    # phi_1 = 0.3 sin t - 0 (err 0); u = 2 N m constant: E = 2 * total variation of phi_1
    run = _run_with(tmp_path, c, {"u_1": np.full_like(c["t"], 2.0)})
    tv = float(np.sum(np.abs(np.diff(c["phi_1"]))))
    assert metrics.mechanical_energy(run) == pytest.approx(2.0 * tv, rel=1e-9)
    half = metrics.mechanical_energy(run, 0.0, 5.0)
    assert 0.0 < half < metrics.mechanical_energy(run)
    assert metrics.mechanical_energy(_run(tmp_path, c)) is None        # no u_i columns
    d = metrics.cm_path(run)
    assert d == pytest.approx(1.0, rel=1e-6)                           # 0.1 m/s for 10 s
    cot, jpm = metrics.cost_of_transport(10.0, 2.0, links=2, mass=1.0)
    assert jpm == pytest.approx(5.0) and cot == pytest.approx(10.0 / (2 * 9.81 * 2.0))
    assert metrics.cost_of_transport(None, 1.0, 2) == (None, None)
    assert metrics.cost_of_transport(1.0, 0.0, 2) == (None, None)


def test_max_ref_step_finds_the_jump(tmp_path):
    c = _cols(duration=5.0)
    c["phi_ref_1"] = np.where(c["t"] >= 2.0, 0.2, 0.0)
    d, t, j = metrics.max_ref_step(_run(tmp_path, c))
    assert d == pytest.approx(math.degrees(0.2)) and t == pytest.approx(2.0) and j == 1


def test_heading_goals_of_a_step_with_overshoot(tmp_path):
    c = _cols(duration=80.0)
    t = c["t"]
    step = math.radians(45.0)
    c["theta_ref"] = np.where(t >= 30.0, step, 0.0)
    # heading: 2 deg off before the step, then a ramp to 53 deg over 5 s, back to 45 at 50 s
    tb = np.full_like(t, math.radians(2.0))
    tb = np.where(t >= 30.0, np.radians(np.interp(t, [30, 35, 45, 50], [2, 53, 53, 45])), tb)
    c["theta_bar"] = tb
    g = metrics.heading_goals(_run(tmp_path, c))
    assert len(g) == 2
    assert g[0]["hold_dev_deg"] == pytest.approx(2.0, abs=1e-6) and g[0]["overshoot_deg"] is None
    assert g[1]["ref_deg"] == pytest.approx(45.0)
    assert 0.0 < g[1]["overshoot_deg"] <= 8.0 + 1e-6      # the 10-s mean never exceeds 53
    # the mean falls back below 50 deg only as the 53-deg plateau (35-45 s) leaves
    # its 10-s window: between 48 and 54 s
    assert g[1]["settle_s"] is not None and 18.0 < g[1]["settle_s"] < 24.0
    c["theta_bar"] = np.where(t >= 30.0, math.radians(20.0), tb)   # stuck short of 45
    assert metrics.heading_goals(_run(tmp_path, c))[1]["settle_s"] is None
