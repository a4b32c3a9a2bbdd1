# The firmware library on the host: its Unity tests under ASan + UBSan, and
# the symbol check that no firmware object references the heap.

FW_HOST_DIR  := $(BUILD)/host/firmware
FW_HOST_OBJS := $(patsubst firmware/src/%.c,$(FW_HOST_DIR)/%.o,$(FW_SRCS))
FW_HOST_SAN_OBJS := $(patsubst firmware/src/%.c,$(FW_HOST_DIR)/san/%.o,$(FW_SRCS))
FW_CFLAGS    := $(CSTD) $(FW_WARN) $(FW_INC)

FW_TEST_SRCS := $(sort $(wildcard tests/unit/test_fw_*.c))
FW_TEST_BINS := $(patsubst tests/unit/%.c,$(BUILD)/host/tests/%,$(FW_TEST_SRCS))
TEST_CFLAGS  := $(CSTD) -Wdouble-promotion $(FW_INC) $(UNITY_INC) $(UNITY_DEFS) -Itests/unit

# Optimised objects (benchmarks, the simulator) ...
$(FW_HOST_DIR)/%.o: firmware/src/%.c $(wildcard firmware/include/snake/*.h) firmware/src/fw_internal.h
	@mkdir -p $(dir $@)
	$(CC) $(FW_CFLAGS) $(OPT) -c $< -o $@

$(BUILD)/host/libsnake.a: $(FW_HOST_OBJS)
	ar rcs $@ $^

# ... and sanitized ones for the tests.
$(FW_HOST_DIR)/san/%.o: firmware/src/%.c $(wildcard firmware/include/snake/*.h) firmware/src/fw_internal.h
	@mkdir -p $(dir $@)
	$(CC) $(FW_CFLAGS) -O1 -g $(SANITIZE) -c $< -o $@

$(BUILD)/host/tests/%: tests/unit/%.c $(FW_HOST_SAN_OBJS) $(UNITY_SRC) $(wildcard tests/unit/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(TEST_CFLAGS) -O1 -g $(SANITIZE) $< $(UNITY_SRC) $(FW_HOST_SAN_OBJS) -lm -o $@

.PHONY: test-fw test-fw-symbols
test-fw: $(FW_TEST_BINS)
	@set -e; for t in $(FW_TEST_BINS); do echo "== $$t"; $$t; done

# No firmware object may reference the heap: check the undefined symbols of
# every object, host build (a cross-build check sits in the target fragment).
test-fw-symbols: $(FW_HOST_OBJS)
	@bad=$$(nm -u $(FW_HOST_OBJS) | grep -E '\b(malloc|calloc|realloc|free)\b' || true); \
	if [ -n "$$bad" ]; then echo "firmware references the heap:"; echo "$$bad"; exit 1; fi; \
	echo "test-fw-symbols: no firmware object references malloc/calloc/realloc/free"

TESTS += test-fw test-fw-symbols
