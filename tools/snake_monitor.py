#!/usr/bin/env python3
"""snake_monitor.py - bus monitor of the snake robot's joint-reference protocol.

Listens on a SocketCAN interface (python-can) or analyses a recording, and
decodes every frame with cantools from firmware/can/snake.dbc. It shows, in
place in the terminal: per joint the latest reference, min/max, update rate;
the frame rate, tick rate and jitter, lost frames (sequence gaps), stale joints
(no update within --stale-ms), values beyond --joint-limit, unknown IDs, bad
lengths, and the controller's status and heartbeat.

  snake_monitor.py --iface vcan0 [--log run.asc] [--duration 10] [--check]
  snake_monitor.py --replay run.asc --summary-json summary.json --check

Exit status: 0; 1 when --check is given and the traffic broke the protocol
(the summary's "violations"); 2 for a usage or start-up error (one line on
stderr, e.g. a missing interface).
"""
from __future__ import annotations

import argparse
import collections
import errno
import json
import logging
import math
import os
import pathlib
import signal
import sys
import threading
import time

import cantools
import numpy as np

try:  # python-can is needed for live buses, logs and replays, not for Analyzer
    import can
except ImportError:  # pragma: no cover
    can = None

ROOT = pathlib.Path(__file__).resolve().parents[1]
DEFAULT_DBC = ROOT / "firmware" / "can" / "snake.dbc"
DBC_BASE = 0x100          # the DBC's IDs are written for this base ID
OFS_STATUS, OFS_HEARTBEAT, OFS_REF0, MAX_GROUPS = 0x00, 0x01, 0x10, 21
JOINTS_PER_FRAME = 3
MODES = {0: "INIT", 1: "RUN", 2: "STOP", 3: "FAULT"}
MAX_PENDING_TICKS = 8     # incomplete ticks kept while waiting for their frames
INTERVAL_WINDOW = 20000   # tick intervals kept for percentiles

# What --check counts as a protocol violation (summary key -> description).
VIOLATIONS = {
    "lost_frames": "reference frames lost (sequence gaps)",
    "duplicate_frames": "reference frames repeated with the same sequence number",
    "out_of_order_frames": "reference frames with an older sequence number than the last one",
    "unknown_id_frames": "frames with IDs outside the protocol (in the base's range or foreign)",
    "bad_length_frames": "frames with a DLC that is not the DBC's",
    "bad_value_frames": "reference frames with a NOT_USED marker in a used slot or a value in an unused one",
    "decode_errors": "frames cantools could not decode",
    "njoints_mismatch_frames": "frames whose NJoints differs from the expected joint count",
    "limit_violations": "joint references beyond --joint-limit",
    "stale_events": "joints that got no update within --stale-ms",
    "heartbeat_lost": "heartbeats lost (counter gaps)",
    "controller_errors": "status frames reporting FAULT or a non-zero LastStatus",
}


class Welford:
    """Running mean / variance / min / max of a stream of floats."""

    def __init__(self):
        self.n, self.mean, self.m2 = 0, 0.0, 0.0
        self.min, self.max = math.inf, -math.inf

    def add(self, x: float):
        self.n += 1
        d = x - self.mean
        self.mean += d / self.n
        self.m2 += d * (x - self.mean)
        self.min = min(self.min, x)
        self.max = max(self.max, x)

    @property
    def std(self) -> float:
        return math.sqrt(self.m2 / (self.n - 1)) if self.n > 1 else 0.0


class JointStats:
    __slots__ = ("latest", "min", "max", "updates", "t_first", "t_last", "stale", "limit_hits")

    def __init__(self):
        self.latest = math.nan
        self.min, self.max = math.inf, -math.inf
        self.updates = 0
        self.t_first = self.t_last = None
        self.stale = False
        self.limit_hits = 0


