# SPDX-License-Identifier: MIT
"""Protocol 2 (firmware/src/bus/can_bus.c through ctypes) against the DBC
(firmware/can/snake.dbc with cantools): JOINT_FB_i, IMU, CTRL_HEALTH and
the CAN FD references decode with cantools to what the C code was given,
and cantools' encoding of the same values gives the C code's bytes; the
DBC carries the version, the cycle times and the FD frame format.

The library is build/can/libsnake_bus.so (make test-can builds it;
SNAKE_BUS_LIB may point elsewhere)."""
import ctypes
import math
import os
import pathlib

import cantools
import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DBC = ROOT / "firmware" / "can" / "snake.dbc"
LIB = pathlib.Path(os.environ.get("SNAKE_BUS_LIB", ROOT / "build" / "can" / "libsnake_bus.so"))
BASE = 0x100


class Cfg(ctypes.Structure):
    _fields_ = [("base_id", ctypes.c_uint16), ("n_joints", ctypes.c_uint16)]


class FdFrame(ctypes.Structure):
    _fields_ = [("id", ctypes.c_uint32), ("len", ctypes.c_uint8), ("flags", ctypes.c_uint8),
                ("data", ctypes.c_uint8 * 64)]


class Fb(ctypes.Structure):
    _fields_ = [("joint", ctypes.c_uint8), ("phi", ctypes.c_float), ("phi_dot", ctypes.c_float),
                ("torque", ctypes.c_float), ("state", ctypes.c_uint8), ("no_ref", ctypes.c_uint8),
                ("counter", ctypes.c_uint8), ("ref_seq", ctypes.c_uint8)]


class Imu(ctypes.Structure):
    _fields_ = [("yaw", ctypes.c_float), ("yaw_rate", ctypes.c_float), ("counter", ctypes.c_uint8),
                ("valid", ctypes.c_uint8)]


class Health(ctypes.Structure):
    _fields_ = [("flags", ctypes.c_uint8), ("n_stale", ctypes.c_uint8), ("first_stale", ctypes.c_uint8),
                ("imu_age", ctypes.c_uint8), ("heading", ctypes.c_float), ("fb_age_max", ctypes.c_uint8)]


@pytest.fixture(scope="module")
def lib():
    if not LIB.exists():
        pytest.fail(f"{LIB} not built: run `make test-can`")
    so = ctypes.CDLL(str(LIB))
    P = ctypes.POINTER
    so.snake_can_encode_fb.argtypes = [P(Cfg), P(Fb), P(FdFrame)]
    so.snake_can_encode_imu.argtypes = [P(Cfg), P(Imu), P(FdFrame)]
    so.snake_can_encode_health.argtypes = [P(Cfg), P(Health), P(FdFrame)]
    so.snake_can_encode_refs_fd.argtypes = [P(Cfg), ctypes.c_uint8, P(ctypes.c_float), P(FdFrame),
                                            ctypes.c_size_t, P(ctypes.c_size_t)]
    for f in ("snake_can_encode_fb", "snake_can_encode_imu", "snake_can_encode_health",
              "snake_can_encode_refs_fd"):
        getattr(so, f).restype = ctypes.c_int
    return so


@pytest.fixture(scope="module")
def db():
    return cantools.database.load_file(str(DBC))


def data(f):
    return bytes(f.data[:f.len])


def test_version_cycle_times_and_fd_format(db):
    assert db.version == "snake-can 2"
    by_name = {m.name: m for m in db.messages}
    for name, ms in [("SNAKE_STATUS", 100), ("SNAKE_HEARTBEAT", 100), ("SNAKE_CTRL_HEALTH", 100),
                     ("SNAKE_IMU", 10), ("SNAKE_JOINT_REF_00", 10), ("SNAKE_JOINT_FB_63", 10),
                     ("SNAKE_JOINT_REF_FD_02", 10)]:
        assert by_name[name].cycle_time == ms, name
    for h in range(3):
        m = by_name[f"SNAKE_JOINT_REF_FD_{h:02d}"]
        assert m.is_fd and m.length == 64 and m.frame_id == BASE + 0x50 + h
    for i in range(1, 64):
        m = by_name[f"SNAKE_JOINT_FB_{i:02d}"]
        assert m.frame_id == BASE + 0x60 + i - 1 and m.length == 8 and not m.is_fd
    assert by_name["SNAKE_IMU"].frame_id == BASE + 3
    assert by_name["SNAKE_CTRL_HEALTH"].frame_id == BASE + 2


