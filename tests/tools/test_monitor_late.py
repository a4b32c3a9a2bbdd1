# SPDX-License-Identifier: MIT
"""The monitor's accounting of heartbeats over their 32-bit Tick (not the 8-bit
HbCounter, which wraps every 256 heartbeats) and of reference frames that
come late, at any age: each is counted, none is dropped."""
from test_monitor import feed_all, heartbeat_frame, stream
from snaketools.can import monitor as sm


def is_heartbeat(m):
    return m.arbitration_id == 0x101


def test_heartbeats_lost_across_a_counter_wrap_are_counted():
    # 3,000 ticks, a heartbeat every 10: drop the 256 heartbeats of ticks 105 .. 2655,
    # so the next one's HbCounter is the same as the last one's + 1 mod 256
    msgs = [m for m in stream(9, 3000)
            if not (is_heartbeat(m) and 105 <= m.timestamp * 100 - 100000 + 1e-6 < 2656)]
    s = feed_all(sm.Analyzer(), msgs)
    assert s["heartbeat_frames"] == 300 - 256
    assert s["heartbeat_lost"] == 256
    assert s["heartbeat_late"] == 0


def test_a_late_heartbeat_is_late_not_lost():
    msgs = stream(9, 300)
    hb = [i for i, m in enumerate(msgs) if is_heartbeat(m)]
    a, b = hb[10], hb[11]
    msgs[a], msgs[b] = msgs[b], msgs[a]  # the heartbeats of ticks 105 and 115 swapped
    s = feed_all(sm.Analyzer(), msgs)
    assert s["heartbeat_lost"] == 0
    assert s["heartbeat_late"] == 1
    assert "heartbeat_late" in s["violations"] and "heartbeat_lost" not in s["violations"]


def test_a_heartbeat_seen_twice_is_a_duplicate():
    msgs = stream(9, 100)
    msgs.append(heartbeat_frame(msgs[-1].timestamp, 95, 9))
    s = feed_all(sm.Analyzer(), msgs)
    assert s["heartbeat_lost"] == 0 and s["heartbeat_late"] == 0 and s["heartbeat_duplicates"] == 1


def test_heartbeats_lost_on_a_short_gap():
    msgs = [m for m in stream(9, 300) if not (is_heartbeat(m) and m.data[4] in (4, 5, 6))]
    s = feed_all(sm.Analyzer(), msgs)
    assert s["heartbeat_lost"] == 3 and s["heartbeat_late"] == 0


def test_a_reference_frame_100_ticks_late_fills_its_hole():
    msgs = stream(9, 300)
    i = next(k for k, m in enumerate(msgs) if m.arbitration_id == 0x110 and m.data[0] == 100)
    late = msgs.pop(i)
    j = next(k for k, m in enumerate(msgs) if m.arbitration_id == 0x110 and m.data[0] == 200)
    late.timestamp = msgs[j].timestamp
    msgs.insert(j + 1, late)  # group 0 of tick 100 arrives after group 0 of tick 200
    s = feed_all(sm.Analyzer(), msgs)
    assert s["lost_frames"] == 0
    assert s["out_of_order_frames"] == 1 and s["too_late_frames"] == 1
    assert s["duplicate_frames"] == 0


def test_a_frame_repeated_100_ticks_later_is_a_duplicate():
    msgs = stream(9, 300)
    i = next(k for k, m in enumerate(msgs) if m.arbitration_id == 0x110 and m.data[0] == 100)
    j = next(k for k, m in enumerate(msgs) if m.arbitration_id == 0x110 and m.data[0] == 200)
    again = sm.can.Message(arbitration_id=0x110, data=msgs[i].data, is_extended_id=False,
                           timestamp=msgs[j].timestamp)
    msgs.insert(j + 1, again)
    s = feed_all(sm.Analyzer(), msgs)
    assert s["lost_frames"] == 0 and s["duplicate_frames"] == 1
    assert s["out_of_order_frames"] == 0 and s["too_late_frames"] == 0
