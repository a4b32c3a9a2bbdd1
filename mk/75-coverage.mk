# Line and branch coverage of the firmware library (firmware/src/) from the
# host Unity tests (tests/firmware/test_*.c), measured by gcov and reported by
# gcovr (pinned in tools/requirements.txt, installed into the venv).
# Objects in their own configuration, build/host/cov/ (-O0 --coverage, no
# sanitizers), so no other build is touched.
#
#   make coverage        run the tests, print the per-file table and the totals,
#                        HTML report in build/host/cov/html/
#   make test-coverage   (in make test) the same, failing below the committed
#                        thresholds COV_MIN_LINE / COV_MIN_BRANCH (docs/coverage.md)

COV_DIR        := $(BUILD)/host/cov
COV_FW_OBJS    := $(patsubst firmware/src/%.c,$(COV_DIR)/firmware/%.o,$(FW_SRCS) $(FW3D_SRCS) $(FWBUS_SRCS) $(FWENV_SRCS))
COV_TEST_BINS  := $(addprefix $(COV_DIR)/tests/,$(FW_TEST_NAMES))
COV_FLAGS      := -O0 -g --coverage
COV_MIN_LINE   ?= 99
COV_MIN_BRANCH ?= 96
GCOVR          := $(VENV_BIN)/gcovr
GCOVR_COMMON   := --root . --object-directory $(COV_DIR) \
                  --exclude-unreachable-branches --gcov-ignore-parse-errors=negative_hits.warn $(COV_DIR)
# The report covers both libraries; the thresholds hold the planar one
# (firmware/src/*.c). The 3-D library (firmware/src/3d/) and the bus nodes
# (firmware/src/bus/) are reported only; the 3-D library:
# its pitch-channel code is tested from Python (tests/system/test_can_pitch.py).
# The environment-adaptive generator (firmware/src/env/) is reported only, too.
GCOVR_ARGS     := --filter 'firmware/src/' $(GCOVR_COMMON)
GCOVR_GATE     := --filter 'firmware/src/[^/]*$$' $(GCOVR_COMMON)

$(COV_DIR)/firmware/%.o: firmware/src/%.c mk/75-coverage.mk
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(FW_WARN) $(FW_INC) $(COV_FLAGS) -MMD -MP -c $< -o $@

$(COV_DIR)/unity.o: $(UNITY_SRC)
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(UNITY_INC) $(UNITY_DEFS) -O0 -c $< -o $@

$(COV_DIR)/tests/%: tests/firmware/%.c $(COV_FW_OBJS) $(COV_DIR)/unity.o mk/75-coverage.mk
	@mkdir -p $(@D)
	$(CC) $(CSTD) -Wdouble-promotion $(FW_INC) -Ifirmware/src -Itests/firmware $(UNITY_INC) $(UNITY_DEFS) \
	    -O0 -g $< $(COV_FW_OBJS) $(COV_DIR)/unity.o --coverage -lm -o $@

-include $(COV_FW_OBJS:.o=.d)

.PHONY: coverage test-coverage cov-run
# Fresh counters, then every test once.
cov-run: $(COV_TEST_BINS) $(VENV)/.stamp
	@find $(COV_DIR) -name '*.gcda' -delete
	@for t in $(COV_TEST_BINS); do $$t > $$t.log 2>&1 || { cat $$t.log; exit 1; }; done

coverage: cov-run
	@mkdir -p $(COV_DIR)/html
	$(GCOVR) $(GCOVR_ARGS) --txt-metric branch --html-details $(COV_DIR)/html/index.html \
	    --txt $(COV_DIR)/branches.txt --print-summary
	@cat $(COV_DIR)/branches.txt
	@$(GCOVR) $(GCOVR_ARGS) --txt $(COV_DIR)/lines.txt >/dev/null && cat $(COV_DIR)/lines.txt

test-coverage: cov-run
	@$(GCOVR) $(GCOVR_GATE) --print-summary --txt /dev/null \
	    --fail-under-line $(COV_MIN_LINE) --fail-under-branch $(COV_MIN_BRANCH) \
	    || { echo "test-coverage: below the thresholds (lines $(COV_MIN_LINE) %, branches $(COV_MIN_BRANCH) %; docs/coverage.md)"; exit 1; }
	@echo "test-coverage: lines >= $(COV_MIN_LINE) %, branches >= $(COV_MIN_BRANCH) % of firmware/src/*.c"

TESTS += test-coverage
