# SPDX-License-Identifier: MIT
"""The closed loop over the bus (docs/bus.md) in the vcan suite: snakectl (the
controller node) and snakesim --plant-can (the robot: model, joint nodes,
IMU) exchanging real frames, lockstep and real time, through the fault
bridge (snaketools.can.bridge) where faults are wanted. Imported by
vcan_suite.py, which owns the interfaces and the result files.

Interfaces: BUS_IFACES (four, MTU 72 so CAN FD works too): [0] lockstep
runs, [1] the real-time run, [2] and [3] the controller's and the robot's
sides of the bridge.

Pass/fail (CASES, make test) counts frames by sequence and tick: lockstep
runs, and a real-time run judged only on what the bus itself shows
(candump). What depends on the guest keeping real time (heading after a
step, latency, frames in flight when a side stops, the bridge's wall-clock
faults) is BENCH (make bench-can), as figures. Waits are for events; their
only time limit is vcan_suite.GUARD_S, a hang guard.
"""
import json
import os
import pathlib
import statistics
import subprocess
import threading
import time

ROOT = pathlib.Path(__file__).resolve().parents[3]
BUILD = pathlib.Path(os.environ.get("BUILD", ROOT / "build"))
if not BUILD.is_absolute():
    BUILD = ROOT / BUILD
SNAKESIM = BUILD / "bin" / "snakesim"
SNAKECTL = BUILD / "bin" / "snakectl"
BUS_IFACES = tuple(os.environ.get("VCAN_BUS_IFACES", "vcan4,vcan5,vcan6,vcan7").split(","))
BASE = 0x100
JOINT_LIMIT = 1.5707963
U_MAX = 20.0


HANG_S = os.environ.get("VCAN_GUARD_S", "600")  # the programs' own bus waits: a hang guard only


class BusCaseFailed(Exception):
    pass


HARNESS = None  # the vcan_suite module, which sets this when it imports this one


def _suite():
    return HARNESS


def wait_bound(iface, before, what, p):
    """Wait until process p has a socket bound to iface (the kernel's receive lists)."""
    s = _suite()
    try:
        s.new_receiver(iface, before, what, alive=lambda: p.poll() is None)
    except s.CaseFailed as exc:
        raise BusCaseFailed(str(exc)) from None


def guards():
    """The programs' start-up and per-tick bus waits, set to the hang guard."""
    return ["--start-timeout", HANG_S, "--bus-timeout", HANG_S]


def check(cond, what):
    if not cond:
        raise BusCaseFailed(what)


def start(d, name, argv):
    out = open(d / f"{name}.out", "w")
    p = subprocess.Popen([str(a) for a in argv], stdout=out, stderr=subprocess.STDOUT)
    p._out_file = out  # closed in finish()
    return p


def finish(d, name, p, timeout=None):
    timeout = float(HANG_S) if timeout is None else timeout
    try:
        rc = p.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()
        rc = "timeout"
    p._out_file.close()
    return rc, (d / f"{name}.out").read_text()


def sim_args(extra=()):
    return ["--scenario", "lateral-undulation"] + list(extra)


def candump_frames(lines):
    """[(t, id, data bytes, is_fd)] from candump -L lines."""
    out = []
    for ln in lines:
        p = ln.split()
        if len(p) < 3 or "#" not in p[2]:
            continue
        ident, payload = p[2].split("#", 1)
        fd = payload.startswith("#")
        data = bytes.fromhex(payload[2:] if fd else payload)
        out.append((float(p[0].strip("()")), int(ident, 16), data, fd))
    return out


def i16(b, o):
    v = b[o] | b[o + 1] << 8
    return v - 65536 if v >= 32768 else v


