# SPDX-License-Identifier: MIT
"""One run: the task a Dask worker executes. It starts the program as a
process in its own temporary folder, waits for it (the study's time-out),
collects the metrics from the run's CSV and returns the row. It never
raises: a non-zero exit, a time-out or unusable output is a failed row
with the exit code (None after a time-out) and the last stderr line."""
from __future__ import annotations

import os
import signal
import socket
import subprocess
import tempfile
import time

from . import collect


def _last_line(text):
    lines = [ln.strip() for ln in (text or "").splitlines() if ln.strip()]
    return lines[-1] if lines else ""


def warm():
    """Import what run_one's metrics need (once per worker process)."""
    from ..analysis import metrics, reading  # noqa: F401
    return True


def run_one(run):
    t0 = time.monotonic()
    row = {"key": run["key"], "status": "failed", "rc": None, "error": "",
           "worker": f"{socket.gethostname()}:{os.getpid()}", "metrics": {}}
    with tempfile.TemporaryDirectory(prefix="snakestudy-") as tmp:
        csv = os.path.join(tmp, "run.csv")
        argv = [run["program"], *run["argv"]]
        if run["csv_option"]:
            argv += [run["csv_option"], csv]
        try:
            p = subprocess.Popen(argv, cwd=tmp, stdin=subprocess.DEVNULL,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                                 start_new_session=True)
        except OSError as exc:
            row["error"] = f"{argv[0]}: {exc.strerror}"
            return _done(row, t0)
        try:
            _, err = p.communicate(timeout=run["timeout"])
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            _, err = p.communicate()
            row["status"] = "timeout"
            row["error"] = f"timed out after {run['timeout']:g} s; {_last_line(err)}".rstrip("; ")
            return _done(row, t0)
        row["rc"] = p.returncode
        if p.returncode != 0:
            row["error"] = _last_line(err) or "(no message)"
            return _done(row, t0)
        try:
            row["metrics"] = collect.collect(run["collect"], run["collect_args"], csv)
        except Exception as exc:  # noqa: BLE001 - any metric failure is this run's failure
            row["error"] = f"metrics: {type(exc).__name__}: {exc}"
            return _done(row, t0)
        row["status"] = "ok"
    return _done(row, t0)


def _done(row, t0):
    row["wall_s"] = time.monotonic() - t0
    return row