class Analyzer:
    """Decodes and checks a stream of can.Message-like objects (attributes
    arbitration_id, dlc, data, timestamp, is_extended_id, is_error_frame,
    is_remote_frame). Feed frames with feed(); call check_stale(now) now and
    then when frames may stop coming; summary() gives the dict of results."""

    def __init__(self, dbc=DEFAULT_DBC, base_id=DBC_BASE, n_joints=None, stale_ms=100.0,
                 joint_limit=math.pi / 2, refs_csv=None):
        self.db = cantools.database.load_file(str(dbc))
        self.base = base_id
        self.by_ofs = {}
        for m in self.db.messages:
            ofs = m.frame_id - DBC_BASE
            self.by_ofs[ofs] = m
        self.expected_n = n_joints
        self.n = n_joints
        self.stale_s = stale_ms / 1000.0
        self.joint_limit = joint_limit
        self.refs_csv = refs_csv
        if refs_csv is not None:
            self._csv_header_done = False
        self.c = collections.Counter()
        self.unknown_ids = collections.Counter()
        self.bad_length_ids = collections.Counter()
        self.lost_by_group = collections.Counter()
        self.joints = [JointStats() for _ in range(MAX_GROUPS * JOINTS_PER_FRAME)]
        self.last_seq = {}          # group -> last seq
        self.pending = collections.OrderedDict()  # unwrapped tick -> {group: values}
        self.first_seq = None
        self.u_cur = None           # latest unwrapped tick index seen
        self.u_last_done = -1
        self.tick_offset = None     # absolute tick (heartbeat) of unwrapped index 0
        self.t_first = self.t_last = None
        self.t_last_ref = None
        self.tick_t = None          # arrival time of the last group-0 frame
        self.tick_iv = Welford()
        self.tick_iv_window = collections.deque(maxlen=INTERVAL_WINDOW)
        self.hb_last_counter = None
        self.hb_t_last = None
        self.hb_iv = Welford()
        self.status = None
        self.stale_latency = Welford()
        self.stale_joints_log = []
        self.wall_start = time.perf_counter()
        self.wall_busy = 0.0

    # ---- helpers ---------------------------------------------------------
    def _groups(self):
        return (self.n + JOINTS_PER_FRAME - 1) // JOINTS_PER_FRAME if self.n else None

    def _unwrap(self, seq):
        if self.first_seq is None:
            self.first_seq = seq
            self.u_cur = 0
            return 0
        cur = (self.first_seq + self.u_cur) & 0xFF
        d = (seq - cur) & 0xFF
        if d >= 128:
            d -= 256
        u = self.u_cur + d
        if u > self.u_cur:
            self.u_cur = u
        return u

    # ---- the main entry --------------------------------------------------
    def feed(self, msg):
        t0 = time.perf_counter()
        try:
            self._feed(msg)
        except Exception as exc:  # malformed traffic must never stop the monitor
            self.c["decode_errors"] += 1
            self.c["internal_errors"] += 1
            self.last_error = repr(exc)
        self.wall_busy += time.perf_counter() - t0

    def _feed(self, msg):
        ts = float(msg.timestamp)
        self.c["frames"] += 1
        if self.t_first is None:
            self.t_first = ts
        self.t_last = ts
        if getattr(msg, "is_error_frame", False):
            self.c["error_frames"] += 1
            return
        if getattr(msg, "is_remote_frame", False):
            self.c["remote_frames"] += 1
            self.unknown_ids[f"rtr:0x{msg.arbitration_id:03x}"] += 1
            self.c["unknown_id_frames"] += 1
            return
        fid = msg.arbitration_id
        m = None
        if not getattr(msg, "is_extended_id", False):
            m = self.by_ofs.get(fid - self.base)
        if m is None:
            key = f"0x{fid:08x}x" if getattr(msg, "is_extended_id", False) else f"0x{fid:03x}"
            self.unknown_ids[key] += 1
            self.c["unknown_id_frames"] += 1
            return
        data = bytes(msg.data)
        if msg.dlc != m.length or len(data) != m.length:
            self.c["bad_length_frames"] += 1
            self.bad_length_ids[f"0x{fid:03x}"] += 1
            return
        try:
            dec = m.decode(data, decode_choices=True)
        except Exception:
            self.c["decode_errors"] += 1
            return
        ofs = fid - self.base
        if ofs == OFS_STATUS:
            self._status(dec, ts)
        elif ofs == OFS_HEARTBEAT:
            self._heartbeat(dec, ts)
        else:
            self._ref(ofs - OFS_REF0, dec, ts)
        self.check_stale(ts)

    def _status(self, dec, ts):
        self.c["status_frames"] += 1
        mode = dec["Mode"]
        self.status = {"mode": str(mode), "n_joints": int(dec["NJoints"]),
                       "last_status": int(dec["LastStatus"]), "ref_seq": int(dec["RefSeq"]),
                       "tx_dropped": int(dec["TxDropped"]), "period_us": int(dec["PeriodUs"]),
                       "t": ts}
        if str(mode) == "FAULT" or int(dec["LastStatus"]) != 0:
            self.c["controller_errors"] += 1

    def _heartbeat(self, dec, ts):
        self.c["heartbeat_frames"] += 1
        cnt = int(dec["HbCounter"])
        if self.hb_last_counter is not None:
            gap = (cnt - self.hb_last_counter - 1) & 0xFF
            if gap:
                self.c["heartbeat_lost"] += gap
        if self.hb_t_last is not None:
            self.hb_iv.add(ts - self.hb_t_last)
        self.hb_last_counter, self.hb_t_last = cnt, ts
        self.hb_tick = int(dec["Tick"])
        if int(dec["ProtocolVersion"]) != 1:
            self.c["protocol_version_mismatch"] += 1
        if self.u_cur is not None and self.tick_offset is None:
            # the heartbeat of tick T follows that tick's reference frames
            s = self.hb_tick & 0xFF
            cur = (self.first_seq + self.u_cur) & 0xFF
            d = (s - cur) & 0xFF
            if d >= 128:
                d -= 256
            self.tick_offset = self.hb_tick - (self.u_cur + d)

    def _ref(self, g, dec, ts):
        self.c["ref_frames"] += 1
        seq = int(dec["Seq"])
        nj = int(dec["NJoints"])
        if self.n is None:
            if not 1 <= nj <= 63:
                self.c["njoints_mismatch_frames"] += 1
                return
            self.n = nj
        if nj != self.n:
            self.c["njoints_mismatch_frames"] += 1
            return
        groups = self._groups()
        if g >= groups:
            self.c["bad_value_frames"] += 1
            self.unknown_ids[f"0x{self.base + OFS_REF0 + g:03x}(group>{groups - 1})"] += 1
            return
        values = []
        bad = False
        for k in range(JOINTS_PER_FRAME):
            j = g * JOINTS_PER_FRAME + k
            v = dec[f"Phi_{j + 1:02d}"]
            used = j < self.n
            is_marker = isinstance(v, str) or not isinstance(v, (int, float)) or str(v) == "NOT_USED"
            if used == is_marker:
                bad = True
                break
            if used:
                v = float(v)
                if not math.isfinite(v):
                    bad = True
                    break
                values.append(v)
        if bad:
            self.c["bad_value_frames"] += 1
            return
        # sequence tracking per group
        last = self.last_seq.get(g)
        if last is not None:
            d = (seq - last) & 0xFF
            if d == 0:
                self.c["duplicate_frames"] += 1
                return
            if d < 128:
                if d > 1:
                    self.c["lost_frames"] += d - 1
                    self.lost_by_group[g] += d - 1
            else:
                self.c["out_of_order_frames"] += 1
        self.last_seq[g] = seq
        if g == 0:
            if self.tick_t is not None:
                iv = ts - self.tick_t
                self.tick_iv.add(iv)
                self.tick_iv_window.append(iv)
            self.tick_t = ts
        self.t_last_ref = ts
        for k, v in enumerate(values):
            j = g * JOINTS_PER_FRAME + k
            js = self.joints[j]
            js.latest = v
            js.min = min(js.min, v)
            js.max = max(js.max, v)
            js.updates += 1
            if js.t_first is None:
                js.t_first = ts
            js.t_last = ts
            js.stale = False
            if self.joint_limit is not None and abs(v) > self.joint_limit:
                js.limit_hits += 1
                self.c["limit_violations"] += 1
        # assemble the tick
        u = self._unwrap(seq)
        if u <= self.u_last_done:
            return
        p = self.pending.setdefault(u, {})
        p[g] = values
        if len(p) == groups:
            del self.pending[u]
            for old in [k for k in self.pending if k < u]:
                del self.pending[old]
                self.c["ticks_incomplete"] += 1
            self.u_last_done = u
            self.c["ticks_complete"] += 1
            if self.refs_csv is not None:
                self._write_tick(u, seq, p)
        while len(self.pending) > MAX_PENDING_TICKS:
            self.pending.popitem(last=False)
            self.c["ticks_incomplete"] += 1

    def _write_tick(self, u, seq, p):
        if not self._csv_header_done:
            self.refs_csv.write("index,seq," + ",".join(f"phi_ref_{j + 1}" for j in range(self.n)) + "\n")
            self._csv_header_done = True
        vals = [v for g in sorted(p) for v in p[g]]
        self.refs_csv.write(f"{u},{seq}," + ",".join(f"{v:.4f}" for v in vals) + "\n")

    def check_stale(self, now):
        """Flag joints whose last update is older than --stale-ms at time now."""
        if self.n is None or self.stale_s <= 0:
            return
        for j in range(self.n):
            js = self.joints[j]
            if js.t_last is None or js.stale:
                continue
            if now - js.t_last > self.stale_s:
                js.stale = True
                self.c["stale_events"] += 1
                latency = now - js.t_last
                self.stale_latency.add(latency)
                if len(self.stale_joints_log) < 200:
                    self.stale_joints_log.append({"joint": j + 1, "t_last": js.t_last, "t_flagged": now,
                                                  "after_ms": round(latency * 1000.0, 3)})

    # ---- results ---------------------------------------------------------
    def summary(self):
        span = (self.t_last - self.t_first) if self.t_first is not None else 0.0
        ivs = np.asarray(self.tick_iv_window, dtype=float)
        tick = {}
        if ivs.size:
            tick = {"mean_ms": float(ivs.mean() * 1e3), "std_ms": float(ivs.std() * 1e3),
                    "min_ms": float(ivs.min() * 1e3), "max_ms": float(ivs.max() * 1e3),
                    "p50_ms": float(np.percentile(ivs, 50) * 1e3),
                    "p99_ms": float(np.percentile(ivs, 99) * 1e3)}
        n = self.n or 0
        joints = []
        for j in range(n):
            js = self.joints[j]
            dur = (js.t_last - js.t_first) if js.updates > 1 else 0.0
            joints.append({"joint": j + 1, "latest": None if math.isnan(js.latest) else js.latest,
                           "min": None if js.updates == 0 else js.min,
                           "max": None if js.updates == 0 else js.max,
                           "updates": js.updates,
                           "rate_hz": (js.updates - 1) / dur if dur > 0 else 0.0,
                           "stale": js.stale, "limit_hits": js.limit_hits, "t_last": js.t_last})
        out = {k: int(self.c.get(k, 0)) for k in (
            "frames", "ref_frames", "status_frames", "heartbeat_frames", "unknown_id_frames",
            "bad_length_frames", "bad_value_frames", "decode_errors", "njoints_mismatch_frames",
            "duplicate_frames", "out_of_order_frames", "lost_frames", "ticks_complete",
            "ticks_incomplete", "limit_violations", "stale_events", "heartbeat_lost",
            "controller_errors", "error_frames", "remote_frames", "internal_errors",
            "protocol_version_mismatch", "log_errors")}
        out.update({
            "n_joints": n,
            "base_id": self.base,
            "span_s": span,
            "frame_rate_hz": (self.c["frames"] - 1) / span if span > 0 else 0.0,
            "tick_rate_hz": 1.0 / tick["mean_ms"] * 1e3 if tick and tick["mean_ms"] > 0 else 0.0,
            "tick_interval": tick,
            "jitter_ms": tick.get("std_ms", 0.0),
            "unknown_ids": dict(self.unknown_ids),
            "bad_length_ids": dict(self.bad_length_ids),
            "lost_by_group": {str(k): v for k, v in sorted(self.lost_by_group.items())},
            "stale_joints": [j + 1 for j in range(n) if self.joints[j].stale],
            "stale_log": self.stale_joints_log,
            "stale_latency_ms_max": self.stale_latency.max * 1e3 if self.stale_latency.n else None,
            "heartbeat_interval_ms": self.hb_iv.mean * 1e3 if self.hb_iv.n else None,
            "status": self.status,
            "tick_offset": self.tick_offset,
            "joints": joints,
            "busy_s": self.wall_busy,
            "decode_rate_fps": self.c["frames"] / self.wall_busy if self.wall_busy > 0 else 0.0,
        })
        out["violations"] = {k: out[k] for k in VIOLATIONS if out.get(k, 0)}
        out["ok"] = not out["violations"]
        return out