def rtt_ms(frames, n_joints):
    """Reference -> feedback: from each JOINT_REF frame (or FD frame) carrying joint
    i's Seq s to the first JOINT_FB_i with RefSeq = s (ms), over all joints."""
    ref_t, out = {}, []
    seen = set()
    for t, ident, data, fd in frames:
        ofs = ident - BASE
        if 0x10 <= ofs < 0x10 + 21 or 0x50 <= ofs < 0x53:
            per = 31 if ofs >= 0x50 else 3
            g = ofs - (0x50 if ofs >= 0x50 else 0x10)
            for j in range(g * per + 1, min(g * per + per, n_joints) + 1):
                ref_t[(j, data[0])] = t  # the newest frame with this Seq (Seq wraps every 256 ticks)
                seen.discard((j, data[0]))
        elif 0x60 <= ofs < 0x60 + n_joints:
            j, s = ofs - 0x60 + 1, data[7]
            if (j, s) in ref_t and (j, s) not in seen and t - ref_t[(j, s)] < 1.0:
                seen.add((j, s))
                out.append(1000.0 * (t - ref_t[(j, s)]))
    return out


def pctl(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q * len(xs)))] if xs else None


def analyze_csv(path):
    from snaketools.analysis import metrics, reading
    m = metrics.analyze(reading.load_run(str(path)))
    return m["final_heading"]["mean_theta_bar_deg"], m["final_heading"]["error_deg"], m["forward_speed_mps"]


def kv_counts(text, prog):
    """frames sent/received/dropped from a summary line of snakesim/snakectl."""
    import re
    for ln in text.splitlines():
        if ln.startswith(prog) and "frames sent" in ln:
            m = re.search(r"frames sent (\d+), received (\d+), dropped (\d+)", ln)
            if m:
                return tuple(int(x) for x in m.groups())
    return None


# ---- cases ------------------------------------------------------------------