@pytest.mark.parametrize("joint", [1, 2, 17, 63])
def test_feedback_against_dbc(lib, db, joint):
    rng = np.random.default_rng(joint)
    cfg = Cfg(BASE, 63)
    for _ in range(50):
        fb = Fb(joint, float(rng.uniform(-3.2, 3.2)), float(rng.uniform(-40, 40)),
                float(rng.uniform(-40, 40)), int(rng.integers(0, 5)), int(rng.integers(0, 2)),
                int(rng.integers(0, 16)), int(rng.integers(0, 256)))
        f = FdFrame()
        assert lib.snake_can_encode_fb(ctypes.byref(cfg), ctypes.byref(fb), ctypes.byref(f)) == 0
        m = db.get_message_by_frame_id(f.id)
        got = m.decode(data(f), decode_choices=False)
        s = f"{joint:02d}"
        assert got[f"Angle_{s}"] == pytest.approx(fb.phi, abs=0.5e-4 + 1e-6)
        assert got[f"Velocity_{s}"] == pytest.approx(max(-32.767, min(32.767, fb.phi_dot)), abs=0.5e-3 + 1e-6)
        assert got[f"Torque_{s}"] == pytest.approx(max(-32.767, min(32.767, fb.torque)), abs=0.5e-3 + 1e-6)
        assert (got[f"State_{s}"], got[f"NoRef_{s}"], got[f"FbCounter_{s}"], got[f"RefSeq_{s}"]) == \
            (fb.state, fb.no_ref, fb.counter, fb.ref_seq)
        assert m.encode(got, scaling=True, strict=False) == data(f)


def test_imu_and_health_against_dbc(lib, db):
    cfg = Cfg(BASE, 9)
    f = FdFrame()
    imu = Imu(4.0, -1.25, 200, 1)  # yaw wraps to 4 - 2 pi
    assert lib.snake_can_encode_imu(ctypes.byref(cfg), ctypes.byref(imu), ctypes.byref(f)) == 0
    got = db.get_message_by_name("SNAKE_IMU").decode(data(f))
    assert got["Yaw"] == pytest.approx(4.0 - 2 * math.pi, abs=1e-4)
    assert got["YawRate"] == pytest.approx(-1.25, abs=1e-6)
    assert (got["ImuCounter"], got["Valid"]) == (200, 1)
    assert db.get_message_by_name("SNAKE_IMU").encode(got, strict=False) == data(f)
    h = Health(0x07, 3, 2, 17, -0.5, 40)
    assert lib.snake_can_encode_health(ctypes.byref(cfg), ctypes.byref(h), ctypes.byref(f)) == 0
    got = db.get_message_by_name("SNAKE_CTRL_HEALTH").decode(data(f))
    assert (got["Flags"], got["NStale"], got["FirstStale"], got["ImuAge"], got["FbAgeMax"]) == (7, 3, 2, 17, 40)
    assert got["HeadingEst"] == pytest.approx(-0.5, abs=1e-6)
    assert db.get_message_by_name("SNAKE_CTRL_HEALTH").encode(got, strict=False) == data(f)


@pytest.mark.parametrize("n", [1, 9, 31, 32, 63])
def test_fd_refs_against_dbc(lib, db, n):
    rng = np.random.default_rng(n)
    phi = rng.uniform(-3.2, 3.2, n).astype(np.float32)
    cfg = Cfg(BASE, n)
    frames = (FdFrame * 3)()
    nf = ctypes.c_size_t()
    arr = (ctypes.c_float * n)(*phi)
    assert lib.snake_can_encode_refs_fd(ctypes.byref(cfg), 77, arr, frames, 3, ctypes.byref(nf)) == 0
    assert nf.value == (n + 30) // 31
    for h, f in enumerate(frames[:nf.value]):
        assert f.len == 64 and f.flags == 3
        m = db.get_message_by_frame_id(f.id)
        assert m.name == f"SNAKE_JOINT_REF_FD_{h:02d}"
        got = m.decode(data(f), decode_choices=False)
        assert got["Seq"] == 77 and got["NJoints"] == n
        for k in range(31):
            j = 31 * h + k + 1
            if j > 63:
                break
            if j <= n:
                assert got[f"Phi_{j:02d}"] == pytest.approx(float(phi[j - 1]), abs=0.5e-4 + 1e-6)
            else:
                assert got[f"Phi_{j:02d}"] == pytest.approx(-3.2768)
        if h < 2:  # groups 0, 1 define every slot: cantools' bytes are the C bytes
            assert m.encode(got, strict=False) == data(f)


def test_no_id_shared_with_the_pitch_channel(db):
    """A 3-D snake carries both DBCs on one bus: no identifier may be in both."""
    pitch = cantools.database.load_file(str(ROOT / "firmware" / "can" / "snake_pitch.dbc"))
    ours = {m.frame_id for m in db.messages}
    theirs = {m.frame_id for m in pitch.messages}
    assert not ours & theirs, sorted(hex(x) for x in ours & theirs)
    assert max(ours) - BASE == 0x9E  # the span snake/can_bus.h documents (base <= 0x761)
