#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# run_vcan_suite.sh [--bench] - the vcan integration suite (or the CAN bench).
#
# Where this kernel has vcan (and we are root) the suite runs directly.
# Otherwise ONE virtme-ng guest is booted on Debian's linux-image-amd64
# kernel under qemu TCG (--disable-kvm: a KVM guest hangs at boot on these
# machines) with the host's root file system shared read-only, and the whole
# suite (tests/system/vcan/vcan_suite.py) runs inside it. The guest writes its
# results to a folder shared read-write (--rwdir); this script checks them on
# the host after the guest has exited. If neither way is possible it fails,
# saying what to install. It never skips.
#
# Environment: BUILD (default build), VCAN_MODE=auto|direct|vm, VCAN_KERNEL
# (default: the newest /boot/vmlinuz-*-amd64), VCAN_CASES=a,b (a subset),
# SNAKESIM_ARGS (the simulator's arguments for the end-to-end case; default
# "--scenario lateral-undulation --duration 10 --realtime"), VCAN_IFACES
# (four names; default vcan0..vcan3 in the guest, snkcan0..3 on a host),
# VCAN_BUS_IFACES (four more for the closed loop, MTU 72; vcan4..7 / snkcan4..7),
# VCAN_BUS_LOCKSTEP_S / VCAN_BUS_REALTIME_S / VCAN_BUS_REALTIME_STEP_S / VCAN_BUS_SUSTAINED_S
# (run lengths), VCAN_GUARD_S (the hang guard of every wait, default 600 s),
# VCAN_SUITE_GUARD_S (the hang guard of the whole guest run, default 3600 s).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
cd "$root"
build=${BUILD:-build}
case "$build" in /*) ;; *) build="$root/$build" ;; esac
py="$build/venv/bin/python"
mode_arg=""
name=vcan
if [ "${1:-}" = "--bench" ]; then mode_arg="--bench"; name=vcan-bench; fi
results="$build/$name"
cases_arg=()
[ -n "${VCAN_CASES:-}" ] && cases_arg=(--cases "$VCAN_CASES")

die() {
    echo "run_vcan_suite: FAIL: $*" >&2
    exit 1
}

[ -x "$py" ] || die "$py missing: run 'make venv' first"
[ -x "$build/bin/can_sendtest" ] || die "$build/bin/can_sendtest missing: run 'make can-tools'"
if [ -z "$mode_arg" ]; then
    [ -x "$build/can/test_socketcan_port" ] || die "$build/can/test_socketcan_port missing: run 'make $build/can/test_socketcan_port'"
fi

rm -rf "$results"
mkdir -p "$results"

host_has_vcan() {
    [ "$(id -u)" = 0 ] || return 1
    command -v ip >/dev/null || return 1
    modprobe vcan 2>/dev/null || true
    if ip link add dev snkprobe0 type vcan 2>/dev/null; then
        ip link del dev snkprobe0
        return 0
    fi
    return 1
}

pick_kernel() {
    if [ -n "${VCAN_KERNEL:-}" ]; then
        [ -f "$VCAN_KERNEL" ] && echo "$VCAN_KERNEL"
        return 0
    fi
    ls /boot/vmlinuz-*-amd64 2>/dev/null | sort -V | tail -n 1
}

vm_missing() {
    local miss=()
    [ -x "$build/venv/bin/vng" ] || miss+=("virtme-ng (pip, pinned in tools/requirements.txt: make venv)")
    command -v qemu-system-x86_64 >/dev/null || miss+=("qemu-system-x86 (apt)")
    [ -n "$(pick_kernel)" ] || miss+=("linux-image-amd64 (apt; a kernel with the vcan module)")
    command -v busybox >/dev/null || miss+=("busybox-static (apt; virtme-ng's guest init)")
    command -v candump >/dev/null || miss+=("can-utils (apt; candump/cansend)")
    command -v tc >/dev/null || miss+=("iproute2 (apt)")
    command -v modprobe >/dev/null || miss+=("kmod (apt)")
    printf '%s\n' "${miss[@]+"${miss[@]}"}"
}

t0=$(date +%s)
mode=${VCAN_MODE:-auto}
if [ "$mode" = auto ]; then
    if host_has_vcan; then mode=direct; else mode=vm; fi
fi

# The guest does not inherit this environment: pass the suite's settings on.
pass_env=()
for v in SNAKESIM_ARGS VCAN_USE_SNAKESIM VCAN_IFACES VCAN_MISSING_IFACE VCAN_BUS_IFACES \
         VCAN_BUS_LOCKSTEP_S VCAN_BUS_REALTIME_S VCAN_BUS_REALTIME_STEP_S VCAN_BUS_SUSTAINED_S VCAN_GUARD_S; do
    [ -n "${!v:-}" ] && pass_env+=("$v=${!v}")
done
inner=(env PYTHONDONTWRITEBYTECODE=1 BUILD="$build" "${pass_env[@]+"${pass_env[@]}"}"
       "$py" "$here/vcan_suite.py" --results "$results" $mode_arg "${cases_arg[@]+"${cases_arg[@]}"}")

if [ "$mode" = direct ]; then
    command -v candump >/dev/null || die "candump not found: apt-get install can-utils"
    echo "run_vcan_suite: this kernel has vcan: running directly"
    # interfaces of our own on a host (a developer's vcan0 is left alone)
    export VCAN_IFACES=${VCAN_IFACES:-snkcan0,snkcan1,snkcan2,snkcan3}
    export VCAN_MISSING_IFACE=${VCAN_MISSING_IFACE:-snkcan9}
    export VCAN_BUS_IFACES=${VCAN_BUS_IFACES:-snkcan4,snkcan5,snkcan6,snkcan7}
    set +e
    "${inner[@]}"
    set -e
else
    missing=$(vm_missing)
    if [ -n "$missing" ]; then
        echo "run_vcan_suite: FAIL: this kernel has no vcan (CONFIG_CAN/CONFIG_CAN_VCAN) and the VM fallback cannot run." >&2
        echo "run_vcan_suite: install:" >&2
        echo "$missing" | sed 's/^/  - /' >&2
        exit 1
    fi
    kernel=$(pick_kernel)
    # the guest's own /lib/modules comes from the host: the kernel's modules must be installed
    kver=${kernel#/boot/vmlinuz-}
    [ -d "/lib/modules/$kver/kernel/drivers/net/can" ] || die "/lib/modules/$kver has no CAN modules (install linux-image-$kver)"
    echo "run_vcan_suite: this kernel has no vcan: booting $kernel in a virtme-ng guest (qemu TCG, ~40 s boot)"
    printf '%q ' "${inner[@]}" > "$results/inner-cmd.sh"
    set +e
    PATH="$build/venv/bin:$PATH" timeout "${VCAN_SUITE_GUARD_S:-3600}" "$build/venv/bin/vng" --run "$kernel" --disable-kvm --memory 1G \
        --cpus 2 --rwdir "$results" --exec "bash $results/inner-cmd.sh > $results/guest.out 2>&1" \
        </dev/null > "$results/vng.out" 2>&1
    vrc=$?
    set -e
    echo "run_vcan_suite: guest exited with status $vrc"
    if [ ! -f "$results/results.json" ]; then
        echo "run_vcan_suite: FAIL: the guest wrote no results; its output:" >&2
        tail -n 30 "$results/vng.out" "$results/guest.out" 2>/dev/null >&2 || true
        exit 1
    fi
fi

t1=$(date +%s)
# Check the results on the host: every case passed and the run finished.
"$py" - "$results/results.json" "$((t1 - t0))" "$mode" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
passed = [c for c in r["cases"] if c.get("ok")]
failed = [c for c in r["cases"] if not c.get("ok")]
for c in r["cases"]:
    line = f"  {'PASS' if c.get('ok') else 'FAIL'} {c['name']} ({c.get('seconds', 0)} s)"
    if not c.get("ok"):
        line += f": {c.get('detail')}"
    print(line)
print("figures: " + json.dumps(r.get("figures", {}), default=str))
print(f"kernel {r.get('kernel')}, mode {sys.argv[3]}, suite {r.get('seconds')} s, total {sys.argv[2]} s")
if not r.get("done"):
    print("run_vcan_suite: FAIL: the suite did not finish (guest died or timed out)")
    failed.append({"name": "unfinished"})
if not r["cases"]:
    print("run_vcan_suite: FAIL: no case ran")
    sys.exit(1)
print(f"vcan: {len(passed)} passed, {len(failed)} failed")
sys.exit(1 if failed else 0)
EOF