def case_bus_lockstep_identical(d, fig, candump_cls):
    """Lockstep split (robot started first) == in-process --bus-quantize, bit for bit;
    CAN FD at N = 20 (controller started first) == its in-process run == the classical one;
    a controller alone reports its start-up time-out and exits 6."""
    iface = BUS_IFACES[0]
    dur = os.environ.get("VCAN_BUS_LOCKSTEP_S", "20")
    q = d / "bus_q.csv"
    r = subprocess.run([str(SNAKESIM)] + sim_args(["--duration", dur, "--bus-quantize", "--csv", q]),
                       capture_output=True, text=True)
    check(r.returncode == 0, f"in-process --bus-quantize failed: {r.stderr[-300:]}")
    dump = candump_cls(d, "bus_lockstep_candump", iface)
    s = d / "bus_split.csv"
    t0 = time.monotonic()
    before = _suite().can_receivers(iface)
    plant = start(d, "bus_lockstep_plant", [SNAKESIM] + sim_args(["--duration", dur, "--plant-can", iface,
                                                                  "--lockstep", "--csv", s] + guards()))
    wait_bound(iface, before, "the robot", plant)
    ctl = start(d, "bus_lockstep_ctl", [SNAKECTL] + sim_args(["--duration", dur, "--can", iface, "--lockstep"]
                                                             + guards()))
    crc, cout = finish(d, "bus_lockstep_ctl", ctl)
    prc, pout = finish(d, "bus_lockstep_plant", plant)
    fig["bus_lockstep_s"] = round(time.monotonic() - t0, 2)
    frames = candump_frames(dump.stop())
    check(crc == 0 and prc == 0, f"lockstep run failed: snakectl {crc} {cout[-300:]} / snakesim {prc} {pout[-300:]}")
    check(s.read_bytes() == q.read_bytes(), "the lockstep split CSV differs from the in-process --bus-quantize CSV")
    lat = rtt_ms(frames, 9)
    fig["bus_lockstep_ticks_per_s"] = round(float(dur) * 100 / fig["bus_lockstep_s"], 1)
    fig["bus_lockstep_rtt_ms_median_p99"] = [round(statistics.median(lat), 3), round(pctl(lat, 0.99), 3)]
    # CAN FD, N = 20, the controller first
    qf, qc, sf = d / "bus_q_fd.csv", d / "bus_q_n20.csv", d / "bus_split_fd.csv"
    for path, extra in ((qf, ["--can-fd"]), (qc, [])):
        r = subprocess.run([str(SNAKESIM)] + sim_args(["--links", "20", "--duration", "5", "--bus-quantize",
                                                       "--csv", path] + extra), capture_output=True, text=True)
        check(r.returncode == 0, f"in-process N = 20 {extra} failed: {r.stderr[-300:]}")
    dump = candump_cls(d, "bus_fd_candump", iface)
    before = _suite().can_receivers(iface)
    ctl = start(d, "bus_fd_ctl", [SNAKECTL] + sim_args(["--links", "20", "--duration", "5", "--can", iface,
                                                        "--can-fd"] + guards()))
    wait_bound(iface, before, "the controller", ctl)
    plant = start(d, "bus_fd_plant", [SNAKESIM] + sim_args(["--links", "20", "--duration", "5", "--plant-can",
                                                            iface, "--can-fd", "--csv", sf] + guards()))
    prc, pout = finish(d, "bus_fd_plant", plant)
    crc, cout = finish(d, "bus_fd_ctl", ctl)
    frames = candump_frames(dump.stop())
    check(crc == 0 and prc == 0, f"FD run failed: snakectl {crc} {cout[-300:]} / snakesim {prc} {pout[-300:]}")
    n_fd = sum(1 for f in frames if f[3])
    check(n_fd == 500, f"{n_fd} FD frames on the bus, expected 500 (one JOINT_REF_FD per tick)")
    check(not any(0x10 <= f[1] - BASE < 0x30 for f in frames), "classical JOINT_REF frames on the FD run")
    check(sf.read_bytes() == qf.read_bytes(), "the FD lockstep CSV differs from its in-process run")
    check(qf.read_bytes() == qc.read_bytes(), "FD and classical references gave different runs")
    # no robot: a reported time-out, never a hang
    t0 = time.monotonic()
    r = subprocess.run([str(SNAKECTL), "--can", iface, "--start-timeout", "10", "--duration", "1"],
                       capture_output=True, text=True, timeout=float(HANG_S))
    fig["bus_start_timeout_s"] = round(time.monotonic() - t0, 1)
    check(r.returncode == 6 and "no feedback for tick 0 within 10.0 s" in r.stderr,
          f"snakectl alone: {r.returncode} {r.stderr}")
    check(len(r.stderr.strip().splitlines()) == 1, "time-out message is not one line")


def ctl_ticks(text):
    import re
    m = re.search(r"snakectl: .*?, (\d+) ticks \(", text)
    return int(m.group(1)) if m else None


def bus_sequences(frames, n_joints, ctl_ticks_n, robot_ticks_n):
    """What the bus shows of each sender, by sequence: [problems]. The controller's JOINT_REF_g
    frames: one per tick per group, Seq +1 (mod 256) from frame to frame. The robot's JOINT_FB_i
    (FbCounter, mod 16) and IMU (ImuCounter, mod 256): its tick 0 may repeat (it is sent again
    each period until the first references arrive), then +1 per tick, one frame per tick."""
    groups = (n_joints + 2) // 3
    series = {("ref", g): [] for g in range(groups)}
    series.update({("fb", j): [] for j in range(1, n_joints + 1)})
    series[("imu", 0)] = []
    for t, ident, data, fd in frames:
        ofs = ident - BASE
        if 0x10 <= ofs < 0x10 + groups:
            series[("ref", ofs - 0x10)].append(data[0])
        elif 0x60 <= ofs < 0x60 + n_joints:
            series[("fb", ofs - 0x60 + 1)].append(data[6] >> 4)
        elif ofs == 0x03:
            series[("imu", 0)].append(data[4])
    bad = []
    for (kind, k), seq in series.items():
        mod, want = (256, ctl_ticks_n) if kind == "ref" else ((16 if kind == "fb" else 256), robot_ticks_n)
        if kind != "ref":
            while len(seq) > 1 and seq[1] == seq[0]:
                seq = seq[1:]
        steps = [(b - a) % mod for a, b in zip(seq, seq[1:])]
        if len(seq) != want or any(x != 1 for x in steps):
            bad.append(f"{kind} {k}: {len(seq)} frames (expected {want}), "
                       f"{sum(1 for x in steps if x != 1)} steps that are not +1")
    return bad


