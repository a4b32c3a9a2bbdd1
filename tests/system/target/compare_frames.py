#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Compare the demo image's CAN frames (Cortex-M4F under QEMU) with the host
twin's (tests/system/target/host_frames.c), frame for frame, decoded with the DBC.

Both logs are candump log files (read with python-can's can.LogReader, as a
vcan capture would be). A pair of frames matches when it has the same
timestamp, identifier and DLC, and every DBC signal agrees within one step
of its encoding (for the joint references 1e-4 rad: a float that differs in
its last bits may round to the neighbouring raw value). Anything else, or a
different number of frames, fails.

Optionally (--target-raw/--host-raw) the references' float bit patterns
before encoding are compared too; that part is reported, never fails: the
two C libraries' sinf/cosf/atan2f are allowed to differ in the last ulps.

Prints a closing line "frames: N passed, M failed" and exits 1 on a mismatch.
"""
import argparse
import struct
import sys

import can
import cantools


def read_log(path):
    with can.LogReader(path) as reader:
        return list(reader)


def decode(db, msg):
    try:
        m = db.get_message_by_frame_id(msg.arbitration_id)
    except KeyError:
        return None, None
    raw = m.decode(bytes(msg.data), decode_choices=False, scaling=False)
    return m, raw


def compare_frames(db, target, host):
    problems = []
    identical = 0
    one_lsb = 0
    max_lsb = 0
    signals_cmp = 0
    for i, (t, h) in enumerate(zip(target, host)):
        where = f"frame {i} (t={h.timestamp:.6f}, id=0x{h.arbitration_id:03X})"
        if (round(t.timestamp * 1e6) != round(h.timestamp * 1e6)
                or t.arbitration_id != h.arbitration_id or t.dlc != h.dlc):
            problems.append(f"{where}: target has t={t.timestamp:.6f} id=0x{t.arbitration_id:03X} "
                            f"dlc={t.dlc}, host dlc={h.dlc}")
            continue
        if bytes(t.data) == bytes(h.data):
            identical += 1
            continue
        m, rt = decode(db, t)
        _, rh = decode(db, h)
        if m is None:
            problems.append(f"{where}: not in the DBC and the payloads differ")
            continue
        worst = 0
        for sig in m.signals:
            signals_cmp += 1
            d = abs(int(rt[sig.name]) - int(rh[sig.name]))
            if sig.name.startswith("Phi_") and d > 0:
                # the unused-slot marker must match exactly
                if -32768 in (rt[sig.name], rh[sig.name]):
                    d = 10**9
            worst = max(worst, d)
            if d > 1:
                problems.append(f"{where}: {sig.name} raw {rt[sig.name]} (target) vs {rh[sig.name]} (host), "
                                f"{d} steps of {sig.scale}")
        max_lsb = max(max_lsb, worst)
        if worst <= 1:
            one_lsb += 1
    if len(target) != len(host):
        problems.append(f"target sent {len(target)} frames, host {len(host)}")
    return identical, one_lsb, max_lsb, problems


def read_raw(path):
    rows = {}
    with open(path) as f:
        for line in f:
            w = line.split()
            if len(w) >= 2 and w[0] == "raw":
                rows[int(w[1])] = [struct.unpack("<f", struct.pack("<I", int(x, 16)))[0] for x in w[2:]]
    return rows


def ordered_int(x):
    """Map a float to an integer such that adjacent floats differ by 1."""
    (u,) = struct.unpack("<i", struct.pack("<f", x))
    return u if u >= 0 else -(u & 0x7FFFFFFF)


def compare_raw(target_raw, host_raw):
    t, h = read_raw(target_raw), read_raw(host_raw)
    ticks = sorted(set(t) & set(h))
    n_vals = n_diff = ticks_diff = 0
    max_ulp = 0
    max_abs = 0.0
    first = None
    for k in ticks:
        row_diff = False
        for a, b in zip(t[k], h[k]):
            n_vals += 1
            if a != b:
                n_diff += 1
                row_diff = True
                max_ulp = max(max_ulp, abs(ordered_int(a) - ordered_int(b)))
                max_abs = max(max_abs, abs(a - b))
        if row_diff:
            ticks_diff += 1
            if first is None:
                first = k
    return dict(ticks=len(ticks), values=n_vals, differing=n_diff, ticks_differing=ticks_diff,
                max_ulp=max_ulp, max_abs=max_abs, first_tick=first)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--target", required=True, action="append", help="target candump log (repeatable)")
    ap.add_argument("--host", required=True, action="append", help="host candump log (same order)")
    ap.add_argument("--target-raw")
    ap.add_argument("--host-raw")
    ap.add_argument("--report")
    a = ap.parse_args()
    db = cantools.database.load_file(a.dbc)

    out = []
    passed = failed = 0
    for tpath, hpath in zip(a.target, a.host):
        target, host = read_log(tpath), read_log(hpath)
        identical, one_lsb, max_lsb, problems = compare_frames(db, target, host)
        # Every target frame must be a message of the DBC and decode (scaled,
        # with choices) without error, as the bus monitor would read it.
        kinds = {}
        for i, msg in enumerate(target):
            try:
                m = db.get_message_by_frame_id(msg.arbitration_id)
                m.decode(bytes(msg.data))
                kinds[m.name] = kinds.get(m.name, 0) + 1
            except Exception as e:  # noqa: BLE001 - any decode failure is a mismatch
                problems.append(f'target frame {i} (id=0x{msg.arbitration_id:03X}) does not decode: {e}')
        if not target:
            problems.append('the target sent no frames')
        ticks = len({round(m.timestamp * 100) for m in host})
        out.append(f"{tpath} vs {hpath}: {len(target)} / {len(host)} frames over {ticks} ticks; "
                   f"{identical} bit-identical, {one_lsb} within one step, largest difference "
                   f"{max_lsb} step(s)")
        out.append('  decoded with the DBC: ' + ', '.join(f'{k} x{v}' for k, v in sorted(kinds.items())))
        for p in problems[:20]:
            out.append("  MISMATCH " + p)
        if len(problems) > 20:
            out.append(f"  ... {len(problems) - 20} more")
        if problems:
            failed += 1
        else:
            passed += 1
    if a.target_raw and a.host_raw:
        r = compare_raw(a.target_raw, a.host_raw)
        out.append(f"float references before encoding ({r['ticks']} ticks, {r['values']} values): "
                   f"{r['differing']} differ ({r['ticks_differing']} ticks, first at tick {r['first_tick']}), "
                   f"largest difference {r['max_ulp']} ulp = {r['max_abs']:.3g} rad "
                   f"(the encoding's step is 1e-4 rad)")
    out.append(f"frames: {passed} passed, {failed} failed")
    text = "\n".join(out)
    print(text)
    if a.report:
        with open(a.report, "w") as f:
            f.write(text + "\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