# ---- terminal view -------------------------------------------------------
def render(an: Analyzer, now: float, source: str) -> str:
    s = an.summary()
    lines = [f"snake_monitor  {source}  base 0x{an.base:03x}  joints {s['n_joints']}  "
             f"frames {s['frames']}  {s['frame_rate_hz']:.0f} frames/s  "
             f"tick {s['tick_rate_hz']:.1f} Hz  jitter {s['jitter_ms']:.3f} ms",
             f"lost {s['lost_frames']}  dup {s['duplicate_frames']}  unknown-id {s['unknown_id_frames']}  "
             f"bad-len {s['bad_length_frames']}  bad-val {s['bad_value_frames']}  "
             f"beyond-limit {s['limit_violations']}  stale {len(s['stale_joints'])} "
             f"(events {s['stale_events']})  ticks {s['ticks_complete']}"]
    st = s["status"]
    if st:
        lines.append(f"status: mode {st['mode']}  last {st['last_status']}  tx-dropped {st['tx_dropped']}  "
                     f"period {st['period_us']} us   heartbeats {s['heartbeat_frames']} (lost {s['heartbeat_lost']})")
    else:
        lines.append("status: (none yet)")
    lines.append(f"{'joint':>5} {'latest':>9} {'min':>9} {'max':>9} {'Hz':>7} {'age ms':>8}  flags")
    for j in s["joints"]:
        flags = []
        if j["stale"]:
            flags.append("STALE")
        if j["limit_hits"]:
            flags.append(f"LIMIT x{j['limit_hits']}")
        fmt = lambda v: f"{v:9.4f}" if v is not None else f"{'-':>9}"  # noqa: E731
        age = f"{(now - j['t_last']) * 1e3:8.0f}" if j["t_last"] is not None else f"{'-':>8}"
        lines.append(f"{j['joint']:5d} {fmt(j['latest'])} {fmt(j['min'])} {fmt(j['max'])} "
                     f"{j['rate_hz']:7.1f} {age}  {' '.join(flags)}")
    if s["unknown_ids"]:
        lines.append("unknown IDs: " + ", ".join(f"{k} x{v}" for k, v in list(s["unknown_ids"].items())[:8]))
    return "\n".join(lines)