def _realtime_run(d, fig, candump_cls, tag, dur):
    """A real-time split run of lateral undulation (the scenario's 0 -> 45 deg step) on BUS_IFACES[1]:
    the run's data and its figures (fig[tag + ...])."""
    iface = BUS_IFACES[1]
    s = d / f"{tag}.csv"
    dump = candump_cls(d, f"{tag}_candump", iface)
    plant = start(d, f"{tag}_plant", [SNAKESIM] + sim_args(["--duration", dur, "--plant-can", iface,
                                                            "--realtime", "--csv", s] + guards()))
    ctl = start(d, f"{tag}_ctl", [SNAKECTL] + sim_args(["--duration", dur, "--can", iface, "--realtime",
                                                        "--ctl-csv", d / f"{tag}_ctl.csv"] + guards()))
    crc, cout = finish(d, f"{tag}_ctl", ctl)
    prc, pout = finish(d, f"{tag}_plant", plant)
    lines = dump.stop()
    frames = candump_frames(lines)
    check(crc == 0 and prc == 0, f"real-time run failed: snakectl {crc} {cout[-300:]} / snakesim {prc} {pout[-300:]}")
    c, p = kv_counts(cout, "snakectl"), kv_counts(pout, "snakesim")
    check(c is not None and p is not None, "no frame counts in the summaries")
    heading, err, speed = analyze_csv(s)
    # frames in flight when a side stopped (figures: how many depends on the guest's scheduling at
    # the end): the controller's frames the robot had not read, and the robot's frames sent before
    # the controller's last frame that the controller had not read
    t_end = max(t for t, ident, data, fd in frames if ident - BASE < 0x60 and ident - BASE != 0x03)
    before = sum(1 for t, ident, data, fd in frames if (ident - BASE >= 0x60 or ident - BASE == 0x03) and t <= t_end)
    span = frames[-1][0] - frames[0][0]
    lat = rtt_ms(frames, 9)
    fig[f"{tag}_final_heading_deg"] = round(heading, 2)
    fig[f"{tag}_forward_speed_mps"] = round(speed, 4)
    fig[f"{tag}_frames"] = {"ctl_sent": c[0], "ctl_received": c[1], "plant_sent": p[0], "plant_received": p[1],
                            "dropped": c[2] + p[2], "candump": len(frames),
                            "ctl_frames_unread_by_robot": c[0] - p[1],
                            "robot_frames_unread_by_ctl_before_its_end": before - c[1],
                            "robot_frames_after_controller_end": p[0] - before}
    fig[f"{tag}_frames_per_s"] = round(len(frames) / span, 1)
    fig[f"{tag}_rtt_ms_median_p99"] = [round(statistics.median(lat), 3), round(pctl(lat, 0.99), 3)]
    return {"lines": lines, "frames": frames, "c": c, "p": p, "cout": cout, "pout": pout, "err": err}


