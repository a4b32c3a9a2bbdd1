# SPDX-License-Identifier: MIT
"""Checks of the 3-D MuJoCo simulator: its runs against the planar one and
the documented gaits (docs/sim3d.md); its command line: test_sim3d_cli.py.

Needs SNAKESIM3D (build/bin/snakesim3d) and SNAKESIM (build/bin/snakesim) in
the environment and snaketools on the path (make test-sim3d sets all three).
"""
import math
import os
import subprocess

import pytest

from snaketools.sim3d import analysis

SIM3D = os.environ.get("SNAKESIM3D", "build/bin/snakesim3d")
SIM2D = os.environ.get("SNAKESIM", "build/bin/snakesim")

# Tolerances of the 3-D vs planar undulation check (stated in docs/sim3d.md).
SPEED_TOL = 0.15   # relative
HEADING_TOL = 5.0  # degrees


def run3d(tmp_path, name, *args):
    out = tmp_path / (name + ".csv")
    p = subprocess.run([SIM3D, *args, "--csv", str(out), "--quiet"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return analysis.load(str(out))


@pytest.fixture(scope="module")
def undulation(tmp_path_factory):
    d = tmp_path_factory.mktemp("und")
    p2 = d / "planar.csv"
    # the paper's start: the 3-D generator's only one (the planar default is the lead-in)
    subprocess.run([SIM2D, "--scenario", "lateral-undulation", "--start", "paper", "--duration", "70",
                    "--csv", str(p2)],
                   check=True, capture_output=True)
    return analysis.load(str(p2)), run3d(d, "3d", "--scenario", "lateral-undulation", "--duration", "70")


@pytest.mark.parametrize("t0,t1", [(10.0, 30.0), (40.0, 70.0)])
def test_undulation_speed_matches_planar(undulation, t0, t1):
    planar, d3 = undulation
    v2, _ = analysis.speed(planar, t0, t1)
    v3, _ = analysis.speed(d3, t0, t1)
    assert abs(v3 - v2) <= SPEED_TOL * v2, (v2, v3)


def test_undulation_heading_matches_planar(undulation):
    planar, d3 = undulation
    deg = math.degrees
    # after the turn to 45 deg at 30 s: the settled heading and the turn itself
    h2, h3 = deg(analysis.mean_heading(planar, 55.0, 70.0)), deg(analysis.mean_heading(d3, 55.0, 70.0))
    assert abs(h3 - h2) <= HEADING_TOL, (h2, h3)
    turn2 = deg(planar["theta_bar"][-1] - analysis.mean_heading(planar, 25.0, 30.0))
    turn3 = deg(d3["heading"][-1] - analysis.mean_heading(d3, 25.0, 30.0))
    assert abs(turn3 - turn2) <= HEADING_TOL, (turn2, turn3)
    # the start-up drift (joints entering the curve, paper Fig. 7(d)) is the
    # most sensitive part: measured 6 deg apart, checked at a looser 10 deg
    e2, e3 = deg(analysis.mean_heading(planar, 20.0, 30.0)), deg(analysis.mean_heading(d3, 20.0, 30.0))
    assert e2 < -2.0 and e3 < -2.0 and abs(e3 - e2) <= 2 * HEADING_TOL, (e2, e3)


def test_undulation_stays_on_the_floor(undulation):
    _, d3 = undulation
    assert max(abs(d3["pz"] - d3["pz"][0])) < 0.01


@pytest.fixture(scope="module")
def rolling(tmp_path_factory):
    d = tmp_path_factory.mktemp("roll")
    return {s: run3d(d, "roll%s" % s, "--scenario", "lateral-rolling", "--duration", "24", "--steer", s)
            for s in ("0", "0.45", "-0.45")}


def test_rolling_rolls_and_moves_sideways(rolling):
    r = rolling["0"]
    turns = analysis.roll_turns(r)
    assert 2.5 <= abs(turns) <= 3.5, turns  # 3 commanded cycles of 8 s
    along, across = analysis.displacement_body_frame(r, 0.0, 24.0)
    assert abs(across) > 0.3, across        # m
    assert abs(across) > 4.0 * abs(along), (along, across)


def test_rolling_unequal_end_amplitudes_shift_the_heading(rolling):
    # The paper's steering: +/-0.45 shifts the heading with the sign of the
    # steer (+4 / -7 deg here) but, measured over 96 s, gives no lasting turn
    # rate (docs/sim3d.md): this checks the shift, not a steady turn.
    h0 = math.degrees(rolling["0"]["heading"][-1])
    hp = math.degrees(rolling["0.45"]["heading"][-1])
    hm = math.degrees(rolling["-0.45"]["heading"][-1])
    assert hp - h0 > 2.0, (h0, hp)
    assert hm - h0 < -2.0, (h0, hm)


def heading_deg_at(r, t):
    return math.degrees(r["heading"][int(abs(r["t"] - t).argmin())])


@pytest.mark.parametrize("twist", ["-30", "30"])
def test_rolling_twist_gives_a_sustained_turn(tmp_path, twist):
    # Unequal end amplitudes give no lasting turn; a phase lag (twist) between
    # the two ends does: the heading keeps growing over 16-48 s (4 roll
    # turns) with the sign of the twist, at 1.5-2 deg per turn
    # (docs/sim3d.md). Twist 0 turns the same way as +30 (the joint order's
    # drift), so the negative twist is the one that turns against it.
    r = run3d(tmp_path, "tw" + twist, "--scenario", "lateral-rolling", "--duration", "48", "--twist", twist)
    sign = 1.0 if float(twist) > 0 else -1.0
    h16, h32, h48 = (heading_deg_at(r, t) for t in (16.0, 32.0, 48.0))
    assert sign * (h32 - h16) > 2.0, (h16, h32)
    assert sign * (h48 - h32) > 2.0, (h32, h48)


def test_sidewinding_speed_per_cycle(tmp_path):
    r = run3d(tmp_path, "sw", "--scenario", "sidewinding", "--duration", "50")
    s = analysis.sidewinding_summary(r, 20.0)
    # sideways: perpendicular to the direction the curve grows (+x)
    assert abs(abs(math.degrees(s["direction"])) - 90.0) < 20.0, s
    # measured about 0.6 body lengths per cycle; the no-slip virtual-tread
    # model with the curve's amplitudes (0.2 m, 0.1 m) gives 0.97 m = 0.48 BL
    assert 0.3 <= s["body_lengths_per_cycle"] <= 0.9, s


# --- Steering (docs/sim3d.md, "Steering"): the runs and tolerances are
# snaketools.sim3d.steer's (make sim3d prints the same figures).

from snaketools.sim3d import steer  # noqa: E402

SWEEP_TEST = (-1.0, -0.5, 0.0, 0.5, 1.0)  # a subset of steer.CONES, to keep the suite short


@pytest.fixture(scope="module")
def cone_sweep(tmp_path_factory):
    d = tmp_path_factory.mktemp("cone")
    return steer.sweep_rates({c: run3d(d, "cone%g" % c, *steer.sweep_args(c)) for c in SWEEP_TEST})


def test_rolling_cone_turn_rate_is_monotone_and_linear(cone_sweep):
    lin = analysis.steer_linearity(list(cone_sweep), list(cone_sweep.values()))
    assert lin["monotone"], cone_sweep
    assert lin["max_dev"] <= steer.LINEAR_TOL, (lin, cone_sweep)
    # the full slope range turns by more than the drift, both ways
    assert cone_sweep[1.0] > 0.1 and cone_sweep[-1.0] < -0.1, cone_sweep


def test_rolling_cone_zero_drift(cone_sweep):
    assert abs(cone_sweep[0.0]) <= steer.DRIFT_TOL, cone_sweep


def test_rolling_heading_pi_holds_a_schedule(tmp_path):
    r = run3d(tmp_path, "rollpi", *steer.roll_pi_args())
    for e in steer.schedule_rows(r, steer.ROLL_STEPS, steer.ROLL_SETTLE):
        assert math.degrees(e["max"]) <= steer.HDG_TOL, e


def test_sidewinding_turns_with_the_directional_controller(tmp_path):
    # (18) turns the sidewinder the commanded way, but does not hold the
    # schedule within the 5-deg goal (docs/sim3d.md, Steering: missed; the
    # heading swings by +-20 deg within each cycle): this checks the
    # direction of each turn on the heading averaged over the step's end.
    r = run3d(tmp_path, "swhdg", *steer.sw_args())
    (_, _, _), (_, t45, h45), (_, t30, h30) = steer.SW_STEPS
    m45 = math.degrees(analysis.mean_heading(r, t45 - steer.SW_SETTLE, t45))
    m30 = math.degrees(analysis.mean_heading(r, t30 - steer.SW_SETTLE, t30))
    assert h45 > 0 and m45 > 20.0, m45
    assert h30 < 0 and m30 < m45 - 30.0 and m30 < 0.0, (m45, m30)
