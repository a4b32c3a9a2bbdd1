# SPDX-License-Identifier: MIT
"""The results store: one SQLite file, one row per run, keyed by the run's
key (spec.runs: a hash of the program's bytes, the full command and the
metric collector). A row is written as soon as its run returns, so an
interrupted study keeps what it finished; the key makes a re-run skip it,
and a changed program gives new keys (its old rows stay, unused).
"""
from __future__ import annotations

import json
import sqlite3
import time

SCHEMA = """
CREATE TABLE IF NOT EXISTS runs (
    key      TEXT PRIMARY KEY,
    study    TEXT NOT NULL,
    case_name TEXT NOT NULL,
    params   TEXT NOT NULL,   -- JSON: the axis values
    command  TEXT NOT NULL,   -- JSON: the program and its argv
    status   TEXT NOT NULL,   -- ok | failed | timeout
    rc       INTEGER,         -- exit status (NULL after a time-out)
    error    TEXT NOT NULL,   -- the last stderr line of a failed run
    wall_s   REAL,
    worker   TEXT,
    finished REAL,            -- Unix time
    metrics  TEXT NOT NULL    -- JSON: the collector's flat dict
)"""


class Store:
    def __init__(self, path):
        self.path = str(path)
        self.db = sqlite3.connect(self.path, timeout=60)
        self.db.execute("PRAGMA journal_mode=WAL")
        self.db.execute("PRAGMA synchronous=NORMAL")   # a crash of the study keeps every commit
        self.db.execute(SCHEMA)
        self.db.commit()

    def close(self):
        self.db.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def done_keys(self, keys, retry_failed=False):
        """The keys among `keys` that have a row (ok rows only with retry_failed)."""
        have = set()
        keys = list(keys)
        q = "SELECT key FROM runs WHERE key IN ({})" + (" AND status = 'ok'" if retry_failed else "")
        for i in range(0, len(keys), 500):
            chunk = keys[i:i + 500]
            have.update(k for (k,) in self.db.execute(q.format(",".join("?" * len(chunk))), chunk))
        return have

    def put(self, study, run, row):
        self.db.execute(
            "INSERT OR REPLACE INTO runs VALUES (?,?,?,?,?,?,?,?,?,?,?,?)",
            (run["key"], study, run["case"], json.dumps(run["params"]),
             json.dumps([run["program"], *run["argv"]]), row["status"], row["rc"], row["error"],
             row.get("wall_s"), row.get("worker"), time.time(), json.dumps(row["metrics"])))
        self.db.commit()

    def rows(self, runs):
        """The stored rows of `runs`, in their order, as flat dicts: key, case,
        the axis values, status, rc, error, wall_s, worker, then the metrics."""
        by_key = {}
        keys = [r["key"] for r in runs]
        for i in range(0, len(keys), 500):
            chunk = keys[i:i + 500]
            cur = self.db.execute(
                "SELECT key, case_name, params, status, rc, error, wall_s, worker, metrics "
                f"FROM runs WHERE key IN ({','.join('?' * len(chunk))})", chunk)
            for key, case, params, status, rc, err, wall, worker, metrics in cur:
                d = {"key": key, "case": case, **json.loads(params), "status": status, "rc": rc,
                     "error": err, "wall_s": wall, "worker": worker, "ok": status == "ok"}
                for k, v in json.loads(metrics).items():
                    d.setdefault(k, v)
                by_key[key] = d
        return [by_key[k] for k in keys if k in by_key]

    def count(self):
        return self.db.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
