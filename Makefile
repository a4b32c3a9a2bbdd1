# Snake-robot shape-curve controller: the one entry point for building,
# testing, benchmarking and running everything. See README.md.
#
#   make sim     the main job: lateral undulation for 70 s, its CSV and plots under build/
#   make test    every test: host Unity tests under ASan+UBSan, symbol checks,
#                pytest, the vcan integration suite and the Cortex-M4F suite under QEMU
#   make bench   the benchmarks (figures quoted in README.md)
#
# Each part of the project keeps its rules in a fragment under mk/; this file
# holds the shared settings and gathers the fragments' targets.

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
	@+MAKE="$(MAKE)" tools/scripts/run_suites.sh $(BUILD)/test-logs $(TESTS)

bench: $(BENCHES)

help:
	@echo "make sim | make test | make bench | make firmware | make clean"

clean:
	rm -rf $(BUILD)
