# SPDX-License-Identifier: MIT
"""The recorded bus logs in tools/snaketools/can/samples/ (candump -l format,
made by tools/scripts/record_bus_samples.sh in the vcan guest) replayed
through `snaketools monitor --check`, as docs/can.md's quick start does: each
decodes whole: its 200 ticks (2 s), protocol 2's frames only where they belong,
no loss.
protocol2.log is a lockstep run, paced by the recording guest (ticks up to
~0.1 s apart), so it is replayed with --stale-ms 500."""
import json
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "tools" / "snaketools" / "can" / "samples"
SNAKETOOLS = pathlib.Path(sys.executable).parent / "snaketools"


def _replay(path, tmp_path, *extra):
    js = tmp_path / "summary.json"
    r = subprocess.run([str(SNAKETOOLS), "monitor", "--replay", str(path), "--check",
                        "--summary-json", str(js), *extra], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, (r.stdout[-500:], r.stderr)
    assert "snake_monitor summary" in r.stdout and "no protocol violations" in r.stdout
    return json.loads(js.read_text())


@pytest.mark.parametrize("version", [1, 2])
def test_sample_replays_whole(version, tmp_path):
    path = SAMPLES / f"protocol{version}.log"
    lines = [ln for ln in path.read_text().splitlines() if ln.strip()]
    s = _replay(path, tmp_path, *(["--stale-ms", "500"] if version == 2 else []))
    assert s["ok"] and s["violations"] == {}
    assert s["frames"] == len(lines)                       # every line decoded
    assert s["lost_frames"] == 0 and s["duplicate_frames"] == 0 and s["heartbeat_lost"] == 0
    assert set(s["protocol_versions"]) == {"2"}            # both senders' HEARTBEAT says 2
    assert s["n_joints"] == 9                              # snakesim's default N = 10
    assert s["ticks_complete"] == 200 and s["ref_frames"] == 600   # 2 s, 3 frames a tick
    assert 1.0 <= s["span_s"] <= 10.0
    b = s["bus"]
    if version == 1:                                       # --realtime: 100 ticks/s
        assert s["tick_rate_hz"] == pytest.approx(100.0, rel=0.05)
        assert b["feedback_frames"] == 0 and b["imu_frames"] == 0   # the first part's frames only
    else:
        assert b["feedback_frames"] > 0 and b["imu_frames"] > 0 and b["imu_lost"] == 0
