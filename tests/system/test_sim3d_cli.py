# SPDX-License-Identifier: MIT
"""The snakesim3d command line: exit statuses, one-line messages, --help, and
the CSV written all or nothing (host_sim/common/sim_out.h).

Needs SNAKESIM3D (build/bin/snakesim3d) in the environment (make test-sim3d
sets it). The runs are short (MuJoCo is the slow part): 0.05-0.5 s of
simulated time, except where a divergence is forced.
"""
import os
import pathlib
import re
import signal
import stat
import subprocess
import threading
import time

import pytest

SIM3D = os.environ.get("SNAKESIM3D", "build/bin/snakesim3d")
SCENARIOS = ("lateral-undulation", "lateral-rolling", "sidewinding")


def run(*args, cwd=None, stdout=subprocess.PIPE):
    return subprocess.run([SIM3D, *map(str, args)], stdout=stdout, stderr=subprocess.PIPE,
                          text=True, cwd=cwd, timeout=300)


def one_line(p):
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert lines[0].startswith("snakesim3d: "), p.stderr
    return lines[0]


def test_cli_contract(tmp_path):
    keep = tmp_path / "keep.csv"
    keep.write_text("keep\n")
    for args, code in [(["--scenario", "x"], 2), (["--scenario", "sidewinding", "--links", "1"], 2),
                       (["--scenario", "sidewinding", "--duration", "-1"], 2),
                       # decimal only: no fractions for integers, no hex, no nan/inf
                       (["--scenario", "sidewinding", "--links", "6.5"], 2),
                       (["--scenario", "sidewinding", "--links", "0x8"], 2),
                       (["--scenario", "sidewinding", "--duration", "0x1p3"], 2),
                       (["--scenario", "sidewinding", "--mu", "nan"], 2),
                       (["--scenario", "sidewinding", "--duration", "inf"], 2),
                       # a steer the gait refuses (60 deg x 1.6 >= 90 deg) is refused up front
                       (["--scenario", "lateral-rolling", "--steer", "0.6"], 2)]:
        p = run(*args, "--csv", keep)
        assert p.returncode == code, (args, p.stderr)
        one_line(p)
        assert keep.read_text() == "keep\n"
    p = run("--scenario", "sidewinding", "--duration", "0.1", "--csv", tmp_path / "no" / "dir.csv")
    assert p.returncode == 4
    one_line(p)
    # divergence: exit 3, the existing file untouched, no temporary left
    p = run("--scenario", "lateral-undulation", "--kp", "1e5", "--kd", "0", "--servo", "tick",
            "--duration", "5", "--csv", keep)
    assert p.returncode == 3
    assert keep.read_text() == "keep\n"
    assert sorted(os.listdir(tmp_path)) == ["keep.csv"]
    # a good run replaces it, with the documented columns
    p = run("--scenario", "lateral-rolling", "--links", "6", "--duration", "0.5", "--csv", keep)
    assert p.returncode == 0, p.stderr
    head = keep.read_text().splitlines()[0].split(",")
    assert head[:5] == ["t", "px", "py", "pz", "heading"]
    assert head[5:8] == ["x_1", "y_1", "z_1"] and "z_6" in head
    assert len(keep.read_text().splitlines()) == 51 + 1
    # the CSV gets fopen's mode under the umask, not mkstemp's 0600
    assert keep.stat().st_mode & 0o044 == 0o644 & ~os.umask(os.umask(0)) & 0o044


def test_scenario_defaults_to_lateral_undulation(tmp_path):
    a, b = tmp_path / "default.csv", tmp_path / "named.csv"
    p = run("--duration", "0.1", "--csv", a)
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("snakesim3d: lateral-undulation N=10 0.1 s"), p.stdout
    assert run("--scenario", "lateral-undulation", "--duration", "0.1", "--csv", b,
               "--quiet").returncode == 0
    assert a.read_bytes() == b.read_bytes()


def test_scenario_typo_lists_the_valid_ones():
    p = run("--scenario", "sidewindin")
    assert p.returncode == 2
    line = one_line(p)
    assert "'sidewindin'" in line
    for sc in SCENARIOS:
        assert sc in line, line


