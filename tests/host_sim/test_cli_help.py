# SPDX-License-Identifier: MIT
"""The host programs' command lines against their own tables
(host_sim/common/opt_table.h): every option --help lists is accepted and
every option the parser takes (--list-options) is listed, with its help and
default; options that do not apply are refused in one line (exit 2); the
output writer's cases (host_sim/common/sim_out.h); the summary's heading
against the analysis tools' final_heading on the same CSV.

    SNAKESIM=build/bin/snakesim SNAKECTL=build/bin/snakectl pytest tests/host_sim/test_cli_help.py
    SNAKESIM3D=build/bin/snakesim3d pytest -k snakesim3d tests/host_sim/test_cli_help.py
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

ROOT = pathlib.Path(__file__).resolve().parents[2]
PROGRAMS = {
    "snakesim": pathlib.Path(os.environ.get("SNAKESIM", ROOT / "build" / "bin" / "snakesim")),
    "snakectl": pathlib.Path(os.environ.get("SNAKECTL", ROOT / "build" / "bin" / "snakectl")),
}
# snakesim3d links MuJoCo (build/venv): checked where it is built, by make
# test-sim3d (SNAKESIM3D set, -k snakesim3d).
if "SNAKESIM3D" in os.environ:
    PROGRAMS["snakesim3d"] = pathlib.Path(os.environ["SNAKESIM3D"])
SNAKESIM = PROGRAMS["snakesim"]
EXIT_INTERRUPTED = 130  # host_sim/common/sim_exit.h


def run(prog, *args, cwd=None, timeout=120):
    exe = PROGRAMS[prog]
    if not (exe.is_file() and os.access(exe, os.X_OK)):
        pytest.fail(f"{prog} not found: {exe} (make {prog})", pytrace=False)
    return subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, cwd=cwd)


# ---- --help against the parser --------------------------------------------

SYNOPSIS = re.compile(r"^  (-[-a-z0-9]+)(?:, (-[a-z]))?(?: |$)")


def help_blocks(text):
    """{option: its --help text (synopsis line and continuation lines)}."""
    blocks, cur = {}, None
    for line in text.splitlines():
        m = SYNOPSIS.match(line)
        if m:
            cur = m.group(1)
            blocks[cur] = line
            if m.group(2):
                blocks[m.group(2)] = line
        elif line.startswith("    ") and cur is not None:
            blocks[cur] += " " + line.strip()
        else:
            cur = None
    return blocks


@pytest.fixture(scope="module", params=sorted(PROGRAMS))
def prog(request):
    return request.param


def test_help_lists_exactly_what_the_parser_takes(prog):
    h = run(prog, "--help")
    assert h.returncode == 0, h.stderr
    listed = set(help_blocks(h.stdout))
    r = run(prog, "--list-options")
    assert r.returncode == 0, r.stderr
    accepted = set(r.stdout.split())
    assert len(accepted) > 20
    assert listed == accepted, (sorted(listed - accepted), sorted(accepted - listed))
    md = run(prog, "--help-markdown")
    assert md.returncode == 0, md.stderr
    in_md = set(re.findall(r"^- `(-[-a-z0-9]+)", md.stdout, re.M))
    assert in_md | {"-h"} == accepted, sorted(accepted ^ (in_md | {"-h"}))


def test_every_option_has_help_and_a_default(prog):
    blocks = help_blocks(run(prog, "--help").stdout)
    builtin = {"--help", "-h", "--help-markdown", "--list-options"}
    for name, text in blocks.items():
        rest = text.split(None, 2)
        assert len(rest) >= 2, (name, text)
        if name not in builtin:
            assert "default " in text, (name, text)


def test_every_listed_option_is_accepted(prog, tmp_path):
    """Each option, given alone with a dummy value, is not refused as unknown
    or as another program's (the value may well be refused)."""
    names = run(prog, "--list-options").stdout.split()
    for name in names:
        if name in ("--help", "-h", "--help-markdown", "--list-options"):
            continue
        r = run(prog, name, "zz-not-a-value", "--zz-unknown", cwd=tmp_path, timeout=30)
        assert f"unknown option '{name}'" not in r.stderr, r.stderr
        assert f"{name} is not a" not in r.stderr, r.stderr
        assert r.returncode == 2, (name, r.returncode, r.stderr)
    assert list(tmp_path.iterdir()) == []


