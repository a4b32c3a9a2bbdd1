# SPDX-License-Identifier: MIT
"""The fault bridge (snaketools.can.bridge) on python-can's virtual bus:
a clean bridge forwards everything in order both ways; the seeded faults
hit their rates and are reproducible; blackouts forward nothing; corrupted
frames differ in exactly one bit."""
import threading
import time

import can
import pytest

from snaketools.can import bridge


def msg(i):
    return can.Message(arbitration_id=0x140 + (i % 9), data=bytes([i & 0xFF, (i >> 8) & 0xFF, 1, 2, 3, 4, 5, 6]),
                       is_extended_id=False)


def test_faults_are_seeded_and_hit_their_rates():
    a = bridge.parse_args(["--a", "x", "--b", "y", "--drop", "20", "--dup", "10", "--seed", "7"])
    runs = []
    for _ in range(2):
        f = bridge.Faults(a, 1)
        runs.append([f.plan(msg(i))[1] for i in range(5000)])
    assert runs[0] == runs[1]
    drop = runs[0].count("dropped") / 5000
    dup = runs[0].count("duplicated") / 5000
    assert 0.18 < drop < 0.22
    assert 0.06 < dup < 0.10  # 10 % of the 80 % kept


def test_corrupt_flips_one_bit():
    a = bridge.parse_args(["--a", "x", "--b", "y", "--corrupt", "100"])
    f = bridge.Faults(a, 1)
    m = msg(3)
    out, kind = f.plan(m)
    assert kind == "corrupted"
    diff = sum(bin(x ^ y).count("1") for x, y in zip(out[0][1].data, m.data))
    assert diff == 1


def test_bad_arguments():
    with pytest.raises(SystemExit):
        bridge.parse_args(["--a", "x", "--b", "y", "--drop", "120"])
    with pytest.raises(SystemExit):
        bridge.parse_args(["--a", "x", "--b", "y", "--blackout", "1"])


GUARD_S = 120  # a hang guard only: the waits below end on an event (a file, a frame count)


def _wait(cond, what):
    t0 = time.monotonic()
    while not cond():
        assert time.monotonic() - t0 < GUARD_S, what
        time.sleep(0.01)


def _run_bridge(args, n, tmp_path):
    """n frames a -> b through a live bridge on the virtual bus: what b received, once n are in."""
    stop = threading.Event()
    chan_a, chan_b = f"bra{time.monotonic_ns()}", f"brb{time.monotonic_ns()}"
    ready = tmp_path / "ready"
    rx_b = can.Bus(interface="virtual", channel=chan_b)
    tx_a = can.Bus(interface="virtual", channel=chan_a)
    th = threading.Thread(target=bridge.run, args=(["--a", chan_a, "--b", chan_b, "--interface", "virtual",
                                                     "--ready-file", str(ready)] + args, stop), daemon=True)
    th.start()
    _wait(ready.exists, "the bridge did not come up")
    for i in range(n):
        tx_a.send(msg(i))
    got = []

    def all_in():
        m = rx_b.recv(timeout=0.01)
        if m is not None:
            got.append(m)
        return len(got) >= n

    _wait(all_in, f"{len(got)} of {n} frames through the bridge")
    stop.set()
    th.join(GUARD_S)
    tx_a.shutdown()
    rx_b.shutdown()
    return got


def test_clean_bridge_forwards_in_order(tmp_path):
    got = _run_bridge([], 300, tmp_path)
    assert [m.data[0] | m.data[1] << 8 for m in got] == list(range(300))


class _Sink:
    def __init__(self):
        self.sent = []

    def send(self, m):
        self.sent.append(m)


def test_delay_and_blackout():
    """The bridge's own clock made explicit: one frame every 10 ms from t = 0, a 20 ms delay and a
    blackout from 0.2 s for 0.2 s: frames 20..39 are blacked out, the others go out 20 ms after
    they came, in order."""
    a = bridge.parse_args(["--a", "x", "--b", "y", "--delay-ms", "20", "--blackout", "0.2:0.2"])
    sink = _Sink()
    d = bridge.Direction("a_to_b", None, sink, bridge.Faults(a, 1), bridge.Bridge(a))
    for i in range(60):
        now = i / 100
        d.take(msg(i), now)
        d.send_due(now + 0.0199)
        assert all(m.data[0] != i for m in sink.sent)  # not before its 20 ms
        d.send_due(now + 0.0201)
    ids = [m.data[0] for m in sink.sent]
    assert ids == list(range(20)) + list(range(40, 60))
    assert d.stats["blacked_out"] == 20 and d.stats["sent"] == 40
