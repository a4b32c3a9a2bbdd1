# SPDX-License-Identifier: MIT
"""Property tests (hypothesis) of the bus monitor against a model of what
was sent: a controller's stream of ticks with STATUS and HEARTBEAT
frames, then a bus that drops frames, loses whole stretches of any length
across the 8-bit Seq wraps, repeats and swaps frames and cuts the stream
short; and candump recordings with comments and a cut last line. The
monitor's lost/duplicate/complete-tick counts and its refs CSV must equal
the model's. HYPOTHESIS_EXAMPLES sets the examples per property (default 150)."""
import io
import os

import can
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from snaketools.can import monitor as sm
from test_monitor import heartbeat_frame, ref_frames, status_frame

EXAMPLES = int(os.environ.get("HYPOTHESIS_EXAMPLES", "150"))
SETTINGS = settings(max_examples=EXAMPLES, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
DT = 0.01


def values(n, tick):
    return [round(((tick * 7 + j * 13) % 2001 - 1000) * 1e-3, 4) for j in range(n)]


@st.composite
def bus_runs(draw):
    n = draw(st.integers(1, 12))
    first = draw(st.integers(0, 2 ** 20))
    ticks = draw(st.integers(1, 400))
    # whole stretches lost (the bus down): any length, across Seq wraps
    outages = draw(st.lists(st.tuples(st.integers(1, max(1, ticks - 1)), st.integers(1, 3000)), max_size=3))
    sent = []                          # (tick, group or None, message) in bus order
    k, left, t = first, ticks, 0
    outage_at = {first + pos: length for pos, length in outages}
    while left > 0:
        if k in outage_at and k != first:
            k += outage_at.pop(k)      # those ticks were sent while the bus was down
            continue
        ts = 100.0 + (k - first) * DT
        for g, m in enumerate(ref_frames(n, k, values(n, k), t=ts)):
            sent.append((k, g, m))
        if k == first or (k - first) % 10 == 0:
            sent.append((k, None, status_frame(ts, n=n, seq=k & 0xFF)))
        if (k - first) % 10 == 5:
            sent.append((k, None, heartbeat_frame(ts, k, (k - first) // 10)))
        k += 1
        left -= 1
    refs = [i for i, (_, g, _) in enumerate(sent) if g is not None]
    # the first frame (tick `first`, group 0, and its STATUS) always gets through
    drops = set(draw(st.lists(st.sampled_from(refs[1:]), max_size=20))) if len(refs) > 1 else set()
    got = [x for i, x in enumerate(sent) if i not in drops]
    for _ in range(draw(st.integers(0, 6))):          # swaps of neighbours from the same or the next tick
        i = draw(st.integers(1, max(1, len(got) - 2)))
        if i + 1 < len(got) and abs(got[i][0] - got[i + 1][0]) <= 1:
            got[i], got[i + 1] = got[i + 1], got[i]
    for _ in range(draw(st.integers(0, 4))):          # repeats, right after the frame
        i = draw(st.integers(1, max(1, len(got) - 1)))
        if i < len(got) and got[i][1] is not None:
            got.insert(i + 1, got[i])
    cut = draw(st.integers(1, len(got)))              # the recording / the run ends here
    return n, first, got[:cut]


def model(n, got):
    groups = (n + 2) // 3
    seen, dups = {}, 0
    for tick, g, _ in got:
        if g is None:
            continue
        s = seen.setdefault(g, set())
        if tick in s:
            dups += 1
        s.add(tick)
    lost = sum(max(s) - min(s) + 1 - len(s) for s in seen.values())
    per_tick = {}
    for g, s in seen.items():
        for tick in s:
            per_tick.setdefault(tick, set()).add(g)
    complete = sorted(t for t, gs in per_tick.items() if len(gs) == groups)
    incomplete = sum(1 for gs in per_tick.values() if len(gs) < groups)
    return lost, dups, complete, incomplete


@SETTINGS
@given(bus_runs(), st.booleans())
def test_sequence_accounting_matches_what_was_sent(run, give_joints):
    n, first, got = run
    csv = io.StringIO()
    an = sm.Analyzer(n_joints=n if give_joints else None, joint_limit=3.3, stale_ms=1e9, refs_csv=csv)
    for _, _, m in got:
        an.feed(m)
    s = an.summary()
    lost, dups, complete, incomplete = model(n, got)
    assert s["n_joints"] == n
    assert s["lost_frames"] == lost
    assert s["duplicate_frames"] == dups
    assert s["ticks_complete"] == len(complete)
    assert s["ticks_incomplete"] == incomplete
    assert s["uncertain_gaps"] == 0                   # STATUS PeriodUs and the timestamps settle every gap
    assert s["internal_errors"] == 0 and s["njoints_mismatch_frames"] == 0
    rows = csv.getvalue().splitlines()[1:]
    got_ticks = sorted(int(r.split(",")[0]) for r in rows)
    assert got_ticks == [t - first for t in complete]
    for r in rows:
        f = r.split(",")
        tick = int(f[0]) + first
        assert int(f[1]) == tick & 0xFF
        assert [float(x) for x in f[2:]] == [float(f"{v:.4f}") for v in values(n, tick)]
    if s["tick_offset"] is not None:
        assert s["tick_offset"] == first


frames_st = st.lists(st.tuples(st.integers(0, 0x7FF), st.binary(max_size=8)), min_size=0, max_size=40)


@SETTINGS
@given(frames_st, st.lists(st.integers(0, 60), max_size=4), st.integers(0, 10 ** 6), st.booleans())
def test_candump_reader_reads_every_intact_line(frames, comment_at, cut_back, cut):
    buf = io.StringIO()
    for i, (fid, data) in enumerate(frames):
        buf.write(f"({1000 + i * 0.001:.6f}) vcan0 {fid:03X}#{data.hex().upper()}\n")
    lines = buf.getvalue().splitlines(keepends=True)
    comments = []
    for pos in sorted(set(min(p, len(lines)) for p in comment_at), reverse=True):
        lines.insert(pos, "# comment\n")
    comments = [i + 1 for i, ln in enumerate(lines) if ln.startswith("#")]
    text = "".join(lines)
    if cut and text:
        text = text[:len(text) - 1 - cut_back % len(text)]
    an = sm.Analyzer()
    sm_frames = list(sm._candump_frames(io.StringIO(text, newline=""), an))
    whole = text.splitlines(keepends=True)
    partial = 1 if whole and not whole[-1].endswith("\n") and whole[-1].strip() else 0
    intact = [ln for ln in whole if ln.endswith("\n") and not ln.startswith("#")]
    assert len(sm_frames) == len(intact)
    bad = [b["line"] for b in an.bad_lines_log]
    assert an.c["bad_lines"] == len([c for c in comments if c <= len(whole) and whole[c - 1].endswith("\n")]) + partial
    for msg, ln in zip(sm_frames, intact):
        fid, data = ln.split()[2].split("#")
        assert msg.arbitration_id == int(fid, 16) and bytes(msg.data) == bytes.fromhex(data)
    assert bad == sorted(bad)