def case_bus_realtime_split(d, fig, candump_cls):
    """Real time, split over vcan, 10 s of lateral undulation: both sides run to the end, every frame
    sent is on the bus (candump = sent, no send refused), and each sender's frames on the bus are
    complete by sequence (one reference frame per group and tick, Seq +1; one feedback frame per
    joint and one IMU frame per robot tick, counter +1); the monitor decodes the recording. Frames in
    flight at the end, heading, latency and rate are figures (the 70 s heading step: make bench-can)."""
    dur = os.environ.get("VCAN_BUS_REALTIME_S", "10")
    r = _realtime_run(d, fig, candump_cls, "bus_rt", dur)
    c, p, frames, lines = r["c"], r["p"], r["frames"], r["lines"]
    check(c[2] == 0 and p[2] == 0, f"frames refused at the senders: {c[2]} + {p[2]}")
    check(len(frames) == c[0] + p[0], f"candump saw {len(frames)} frames, {c[0] + p[0]} were sent")
    nt = ctl_ticks(r["cout"])
    check(nt == round(float(dur) * 100), f"snakectl ran {nt} ticks, not {float(dur) * 100:.0f}")
    bad = bus_sequences(frames, 9, nt, nt)
    check(not bad, "the bus by sequence: " + "; ".join(bad[:4]))
    check(0 < p[1] <= c[0] and 0 < c[1] <= p[0], f"received counts out of range: {c} / {p}")
    from snaketools.can import budget
    tmp = d / "bus_rt_candump.log"
    tmp.write_text("\n".join(lines) + "\n")
    fig["bus_rt_load_pct_500k"] = round(budget.load_of_log(str(tmp), 500_000)["load_pct"], 2)
    # the monitor decodes ~1,000 frames/s in the TCG guest (less on a loaded machine): it replays
    # the first 4,000 frames (3 s)
    head = d / "bus_rt_candump_head.log"
    head.write_text("\n".join(lines[:4000]) + "\n")
    # the monitor reads the recording: per-joint tracking, node states, IMU age, bus load
    from snaketools.can import monitor as sm
    mj = d / "bus_rt_monitor.json"
    with open(d / "bus_rt_monitor.out", "w") as out_f:
        import sys
        old, sys.stdout = sys.stdout, out_f
        try:
            sm.run(["--replay", str(head), "--summary-json", str(mj)])
        finally:
            sys.stdout = old
    mb = json.loads(mj.read_text())["bus"]
    fig["bus_rt_monitor"] = {"load_pct": round(mb["bus_load_pct"], 2), "node_states": mb["node_states"],
                             "imu_gap_max_ms": round(mb["imu_gap_max_ms"], 1), "imu_lost": mb["imu_lost"],
                             "tracking_rms_max_rad": max((round(j["tracking_rms"], 4) for j in mb["joints"]
                                                          if j["tracking_rms"] is not None), default=None)}
    check(mb["feedback_frames"] > 0 and mb["imu_frames"] > 0 and len(mb["joints"]) == 9 and
          fig["bus_rt_monitor"]["tracking_rms_max_rad"] is not None,
          "the monitor did not decode the feedback and IMU frames")
    check(mb["imu_lost"] == 0, f"the monitor counts {mb['imu_lost']} IMU frames lost on the recording")


def case_bus_realtime_step(d, fig, candump_cls):
    """Real time, split over vcan, 70 s of lateral undulation with the 0 -> 45 deg step: the final
    heading (goal 45 +- 5 deg), speed, round-trip latency, frames/s and the frames in flight when a
    side stopped, as figures (they depend on the guest keeping real time)."""
    dur = os.environ.get("VCAN_BUS_REALTIME_STEP_S", "70")
    r = _realtime_run(d, fig, candump_cls, "bus_rt_step", dur)
    fig["bus_rt_step_heading_within_5deg"] = abs(r["err"]) <= 5.0


def _bridge_thread(d, name, argv):
    from snaketools.can import bridge
    stop = threading.Event()
    ready = d / f"{name}.ready"
    th = threading.Thread(target=bridge.run, args=(argv + ["--ready-file", str(ready),
                                                           "--stats-json", str(d / f"{name}.json")], stop),
                          daemon=True)
    th.start()
    t0 = time.monotonic()
    while not ready.exists():
        check(th.is_alive(), "the bridge exited at start")
        check(time.monotonic() - t0 < 120, "the bridge did not come up")
        time.sleep(0.05)
    return th, stop