# ---- options that do not apply ---------------------------------------------

REFUSED = [
    ("snakesim", ["--seed", "3"], "--seed: only with --scenario peg-field"),
    ("snakesim", ["--field-length", "3"], "--field-length: only with --scenario peg-field"),
    ("snakesim", ["--scenario", "peg-field", "--density", "8"], "--density: only with --seed"),
    ("snakesim", ["--corridor-width", "1"], "--corridor-width: only with --scenario corridor"),
    ("snakesim", ["--gait", "lu"], "--gait: only with --scenario peg-field or corridor"),
    ("snakesim", ["--scenario", "concertina", "--adapt", "on"], "needs the lateral-undulation gait"),
    ("snakesim", ["--scenario", "corridor", "--adapt", "on"], "needs the lateral-undulation gait"),
    ("snakesim", ["--adapt-escape", "20"], "--adapt-escape: only with --adapt on"),
    ("snakesim", ["--adapt", "on", "--prior", "none", "--sensor-range", "2"],
     "--sensor-range: only with --adapt on --prior sensor"),
    ("snakesim", ["--serp-amp", "20"], "--serp-amp: only with the serpenoid"),
    ("snakesim", ["--scenario", "serpenoid", "--v-shape", "0.2"], "--v-shape: only with"),
    ("snakesim", ["--roll-s", "1"], "--roll-s: only with --scenario lateral-rolling"),
    ("snakesim", ["--dirctl", "0.7,1,0.05,25"], "--dirctl: only with --dir-mode predictive"),
    ("snakesim", ["--friction", "viscous", "--mu-n", "1"], "--mu-n: only with --friction coulomb"),
    ("snakesim", ["--c-t", "1"], "--c-t: only with --friction viscous"),
    ("snakesim", ["--mu-obstacle", "0.5"], "--mu-obstacle: only with obstacles"),
    ("snakesim", ["--csv-torques"], "--csv-torques: only with --csv"),
    ("snakesim", ["--scenario", "serpenoid", "--curve-csv", "c.csv"], "--curve-csv: only with"),
    ("snakesim", ["--imu-noise", "1"], "--imu-noise: only with --plant-can or --bus-quantize"),
    ("snakesim", ["--bus-seed", "2"], "--bus-seed: only with --bus-quantize"),
    ("snakesim", ["--lockstep"], "--lockstep: only with --plant-can"),
    ("snakesim", ["--bus-timeout", "2"], "--bus-timeout: only with --plant-can"),
    ("snakesim", ["--can-base-id", "0x200"], "--can-base-id: only with a CAN bus"),
    ("snakesim", ["--bus-quantize", "--stale-ticks", "3", "--contact-log"],
     "--contact-log: only with a run off the bus"),
    ("snakesim", ["--ctl-csv", "x.csv"], "unknown option '--ctl-csv'"),
    ("snakesim", ["--obstacles-out", ""], "--obstacles-out: empty file name"),
    ("snakesim", ["--plant-can", ""], "--plant-can: empty interface name"),
    ("snakesim", ["--can", ""], "--can: empty interface name"),
    ("snakesim", ["--csv", ""], "--csv: empty file name"),
    ("snakectl", ["--can", "vcan0", "--csv", "x.csv"], "--csv is not a snakectl option"),
    ("snakectl", ["--can", "vcan0", "--obstacles", "o.csv"], "--obstacles is not a snakectl option"),
    ("snakectl", ["--can", "vcan0", "--mass", "2"], "--mass is not a snakectl option"),
    ("snakectl", ["--can", "vcan0", "--plant-can", "vcan1"], "--plant-can is not a snakectl option"),
    ("snakectl", ["--can", "vcan0", "--serp-amp", "20"], "--serp-amp: only with the serpenoid"),
    ("snakectl", ["--can", "vcan0", "--scenario", "peg-field"], "not on the closed-loop bus"),
    ("snakectl", ["--can", "vcan0", "--ctl-csv", ""], "--ctl-csv: empty file name"),
    ("snakectl", ["--can", ""], "--can: empty interface name"),
    # values within the option's range that the firmware's configuration check refuses:
    # the line names the option
    ("snakesim", ["--adapt", "on", "--adapt-adv-max", "0.1"], "--adapt-adv-max: "),
    ("snakesim", ["--adapt", "on", "--adapt-lat-max", "0.05"], "--adapt-lat-max: "),
    ("snakesim", ["--adapt", "on", "--half-length", "1"], "--adapt-adv-max: "),
    ("snakesim", ["--dir-mode", "predictive", "--dirctl", "1000,1,0.05,25"], "--dirctl G: "),
    ("snakectl", ["--can", "vcan0", "--dir-mode", "predictive", "--dirctl", "0.7,0,0.05,25"],
     "--dirctl K: "),
    # the lattice would need more pegs than the world holds: refused, not cut
    ("snakesim", ["--scenario", "peg-field", "--links", "64", "--half-length", "10",
                  "--field-length", "1000"], "--field-length: "),
    # more frames in flight than the in-process bus holds: refused, not dropped
    ("snakesim", ["--bus-quantize", "--links", "64", "--bus-latency-ms", "10000"],
     "--bus-latency-ms: "),
]


