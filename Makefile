# SPDX-License-Identifier: MIT
# Snake-robot shape-curve controller: the one entry point for building,
# testing, benchmarking and running everything. See README.md.
#
#   make sim     the main job: lateral undulation for 70 s, its CSV and plots under build/
#   make test    every test: host Unity tests under ASan+UBSan, symbol checks,
#                pytest, the vcan integration suite and the Cortex-M4F suite under QEMU
#   make bench   the benchmarks (figures quoted in README.md)
#   make help    every target with its description
#   make all     the same as make help (the default goal)
#   make clean   remove build/
#
# Each part of the project keeps its rules in a fragment under mk/; this file
# holds the shared settings and gathers the fragments' targets.
#
# `make help` is made from these comment lines, here and in each fragment: a
# line `#   make TARGET [VAR=VALUE ...]  text` (`#`, three spaces, `make`)
# documents TARGET, and the lines after it indented further carry on its text.
# An upper-case part of TARGET stands for a family of generated targets
# (run-fw-NAME). Every .PHONY target has such a line
# (tests/tools/test_make_help.py).

BUILD   ?= build
CC      ?= cc
PYTHON  ?= python3

# Warnings are errors everywhere; the firmware must also be free of silent
# float<->double conversions (a Cortex-M4F has a single-precision FPU only).
CSTD      := -std=c99 -Wall -Wextra -Wpedantic -Werror
FW_WARN   := -Wdouble-promotion -Wfloat-conversion -Wshadow -Wcast-qual -Wstrict-prototypes
SANITIZE  := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
OPT       ?= -O2

FW_INC    := -Ifirmware/include
FW_SRCS   := $(wildcard firmware/src/*.c)

VENV      := $(BUILD)/venv
PY        := $(VENV)/bin/python

# Fragments append to these.
TESTS   :=
BENCHES :=

# Keep intermediate objects (make would delete them after linking).
.SECONDARY:

.PHONY: all test bench sim firmware clean help
all: help

include $(sort $(wildcard mk/*.mk))

# Every suite in turn, also after one has failed, each logged under
# $(BUILD)/test-logs/; the last line is "suites: N passed, M failed" and the
# exit status is non-zero when M > 0 (tools/scripts/run_suites.sh).
test:
	@+MAKE="$(MAKE)" DOCS_SUITES_DEP= tools/scripts/run_suites.sh $(BUILD)/test-logs $(TESTS)

bench: $(BENCHES)

help:
	@awk 'function out() { if (t != "" && !(t in seen)) { seen[t] = 1; printf "make %-30s %s\n", t, d } t = "" } \
	     /^#   make [^ ]/ { out(); s = substr($$0, 10); match(s, /^[^ ]+( [A-Z_]+=[^ ]+)*/); \
	                        t = substr(s, 1, RLENGTH); d = substr(s, RLENGTH + 1); sub(/^ +/, "", d); next } \
	     t != "" && /^#     +[^ ]/ { x = $$0; sub(/^# +/, "", x); d = d " " x; next } \
	     { out() } END { out() }' Makefile $(sort $(wildcard mk/*.mk))

clean:
	rm -rf $(BUILD)