def fb_states(frames, n_joints):
    """{joint: [(t, state, torque)]} from JOINT_FB frames; refs: [(t, seq, [phi...])] of group frames."""
    st = {j: [] for j in range(1, n_joints + 1)}
    for t, ident, data, fd in frames:
        ofs = ident - BASE
        if 0x60 <= ofs < 0x60 + n_joints:
            st[ofs - 0x60 + 1].append((t, data[6] & 7, i16(data, 4) / 1000.0))
    return st


def ref_values(frames):
    out = []
    for t, ident, data, fd in frames:
        ofs = ident - BASE
        if 0x10 <= ofs < 0x10 + 21:
            out += [i16(data, 2 + 2 * k) / 1e4 for k in range(3) if i16(data, 2 + 2 * k) != -32768]
    return out


def case_bus_blackout(d, fig, candump_cls):
    """A 500 ms blackout in the bridge, 20 s into a 35 s real-time run (heading step at 5 s):
    every joint node reaches SAFE_HOLD within T_hold and LIMP by T_limp where the gap lasts that
    long, the controller reports the stale feedback, the gait resumes; no reference or torque out of
    its limit at any time."""
    ctl_if, plant_if = BUS_IFACES[2], BUS_IFACES[3]
    th, stop = _bridge_thread(d, "bus_bo_bridge", ["--a", ctl_if, "--b", plant_if, "--blackout", "20:0.5"])
    dump_c = candump_cls(d, "bus_bo_candump_ctl", ctl_if)
    dump_p = candump_cls(d, "bus_bo_candump_plant", plant_if)
    args = ["--duration", "35", "--heading", "0:0,5:45", "--realtime"]
    plant = start(d, "bus_bo_plant", [SNAKESIM] + sim_args(args + ["--plant-can", plant_if, "--csv", d / "bus_bo.csv"]))
    ctl = start(d, "bus_bo_ctl", [SNAKECTL] + sim_args(args + ["--can", ctl_if, "--ctl-csv", d / "bus_bo_ctl.csv"]))
    crc, cout = finish(d, "bus_bo_ctl", ctl, 600)
    prc, pout = finish(d, "bus_bo_plant", plant, 120)
    stop.set()
    th.join(10)
    fc, fp = candump_frames(dump_c.stop()), candump_frames(dump_p.stop())
    check(crc == 0 and prc == 0, f"run failed: snakectl {crc} {cout[-300:]} / snakesim {prc} {pout[-300:]}")
    bstats = json.loads((d / "bus_bo_bridge.json").read_text())
    bw0, bw1 = bstats.pop("blackout_wall")[0]
    fig["bus_bo_bridge_blacked_out"] = {k: v["blacked_out"] for k, v in bstats.items()}
    check(bstats["a_to_b"]["blacked_out"] > 0, "the blackout dropped no reference frame")
    # the robot's side: the reference gap around the bridge's blackout (wall clock, as candump's);
    # the TCG guest itself stalls now and then (other gaps are counted, not judged)
    refs_t = sorted(t for t, ident, data, fd in fp if 0x10 <= ident - BASE < 0x13)
    mid = 0.5 * (bw0 + bw1)
    g0 = max(t for t in refs_t if t < mid)
    g1 = min(t for t in refs_t if t > mid)
    fig["bus_bo_gap_ms"] = round(1000 * (g1 - g0), 1)
    fig["bus_bo_other_gaps_over_50ms"] = sum(1 for a, b in zip(refs_t, refs_t[1:]) if b - a > 0.05 and a != g0)
    check(g1 - g0 >= 0.45, f"the longest reference gap is {1000 * (g1 - g0):.0f} ms: no blackout seen")
    states = fb_states(fp, 9)
    hold_lat, limp_seen, ok_after = [], [], []
    for j, rows in states.items():
        # judged in the node's own ticks (its feedback frames): the guest's stalls stretch wall time;
        # feedback frame m after the last reference reports the step with m - 1 ticks without one
        during = [(t, s) for t, s, _ in rows if g0 < t < g1 + 0.005]
        hold = [m for m, (t, s) in enumerate(during, 1) if s == 2]
        check(hold, f"joint {j}: no SAFE_HOLD in the blackout")
        check(hold[0] - 1 <= 5 + 2, f"joint {j}: SAFE_HOLD after {hold[0] - 1} ticks without a reference (T_hold 5)")
        hold_lat.append(1000 * (during[hold[0] - 1][0] - g0))
        limp = [m for m, (t, s) in enumerate(during, 1) if s == 3]
        if len(during) > 52:
            check(limp, f"joint {j}: {len(during)} ticks without a reference and no LIMP")
            check(limp[0] - 1 <= 50 + 2, f"joint {j}: LIMP after {limp[0] - 1} ticks (T_limp 50)")
        if limp:
            check(limp[0] - 1 >= 50, f"joint {j}: LIMP after only {limp[0] - 1} ticks")
        limp_seen.append(bool(limp))
        after = [s for t, s, _ in rows if g1 < t < refs_t[-1] - 0.05]  # the controller stops first
        check(any(s == 0 for s in after), f"joint {j}: never OK again after the blackout")
        ok_after.append(sum(1 for s in after if s == 0) / len(after))
    fig["bus_bo_safe_hold_ms_max"] = round(max(hold_lat), 1)
    fig["bus_bo_joints_limp"] = sum(limp_seen)
    fig["bus_bo_ok_share_after"] = round(min(ok_after), 3)  # the guest's own stalls make STALE_REF ticks
    # the controller's side: CTRL_HEALTH with FB_STALE during the blackout
    stale = [t for t, ident, data, fd in fc if ident == BASE + 2 and data[0] & 2]
    check(any(g0 < t < g1 + 0.2 for t in stale), "the controller did not report stale feedback")
    fig["bus_bo_health_stale_frames"] = len(stale)
    # limits: every reference on either side, every torque
    refs = ref_values(fc) + ref_values(fp)
    torques = [tq for rows in states.values() for _, _, tq in rows]
    fig["bus_bo_max_ref_rad"], fig["bus_bo_max_torque_nm"] = round(max(map(abs, refs)), 4), round(max(map(abs, torques)), 3)
    check(max(map(abs, refs)) <= JOINT_LIMIT, "a reference beyond the joint limit")
    check(max(map(abs, torques)) <= U_MAX, "a torque beyond u_max")
    heading, err, speed = analyze_csv(d / "bus_bo.csv")
    fig["bus_bo_final_heading_deg"] = round(heading, 2)


