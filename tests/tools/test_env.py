# SPDX-License-Identifier: MIT
"""Obstacles through snakesim and the tools (docs/obstacles.md): obstacle
files (pegs, walls, bad rows), the contact/energy columns, sensing (threshold,
noise), the penetration bound in every obstacle scenario, the adaptive
generator reading only what its sensors report, the second field generator,
the obstacle metrics (gait cycle, deflection, jam fraction), the pictures and
a small comparison through the study engine (studies/env-*.toml, the results
file, the report from it, the goals)."""
import re
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from snaketools.analysis import env_goals, envplot, metrics, reading

ROOT = pathlib.Path(__file__).resolve().parents[2]
SNAKESIM = os.environ.get("SNAKESIM", str(ROOT / "build" / "bin" / "snakesim"))
SNAKETOOLS = [sys.executable, "-m", "snaketools.cli"]
PEN_BOUND = 0.001  # m, docs/obstacles.md section 1 (0.72 mm at k = 2e6; 1.37 mm at the former 2e5)


def sim(*args):
    if not os.path.exists(SNAKESIM):
        pytest.fail(f"{SNAKESIM} not built (make snakesim)")
    return subprocess.run([SNAKESIM, *map(str, args)], capture_output=True, text=True)


def load(path):
    return reading.load_run(path, need_body=True)


@pytest.mark.parametrize("text, line, what", [
    ("x,y,r\n1,2,0.05\n1,2\n", 3, "3 numbers x,y,r"),
    ("x,y,r\n1,2,-0.05\n", 2, "r >= 0"),
    ("1,2,0.05\n", 1, "header line"),
    ("x,y,r\n1,2,0.05\nx0,y0,x1,y1,r\n0,0,1,nan,0\n", 4, "5 numbers"),
    ("x,y,r\n1,2,0.05,7\n", 2, "3 numbers"),
    ("", 1, "empty"),
])
def test_bad_obstacle_file_names_the_row_and_exits_2(tmp_path, text, line, what):
    f = tmp_path / "obs.csv"
    f.write_text(text)
    out = tmp_path / "run.csv"
    r = sim("--obstacles", f, "--duration", 0.1, "--csv", out)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and f"{f}:{line}:" in lines[0] and what in lines[0]
    assert not out.exists()  # nothing written for a refused run


def test_endless_or_binary_obstacle_file_exits_2(tmp_path):
    """/dev/zero never ends and holds no newline (found by fuzz_snakesim_args
    as a 10-s timeout on /dev/full): not a regular file, one line, exit 2, at
    once."""
    out = tmp_path / "run.csv"
    r = subprocess.run([SNAKESIM, "--obstacles", "/dev/zero", "--duration", "0.1", "--csv", str(out)],
                       capture_output=True, text=True, timeout=120)  # a hang guard: it exits at once
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "'/dev/zero' is not a regular file" in lines[0]
    assert not out.exists()


def test_unreadable_obstacle_file_exits_2(tmp_path):
    r = sim("--obstacles", tmp_path / "missing.csv", "--duration", 0.1)
    assert r.returncode == 2 and "cannot read" in r.stderr


