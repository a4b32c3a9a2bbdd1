# SPDX-License-Identifier: MIT
"""The body pose estimator through snakesim (docs/pose.md): --pose-log changes
nothing else in a run, its rows match the run's, the estimate meets the goal on
flat anisotropic ground, contacts reach it in a peg field, the option is refused
where it does not apply, and snaketools pose-error refuses a mismatched pair."""
import os
import pathlib
import subprocess

import numpy as np
import pytest

from snaketools.analysis import pose_error, reading

ROOT = pathlib.Path(__file__).resolve().parents[2]
SNAKESIM = os.environ.get("SNAKESIM", str(ROOT / "build" / "bin" / "snakesim"))


def sim(*args):
    if not os.path.exists(SNAKESIM):
        pytest.fail(f"{SNAKESIM} not built (make snakesim)")
    return subprocess.run([SNAKESIM, "--quiet", *map(str, args)], capture_output=True, text=True)


def test_pose_log_changes_nothing_else_and_meets_the_goal_on_flat_ground(tmp_path):
    base = ["--scenario", "lateral-undulation", "--duration", "20"]
    assert sim(*base, "--csv", tmp_path / "a.csv").returncode == 0
    r = sim(*base, "--csv", tmp_path / "b.csv", "--pose-log", tmp_path / "b.pose.csv")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
    m = pose_error.compare(tmp_path / "b.csv", tmp_path / "b.pose.csv")
    assert m["path"] > 1.0
    assert m["drift"] < pose_error.GOAL_DRIFT
    assert m["head_max"] < pose_error.GOAL_HEAD
    assert m["refused"] == 0


def test_noise_reaches_only_the_estimate(tmp_path):
    base = ["--scenario", "lateral-undulation", "--duration", "5", "--csv"]
    assert sim(*base, tmp_path / "a.csv").returncode == 0
    r = sim(*base, tmp_path / "b.csv", "--pose-log", tmp_path / "b.pose.csv", "--imu-noise", "2",
            "--pose-joint-noise", "1")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
    m = pose_error.compare(tmp_path / "b.csv", tmp_path / "b.pose.csv")
    assert 0.5 < m["head_rms"] < 5.0  # the noise, not an exact heading


def test_contacts_reach_the_estimator_in_a_peg_field(tmp_path):
    r = sim("--scenario", "peg-field", "--seed", "7", "--adapt", "on", "--duration", "15", "--csv",
            tmp_path / "p.csv", "--pose-log", tmp_path / "p.pose.csv")
    assert r.returncode == 0, r.stderr
    names, data = reading._read_numeric_csv(tmp_path / "p.pose.csv", "pose")
    assert names[:6] == ["t", "px", "py", "vx", "vy", "theta_bar"]
    assert np.all(data[:, names.index("status")] == 0)
    assert np.max(data[:, names.index("contacts")]) >= 1
    assert pose_error.compare(tmp_path / "p.csv", tmp_path / "p.pose.csv")["refused"] == 0


@pytest.mark.parametrize("extra, what", [
    (["--bus-quantize"], "only with"),
    (["--csv", "SAME"], "also the --csv"),
])
def test_pose_log_refused_where_it_does_not_apply(tmp_path, extra, what):
    f = tmp_path / "x.pose.csv"
    extra = [str(f) if e == "SAME" else e for e in extra]
    r = sim("--duration", "1", "--pose-log", f, *extra)
    assert r.returncode == 2
    assert what in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not f.exists()


def test_pose_options_need_the_pose_log():
    r = sim("--duration", "1", "--pose-joint-noise", "1")
    assert r.returncode == 2 and "only with --pose-log" in r.stderr


def test_compare_refuses_a_mismatched_pair(tmp_path):
    assert sim("--duration", "2", "--csv", tmp_path / "a.csv", "--pose-log",
               tmp_path / "a.pose.csv").returncode == 0
    assert sim("--duration", "1", "--csv", tmp_path / "b.csv").returncode == 0
    with pytest.raises(reading.SimDataError):
        pose_error.compare(tmp_path / "b.csv", tmp_path / "a.pose.csv")
    assert pose_error.main(["--truth", str(tmp_path / "b.csv"), "--pose",
                            str(tmp_path / "a.pose.csv")]) == 2