@pytest.mark.parametrize("args,fragment", [
    (["--steer", "0.3"], "--steer: only with --scenario lateral-rolling"),
    (["--scenario", "sidewinding", "--twist", "10"], "--twist: only with --scenario lateral-rolling"),
    (["--scenario", "lateral-rolling", "--v-shape", "0.2"],
     "--v-shape: only with --scenario lateral-undulation or --scenario sidewinding"),
    (["--scenario", "lateral-rolling", "--k-theta", "0.3"],
     "--k-theta: only with --scenario lateral-undulation or --scenario sidewinding"),
    (["--scenario", "sidewinding", "--rolling-arc", "conical"], "--rolling-arc: only with --scenario lateral-rolling"),
    (["--scenario", "lateral-rolling", "--cone-slope", "0.3"], "--cone-slope: only with --rolling-arc conical"),
    (["--scenario", "lateral-rolling", "--hdg-kp", "1"], "--hdg-kp: only with --rolling-arc conical"),
    (["--scenario", "sidewinding", "--turn2-at", "3"], "--turn2-at: only with a heading controller"),
    (["--scenario", "lateral-rolling", "--rolling-arc", "conical", "--cone-slope", "0.2", "--hdg-ki", "1"],
     "--cone-slope 0.2: not with the heading PI"),
    (["--turn-to", "10", "--scenario", "lateral-rolling"], "--turn-to: only with"),
    (["--lift", "0.3"], "--lift: only with --scenario sidewinding"),
    (["--mu", "0.3"], "--mu: only with --scenario lateral-rolling or --scenario sidewinding"),
    (["--scenario", "sidewinding", "--mu-t", "0.3"], "--mu-t: only with --scenario lateral-undulation"),
    (["--csv", ""], "--csv: empty file name"),
])
def test_an_option_that_does_not_apply_is_refused(tmp_path, args, fragment):
    p = run(*args, "--duration", "0.1", cwd=tmp_path)
    assert p.returncode == 2
    assert fragment in one_line(p)
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("args,option", [
    (["--scenario", "lateral-rolling", "--steer", "0.6"], "--steer 0.6"),
    (["--scenario", "lateral-rolling", "--steer", "-0.5"], "--steer -0.5"),
    # N = 2: the conical arc's end tangent passes 120 deg above |slope| 0.444
    (["--scenario", "lateral-rolling", "--rolling-arc", "conical", "--links", "2", "--cone-slope", "1"],
     "--cone-slope 1: refused by the firmware's conical arc"),
])
def test_a_configuration_the_firmware_refuses_names_the_option(tmp_path, args, option):
    p = run(*args, "--csv", tmp_path / "x.csv")
    assert p.returncode == 2
    assert option in one_line(p)
    assert os.listdir(tmp_path) == []


def test_help_lists_the_scenarios_and_the_exit_statuses():
    p = run("--help")
    assert p.returncode == 0 and p.stderr == ""
    text = p.stdout
    for sc in SCENARIOS:
        assert sc in text
    assert "(default lateral-undulation)" in " ".join(text.split()), text
    status = text[text.index("Exit status"):]
    for code in ("0", "2", "3", "4", "130"):
        assert re.search(r"\b%s\b" % code, status), (code, status)


@pytest.mark.parametrize("args", [["--help"], ["--print-mjcf"],
                                  ["--duration", "0.05"]])  # the summary
def test_stdout_into_a_full_device_is_exit_4(args):
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    with open("/dev/full", "w") as full:
        p = run(*args, stdout=full)
    assert p.returncode == 4, p.stderr
    assert "stdout" in one_line(p)


@pytest.mark.parametrize("opt", ["--csv", "--scenario", "--duration", "--servo"])
def test_an_option_value_may_not_be_an_option(tmp_path, opt):
    p = run(opt, "--quiet", cwd=tmp_path)
    assert p.returncode == 2
    assert "--quiet" in one_line(p)
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("duration", ["0", "0.004"])
def test_a_duration_below_one_control_period_is_refused(tmp_path, duration):
    p = run("--duration", duration, "--csv", tmp_path / "x.csv")
    assert p.returncode == 2
    assert "--duration" in one_line(p)
    assert os.listdir(tmp_path) == []


def test_the_csv_goes_through_a_symlink_and_into_devices(tmp_path):
    target = tmp_path / "target.csv"
    link = tmp_path / "link.csv"
    link.symlink_to(target.name)
    assert run("--duration", "0.05", "--csv", link, "--quiet").returncode == 0
    assert link.is_symlink() and target.read_text().startswith("t,px,py,pz,heading")
    assert sorted(os.listdir(tmp_path)) == ["link.csv", "target.csv"]
    p = run("--duration", "0.05", "--csv", "/dev/null", "--quiet")
    assert p.returncode == 0, p.stderr
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    if os.path.exists("/dev/full"):
        p = run("--duration", "0.05", "--csv", "/dev/full", "--quiet")
        assert p.returncode == 4
        assert "/dev/full" in one_line(p)