@pytest.mark.parametrize("prog,args,fragment", REFUSED)
def test_refused_in_one_line(prog, args, fragment, tmp_path):
    r = run(prog, *args, "--duration", "1", cwd=tmp_path)
    assert r.returncode == 2, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{prog}: ") and fragment in lines[0], r.stderr
    assert list(tmp_path.iterdir()) == []  # nothing written


ADAPT_RANGE = re.compile(r"^- `(--[-a-z]+) [^`]*`: .*\(([-0-9.e+]+) to ([-0-9.e+]+); default "
                         r"[^;]*; only with --adapt on\)$", re.M)


def test_adapt_values_in_range_are_taken_or_refused_by_name(tmp_path):
    """Each --adapt-* number at both ends of its range: the run starts, or
    the line names the option (never a bare SNAKE_E_RANGE)."""
    md = run("snakesim", "--help-markdown").stdout
    rows = ADAPT_RANGE.findall(md)
    assert len(rows) >= 15, rows
    for name, lo, hi in rows:
        for v in (lo, hi):
            r = run("snakesim", "--adapt", "on", name, v, "--duration", "0.02", "--quiet",
                    cwd=tmp_path)
            assert r.returncode == 0 or (r.returncode == 2 and f"{name}: " in r.stderr), \
                (name, v, r.returncode, r.stderr)


@pytest.mark.parametrize("value", ["0.1,2,1,90", "2,0.001,0,0.01"])
def test_dirctl_range_ends_are_taken(value, tmp_path):
    r = run("snakesim", "--dir-mode", "predictive", "--dirctl", value, "--duration", "0.02",
            "--quiet", cwd=tmp_path)
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("prog", ["snakesim", "snakectl"])
def test_zero_ticks_is_refused(prog, tmp_path):
    r = run(prog, "--can", "vcan0", "--duration", "0", cwd=tmp_path) if prog == "snakectl" \
        else run(prog, "--duration", "0", cwd=tmp_path)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "--duration: 0 s is less than one control period" in lines[0]
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("what", ["--help", "--help-markdown", "--list-options"])
def test_usage_into_a_full_device_is_exit_4(prog, what):
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    with open("/dev/full", "w") as full:
        r = subprocess.run([str(PROGRAMS[prog]), what], stdout=full, stderr=subprocess.PIPE,
                           text=True, timeout=60)
    assert r.returncode == 4, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{prog}: "), r.stderr


# ---- the output writer -----------------------------------------------------

def leftovers(folder):
    """Temporary files (hidden, mkstemp-named) left in folder."""
    return [p.name for p in folder.iterdir() if p.name.startswith(".")]


def sim(*args, cwd):
    return run("snakesim", "--duration", "0.5", "--quiet", *args, cwd=cwd)


def test_fifo_is_written_in_place(tmp_path):
    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    got = {}

    def reader():
        with open(fifo, "rb") as f:
            got["data"] = f.read()

    th = threading.Thread(target=reader)
    th.start()
    r = sim("--csv", fifo, cwd=tmp_path)
    th.join(60)
    assert r.returncode == 0, r.stderr
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert got["data"].startswith(b"t,px,py,theta_bar,theta_ref")
    assert got["data"].count(b"\n") == 51
    assert leftovers(tmp_path) == []