def print_summary(s, out):
    print(f"snake_monitor summary: {s['frames']} frames ({s['ref_frames']} reference, "
          f"{s['status_frames']} status, {s['heartbeat_frames']} heartbeat) in {s['span_s']:.3f} s; "
          f"{s['ticks_complete']} complete ticks of {s['n_joints']} joints", file=out)
    print(f"  frame rate {s['frame_rate_hz']:.1f}/s, tick rate {s['tick_rate_hz']:.2f} Hz, "
          f"jitter {s['jitter_ms']:.3f} ms; decode {s['decode_rate_fps']:.0f} frames/s", file=out)
    if s["violations"]:
        for k, v in s["violations"].items():
            print(f"  VIOLATION {k}: {v} ({VIOLATIONS[k]})", file=out)
    else:
        print("  no protocol violations", file=out)


# ---- command line --------------------------------------------------------
def die(msg):
    print(f"snake_monitor: {msg}", file=sys.stderr)
    sys.exit(2)


def open_error_text(iface, exc):
    e = getattr(exc, "errno", None)
    cause = exc.__cause__ or exc.__context__
    if e is None and cause is not None:
        e = getattr(cause, "errno", None)
    text = str(exc) or repr(exc)
    if e in (errno.EAFNOSUPPORT, errno.EPROTONOSUPPORT) or "Address family not supported" in text:
        return f"{iface}: this kernel has no CAN support (CONFIG_CAN)"
    if e in (errno.ENODEV, errno.ENXIO) or "No such device" in text:
        return f"{iface}: no such CAN interface"
    return f"{iface}: cannot open CAN interface: {text}"


