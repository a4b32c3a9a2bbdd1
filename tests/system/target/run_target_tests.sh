#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# run_target_tests.sh "QEMU CMD" TIMEOUT LOGDIR TEST.elf...
#
# Runs each Unity test program under QEMU (mps2-an386, semihosting), keeps
# its output in LOGDIR/NAME.log, and prints one line per program plus a
# closing "target: N passed, M failed". A program fails when QEMU's exit
# status (the program's return from main, i.e. Unity's failure count, or 3
# for a fault, 124 for a timeout) is not 0, or when Unity's summary line is
# missing. Exits 1 if any failed.
set -u
qemu=$1 timeout_s=$2 logdir=$3
shift 3
pass=0 fail=0 failed=()
mkdir -p "$logdir"
for elf in "$@"; do
    name=$(basename "$elf" .elf)
    log="$logdir/$name.log"
    # shellcheck disable=SC2086
    timeout "$timeout_s" $qemu,arg="$name" -kernel "$elf" > "$log" 2>&1 < /dev/null
    rc=$?
    summary=$(grep -E '^[0-9]+ Tests [0-9]+ Failures [0-9]+ Ignored' "$log" | tail -n 1)
    if [ "$rc" -eq 0 ] && [ -n "$summary" ]; then
        pass=$((pass + 1))
        echo "PASS $name ($summary)"
    else
        fail=$((fail + 1))
        failed+=("$name")
        [ "$rc" -eq 124 ] && why="timed out after ${timeout_s}s" || why="exit status $rc"
        echo "FAIL $name ($why; ${summary:-no Unity summary}); output:"
        grep -E ':FAIL|\*\*\*' "$log" | head -n 20 | sed 's/^/    /'
        echo "    full log: $log"
    fi
done
echo "target: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
