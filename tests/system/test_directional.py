# SPDX-License-Identifier: MIT
"""Directional control (docs/directional-control.md): the CLI values
and the goals the predictive controller with the lead-in meets, measured with
snaketools.analysis.turning on build/bin/snakesim (or $SNAKESIM)."""
import os
import pathlib
import subprocess

import pytest

from snaketools.analysis import turning as T

ROOT = pathlib.Path(__file__).resolve().parents[2]

SNAKESIM = pathlib.Path(os.environ.get("SNAKESIM", ROOT / "build" / "bin" / "snakesim"))


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    if not (SNAKESIM.is_file() and os.access(SNAKESIM, os.X_OK)):
        pytest.fail(f"simulator not found: {SNAKESIM}", pytrace=False)
    out = tmp_path_factory.mktemp("dir")
    res = {}
    for name, args in (("paper", ["--dir-mode", "relative", "--start", "paper"]),
                       ("new", ["--dir-mode", "predictive", "--start", "lead-in"])):
        run, _ = T.run_sim(SNAKESIM, out, name, args)
        res[name] = (run, T.summary(run))
    return res


def test_help_lists_the_new_values():
    r = subprocess.run([str(SNAKESIM), "--help"], capture_output=True, text=True)
    assert r.returncode == 0
    assert "relative|absolute|predictive" in r.stdout and "lead-in" in r.stdout
    assert "--csv-torques" in r.stdout


def test_bad_values_exit_2():
    for args in (["--dir-mode", "smith"], ["--start", "late"], ["--dirctl", "1,2"],
                 ["--dirctl", "0.01,1,0,20"]):
        r = subprocess.run([str(SNAKESIM), *args, "--duration", "1"], capture_output=True, text=True)
        assert r.returncode == 2, (args, r.stderr)


def test_torque_columns_give_a_finite_positive_energy(runs):
    run, m = runs["new"]
    assert all(f"u_{i}" in run for i in range(1, run.links))
    assert m["E"] > 0 and m["jpm"] > 0


def test_lead_in_has_no_reference_steps(runs):
    assert runs["new"][1]["ref_step"][0] <= 2.0
    assert runs["paper"][1]["ref_step"][0] > 10.0        # the paper's entry jumps


def test_predictive_beats_the_paper_reading_where_the_doc_says(runs):
    new, old = runs["new"][1], runs["paper"][1]
    assert new["pre_dev"] < 3.5 and new["pre_dev"] < old["pre_dev"] - 5.0
    assert new["settle"] is not None and new["settle"] < old["settle"] - 8.0
    assert new["overshoot"] <= 10.0
    assert new["v"] >= old["v"]