def test_obstacle_file_pegs_and_walls_and_columns(tmp_path):
    f = tmp_path / "obs.csv"
    # a peg the swinging body reaches with the paper's start (clear of the
    # start body, which a file's obstacles must be: test_obstacles_cli.py), and
    # a wall along it
    f.write_text("# a peg and a wall\nx,y,r\n0.5,-0.102,0.05\n\nx0,y0,x1,y1,r\n-1,0.2,1,0.2,0.0\n")
    csv, back = tmp_path / "run.csv", tmp_path / "back.csv"
    r = sim("--obstacles", f, "--start", "paper", "--duration", 4, "--quiet", "--csv", csv,
            "--obstacles-out", back)
    assert r.returncode == 0, r.stderr
    run = load(csv)
    n = run.links
    for c in [f"u_{i}" for i in range(1, n)] + ["energy", "pen"] + \
             [f"{p}_{i}" for p in ("fc", "sc", "sd") for i in range(1, n + 1)]:
        assert c in run, c
    fc = np.array([run[f"fc_{i}"] for i in range(1, n + 1)])
    k, t = np.unravel_index(np.argmax(fc), fc.shape)  # the strongest contact
    assert fc[k, t] > 0 and run[f"sd_{k + 1}"][t] == -1.0  # the peg is on the right
    assert abs(run[f"sc_{k + 1}"][t]) <= 0.1
    assert np.all(np.diff(run["energy"]) >= 0) and run["energy"][-1] > 0
    pegs, walls = envplot.load_obstacles(back)
    np.testing.assert_allclose(pegs, [[0.5, -0.102, 0.05]])
    np.testing.assert_allclose(walls, [[-1, 0.2, 1, 0.2, 0.0]])