def case_bus_faults(d, fig, candump_cls):
    """5 % loss and 20 ms one-way latency through the bridge, 30 s real time: the robot still turns
    (final heading error and speed reported next to the in-process prediction)."""
    ctl_if, plant_if = BUS_IFACES[2], BUS_IFACES[3]
    th, stop = _bridge_thread(d, "bus_f_bridge", ["--a", ctl_if, "--b", plant_if, "--drop", "5",
                                                  "--delay-ms", "20", "--seed", "3"])
    args = ["--duration", "40", "--heading", "0:0,5:45", "--realtime"]
    plant = start(d, "bus_f_plant", [SNAKESIM] + sim_args(args + ["--plant-can", plant_if, "--csv", d / "bus_f.csv"]))
    ctl = start(d, "bus_f_ctl", [SNAKECTL] + sim_args(args + ["--can", ctl_if]))
    crc, cout = finish(d, "bus_f_ctl", ctl, 600)
    prc, pout = finish(d, "bus_f_plant", plant, 120)
    stop.set()
    th.join(10)
    check(crc == 0 and prc == 0, f"run failed: snakectl {crc} {cout[-300:]} / snakesim {prc} {pout[-300:]}")
    heading, err, speed = analyze_csv(d / "bus_f.csv")
    q = d / "bus_f_q.csv"
    r = subprocess.run([str(SNAKESIM)] + sim_args(["--duration", "40", "--heading", "0:0,5:45", "--bus-quantize",
                                                   "--bus-loss", "5", "--bus-latency-ms", "20", "--csv", q]),
                       capture_output=True, text=True)
    check(r.returncode == 0, "in-process prediction failed")
    qh, qerr, qspeed = analyze_csv(q)
    fig["bus_faults_5pct_20ms"] = {"vcan_final_heading_deg": round(heading, 2), "vcan_speed_mps": round(speed, 4),
                                   "inprocess_final_heading_deg": round(qh, 2), "inprocess_speed_mps": round(qspeed, 4),
                                   "bridge": json.loads((d / "bus_f_bridge.json").read_text())}
    check(abs(err) <= 10.0, f"final heading {heading:.1f} deg with 5 % loss and 20 ms: not within 45 +- 10")