def parse_args(argv):
    p = argparse.ArgumentParser(prog="snake_monitor.py", description=__doc__.split("\n\n")[0])
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--iface", help="SocketCAN interface to listen on (e.g. vcan0)")
    src.add_argument("--replay", metavar="FILE", help="analyse a recording (.asc, .blf, candump .log)")
    p.add_argument("--bustype", default="socketcan", choices=["socketcan", "virtual"],
                   help="python-can interface for --iface (virtual: for tests)")
    p.add_argument("--dbc", default=str(DEFAULT_DBC))
    p.add_argument("--base-id", type=lambda s: int(s, 0), default=DBC_BASE)
    p.add_argument("--joints", type=int, default=None, help="expected joint count (default: from the frames)")
    p.add_argument("--stale-ms", type=float, default=100.0)
    p.add_argument("--joint-limit", type=float, default=math.pi / 2, help="rad (default pi/2)")
    p.add_argument("--log", metavar="FILE", help="record the traffic (.asc or .blf)")
    p.add_argument("--count", type=int, default=None, help="stop after N frames")
    p.add_argument("--duration", type=float, default=None, help="stop after S seconds")
    p.add_argument("--check", action="store_true", help="exit 1 on protocol violations")
    p.add_argument("--summary-json", metavar="FILE")
    p.add_argument("--refs-csv", metavar="FILE", help="write each complete tick's references")
    p.add_argument("--ui", choices=["auto", "on", "off"], default="auto",
                   help="live view (auto: when stdout is a terminal)")
    p.add_argument("--refresh-hz", type=float, default=5.0)
    p.add_argument("--ready-file", metavar="FILE", help="touch FILE once listening (for scripts)")
    a = p.parse_args(argv)
    if a.base_id < 0 or a.base_id > 0x7DB:
        p.error("--base-id must be 0..0x7DB")
    if a.joints is not None and not 1 <= a.joints <= 63:
        p.error("--joints must be 1..63")
    if a.count is not None and a.count < 1:
        p.error("--count must be >= 1")
    if a.duration is not None and a.duration <= 0:
        p.error("--duration must be > 0")
    if a.log and pathlib.Path(a.log).suffix.lower() not in (".asc", ".blf"):
        p.error("--log FILE must end in .asc or .blf")
    return a


