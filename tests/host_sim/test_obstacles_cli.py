# SPDX-License-Identifier: MIT
"""snakesim's obstacle files (--obstacles, docs/obstacles.md "Obstacle
files"): the bounds of the world, obstacles on the robot's start body, the
reader's refusals (read errors, files that are not regular, hex numbers), a
BOM, the summary line, and a zero-length wall that acts as a peg."""
import os
import pathlib
import re
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SNAKESIM = os.environ.get("SNAKESIM", str(ROOT / "build" / "bin" / "snakesim"))


def sim(*args, timeout=60):
    if not os.path.exists(SNAKESIM):
        pytest.fail(f"{SNAKESIM} not built (make snakesim)")
    return subprocess.run([SNAKESIM, *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)


def refused(r, *words):
    """Exit 2 and one line on stderr holding every word."""
    assert r.returncode == 2, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, lines
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


@pytest.mark.parametrize("text, what", [
    ("x,y,r\n3,5,1e9\n", "r >= 0"),                            # a radius of 10^6 km
    ("x,y,r\n1e300,5,0.1\n", "|x|, |y| <= 10000"),             # a 300-digit far side
    ("x,y,r\n10000.001,5,0.1\n", "|x|, |y| <= 10000"),
    ("x,y,r\n3,5,10.5\n", "r >= 0"),
    ("x0,y0,x1,y1,r\n-1e200,1,1e200,1,0\n", "5 numbers"),      # its length^2 overflows
    ("x0,y0,x1,y1,r\n-5,1,5,1,11\n", "5 numbers"),
    ("x,y,r\n0x1p1,1,0.1\n", "plain decimal"),                 # hex floats, as arguments
    ("x,y,r\n2,0x10,0.1\n", "plain decimal"),
    ("x,y,r\n2,5,inf\n", "3 numbers"),
])
def test_out_of_bounds_or_non_decimal_rows_exit_2(tmp_path, text, what):
    f = tmp_path / "obs.csv"
    f.write_text(text)
    out = tmp_path / "run.csv"
    refused(sim("--obstacles", f, "--duration", 0.1, "--csv", out), f"{f}:2:", what)
    assert not out.exists()


def test_the_bounds_themselves_are_taken(tmp_path):
    f = tmp_path / "obs.csv"
    # (pegs so far apart would need more grid cells than snakesim has: one)
    f.write_text("x,y,r\n 10000 , -10000 , 10 \n"
                 "x0,y0,x1,y1,r\n-10000,-9990,10000,-9990,10\n-10000,10000,-10000,10000,0\n")
    r = sim("--obstacles", f, "--duration", 0.1)
    assert r.returncode == 0, r.stderr
    assert "obstacles: 1 pegs, 2 walls" in r.stderr


@pytest.mark.parametrize("text", [
    "x,y,r\n0,0,10\n",                  # a peg around the robot
    "x,y,r\n0,0,0.05\n",                # a peg in its middle
    "x,y,r\n0.3,-0.099,0.05\n",         # within 2 cm of its side (body |x| <= 1 m)
    "x,y,r\n-0.75,0.05,0.05\n",         # over its tail
    "x0,y0,x1,y1,r\n0,0,0,0,0.05\n",    # a zero-length wall in its middle
    "x0,y0,x1,y1,r\n0.2,-1,0.2,1,0\n",  # a wall across it
    "x0,y0,x1,y1,r\n-5,0.049,5,0.049,0\n",  # a wall along it, 4.9 cm off
])
def test_obstacles_on_the_start_body_are_refused(tmp_path, text):
    """As the scenarios leave their pegs out there (env.h): the robot must not
    start inside or against an obstacle."""
    f = tmp_path / "obs.csv"
    f.write_text(text)
    refused(sim("--obstacles", f, "--duration", 0.1), f"{f}:2:", "start body")


def test_obstacles_clear_of_the_start_body_are_taken(tmp_path):
    f = tmp_path / "obs.csv"
    f.write_text("x,y,r\n0.3,-0.101,0.05\n-1.101,0,0.05\n"
                 "x0,y0,x1,y1,r\n-5,0.051,5,0.051,0\n0.2,0.11,0.2,1,0\n")
    r = sim("--obstacles", f, "--duration", 0.1)
    assert r.returncode == 0, r.stderr


def test_zero_length_wall_is_a_peg(tmp_path):
    """The same contacts, to the bit, from a peg and from a zero-length wall
    at the same place (one the body reaches within the run with the paper's
    start)."""
    peg, wall = tmp_path / "peg.csv", tmp_path / "wall.csv"
    peg.write_text("x,y,r\n0.5,-0.102,0.05\n")
    wall.write_text("x0,y0,x1,y1,r\n0.5,-0.102,0.5,-0.102,0.05\n")
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    ra = sim("--obstacles", peg, "--start", "paper", "--duration", 4, "--csv", a)
    rb = sim("--obstacles", wall, "--start", "paper", "--duration", 4, "--csv", b)
    assert ra.returncode == 0 and rb.returncode == 0, (ra.stderr, rb.stderr)
    force = re.search(r"largest force on a link ([0-9.]+) N", ra.stderr)
    assert force and float(force.group(1)) > 10.0, ra.stderr  # the body does touch it (29 N)
    assert a.read_bytes() == b.read_bytes()


def test_a_bom_is_skipped(tmp_path):
    f = tmp_path / "obs.csv"
    f.write_bytes(b"\xef\xbb\xbfx,y,r\r\n3,1,0.05\r\n")
    r = sim("--obstacles", f, "--duration", 0.1)
    assert r.returncode == 0, r.stderr
    assert "obstacles: 1 pegs, 0 walls" in r.stderr


def test_a_bom_elsewhere_is_not_a_number(tmp_path):
    f = tmp_path / "obs.csv"
    f.write_bytes(b"x,y,r\n\xef\xbb\xbf3,1,0.05\n")
    refused(sim("--obstacles", f, "--duration", 0.1), f"{f}:2:", "3 numbers")


def test_a_folder_is_not_an_obstacle_file(tmp_path):
    line = refused(sim("--obstacles", tmp_path, "--duration", 0.1), "not a regular file")
    assert "empty" not in line


def test_a_read_error_is_not_the_end_of_the_file():
    """/proc/self/mem is a regular file whose first read fails (EIO): the
    reader says so rather than 'empty obstacle file'."""
    refused(sim("--obstacles", "/proc/self/mem", "--duration", 0.1),
            "reading '/proc/self/mem' failed", "Input/output error")


def test_a_fifo_is_refused_at_once(tmp_path):
    """A FIFO nobody writes to would block the reader for ever: refused
    without being read (the timeout only guards the test run)."""
    fifo = tmp_path / "obs.fifo"
    os.mkfifo(fifo)
    refused(sim("--obstacles", fifo, "--duration", 0.1, timeout=30), "not a regular file")


def test_dev_zero_is_refused_at_once():
    refused(sim("--obstacles", "/dev/zero", "--duration", 0.1, timeout=30),
            "'/dev/zero'", "not a regular file")


def test_a_long_line_in_a_regular_file(tmp_path):
    f = tmp_path / "obs.csv"
    f.write_text("x,y,r\n" + "1" * 600 + ",2,0.05\n")
    refused(sim("--obstacles", f, "--duration", 0.1), f"{f}:2:", "line too long")


def test_the_summary_line_is_bounded(tmp_path):
    f = tmp_path / "obs.csv"
    f.write_text("x,y,r\n9999.5,5,0.05\n")
    r = sim("--obstacles", f, "--duration", 0.1)
    assert r.returncode == 0, r.stderr
    line = [s for s in r.stderr.splitlines() if "obstacles:" in s]
    assert len(line) == 1 and len(line[0]) < 120, line
    assert re.fullmatch(r"snakesim: obstacles: 1 pegs, 0 walls; largest penetration 0\.00 mm; "
                        r"far side x = 9999\.50 m not reached", line[0]), line[0]


STEPS = re.compile(r"physics step: (\w+); (\d+) steps accepted, (\d+) rejected, smallest (\S+) s")


def test_the_step_adapts_and_rejects_in_a_peg_field():
    # 10 s of the adaptive generator in field 1 (docs/obstacles.md, the contact study)
    r = sim("--scenario", "peg-field", "--seed", 1, "--density", 8, "--adapt", "on",
            "--duration", 10, "--csv", os.devnull)
    assert r.returncode == 0, r.stderr
    m = STEPS.search(r.stderr)
    assert m, r.stderr
    kind, acc, rej, small = m.group(1), int(m.group(2)), int(m.group(3)), float(m.group(4))
    assert kind == "adaptive"
    assert acc >= 10000 and rej > 0  # at most 1 ms: 10 steps a period, and some retried
    assert 0 < small < 1e-3
    r = sim("--scenario", "peg-field", "--seed", 1, "--density", 8, "--adapt", "on",
            "--duration", 1, "--step", "fixed", "--csv", os.devnull)
    assert r.returncode == 0 and STEPS.search(r.stderr).group(1) == "fixed", r.stderr


def test_the_step_floor_stops_the_run_with_exit_3(tmp_path):
    csv = tmp_path / "run.csv"
    r = sim("--scenario", "peg-field", "--step-tol", 1e-9, "--step-min", 9e-4, "--duration", 2,
            "--csv", csv)
    assert r.returncode == 3, r.stderr
    assert "the physics step fell below --step-min 0.0009 s" in r.stderr
    assert r.stderr.count("\n") == 1
    rows = csv.read_text().splitlines()
    assert 1 < len(rows) < 201  # the rows before the bad period are kept
