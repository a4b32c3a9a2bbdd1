# SPDX-License-Identifier: MIT
# The firmware library on the host, each source compiled once per
# configuration:
#   build/host/firmware/*.o      -O2 -fPIC: build/host/libsnake.a (simulator,
#                                benchmarks) and libsnake_can.so (mk/40-can.mk)
#   build/host/firmware/san/*.o  sanitized (ASan + UBSan): build/host/libsnake_san.a
#                                for the Unity tests
# and its Unity tests, tests/firmware/test_<module>.c, one binary each, under
# the sanitizers; and the check that no firmware object references the heap.
#
#   make test-fw          every tests/firmware/test_*.c
#   make test-fw-symbols  no malloc/calloc/realloc/free in any firmware object
#   make run-fw-NAME      one of them, tests/firmware/NAME.c (run-fw-test_curve)

FW_HOST_DIR      := $(BUILD)/host/firmware
FW_HOST_OBJS     := $(patsubst firmware/src/%.c,$(FW_HOST_DIR)/%.o,$(FW_SRCS))
FW_HOST_SAN_OBJS := $(patsubst firmware/src/%.c,$(FW_HOST_DIR)/san/%.o,$(FW_SRCS))
FW_HOST_LIB      := $(BUILD)/host/libsnake.a
FW_HOST_SAN_LIB  := $(BUILD)/host/libsnake_san.a
FW_CFLAGS        := $(CSTD) $(FW_WARN) $(FW_INC) -MMD -MP
# -fPIC so the shared library for the DBC check links from these objects;
# -fno-semantic-interposition keeps the code what it is without -fPIC.
FW_PIC           := -fPIC -fno-semantic-interposition

$(FW_HOST_DIR)/%.o: firmware/src/%.c mk/10-firmware.mk
	@mkdir -p $(@D)
	$(CC) $(FW_CFLAGS) $(OPT) $(FW_PIC) -c $< -o $@

$(FW_HOST_DIR)/san/%.o: firmware/src/%.c mk/10-firmware.mk
	@mkdir -p $(@D)
	$(CC) $(FW_CFLAGS) -O1 -g $(SANITIZE) -c $< -o $@

$(FW_HOST_LIB): $(FW_HOST_OBJS)
	@rm -f $@
	ar rcs $@ $^

$(FW_HOST_SAN_LIB): $(FW_HOST_SAN_OBJS)
	@rm -f $@
	ar rcs $@ $^

-include $(FW_HOST_OBJS:.o=.d) $(FW_HOST_SAN_OBJS:.o=.d)