def _sigterm(signum, frame):
    raise KeyboardInterrupt


def run(argv=None, bus=None, stop=None):
    """The command line. bus: an open python-can bus to use instead of
    opening --iface; stop: a threading.Event that ends a live run (for
    running the monitor in a thread)."""
    a = parse_args(argv)
    # python-can logs its own copy of an open error; ours is the one line
    can_log = logging.getLogger("can")
    if not any(isinstance(h, logging.NullHandler) for h in can_log.handlers):
        can_log.addHandler(logging.NullHandler())
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _sigterm)  # stop like Ctrl-C: summary, log closed
    if can is None:
        die("python-can is not installed (pip install -r tools/requirements.txt)")
    if not pathlib.Path(a.dbc).is_file():
        die(f"{a.dbc}: DBC file not found")
    refs = None
    if a.refs_csv:
        try:
            refs = open(a.refs_csv, "w")
        except OSError as exc:
            die(f"{a.refs_csv}: {exc.strerror}")
    try:
        an = Analyzer(a.dbc, a.base_id, a.joints, a.stale_ms, a.joint_limit, refs)
    except Exception as exc:
        die(f"{a.dbc}: cannot load DBC: {exc}")
    ui = a.ui == "on" or (a.ui == "auto" and sys.stdout.isatty())
    source = a.replay or f"{a.bustype}:{a.iface}"
    logger = None
    own_bus = False
    try:
        if a.replay:
            path = pathlib.Path(a.replay)
            if not path.is_file():
                die(f"{a.replay}: no such recording")
            try:
                reader = can.LogReader(str(path))
            except Exception as exc:
                die(f"{a.replay}: cannot read recording: {exc}")
            n = 0
            try:
                for msg in reader:
                    an.feed(msg)
                    n += 1
                    if a.count and n >= a.count:
                        break
            except Exception as exc:
                die(f"{a.replay}: recording is damaged after {n} frames: {exc}")
            stop_reason = "end of recording"
        else:
            if bus is None:
                try:
                    bus = can.Bus(interface=a.bustype, channel=a.iface, receive_own_messages=False)
                    own_bus = True
                except Exception as exc:
                    die(open_error_text(a.iface, exc))
                _grow_rcvbuf(bus)
            if a.log:
                try:
                    logger = can.Logger(a.log)
                except Exception as exc:
                    die(f"{a.log}: cannot write log: {exc}")
            if a.ready_file:
                pathlib.Path(a.ready_file).write_text("ready\n")
            stop_reason = _live(a, an, bus, logger, ui, source, stop)
    except KeyboardInterrupt:
        stop_reason = "interrupted"
        if a.replay:
            stop_reason = "interrupted (replay incomplete)"
    finally:
        if logger is not None:
            logger.stop()
        if own_bus and bus is not None:
            bus.shutdown()
        if refs is not None:
            refs.close()
    s = an.summary()
    s["source"] = source
    s["stop_reason"] = stop_reason
    if ui:
        sys.stdout.write("\x1b[H\x1b[J" + render(an, (an.t_last or 0.0) if a.replay else time.time(), source) + "\n")
    print_summary(s, sys.stdout)
    if a.summary_json:
        tmp = a.summary_json + ".tmp"
        with open(tmp, "w") as f:
            json.dump(s, f, indent=1, default=str)
        os.replace(tmp, a.summary_json)
    return 1 if (a.check and not s["ok"]) else 0


