"""The recorded bus logs in tools/snaketools/can/samples/ (candump -l format,
made by tools/scripts/record_bus_samples.sh in the vcan guest) replayed
through `snaketools monitor`, as docs/can.md's quick start does: each decodes
whole, with its protocol version, a plausible frame count and no loss."""
import json
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SAMPLES = ROOT / "tools" / "snaketools" / "can" / "samples"
SNAKETOOLS = pathlib.Path(sys.executable).parent / "snaketools"


def _replay(path, tmp_path):
    js = tmp_path / "summary.json"
    r = subprocess.run([str(SNAKETOOLS), "monitor", "--replay", str(path), "--check",
                        "--summary-json", str(js)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, (r.stdout[-500:], r.stderr)
    assert "snake_monitor summary" in r.stdout and "no protocol violations" in r.stdout
    return json.loads(js.read_text())


@pytest.mark.parametrize("version", [1, 2])
def test_sample_replays_whole(version, tmp_path):
    path = SAMPLES / f"protocol{version}.log"
    lines = [ln for ln in path.read_text().splitlines() if ln.strip()]
    s = _replay(path, tmp_path)
    assert s["ok"] and s["violations"] == {}
    assert s["frames"] == len(lines)                       # every line decoded
    assert s["lost_frames"] == 0 and s["duplicate_frames"] == 0
    assert s["bad_line_list"] == [] if "bad_line_list" in s else True
    assert set(s["protocol_versions"]) == {str(version)}
    assert s["n_joints"] == 9                              # snakesim's default N = 10
    # a few seconds of real time at 100 ticks/s
    assert 1.0 <= s["span_s"] <= 10.0
    assert s["tick_rate_hz"] == pytest.approx(100.0, rel=0.05)
    assert s["ticks_complete"] >= 90 * s["span_s"]
    if version == 2:
        b = s["bus"]
        assert b["feedback_frames"] > 0 and b["imu_frames"] > 0 and b["imu_lost"] == 0
