# SPDX-License-Identifier: MIT
"""snaketools tune: a tiny Optuna study (3 trials of 2 short runs each, on a
LocalCluster of 2 workers) completes, keeps the tuning and held-out seeds
apart, and the snaketools study command it prints reproduces its best score."""
import os
import pathlib
import re
import shlex
import subprocess
import sys
import textwrap

import pytest

SNAKESIM = os.environ.get("SNAKESIM", "build/bin/snakesim")
BIN = pathlib.Path(sys.executable).parent
HANG = 600  # s: a hang guard only


@pytest.fixture(scope="module")
def tuned(tmp_path_factory):
    d = tmp_path_factory.mktemp("tune")
    f = d / "tiny.toml"
    f.write_text(textwrap.dedent("""\
        [study]
        name = "tiny-tune"
        program = "snakesim"
        timeout = 300

        [options]
        scenario = "peg-field"
        density = 8
        links = 10
        duration = 10
        quiet = true
        adapt = "on"

        [axes]
        seed = { values = [1] }

        [metrics]
        collect = "obstacle"
        x_goal = 1.0

        [tune]
        trials = 3
        sampler_seed = 7
        train_seeds = [1, 2]
        eval_seeds = [3, 4]
        objective = [ { metric = "success", weight = 1.0 },
                      { metric = "forward_speed_mps", weight = 1.0 } ]

        [tune.params]
        v-shape = { low = 0.2, high = 0.4 }
        """))
    env = dict(os.environ, SNAKESIM=os.path.abspath(SNAKESIM))
    cmd = [str(BIN / "snaketools"), "tune", str(f), "--workers", "2", "--out", str(d / "out"),
           "--no-progress"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=HANG, env=env)
    return {"dir": d, "r": r, "cmd": cmd, "env": env}


def test_tiny_tune_completes_with_seeds_apart(tuned):
    r = tuned["r"]
    assert r.returncode == 0, r.stderr
    assert re.search(r"tune tiny-tune: 3 trials \(\d pruned\), best trial \d: objective", r.stdout)
    assert "tuning seeds 1,2 (2 runs; used to choose): success " in r.stdout
    assert "held-out seeds 3,4 (2 runs; never seen while tuning): success " in r.stdout
    assert "held-out evaluation seeds 3,4 are not used while tuning" in r.stderr
    assert len(re.findall(r"trial \d: [0-9.]+ \{'v-shape'", r.stderr)) == 3
    assert (tuned["dir"] / "out" / "tune.journal").stat().st_size > 0


def test_best_command_reproduces_the_score(tuned):
    out = tuned["r"].stdout
    best = re.search(r"best trial \d: objective ([0-9.]+)", out).group(1)
    line = out.strip().splitlines()[-1].strip()
    argv = shlex.split(line)
    assert argv[:2] == ["snaketools", "study"] and argv[-1] == "--fresh"
    r = subprocess.run([str(BIN / "snaketools"), *argv[1:], "--no-progress",
                        "--out", str(tuned["dir"] / "repro")],
                       capture_output=True, text=True, timeout=HANG, env=tuned["env"])
    assert r.returncode == 0, r.stderr
    assert "2 to run" in r.stderr                 # --fresh: the runs ran again
    assert f"objective: {best} (" in r.stdout


def test_a_second_tune_continues_the_optuna_study(tuned):
    r = subprocess.run(tuned["cmd"], capture_output=True, text=True, timeout=HANG,
                       env=tuned["env"])
    assert r.returncode == 0, r.stderr
    assert "trial 3" not in r.stderr               # 3 trials were done: none more
    assert r.stdout == tuned["r"].stdout