def _grow_rcvbuf(bus):
    """Ask for a large receive buffer so a burst is not lost in the kernel."""
    sock = getattr(bus, "socket", None)
    if sock is None:
        return
    import socket as _s
    for opt in (getattr(_s, "SO_RCVBUFFORCE", 33), _s.SO_RCVBUF):
        try:
            sock.setsockopt(_s.SOL_SOCKET, opt, 8 * 1024 * 1024)
            return
        except OSError:
            continue


def _log(logger, msg, an):
    """Record one frame; a frame the log format cannot hold is counted, not fatal."""
    if msg.channel is not None and not isinstance(msg.channel, int):
        msg.channel = None  # BLF wants an integer channel; the virtual bus gives a name
    try:
        logger(msg)
    except Exception:
        an.c["log_errors"] += 1


def _live(a, an, bus, logger, ui, source, stop=None):
    t_start = time.monotonic()
    next_draw = 0.0
    if ui:
        sys.stdout.write("\x1b[2J")
    while True:
        now_m = time.monotonic()
        if stop is not None and stop.is_set():
            return "stopped"
        if a.duration is not None and now_m - t_start >= a.duration:
            return "duration"
        timeout = 0.05
        if a.duration is not None:
            timeout = max(0.0, min(timeout, a.duration - (now_m - t_start)))
        try:
            msg = bus.recv(timeout=timeout)
        except Exception as exc:  # a bus that goes away mid-run
            print(f"snake_monitor: receive failed: {exc}", file=sys.stderr)
            return "receive error"
        if msg is not None:
            if logger is not None:
                _log(logger, msg, an)
            an.feed(msg)
            if a.count and an.c["frames"] >= a.count:
                return "count"
        else:
            an.check_stale(time.time())
        if ui and now_m >= next_draw:
            next_draw = now_m + 1.0 / max(a.refresh_hz, 0.1)
            sys.stdout.write("\x1b[H\x1b[J" + render(an, time.time(), source) + "\n")
            sys.stdout.flush()


def main(argv=None):
    return run(argv)


if __name__ == "__main__":
    sys.exit(main())