def test_flat_runs_keep_their_columns_unless_asked(tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    assert sim("--duration", 0.5, "--quiet", "--csv", a).returncode == 0
    assert sim("--duration", 0.5, "--quiet", "--csv", b, "--contact-log").returncode == 0
    ha = a.read_text().splitlines()[0].split(",")
    hb = b.read_text().splitlines()[0].split(",")
    assert ha[-1] == "s_head" and "fc_1" not in ha
    assert hb[:len(ha)] == ha and "energy" in hb and "fc_1" in hb


def test_threshold_and_noise(tmp_path):
    base = ["--scenario", "peg-field", "--seed", 3, "--density", 8, "--duration", 15, "--quiet"]
    a, b, c = tmp_path / "a.csv", tmp_path / "b.csv", tmp_path / "c.csv"
    assert sim(*base, "--csv", a).returncode == 0
    assert sim(*base, "--csv", b, "--contact-threshold", 1e4).returncode == 0
    assert sim(*base, "--csv", c, "--contact-noise", 2.0).returncode == 0
    ra, rb, rc = load(a), load(b), load(c)
    fa = np.array([ra[f"fc_{i}"] for i in range(1, 11)])
    fb = np.array([rb[f"fc_{i}"] for i in range(1, 11)])
    fcn = np.array([rc[f"fc_{i}"] for i in range(1, 11)])
    assert fa.max() > 1.0 and fb.max() == 0.0  # nothing passes a 10 kN threshold
    # the plain gait does not listen: the same motion whatever is sensed
    np.testing.assert_array_equal(ra["px"], rc["px"])
    touched = fa > 0.5
    assert np.any(np.abs(fcn[touched] - fa[touched]) > 0.1)  # noisy where touched


def test_adaptive_reads_only_its_sensors(tmp_path):
    """Without its range sensor and with every contact below the threshold,
    the adaptive generator knows nothing: with its escape off it is the plain
    gait, exactly; with the escape on (default) it fades to the head-ward
    serpenoid after --adapt-search-after s without a contact, and nothing else.
    Its real body (--adapt-body on, the default: a pose estimate from the joint
    feedback and the IMU) and its jam detection (on sensed forces) see nothing
    either: the same run with them as without."""
    base = ["--scenario", "peg-field", "--seed", 5, "--density", 8, "--duration", 20, "--quiet"]
    a, b, c = tmp_path / "a.csv", tmp_path / "b.csv", tmp_path / "c.csv"
    deaf = ["--adapt", "on", "--prior", "none", "--contact-threshold", 1e4]
    assert sim(*base, "--csv", a).returncode == 0
    assert sim(*base, "--csv", b, *deaf, "--adapt-escape", 0).returncode == 0
    assert sim(*base, "--csv", c, *deaf).returncode == 0
    ra, rb, rc = load(a), load(b), load(c)
    np.testing.assert_array_equal(ra["px"], rb["px"])
    np.testing.assert_array_equal(ra.phi_ref(), rb.phi_ref())
    d, e = tmp_path / "d.csv", tmp_path / "e.csv"
    assert sim(*base, "--csv", d, *deaf, "--adapt-escape", 0, "--adapt-body", "off").returncode == 0
    assert sim(*base, "--csv", e, *deaf, "--adapt-escape", 0, "--adapt-jam", 1).returncode == 0
    np.testing.assert_array_equal(ra.phi_ref(), load(d).phi_ref())
    np.testing.assert_array_equal(ra.phi_ref(), load(e).phi_ref())
    early = ra["t"] < 2.985  # the 300th quiet tick (t = 2.99 s) is the first of the fade
    np.testing.assert_array_equal(ra.phi_ref()[early], rc.phi_ref()[early])
    assert np.abs(rc.phi_ref() - ra.phi_ref()).max() > 0.05


def test_adapt_needs_lateral_undulation():
    r = sim("--scenario", "peg-field", "--gait", "serpenoid", "--adapt", "on")
    assert r.returncode == 2 and "--adapt on" in r.stderr


@pytest.mark.parametrize("args", [
    ["--scenario", "peg-field"],
    ["--scenario", "peg-field", "--seed", 2, "--density", 8],
    ["--scenario", "peg-field", "--seed", 2, "--density", 8, "--adapt", "on"],
    ["--scenario", "peg-field", "--seed", 2, "--density", 8, "--gait", "serpenoid"],
    ["--scenario", "corridor"],
])
def test_penetration_bound_in_every_obstacle_scenario(tmp_path, args):
    csv = tmp_path / "run.csv"
    r = sim(*args, "--duration", 30, "--csv", csv)
    assert r.returncode == 0, r.stderr
    run = load(csv)
    assert 0 < run["pen"].max() < PEN_BOUND
    assert "largest penetration" in r.stderr


def test_random_fields_are_seeded_and_non_overlapping(tmp_path):
    a, b, c = tmp_path / "a.csv", tmp_path / "b.csv", tmp_path / "c.csv"
    for out, seed in ((a, 7), (b, 7), (c, 8)):
        assert sim("--scenario", "peg-field", "--seed", seed, "--density", 6, "--duration", 0.1,
                   "--quiet", "--obstacles-out", out).returncode == 0
    pa, _ = envplot.load_obstacles(a)
    pb, _ = envplot.load_obstacles(b)
    pc, _ = envplot.load_obstacles(c)
    np.testing.assert_array_equal(pa, pb)
    assert pa.shape != pc.shape or not np.array_equal(pa, pc)
    d = np.hypot(pa[:, None, 0] - pa[None, :, 0], pa[:, None, 1] - pa[None, :, 1])
    need = pa[:, None, 2] + pa[None, :, 2] + 0.02 - 1e-9
    np.fill_diagonal(d, np.inf)
    assert np.all(d >= need)
    area = 6.0 * (2.0 + 0.5 + 4.0)  # |y| <= 3, from -N l - 0.5 to N l + 4
    assert abs(len(pa) - 6 * area) <= 0.1 * 6 * area


class FakeRun:
    def __init__(self, t, px, extra=None):
        self.t = np.asarray(t, float)
        self.cols = {"px": np.asarray(px, float), "py": np.zeros(len(t))}
        self.cols.update(extra or {})
        self.links = 2
        self.n = len(t)

    def __contains__(self, k):
        return k in self.cols

    def __getitem__(self, k):
        return self.cols[k]


def summary_wilson(k, n):
    from snaketools.study import summary
    return summary.wilson(k, n)


def test_gait_cycle_deflection_and_jam_fraction():
    """gait_cycle: the middle joint's reference period (a 5.3-s sine plus a
    weaker 1.1-s one); body lengths per cycle; deflection: the direction of
    the last 20 s of travel (45 deg left), undefined for a body that does
    not move; jam fraction = jammed time / duration."""
    t = np.arange(0, 90.001, 0.01)
    px = np.where(t < 70, 0.02 * t, 1.4 + 0.01 * (t - 70))
    py = np.where(t < 70, 0.0, 0.01 * (t - 70))
    extra = {f"phi_ref_{k}": np.zeros(len(t)) for k in range(1, 4)}
    extra["phi_ref_2"] = 0.5 * np.sin(2 * np.pi * t / 5.3) + 0.1 * np.sin(2 * np.pi * t / 1.1)
    extra.update({"x_1": np.full(len(t), -0.1), "y_1": np.zeros(len(t)),
                  "x_2": np.full(len(t), 0.1), "y_2": np.zeros(len(t))})
    run = FakeRun(t, px, extra)
    run.links = 4
    run.cols["py"] = py
    m = metrics.obstacle_metrics(run, x_goal=10.0)
    assert m["cycle_s"] == pytest.approx(5.3, rel=0.01)
    assert m["body_lengths_per_cycle"] == pytest.approx(m["forward_speed_mps"] * m["cycle_s"] / 0.8)
    assert m["deflection_deg"] == pytest.approx(45.0, abs=0.5)
    assert m["jam_fraction"] == pytest.approx(m["jammed_s"] / 90.0)
    still = FakeRun(t, np.zeros(len(t)))
    m = metrics.obstacle_metrics(still)
    assert m["deflection_deg"] is None and m["cycle_s"] is None and m["jam_fraction"] > 0.85


def test_obstacle_metrics_success_jams_cot():
    t = np.arange(0, 60.01, 0.1)
    px = np.where(t < 20, 0.05 * t, 1.0)          # moves 1 m, then stalls for 25 s
    px = np.where(t > 45, 1.0 + 0.2 * (t - 45), px)  # then runs to 4 m
    fc = np.where((t > 10) & (t < 12), 5.0, 0.0)
    run = FakeRun(t, px, {"energy": 0.5 * t, "fc_1": fc, "fc_2": 2 * fc,
                          "pen": np.full(len(t), 1e-3)})
    m = metrics.obstacle_metrics(run, x_goal=3.0)
    assert m["success"] and m["time_to_goal_s"] == pytest.approx(55.0, abs=0.11)
    assert m["jams"] == 1 and m["jammed_s"] == pytest.approx(25.5, abs=1.0)
    assert m["peak_contact_force_N"] == 10.0
    assert m["mean_contact_force_N"] == pytest.approx(15.0 * np.count_nonzero(fc) / len(t), rel=1e-9)
    assert m["cost_of_transport"] == pytest.approx(30.0 / (2 * 9.81 * 4.0), rel=1e-6)
    m2 = metrics.obstacle_metrics(run, x_goal=5.0)
    assert not m2["success"] and m2["time_to_goal_s"] is None
    back = FakeRun(t, -0.01 * t, {"energy": t})
    assert metrics.obstacle_metrics(back)["cost_of_transport"] is None


def _env_study(name, tmp_path, *args):
    out = tmp_path / name
    return subprocess.run([*SNAKETOOLS, "study", str(ROOT / "studies" / f"{name}.toml"),
                           "--program", SNAKESIM, "--fresh", "--workers", "2", "--no-progress",
                           "--out", str(out), *map(str, args)],
                          capture_output=True, text=True, cwd=ROOT), out


def test_small_comparison_through_the_study_engine(tmp_path):
    """studies/env-eval.toml on 2 held-out fields of 8 s: one table row per
    controller with the Wilson interval and every figure, the failed-run
    list, a results file without timings, the same report from that file,
    and the goals from it (marked met or MISSED)."""
    res = tmp_path / "results"
    r, out = _env_study("env-eval", tmp_path, "--set", "duration=8", "--axis", "seed=1001,1002",
                        "--results", res / "env-eval.csv")
    assert r.returncode == 0, r.stderr
    text = (out / "report.md").read_text()
    assert r.stdout == text
    assert "2 held-out random fields (darts) of 8 pegs/m^2, seeds 1001..1002; 12 runs." in text
    for name in ("plain LU", "serpenoid", "concertina", "adaptive (real body)"):
        row = [ln for ln in text.splitlines() if ln.startswith(f"| {name} |")]
        assert len(row) == 1, name
        cells = [c.strip() for c in row[0].strip("|").split("|")]
        assert len(cells) == 10 and cells[-1] == "2/2"
        k, n = map(int, cells[1].split(" ")[0].split("/"))
        lo, hi = summary_wilson(k, n)
        assert cells[1] == f"{k}/{n} [{lo:.2f}, {hi:.2f}]"
        assert " +- " in cells[2] and " +- " in cells[3] and "(" in cells[7]
        assert float(cells[8]) < 3.0  # mm, 8 s
    assert "Failed runs: none." in text
    head = (res / "env-eval.csv").read_text().splitlines()[0].split(",")
    assert "wall_s" not in head and "worker" not in head
    for col in ("success", "forward_speed_mps", "body_lengths_per_cycle", "cycle_s",
                "jam_fraction", "cost_of_transport", "deflection_deg", "max_penetration_m"):
        assert col in head, col
    again = subprocess.run([*SNAKETOOLS, "study", str(ROOT / "studies" / "env-eval.toml"),
                            "--program", SNAKESIM, "--set", "duration=8",
                            "--from-rows", str(res / "env-eval.csv")],
                           capture_output=True, text=True, cwd=ROOT)
    assert again.returncode == 0, again.stderr
    assert again.stdout == text
    assert env_goals.main(["--results", str(res), "--report", str(tmp_path / "goals.md")]) == 0
    goals = (tmp_path / "goals.md").read_text()
    assert "adaptive (real body):" in goals and not re.search(r"\b2 runs", goals)
    assert goals.count("**MISSED**") + goals.count("**met**") >= 3
    assert "density sweep: not measured" in goals and "anisotropic ground: not measured" in goals


def test_density_plot_and_a_failed_run_listed(tmp_path):
    """env-density on 1 field at 2 and 8 pegs/m^2 (5 s): the table per case
    and density and the success-against-density PNG; a run that fails
    (here: an option snakesim refuses, exit 2) is a listed failure counted
    in the success rate, not dropped."""
    r, out = _env_study("env-density", tmp_path, "--set", "duration=5", "--axis", "seed=2001",
                        "--axis", "density=2,8", "--case", "plain LU", "--case", "adaptive (real body)")
    assert r.returncode == 0, r.stderr
    text = (out / "report.md").read_text()
    assert "| plain LU | 2 | 0/1 [0.00, 0.79] |" in text and "| adaptive (real body) | 8 |" in text
    png = out / "success-vs-density.png"
    assert png.exists() and png.stat().st_size > 5000
    r, out = _env_study("env-density", tmp_path, "--set", "duration=5", "--set", "adapt-lead=-1",
                        "--axis", "seed=2001", "--axis", "density=2", "--case", "adaptive (real body)")
    assert r.returncode == 1
    text = (out / "report.md").read_text()
    assert "| adaptive (real body) | 2 | 0/1 [0.00, 0.79] |" in text
    assert "Failed runs (1; counted as failures, not dropped):" in text
    assert "- adaptive (real body) seed=2001 density=2: failed, exit 2: " in text


def test_clustered_fields_are_seeded_spaced_and_as_dense(tmp_path):
    """--field-gen clustered: deterministic by seed, the same count as the
    darts generator over the same region, radii in [0.035, 0.065], gaps of
    at least 3 cm, more clumped (a larger variance of pegs per 0.5 m cell);
    only with --seed."""
    def field(seed, *gen):
        out = tmp_path / f"f{seed}{''.join(gen)}.csv"
        r = sim("--scenario", "peg-field", "--seed", seed, "--density", 8, *gen, "--duration", 0.1,
                "--quiet", "--obstacles-out", out)
        assert r.returncode == 0, r.stderr
        return envplot.load_obstacles(out)[0]
    a, b = field(3001, "--field-gen", "clustered"), field(3001, "--field-gen", "clustered")
    c, darts = field(3002, "--field-gen", "clustered"), field(3001)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    assert len(a) == len(darts) == round(8 * 6.0 * (2.0 + 0.5 + 4.0))
    assert a[:, 2].min() >= 0.035 and a[:, 2].max() <= 0.065
    assert np.all(np.abs(a[:, 1]) <= 3.0) and a[:, 0].min() >= -1.5 and a[:, 0].max() <= 5.0
    d = np.hypot(a[:, None, 0] - a[None, :, 0], a[:, None, 1] - a[None, :, 1])
    np.fill_diagonal(d, np.inf)
    assert np.all(d >= a[:, None, 2] + a[None, :, 2] + 0.03 - 1e-9)

    def clump(p):
        h, _, _ = np.histogram2d(p[:, 0], p[:, 1], bins=[13, 12], range=[[-1.5, 5.0], [-3, 3]])
        return h.var() / h.mean()
    assert clump(a) > 1.25 * clump(darts)  # 1.00 against 0.75 (hard-core darts: under-dispersed)
    r = sim("--scenario", "peg-field", "--field-gen", "clustered", "--duration", 0.1)
    assert r.returncode == 2 and "--field-gen: only with --seed" in r.stderr
    r = sim("--scenario", "peg-field", "--seed", 1, "--field-gen", "poisson", "--duration", 0.1)
    assert r.returncode == 2 and "--field-gen" in r.stderr


def test_small_comparison_and_pictures(tmp_path, capsys):
    k = tmp_path / "k"
    k.mkdir()
    base = ["--scenario", "peg-field", "--seed", 1, "--density", 8, "--duration", 10, "--quiet"]
    csv, csv2 = k / "field_adaptive_01.csv", k / "field_LU_01.csv"
    assert sim(*base, "--adapt", "on", "--csv", csv).returncode == 0
    assert sim(*base, "--csv", csv2).returncode == 0
    obs = tmp_path / "obs.csv"
    assert sim("--scenario", "peg-field", "--seed", 1, "--density", 8, "--duration", 0.1,
               "--quiet", "--obstacles-out", obs).returncode == 0
    assert envplot.main([str(csv), "--obstacles", str(obs), "--out", str(tmp_path / "pics"),
                         "--gif"]) == 0
    for ext in ("field.png", "force.png", "gif"):
        p = tmp_path / "pics" / f"field_adaptive_01.{ext}"
        assert p.exists() and p.stat().st_size > 1000
    # several runs on one field: one overlay on common axes, a summary line each
    capsys.readouterr()
    assert envplot.main([str(csv), str(csv2), "--obstacles", str(obs), "--out", str(tmp_path / "pics"),
                         "--label", "adaptive", "--label", "plain"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [ln.split(":")[0] for ln in lines[:2]] == ["adaptive", "plain"]
    assert all("final heading" in ln and "forward" in ln for ln in lines[:2])
    for ext in ("field.png", "force.png"):
        p = tmp_path / "pics" / f"overlay.{ext}"
        assert p.exists() and p.stat().st_size > 1000
    runs = [reading.load_run(c, need_body=True) for c in (csv, csv2)]
    (x0, x1), (y0, y1) = envplot._limits(runs)
    for r in runs:
        assert x0 < r["px"].min() and r["px"].max() < x1 and y0 < r["py"].min() and r["py"].max() < y1
    # one --label per CSV, or none
    with pytest.raises(SystemExit) as e:
        envplot.main([str(csv), str(csv2), "--obstacles", str(obs), "--out", str(tmp_path / "pics"),
                      "--label", "only-one"])
    assert e.value.code == 2
