# SPDX-License-Identifier: MIT
"""The monitor on protocol 2 (snaketools.can.protocol2 through the Analyzer):
joint feedback gives per-joint tracking error and node states, the IMU its
age and gaps, CTRL_HEALTH the controller's flags, CAN FD references the
references, and the bus load counts every frame's bits; heartbeats of
protocol 1 and 2 are both accepted, others counted."""
import cantools
import can
import pytest

from snaketools.can.analyzer import DEFAULT_DBC, Analyzer

DB = cantools.database.load_file(str(DEFAULT_DBC))


def enc(name, t, fd=False, **sig):
    m = DB.get_message_by_name(name)
    return can.Message(arbitration_id=m.frame_id, data=m.encode(sig, strict=False), is_extended_id=False,
                       is_fd=fd, timestamp=t)


def refs(t, seq, phi):
    out = []
    for g in range(3):
        sig = {"Seq": seq, "NJoints": 9}
        for k in range(3):
            sig[f"Phi_{3 * g + k + 1:02d}"] = phi[3 * g + k]
        out.append(enc(f"SNAKE_JOINT_REF_{g:02d}", t, **sig))
    return out


def fb(t, i, angle, state, seq, counter):
    s = f"{i:02d}"
    return enc(f"SNAKE_JOINT_FB_{s}", t, **{f"Angle_{s}": angle, f"Velocity_{s}": 0.0, f"Torque_{s}": 1.5,
                                            f"State_{s}": state, f"NoRef_{s}": 0, f"FbCounter_{s}": counter,
                                            f"RefSeq_{s}": seq})


def run(frames):
    an = Analyzer(n_joints=9, stale_ms=1e6)
    for f in frames:
        an.feed(f)
    return an.summary()


def test_feedback_tracking_states_imu_health_and_load():
    frames = []
    for k in range(50):
        t = 10.0 + 0.01 * k
        frames += refs(t, k, [0.1 * (j + 1) for j in range(9)])
        for i in range(1, 10):
            frames.append(fb(t + 0.001, i, 0.1 * i - 0.01, 2 if (i == 4 and k > 40) else 0, k, k % 16))
        if k != 20:  # one IMU frame missing
            frames.append(enc("SNAKE_IMU", t + 0.002, Yaw=0.3, YawRate=0.0, ImuCounter=k, Valid=1, Reserved=0))
        if k % 10 == 0:
            frames.append(enc("SNAKE_CTRL_HEALTH", t + 0.003, Flags=2, NStale=1, FirstStale=4, ImuAge=0,
                              HeadingEst=0.25, FbAgeMax=7, Reserved=0))
    s = run(frames)
    b = s["bus"]
    assert s["ok"], s["violations"]
    assert b["feedback_frames"] == 450 and b["imu_frames"] == 49 and b["health_frames"] == 5
    assert b["imu_lost"] == 1 and b["imu_gap_max_ms"] == pytest.approx(20.0, abs=0.1)
    assert b["imu_age_ms"] == pytest.approx(0.0, abs=0.1)  # the last frame is an IMU frame
    j4 = b["joints"][3]
    assert j4["state"] == "SAFE_HOLD" and j4["state_counts"]["SAFE_HOLD"] == 9
    assert j4["tracking_error"] == pytest.approx(0.01, abs=2e-4)
    assert j4["tracking_rms"] == pytest.approx(0.01, abs=2e-4)
    assert b["node_states"]["OK"] == 8 and b["node_states"]["SAFE_HOLD"] == 1
    assert b["health"]["flags"] == ["FB_STALE"] and b["health"]["first_stale"] == 4
    # 50 ticks of 3 + 9 + ~1 frames + health in 0.493 s at 500 kbit/s, ~120 bits each
    assert 25 < b["bus_load_pct"] < 40  # ~13.1 frames of ~120 bits per 10 ms: ~31 % of 500 kbit/s


def test_fd_references_feed_tracking():
    frames = []
    for k in range(5):
        t = 1.0 + 0.01 * k
        sig = {"Seq": k, "NJoints": 9}
        for j in range(1, 32):
            sig[f"Phi_{j:02d}"] = 0.2 if j <= 9 else -3.2768
        frames.append(enc("SNAKE_JOINT_REF_FD_00", t, fd=True, **sig))
        frames.append(fb(t + 0.001, 1, 0.15, 0, k, k))
    s = run(frames)
    assert s["bus"]["fd_ref_frames"] == 5
    assert s["bus"]["joints"][0]["tracking_error"] == pytest.approx(0.05, abs=2e-4)


@pytest.mark.parametrize("version,mismatch", [(1, 0), (2, 0), (3, 1)])
def test_both_protocol_versions(version, mismatch):
    frames = refs(1.0, 0, [0.0] * 9) + [enc("SNAKE_HEARTBEAT", 1.001, Tick=0, HbCounter=0,
                                           ProtocolVersion=version, Reserved=0)]
    s = run(frames)
    assert s["protocol_version_mismatch"] == mismatch
    assert s["protocol_versions"] == {str(version): 1}