# The 3-D library (firmware/src/3d/: 3-D curves, virtual snake, gaits, the
# pitch channel) sits on top of the planar one and builds by the same rules
# into its own archives, so the planar library's budgets stay its own.
FW3D_SRCS         := $(sort $(wildcard firmware/src/3d/*.c))
FW3D_HOST_OBJS    := $(patsubst firmware/src/%.c,$(FW_HOST_DIR)/%.o,$(FW3D_SRCS))
FW3D_HOST_SAN_OBJS := $(patsubst firmware/src/%.c,$(FW_HOST_DIR)/san/%.o,$(FW3D_SRCS))
FW3D_HOST_LIB     := $(BUILD)/host/libsnake3d.a
FW3D_HOST_SAN_LIB := $(BUILD)/host/libsnake3d_san.a

$(FW3D_HOST_LIB): $(FW3D_HOST_OBJS)
	@rm -f $@
	ar rcs $@ $^

$(FW3D_HOST_SAN_LIB): $(FW3D_HOST_SAN_OBJS)
	@rm -f $@
	ar rcs $@ $^

-include $(FW3D_HOST_OBJS:.o=.d) $(FW3D_HOST_SAN_OBJS:.o=.d)

# The bus nodes (firmware/src/bus/: feedback/IMU/FD frames, the joint node,
# the controller node, docs/bus.md): optional for the planar controller, so in
# an archive of their own by the same rules (the planar flash budget stays).
FWBUS_SRCS         := $(sort $(wildcard firmware/src/bus/*.c))
FWBUS_HOST_OBJS    := $(patsubst firmware/src/%.c,$(FW_HOST_DIR)/%.o,$(FWBUS_SRCS))
FWBUS_HOST_SAN_OBJS := $(patsubst firmware/src/%.c,$(FW_HOST_DIR)/san/%.o,$(FWBUS_SRCS))
FWBUS_HOST_LIB     := $(BUILD)/host/libsnakebus.a
FWBUS_HOST_SAN_LIB := $(BUILD)/host/libsnakebus_san.a

$(FWBUS_HOST_LIB): $(FWBUS_HOST_OBJS)
	@rm -f $@
	ar rcs $@ $^

$(FWBUS_HOST_SAN_LIB): $(FWBUS_HOST_SAN_OBJS)
	@rm -f $@
	ar rcs $@ $^

-include $(FWBUS_HOST_OBJS:.o=.d) $(FWBUS_HOST_SAN_OBJS:.o=.d)

# The environment-adaptive motion generator (firmware/src/env/: obstacle map,
# SCPs placed from it; docs/obstacles.md) is optional for the planar
# controller: its own archives, the same rules, on top of libsnake.a.
FWENV_SRCS          := $(sort $(wildcard firmware/src/env/*.c))
FWENV_HOST_OBJS     := $(patsubst firmware/src/%.c,$(FW_HOST_DIR)/%.o,$(FWENV_SRCS))
FWENV_HOST_SAN_OBJS := $(patsubst firmware/src/%.c,$(FW_HOST_DIR)/san/%.o,$(FWENV_SRCS))
FWENV_HOST_LIB      := $(BUILD)/host/libsnakeenv.a
FWENV_HOST_SAN_LIB  := $(BUILD)/host/libsnakeenv_san.a

$(FWENV_HOST_LIB): $(FWENV_HOST_OBJS)
	@rm -f $@
	ar rcs $@ $^

$(FWENV_HOST_SAN_LIB): $(FWENV_HOST_SAN_OBJS)
	@rm -f $@
	ar rcs $@ $^

-include $(FWENV_HOST_OBJS:.o=.d) $(FWENV_HOST_SAN_OBJS:.o=.d)

# --- host Unity tests (one pattern rule for every tests/firmware/test_*.c) ---
FW_TEST_SRCS := $(sort $(wildcard tests/firmware/test_*.c))
FW_TEST_NAMES := $(patsubst tests/firmware/%.c,%,$(FW_TEST_SRCS))
FW_TEST_DIR  := $(BUILD)/host/tests/firmware
FW_TEST_BINS := $(addprefix $(FW_TEST_DIR)/,$(FW_TEST_NAMES))
# Tests may include firmware/src's internal headers (e.g. vsnake_internal.h).
FW_TEST_CFLAGS := $(CSTD) -Wdouble-promotion $(FW_INC) -Ifirmware/src -Itests/firmware \
                  $(UNITY_INC) $(UNITY_DEFS) -O1 -g $(SANITIZE) -MMD -MP
HOST_UNITY_SAN := $(BUILD)/host/unity/san/unity.o

$(HOST_UNITY_SAN): $(UNITY_SRC)
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(UNITY_INC) $(UNITY_DEFS) -O1 -g $(SANITIZE) -c $< -o $@

$(FW_TEST_DIR)/%.o: tests/firmware/%.c mk/10-firmware.mk $(UNITY_SRC)
	@mkdir -p $(@D)
	$(CC) $(FW_TEST_CFLAGS) -c $< -o $@

$(FW_TEST_DIR)/test_%: $(FW_TEST_DIR)/test_%.o $(HOST_UNITY_SAN) $(FWBUS_HOST_SAN_LIB) $(FWENV_HOST_SAN_LIB) $(FW3D_HOST_SAN_LIB) $(FW_HOST_SAN_LIB)
	$(CC) $(SANITIZE) $^ -lm -o $@

-include $(FW_TEST_BINS:=.d)

# One phony run per test, so a suite that also wants one (test-can wants
# test_can_msg) shares the run: make runs each at most once.
FW_TEST_RUNS := $(addprefix run-fw-,$(FW_TEST_NAMES))
.PHONY: test-fw test-fw-symbols $(FW_TEST_RUNS)
$(FW_TEST_RUNS): run-fw-%: $(FW_TEST_DIR)/%
	@echo "== $<"
	@$<

test-fw: $(FW_TEST_RUNS)
	@echo "test-fw: $(words $(FW_TEST_RUNS)) firmware test programs passed"

# No firmware object may reference the heap: check the undefined symbols of
# every object, host build (a cross-build check sits in the target fragment).
test-fw-symbols: $(FW_HOST_OBJS) $(FW3D_HOST_OBJS) $(FWBUS_HOST_OBJS)
	@bad=$$(nm -u $^ | grep -E '\b(malloc|calloc|realloc|free)\b' || true); \
	if [ -n "$$bad" ]; then echo "firmware references the heap:"; echo "$$bad"; exit 1; fi; \
	echo "test-fw-symbols: no firmware object references malloc/calloc/realloc/free"

TESTS += test-fw test-fw-symbols
