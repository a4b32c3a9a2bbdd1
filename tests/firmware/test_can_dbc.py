# SPDX-License-Identifier: MIT
"""The C encoder (firmware/src/can_msg.c, loaded through ctypes) against the
DBC (firmware/can/snake.dbc, read with cantools): the DBC is the single
source of truth of the frame layout, so every frame the C code produces must
decode with cantools to the same values, and cantools' encoding of the same
values must give the same bytes.

The library is build/can/libsnake_can.so (make test-can builds it; the
SNAKE_CAN_LIB environment variable may point elsewhere)."""
import ctypes
import math
import os
import pathlib

import cantools
import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DBC = ROOT / "firmware" / "can" / "snake.dbc"
LIB = pathlib.Path(os.environ.get("SNAKE_CAN_LIB", ROOT / "build" / "can" / "libsnake_can.so"))
DBC_BASE = 0x100
SNAKE_OK, SNAKE_E_NONFINITE, SNAKE_E_RANGE = 0, -2, -3


class Cfg(ctypes.Structure):
    _fields_ = [("base_id", ctypes.c_uint16), ("n_joints", ctypes.c_uint16)]


class Frame(ctypes.Structure):
    _fields_ = [("id", ctypes.c_uint32), ("dlc", ctypes.c_uint8), ("data", ctypes.c_uint8 * 8)]


class Status(ctypes.Structure):
    _fields_ = [("mode", ctypes.c_uint8), ("n_joints", ctypes.c_uint8),
                ("last_status", ctypes.c_int8), ("ref_seq", ctypes.c_uint8),
                ("tx_dropped", ctypes.c_uint16), ("period_us", ctypes.c_uint16)]


class Heartbeat(ctypes.Structure):
    _fields_ = [("tick", ctypes.c_uint32), ("counter", ctypes.c_uint8), ("version", ctypes.c_uint8)]


@pytest.fixture(scope="module")
def lib():
    if not LIB.exists():
        pytest.fail(f"{LIB} not built: run `make test-can` (or make {LIB})")
    so = ctypes.CDLL(str(LIB))
    so.snake_can_encode_refs.argtypes = [ctypes.POINTER(Cfg), ctypes.c_uint8,
                                         ctypes.POINTER(ctypes.c_float), ctypes.POINTER(Frame),
                                         ctypes.c_size_t, ctypes.POINTER(ctypes.c_size_t)]
    so.snake_can_encode_refs.restype = ctypes.c_int
    so.snake_can_encode_status.argtypes = [ctypes.POINTER(Cfg), ctypes.POINTER(Status),
                                           ctypes.POINTER(Frame)]
    so.snake_can_encode_status.restype = ctypes.c_int
    so.snake_can_encode_heartbeat.argtypes = [ctypes.POINTER(Cfg), ctypes.POINTER(Heartbeat),
                                              ctypes.POINTER(Frame)]
    so.snake_can_encode_heartbeat.restype = ctypes.c_int
    return so


@pytest.fixture(scope="module")
def db():
    return cantools.database.load_file(str(DBC))


def c_encode_refs(lib, phi, seq=0, base=DBC_BASE):
    n = len(phi)
    cfg = Cfg(base, n)
    arr = (ctypes.c_float * max(n, 1))(*phi)
    frames = (Frame * 32)()
    nf = ctypes.c_size_t(0)
    st = lib.snake_can_encode_refs(ctypes.byref(cfg), seq, arr, frames, 32, ctypes.byref(nf))
    return st, [(f.id, bytes(f.data[:f.dlc])) for f in frames[:nf.value]]


def test_dbc_layout_matches_the_documented_offsets(db):
    names = {m.name: m for m in db.messages}
    assert names["SNAKE_STATUS"].frame_id == DBC_BASE + 0x00
    assert names["SNAKE_HEARTBEAT"].frame_id == DBC_BASE + 0x01
    for g in range(21):
        m = names[f"SNAKE_JOINT_REF_{g:02d}"]
        assert m.frame_id == DBC_BASE + 0x10 + g
        assert m.length == 8 and not m.is_extended_frame
        sig = {s.name: s for s in m.signals}
        assert (sig["Seq"].start, sig["Seq"].length, sig["Seq"].is_signed) == (0, 8, False)
        assert (sig["NJoints"].start, sig["NJoints"].length) == (8, 8)
        for k in range(3):
            s = sig[f"Phi_{3 * g + k + 1:02d}"]
            assert (s.start, s.length, s.is_signed, s.byte_order) == (16 + 16 * k, 16, True, "little_endian")
            assert s.scale == pytest.approx(1e-4) and s.offset == 0
    # protocol 1's 23 frames, plus protocol 2's health, IMU, 3 FD reference and 63 feedback frames
    assert len(db.messages) == 23 + 2 + 3 + 63
    assert all(m.frame_id <= 0x7FF for m in db.messages)