def test_dev_null_stays_a_device(tmp_path):
    r = sim("--csv", "/dev/null", "--obstacles-out", "/dev/null", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize("dangling", [False, True])
def test_symlink_is_followed(tmp_path, dangling):
    target, link = tmp_path / "real.csv", tmp_path / "link.csv"
    if not dangling:
        target.write_text("old\n")
    link.symlink_to("real.csv")
    r = sim("--csv", link, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert link.is_symlink() and os.readlink(link) == "real.csv"
    assert target.read_text().startswith("t,px,py")
    assert leftovers(tmp_path) == []


def test_unrelated_tmp_file_and_mode_are_kept(tmp_path):
    out, tmp, obs = tmp_path / "out.csv", tmp_path / "out.csv.tmp", tmp_path / "obs.csv.tmp"
    out.write_text("old\n")
    os.chmod(out, 0o640)
    tmp.write_text("precious\n")
    obs.write_text("precious too\n")
    r = run("snakesim", "--scenario", "peg-field", "--duration", "0.2", "--quiet", "--csv", out,
            "--obstacles-out", tmp_path / "obs.csv", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert stat.S_IMODE(os.stat(out).st_mode) == 0o640
    assert out.read_text().startswith("t,px,py")
    assert tmp.read_text() == "precious\n" and obs.read_text() == "precious too\n"
    assert (tmp_path / "obs.csv").read_text().startswith("x,y,r\n")
    assert leftovers(tmp_path) == []


def test_new_file_gets_the_umask_mode(tmp_path):
    out = tmp_path / "new.csv"
    old = os.umask(0o027)
    try:
        r = sim("--csv", out, cwd=tmp_path)
    finally:
        os.umask(old)
    assert r.returncode == 0, r.stderr
    assert stat.S_IMODE(os.stat(out).st_mode) == 0o640


def test_failed_run_leaves_the_old_file(tmp_path):
    out = tmp_path / "out.csv"
    out.write_text("old\n")
    r = sim("--csv", out, "--curve-csv", "/dev/full", cwd=tmp_path)
    assert r.returncode == 4, r.stderr
    assert r.stderr.strip() == "snakesim: writing '/dev/full' failed: No space left on device"
    assert out.read_text() == "old\n"
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_signal_leaves_no_temporary(tmp_path, sig):
    out = tmp_path / "out.csv"
    out.write_text("old\n")
    p = subprocess.Popen([str(SNAKESIM), "--duration", "100000", "--quiet", "--csv", str(out)],
                         cwd=tmp_path, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not leftovers(tmp_path) and time.monotonic() < deadline and p.poll() is None:
            time.sleep(0.05)
        assert leftovers(tmp_path), "the run's temporary file never appeared"
        p.send_signal(sig)
        _, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert p.returncode == EXIT_INTERRUPTED, err
    assert err.strip() == "snakesim: interrupted"
    assert leftovers(tmp_path) == []
    assert out.read_text() == "old\n"


# ---- the reported heading --------------------------------------------------

@pytest.mark.parametrize("args", [["--duration", "40"],
                                  ["--duration", "5"],
                                  ["--scenario", "serpenoid", "--duration", "45",
                                   "--heading", "0:0,20:170"]])
def test_summary_heading_is_the_final_heading_metric(tmp_path, args):
    from snaketools.analysis import metrics, reading
    csv = tmp_path / "run.csv"
    r = run("snakesim", *args, "--csv", csv)
    assert r.returncode == 0, r.stderr
    m = re.search(r"heading \(mean over the last 10 s\) (-?[0-9.]+) deg", r.stderr)
    assert m, r.stderr
    want = metrics.analyze(reading.load_run(csv))["final_heading"]["mean_theta_bar_deg"]
    assert abs(float(m.group(1)) - want) <= 0.05 + 1e-9, (m.group(1), want)


def test_docs_option_list_is_the_programs():
    """docs/simulator.md holds snakesim --help-markdown between its markers (make sim-docs)."""
    doc = (ROOT / "docs" / "simulator.md").read_text()
    m = re.search(r"<!-- BEGIN GENERATED: snakesim --help-markdown -->\n\n(.*?)\n<!-- END GENERATED -->",
                  doc, re.S)
    assert m, "docs/simulator.md has no generated option list"
    assert m.group(1) == run("snakesim", "--help-markdown").stdout, "run make sim-docs"