def case_bus_sustained_n64(d, fig, candump_cls):
    """N = 64 at 100 Hz in real time for 60 s (8,530 frames/s): frames/s and frames lost (goal 0)."""
    iface = BUS_IFACES[1]
    dur = os.environ.get("VCAN_BUS_SUSTAINED_S", "60")
    dump = candump_cls(d, "bus_n64_candump", iface, keep=False)
    args = ["--links", "64", "--duration", dur, "--realtime"]
    plant = start(d, "bus_n64_plant", [SNAKESIM] + sim_args(args + ["--plant-can", iface]))
    ctl = start(d, "bus_n64_ctl", [SNAKECTL] + sim_args(args + ["--can", iface]))
    crc, cout = finish(d, "bus_n64_ctl", ctl, 900)
    prc, pout = finish(d, "bus_n64_plant", plant, 120)
    frames = dump.stop()
    check(crc == 0 and prc == 0, f"run failed: snakectl {crc} {cout[-300:]} / snakesim {prc} {pout[-300:]}")
    c, p = kv_counts(cout, "snakectl"), kv_counts(pout, "snakesim")
    check(c is not None and p is not None, "no frame counts in the summaries")
    # the controller's frames are IDs below base + 0x60; the robot's frames sent before the
    # controller's last one are what the controller had to receive (in the TCG guest the robot's
    # N = 64 model falls behind real time, and its late ticks find the controller gone)
    t_end, sent_by_robot_before = None, 0
    rows = []
    for ln in frames:
        w = ln.split()
        ident = int(w[2].split("#", 1)[0], 16)
        rows.append((float(w[0].strip("()")), ident - BASE >= 0x60 or ident - BASE == 0x03))
    t_end = max(t for t, robot in rows if not robot)
    sent_by_robot_before = sum(1 for t, robot in rows if robot and t <= t_end)
    fig["bus_n64"] = {"ctl_sent": c[0], "ctl_received": c[1], "plant_sent": p[0], "plant_received": p[1],
                      "dropped": c[2] + p[2], "candump": len(frames),
                      "frames_per_s": round((c[0] + p[0]) / float(dur), 1),
                      "robot_frames_before_controller_end": sent_by_robot_before,
                      "lost": (c[0] - p[1]) + max(0, sent_by_robot_before - c[1]) + c[2] + p[2] +
                              (c[0] + p[0] - len(frames))}
    check(fig["bus_n64"]["lost"] == 0, f"{fig['bus_n64']['lost']} frames lost at N = 64")


# bus_blackout runs the Python bridge in real time inside the TCG guest: on this loaded 2-core
# machine the guest falls behind real time now and then, so it is a bench case (make bench-can);
# the blackout's rules are also checked deterministically in process (tests/host_sim/test_sim_bus.c).
CASES = {
    "bus_lockstep_identical": case_bus_lockstep_identical,
    "bus_realtime_split": case_bus_realtime_split,
}
BENCH = {
    "bus_realtime_step": case_bus_realtime_step,
    "bus_blackout": case_bus_blackout,
    "bus_faults": case_bus_faults,
    "bus_sustained_n64": case_bus_sustained_n64,
}