@pytest.mark.parametrize("n", range(1, 64))
def test_c_reference_frames_equal_cantools(lib, db, n):
    rng = np.random.default_rng(n)
    phi = rng.uniform(-1.6, 1.6, n).astype(np.float32)
    phi[0] = 3.2767 if n % 2 else -3.2767  # the range edges too
    seq = (n * 37) % 256
    st, frames = c_encode_refs(lib, phi.tolist(), seq)
    assert st == SNAKE_OK
    assert len(frames) == math.ceil(n / 3)
    for g, (fid, data) in enumerate(frames):
        m = db.get_message_by_frame_id(fid)
        assert m.name == f"SNAKE_JOINT_REF_{g:02d}"
        dec = m.decode(data, decode_choices=True)
        raw = m.decode(data, decode_choices=False, scaling=False)
        assert dec["Seq"] == seq and dec["NJoints"] == n
        for k in range(3):
            j = 3 * g + k
            name = f"Phi_{j + 1:02d}"
            if j < n:
                assert dec[name] == pytest.approx(float(phi[j]), abs=0.5e-4 + 1e-7)
                # the C rounding: half away from zero, in float32
                scaled = np.float32(phi[j]) * np.float32(10000.0)
                want = int(np.floor(scaled + np.float32(0.5))) if scaled >= 0 else -int(np.floor(np.float32(0.5) - scaled))
                assert raw[name] == want
            else:
                assert str(dec[name]) == "NOT_USED" and raw[name] == -32768
        # and cantools' own encoding of the same raw values gives the same bytes
        assert m.encode(raw, scaling=False) == data


def test_c_encoder_rejects_what_the_dbc_cannot_carry(lib):
    assert c_encode_refs(lib, [3.27676])[0] == SNAKE_E_RANGE
    assert c_encode_refs(lib, [-4.0, 0.0])[0] == SNAKE_E_RANGE
    assert c_encode_refs(lib, [0.0, float("nan")])[0] == SNAKE_E_NONFINITE
    assert c_encode_refs(lib, [float("inf")])[0] == SNAKE_E_NONFINITE
    assert c_encode_refs(lib, [0.0] * 63, base=0x7DC)[0] == SNAKE_E_RANGE


def test_base_id_shifts_every_id(lib):
    st, frames = c_encode_refs(lib, [0.1] * 10, base=0x500)
    assert st == SNAKE_OK
    assert [f[0] for f in frames] == [0x510, 0x511, 0x512, 0x513]


def test_c_status_and_heartbeat_equal_cantools(lib, db):
    cfg = Cfg(DBC_BASE, 9)
    fr = Frame()
    for mode, last, seq, drop, per in [(0, 0, 0, 0, 10000), (3, -4, 255, 65535, 1), (1, -8, 17, 300, 20000)]:
        st = Status(mode, 0, last, seq, drop, per)
        assert lib.snake_can_encode_status(ctypes.byref(cfg), ctypes.byref(st), ctypes.byref(fr)) == SNAKE_OK
        m = db.get_message_by_frame_id(fr.id)
        assert m.name == "SNAKE_STATUS" and fr.dlc == m.length
        dec = m.decode(bytes(fr.data), decode_choices=False)
        assert dec == {"Mode": mode, "NJoints": 9, "LastStatus": last, "RefSeq": seq,
                       "TxDropped": drop, "PeriodUs": per}
        assert m.encode(dec) == bytes(fr.data)
    for tick, cnt in [(0, 0), (0xFFFFFFFF, 255), (123456, 7)]:
        hb = Heartbeat(tick, cnt, 0)
        assert lib.snake_can_encode_heartbeat(ctypes.byref(cfg), ctypes.byref(hb), ctypes.byref(fr)) == SNAKE_OK
        m = db.get_message_by_frame_id(fr.id)
        assert m.name == "SNAKE_HEARTBEAT"
        dec = m.decode(bytes(fr.data))
        assert dec == {"Tick": tick, "HbCounter": cnt, "ProtocolVersion": 2, "Reserved": 0}
        assert m.encode(dec) == bytes(fr.data)
