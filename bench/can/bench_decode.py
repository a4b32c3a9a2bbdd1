# SPDX-License-Identifier: MIT
"""The monitor's decode throughput from a recording (part of make bench-can).

Writes a recording of TICKS ticks of N joints (reference frames made by
cantools from the DBC, plus status and heartbeat at the sender's rates) as
BLF and as ASC, then runs `snake-monitor --replay` on each and reports
frames per second: wall clock for the whole replay (file parsing included)
and the analyser's own time (decode + checks). Prints one JSON line.

    python bench_decode.py [--ticks 5000] [--joints 63] [--out DIR]
"""
import argparse
import json
import math
import pathlib
import subprocess
import sys
import time

import can
import cantools

ROOT = pathlib.Path(__file__).resolve().parents[2]
MONITOR = pathlib.Path(sys.executable).parent / "snake-monitor"  # the console command (make venv)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ticks", type=int, default=5000)
    ap.add_argument("--joints", type=int, default=63)
    ap.add_argument("--out", default=str(ROOT / "build" / "vcan-bench"))
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    db = cantools.database.load_file(str(ROOT / "firmware" / "can" / "snake.dbc"))
    n = a.joints
    groups = [db.get_message_by_name(f"SNAKE_JOINT_REF_{g:02d}") for g in range((n + 2) // 3)]
    st = db.get_message_by_name("SNAKE_STATUS")
    hb = db.get_message_by_name("SNAKE_HEARTBEAT")
    msgs = []
    for k in range(a.ticks):
        t = 1000.0 + 0.01 * k
        for g, m in enumerate(groups):
            sig = {"Seq": k & 0xFF, "NJoints": n}
            for i in range(3):
                j = 3 * g + i
                sig[f"Phi_{j + 1:02d}"] = round(0.8 * math.sin(0.05 * k + 0.3 * j), 4) if j < n else "NOT_USED"
            msgs.append(can.Message(timestamp=t, arbitration_id=m.frame_id, data=m.encode(sig), is_extended_id=False))
        if k % 10 == 0:
            msgs.append(can.Message(timestamp=t, arbitration_id=st.frame_id, is_extended_id=False,
                                    data=st.encode({"Mode": 1, "NJoints": n, "LastStatus": 0, "RefSeq": k & 0xFF,
                                                    "TxDropped": 0, "PeriodUs": 10000})))
        if k % 10 == 5:
            msgs.append(can.Message(timestamp=t, arbitration_id=hb.frame_id, is_extended_id=False,
                                    data=hb.encode({"Tick": k, "HbCounter": (k // 10) & 0xFF,
                                                    "ProtocolVersion": 1, "Reserved": 0})))
    result = {"frames": len(msgs), "joints": n, "ticks": a.ticks}
    for ext in ("blf", "asc"):
        rec = out / f"bench_recording.{ext}"
        with can.Logger(str(rec)) as lg:
            for m in msgs:
                lg(m)
        js = out / f"bench_replay_{ext}.json"
        t0 = time.perf_counter()
        r = subprocess.run([str(MONITOR), "--replay", str(rec), "--summary-json", str(js),
                            "--check"], capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if r.returncode != 0:
            print(r.stdout, r.stderr, file=sys.stderr)
            sys.exit(f"bench_decode: replay of {rec} failed ({r.returncode})")
        s = json.loads(js.read_text())
        assert s["frames"] == len(msgs) and s["ticks_complete"] == a.ticks and s["ok"]
        result[ext] = {"wall_s": round(wall, 3), "wall_fps": round(len(msgs) / wall),
                       "decode_fps": round(s["decode_rate_fps"])}
    print(json.dumps(result))
    (out / "bench_decode.json").write_text(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