def test_the_csv_into_a_fifo_is_written_in_place(tmp_path):
    fifo = tmp_path / "rows"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(open(fifo).read()))
    reader.start()
    p = run("--duration", "0.05", "--csv", fifo, "--quiet")
    reader.join(timeout=60)
    assert p.returncode == 0, p.stderr
    assert got and got[0].startswith("t,px,py,pz,heading") and len(got[0].splitlines()) == 6 + 1
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert os.listdir(tmp_path) == ["rows"]


def test_mujoco_warnings_stay_one_line_and_leave_no_log_file(tmp_path):
    # 4 ms physics steps: MuJoCo warns of a bad acceleration, the run diverges
    p = run("--duration", "3", "--dt", "0.02", "--substeps", "20", "--quiet", cwd=tmp_path)
    assert p.returncode == 3
    assert "diverged" in one_line(p)
    assert os.listdir(tmp_path) == []  # no MUJOCO_LOG.TXT


def test_sigterm_removes_the_temporary_file(tmp_path):
    keep = tmp_path / "keep.csv"
    keep.write_text("keep\n")
    proc = subprocess.Popen([SIM3D, "--duration", "600", "--csv", str(keep), "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # wait (however long it takes) until the run has its temporary file open
    deadline = time.monotonic() + 120
    while len(os.listdir(tmp_path)) < 2 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    assert len(os.listdir(tmp_path)) == 2, os.listdir(tmp_path)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert err.strip() == "snakesim3d: interrupted"
    assert os.listdir(tmp_path) == ["keep.csv"] and keep.read_text() == "keep\n"


def test_docs_option_list_is_the_programs():
    """docs/sim3d.md holds snakesim3d --help-markdown between its markers (make sim3d-docs)."""
    doc = (pathlib.Path(__file__).resolve().parents[2] / "docs" / "sim3d.md").read_text()
    m = re.search(r"<!-- BEGIN GENERATED: snakesim3d --help-markdown -->\n\n(.*?)\n"
                  r"<!-- END GENERATED -->", doc, re.S)
    assert m, "docs/sim3d.md has no generated option list"
    assert m.group(1) == run("--help-markdown").stdout, "run make sim3d-docs"


@pytest.mark.parametrize("root", ["tail", "middle"])
def test_qpos_csv_poses_the_model_at_the_csv_links(tmp_path, root):
    # sim3d-render poses the --print-mjcf model from --qpos-csv: the joint
    # angles it gets are the CSV's and the link centres too, at every 20th
    # row (also with the free joint in the middle, whose tail-side joints are
    # written the other way round)
    import mujoco
    import numpy as np

    args = ["--scenario", "sidewinding", "--root", root]
    csv, qcsv = tmp_path / "run.csv", tmp_path / "q.csv"
    p = run(*args, "--duration", "3", "--csv", csv, "--qpos-csv", qcsv, "--quiet")
    assert p.returncode == 0, p.stderr
    xml = run(*args, "--print-mjcf").stdout
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    r = np.genfromtxt(csv, delimiter=",", names=True)
    q = np.genfromtxt(qcsv, delimiter=",", names=True)
    assert len(q) == len(r) == 301 and len(q.dtype.names) == 1 + m.nq
    worst = 0.0
    for k in range(0, len(r), 20):
        d.qpos[:] = [q["qpos_%d" % i][k] for i in range(m.nq)]
        mujoco.mj_kinematics(m, d)
        for i in range(1, 11):
            b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "link%d" % i)
            worst = max(worst, float(np.max(np.abs(d.xipos[b] - [r["x_%d" % i][k], r["y_%d" % i][k],
                                                                  r["z_%d" % i][k]]))))
        for j in range(1, 10):
            jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "pitch%d" % j)
            assert abs(d.qpos[m.jnt_qposadr[jid]] - r["pitch_%d" % j][k]) < 1e-4
    # the CSV's link centres are MuJoCo's xipos, computed at the start of the
    # tick's last physics step: 1 ms older than qpos (under 1 mm here); a
    # wrong joint or root would be centimetres off
    assert worst < 2e-3, worst
    assert np.ptp(r["z_5"]) > 0.01  # sidewinding lifts the links: a 3-D pose was checked
