# SPDX-License-Identifier: MIT
"""The joint node's figures on the emulated M4F (make bench-joint-node):
flash and RAM of the node's code (the objects it links from libsnakebus.a
and libsnake.a, arm-none-eabi-size -A) and of the whole image, the stack of
its tick (GCC -fstack-usage of the node's functions, and the painted-stack
high-water mark of each tick), and instructions per tick (SysTick counts x
40 under QEMU -icount shift=0, calibrated as `snaketools m4f-budget` does)."""
import argparse
import pathlib
import re
import statistics
import subprocess

NODE_OBJS = ("bus/joint_node.o", "bus/can_bus.o", "can_msg.o", "joint_ctrl.o")


def sizes(size_tool, obj):
    out = subprocess.run([size_tool, "-A", str(obj)], capture_output=True, text=True, check=True).stdout
    flash = ram = 0
    for ln in out.splitlines():
        w = ln.split()
        if len(w) >= 2 and w[1].isdigit():
            if w[0].startswith((".text", ".rodata", ".ARM.ex")):
                flash += int(w[1])
            elif w[0].startswith((".data", ".bss")):
                ram += int(w[1])
    return flash, ram


def stack_usage(objdir):
    su = {}
    for f in NODE_OBJS:
        p = pathlib.Path(objdir) / f.replace(".o", ".su")
        if p.exists():
            for ln in p.read_text().splitlines():
                m = re.match(r".*:\d+:\d+:(\S+)\s+(\d+)\s+(\S+)", ln)
                if m:
                    su[m.group(1)] = (int(m.group(2)), m.group(3))
    return su


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--size", default="arm-none-eabi-size")
    ap.add_argument("--objdir", required=True)
    ap.add_argument("--report", required=True)
    a = ap.parse_args()
    calib, ticks = None, []
    for ln in pathlib.Path(a.rows).read_text().splitlines():
        w = ln.split()
        if w and w[0] == "calib":
            calib = (int(w[1]), int(w[2]))
        elif w and w[0] == "tick":
            ticks.append((int(w[1]), int(w[2]), int(w[4])))
    if calib is None or calib[1] * 40 != calib[0]:
        raise SystemExit(f"calibration failed: {calib} (expected 400000 instructions = 10000 counts)")
    insn = [c * 40 for _, c, _ in ticks]
    lines = []
    say = lines.append
    f_tot = r_tot = 0
    for o in NODE_OBJS:
        f, r = sizes(a.size, pathlib.Path(a.objdir) / o)
        f_tot, r_tot = f_tot + f, r_tot + r
        say(f"{o:<22} flash {f:6d} B  RAM {r:4d} B")
    nm = subprocess.run([a.size.replace("size", "nm"), "-S", a.elf], capture_output=True, text=True, check=True).stdout
    st = [int(w[1], 16) for w in (ln.split() for ln in nm.splitlines()) if len(w) == 4 and w[3] == "node"]
    say(f"{'node code total':<22} flash {f_tot:6d} B  RAM {r_tot:4d} B (whole objects: an upper bound of what "
        f"--gc-sections links); node state sizeof(snake_jn_t) = {st[0] if st else '?'} B, caller-owned")
    img = subprocess.run([a.size, a.elf], capture_output=True, text=True, check=True).stdout.splitlines()[1].split()
    say(f"image snake_joint.elf  text {img[0]} B, data {img[1]} B, bss {img[2]} B (with the port, libm's sinf for the simulated bus)")
    su = stack_usage(a.objdir)
    for fn in ("snake_jn_rx", "rx_ref", "rx_heartbeat", "snake_jn_step", "snake_jn_feedback", "snake_can_encode_fb",
               "snake_can_decode_ref", "snake_jc_torques"):
        if fn in su:
            say(f"stack {fn:<24} {su[fn][0]:4d} B ({su[fn][1]})")
    say(f"stack painted high-water mark of a tick: max {max(s for _, _, s in ticks)} B")
    blk = [c * 40 for k, c, _ in ticks if 200 <= k < 270]
    say(f"instructions per tick: median {statistics.median(insn):.0f}, max {max(insn)}, "
        f"in the blackout (no frames) median {statistics.median(blk):.0f}; {len(ticks)} ticks")
    text = "\n".join(lines)
    print(text)
    pathlib.Path(a.report).write_text(text + "\n")


if __name__ == "__main__":
    main()
