# SPDX-License-Identifier: MIT
"""Execution on Dask distributed: a LocalCluster sized to the machine, or
an existing scheduler; each run one task (runner.run_one); rows stored as
they come back, with a progress bar (runs done, failed, time to go)."""
from __future__ import annotations

import contextlib
import logging
import os
import sys
import time


class ClusterError(Exception):
    """The scheduler could not be reached or the cluster not started."""


@contextlib.contextmanager
def client(scheduler=None, workers=None):
    """A dask.distributed Client: to `scheduler` (tcp://HOST:PORT) if given,
    else to a LocalCluster of `workers` single-threaded worker processes
    (default: one per CPU)."""
    from dask.distributed import Client, LocalCluster
    cluster = None
    try:
        if scheduler:
            c = Client(scheduler, timeout="30s")
        else:
            cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                                   processes=True, host="127.0.0.1", dashboard_address=None,
                                   silence_logs=logging.CRITICAL)
            c = Client(cluster)
    except Exception as exc:  # noqa: BLE001 - unreachable, refused, a nanny that died: one line
        if cluster is not None:
            cluster.close()
        raise ClusterError(f"{scheduler or 'LocalCluster'}: {exc}") from None
    try:
        yield c
    finally:
        c.close()
        if cluster is not None:
            cluster.close()


def n_workers(c):
    return len(c.scheduler_info().get("workers", {}))


def _progress(total, enabled, label):
    from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                               TimeElapsedColumn, TimeRemainingColumn)
    from rich.console import Console
    p = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                 TextColumn("failed {task.fields[failed]}"), TimeElapsedColumn(),
                 TextColumn("to go"), TimeRemainingColumn(),
                 console=Console(file=sys.stderr), disable=not enabled, transient=False)
    return p, label


def execute(c, study_name, todo, store, progress=True, on_row=None):
    """Submit the runs `todo` to client c and store each row as it returns.
    A task whose workers kept dying (dask's KilledWorker) is a failed row.
    Returns (ok, failed) counts."""
    from dask.distributed import as_completed
    from .runner import run_one
    by_key = {f"snake-run-{r['key']}": r for r in todo}
    futs = [c.submit(run_one, r, key=k, pure=False) for k, r in by_key.items()]
    ok = failed = 0
    tty = sys.stderr.isatty()
    prog, label = _progress(len(todo), progress and tty, study_name)
    step = max(1, len(todo) // 10)
    t0 = time.monotonic()
    with prog:
        task = prog.add_task(label, total=len(todo), failed=0)
        for f in as_completed(futs):
            run = by_key[f.key]
            try:
                row = f.result()
            except Exception as exc:  # noqa: BLE001 - the cluster gave up on this task
                row = {"key": run["key"], "status": "failed", "rc": None,
                       "error": f"dask: {type(exc).__name__}: {exc}"[:500], "worker": None,
                       "wall_s": None, "metrics": {}}
            f.release()
            store.put(study_name, run, row)
            if row["status"] == "ok":
                ok += 1
            else:
                failed += 1
            prog.update(task, advance=1, failed=failed)
            n = ok + failed
            if progress and not tty and (n % step == 0 or n == len(todo)):
                left = (time.monotonic() - t0) / n * (len(todo) - n)
                sys.stderr.write(f"study {study_name}: {n}/{len(todo)} done, {failed} failed, "
                                 f"~{left:.0f} s to go\n")
            if on_row is not None:
                on_row(run, row)
    return ok, failed
