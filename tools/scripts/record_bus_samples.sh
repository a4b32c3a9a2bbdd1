#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# record_bus_samples.sh [OUTDIR] - record the sample bus logs of both protocol
# versions (candump -L format, the format of candump -l files) into OUTDIR
# (default tools/snaketools/can/samples):
#
#   protocol1.log  snakesim --can: the joint references, status and heartbeat
#                  of lateral undulation, 2 s in real time (--realtime)
#   protocol2.log  snakesim --plant-can with snakectl: the closed loop over the
#                  bus (references, joint feedback, IMU, controller health), 2 s
#                  of simulated time in lockstep (as fast as the two sides go)
#
# Needs build/bin/snakesim, build/bin/snakectl and, where this kernel has no
# vcan, the vcan suite's guest (virtme-ng: make build/venv/.stamp-vm; qemu,
# can-utils, a linux-image-amd64 kernel). As root on a kernel with vcan it
# runs directly on interfaces of its own (snkrec0, snkrec1). Writes each log
# as FILE.tmp and renames it when complete. Exit 0, or 1 with one line.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${BUILD:-$root/build}
out=${1:-$root/tools/snaketools/can/samples}
secs=${SAMPLE_SECONDS:-2}

die() { echo "record_bus_samples: $*" >&2; exit 1; }

record() {          # inside a kernel with vcan, as root: IF1 IF2
    local if1=$1 if2=$2 t
    modprobe vcan 2>/dev/null || true
    modprobe can_raw 2>/dev/null || true
    for i in "$if1" "$if2"; do
        ip link del dev "$i" 2>/dev/null || true
        ip link add dev "$i" type vcan && ip link set "$i" mtu 72 && ip link set up "$i"
    done
    t=$(mktemp -d)
    # protocol 1: the references of snakesim --can
    candump -L "$if1" > "$t/p1.log" & d1=$!
    sleep 0.3
    "$build/bin/snakesim" --scenario lateral-undulation --duration "$secs" --can "$if1" --realtime --quiet
    sleep 0.3; kill -INT "$d1"; wait "$d1" || true
    # protocol 2: robot (snakesim --plant-can) and controller node (snakectl)
    # in lockstep (each tick waits for the other side's frames), the robot
    # first, as in the vcan suite: whole ticks whatever the machine's speed
    candump -L "$if2" > "$t/p2.log" & d2=$!
    sleep 0.3
    "$build/bin/snakesim" --scenario lateral-undulation --duration "$secs" --plant-can "$if2" \
        --lockstep --quiet & sim=$!
    sleep 1.0
    "$build/bin/snakectl" --scenario lateral-undulation --duration "$secs" --can "$if2" --lockstep
    wait "$sim"
    sleep 0.3; kill -INT "$d2"; wait "$d2" || true
    for i in "$if1" "$if2"; do ip link del dev "$i" 2>/dev/null || true; done
    mkdir -p "$out"
    cp "$t/p1.log" "$out/protocol1.log.tmp" && mv "$out/protocol1.log.tmp" "$out/protocol1.log"
    cp "$t/p2.log" "$out/protocol2.log.tmp" && mv "$out/protocol2.log.tmp" "$out/protocol2.log"
    rm -rf "$t"
    echo "record_bus_samples: $(wc -l < "$out/protocol1.log") + $(wc -l < "$out/protocol2.log") frames in $out/"
}

if [ "${1:-}" = "--inside" ]; then      # in the guest: --inside OUTDIR
    out=$2
    record vcan0 vcan1
    exit 0
fi

for b in snakesim snakectl; do
    [ -x "$build/bin/$b" ] || die "$build/bin/$b missing (make snakesim snakectl)"
done
command -v candump >/dev/null || die "candump missing (apt-get install can-utils)"
if [ "$(id -u)" = 0 ] && { modprobe vcan 2>/dev/null; ip link add dev snkrecprobe type vcan 2>/dev/null; }; then
    ip link del dev snkrecprobe
    record snkrec0 snkrec1
    exit 0
fi
[ -x "$build/venv/bin/vng" ] || die "no vcan here and no virtme-ng (make build/venv/.stamp-vm)"
kernel=$(ls /boot/vmlinuz-*-amd64 2>/dev/null | sort -V | tail -n 1)
[ -n "$kernel" ] || die "no vcan here and no /boot/vmlinuz-*-amd64 for the guest"
mkdir -p "$out"
out=$(cd "$out" && pwd)
echo "record_bus_samples: booting $kernel in a virtme-ng guest (qemu TCG)"
PATH="$build/venv/bin:$PATH" timeout 600 "$build/venv/bin/vng" --run "$kernel" --disable-kvm --memory 1G \
    --cpus 2 --rwdir "$out" --exec "BUILD=$build SAMPLE_SECONDS=$secs bash $0 --inside $out" </dev/null
[ -s "$out/protocol1.log" ] && [ -s "$out/protocol2.log" ] || die "the guest wrote no logs"
