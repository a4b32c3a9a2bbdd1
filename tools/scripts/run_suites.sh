#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# run_suites.sh LOGDIR SUITE... - make test's runner: runs `make SUITE` for
# every suite in turn, also after one has failed, each with its output in
# LOGDIR/SUITE.log; prints one line per suite (PASS/FAIL, seconds, log) and,
# for a failed suite, the last lines of its log; the last line is always
#   suites: N passed, M failed
# Exit status: 0 when every suite passed, 1 when one failed, 2 on a usage error.
# MAKE (default make) and MAKEFLAGS (-j2, variables) come from the calling make.
set -u

if [ "$#" -lt 2 ]; then
    echo "usage: run_suites.sh LOGDIR SUITE..." >&2
    exit 2
fi
logdir=$1
shift
if ! mkdir -p "$logdir"; then
    echo "run_suites: cannot create $logdir" >&2
    exit 2
fi
make_cmd=${MAKE:-make}
passed=0
failed=0
failed_names=()
for suite in "$@"; do
    log="$logdir/$suite.log"
    t0=$(date +%s)
    echo "run_suites: $suite ..."
    "$make_cmd" --no-print-directory "$suite" > "$log" 2>&1 < /dev/null
    rc=$?
    t1=$(date +%s)
    if [ "$rc" -eq 0 ]; then
        passed=$((passed + 1))
        echo "  PASS $suite ($((t1 - t0)) s, $log)"
    else
        failed=$((failed + 1))
        failed_names+=("$suite")
        echo "  FAIL $suite (exit $rc, $((t1 - t0)) s, $log); its last lines:"
        tail -n 15 "$log" | sed 's/^/    | /'
    fi
done
[ "$failed" -gt 0 ] && echo "failed: ${failed_names[*]}"
echo "suites: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
