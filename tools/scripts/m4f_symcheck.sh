#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# m4f_symcheck.sh NM FILE...            check target objects/archives/images
# m4f_symcheck.sh --self-test CC "ARCH FLAGS" NM WORKDIR
#
# Fails (exit 1) if any FILE defines or references
#   - a double-precision helper of the Arm run-time ABI or libgcc:
#     __aeabi_d* (dadd, dmul, ddiv, dcmp*, d2f, d2iz, ...), __aeabi_*2d
#     (f2d, i2d, ui2d, l2d, ul2d), or libgcc's own names (__adddf3,
#     __muldf3, __extendsfdf2, __truncdfsf2, __fixdfsi, __floatsidf, ...);
#   - the heap: malloc, calloc, realloc, free, their reentrant _*_r forms,
#     sbrk/_sbrk.
# A Cortex-M4F has a single-precision FPU: each of the first is a silent
# software-float call; the second is forbidden in the firmware.
# --self-test builds two tiny objects that must be caught (one using double,
# one calling malloc) and a clean one that must pass, so a broken pattern
# cannot make the check pass vacuously.
set -euo pipefail

pattern='^(__aeabi_d[a-z0-9]*|__aeabi_[a-z0-9]+2d|__[a-z]+df[0-9]|__extendsfdf2|__truncdfsf2|__(fix|fixuns)df[sd]i|__float(un)?[sd]idf|_?(malloc|calloc|realloc|free)(_r)?|_?sbrk(_r)?)$'

check() {
    local nm=$1; shift
    local bad=0 f hits
    for f in "$@"; do
        # every symbol name, defined or undefined
        hits=$("$nm" -A "$f" 2>/dev/null | awk '{print $NF}' | grep -E "$pattern" | sort -u || true)
        if [ -n "$hits" ]; then
            echo "m4f_symcheck: $f has forbidden symbols:"
            echo "$hits" | sed 's/^/    /'
            "$nm" -A "$f" | grep -E " [UTtWw] ($(echo "$hits" | paste -sd'|'))$" | head -n 20 | sed 's/^/      /'
            bad=1
        fi
    done
    return $bad
}

if [ "${1:-}" = "--self-test" ]; then
    cc=$2 arch=$3 nm=$4 work=$5
    mkdir -p "$work"
    printf 'double f(double x, double y) { return x / y + x * y; }\n' > "$work/bad_double.c"
    printf '#include <stdlib.h>\nvoid *g(void) { return malloc(8); }\n' > "$work/bad_heap.c"
    printf 'float h(float x) { return x * 1.5f; }\n' > "$work/good.c"
    for t in bad_double bad_heap good; do
        # shellcheck disable=SC2086
        "$cc" $arch -O2 -c "$work/$t.c" -o "$work/$t.o"
    done
    check "$nm" "$work/bad_double.o" > /dev/null && { echo "m4f_symcheck self-test: a double helper went unnoticed"; exit 1; }
    check "$nm" "$work/bad_heap.o" > /dev/null && { echo "m4f_symcheck self-test: malloc went unnoticed"; exit 1; }
    check "$nm" "$work/good.o" || { echo "m4f_symcheck self-test: a clean object was refused"; exit 1; }
    echo "m4f_symcheck self-test: catches a double helper and malloc, passes a clean object"
    exit 0
fi

nm=$1; shift
if check "$nm" "$@"; then
    echo "m4f_symcheck: no double-precision helper and no heap in: $*"
else
    exit 1
fi
