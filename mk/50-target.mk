# SPDX-License-Identifier: MIT
# The Cortex-M4F build: the firmware cross-compiled for the target, the
# board support (firmware/port/m4f/) and the demo application
# (apps/m4f_demo/) linked into an image for QEMU's mps2-an386, the Unity
# suite on the emulated target,
# the host-vs-target frame comparison and the flash/RAM/stack/instruction
# budgets.
#
#   make firmware             build/m4f/libsnake.a, build/m4f/snake_demo.elf, snake_adaptive.elf
#   make run-demo             run the demo under QEMU, frames to build/m4f/demo_frames.log
#   make test-target          every tests/firmware/test_*.c and tests/system/target/test_target_*.c
#                             built for the M4F and run under qemu-system-arm
#   make test-target-symbols  no double-precision helper, no malloc family in the
#                             target libraries or the images
#   make test-target-frames   the demo's first 300 ticks of frames against a host build
#   make test-target-stack    static worst-case stack of a control tick <= 1 KiB, no recursion
#   make bench-target         flash/RAM (N = 20 and default), state size, stack, insns per tick
#   make test-target-budget   the same, failing when a budget is over its goal
#   make test-target-budgets  flash/RAM/insns of the linked images against their budgets
#   make profile-target       where a tick's instructions go, per function (QEMU exec log)
#   make profile-adaptive     the same for the adaptive image's tick
#
# Toolchain: Debian's gcc-arm-none-eabi, libnewlib-arm-none-eabi, qemu-system-arm
# (see .ci/apt-packages.txt). Override M4F_PREFIX / QEMU_ARM to use others.

M4F_PREFIX  ?= arm-none-eabi-
M4F_CC      := $(M4F_PREFIX)gcc
M4F_AR      := $(M4F_PREFIX)ar
M4F_NM      := $(M4F_PREFIX)nm
M4F_SIZE    := $(M4F_PREFIX)size
M4F_OBJDUMP := $(M4F_PREFIX)objdump
QEMU_ARM    ?= qemu-system-arm
# Optimisation: -Os for the library, -O2 for the modules that hold a
# tick's inner loops (the chord search, vsnake.c, Bezier evaluation,
# geom.c, and the adaptive generator's map, env_map.c); measured with make
# bench-target and make target-budgets in docs/target.md. The results are the
# same at any level (IEEE single precision, no contraction, no fast-math),
# which test-target-frames and test-adaptive-lto check bit for bit.
# M4F_OPT_<module> sets one module.
M4F_OPT     ?= -Os
M4F_OPT_vsnake  ?= -O2
M4F_OPT_geom    ?= -O2
M4F_OPT_env_map ?= -O2

M4F_DIR   := $(BUILD)/m4f
M4F_PORT  := firmware/port/m4f
M4F_LD    := $(M4F_PORT)/mps2_an386.ld
M4F_ARCH  := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
# -ffp-contract=off: no fused multiply-add on either side (it is GCC's default
# for -std=c99 already; said out loud because the host comparison relies on it).
# Two flags that change no result (docs/target.md): -fno-math-errno (the firmware never reads errno, it checks its own
# inputs, so sqrtf needs no libm fallback call to set it: ~500 B, and fewer
# instructions), and -fno-inline-functions (inline only what is declared
# inline or small: ~200 B, no measurable cost per tick).
M4F_CFLAGS := $(M4F_ARCH) $(CSTD) $(FW_WARN) $(M4F_OPT) -ffp-contract=off -fno-math-errno \
              -fno-inline-functions \
              -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su \
              -MMD -MP $(FW_INC)
M4F_LDFLAGS := $(M4F_ARCH) -nostartfiles -T$(M4F_LD) -Wl,--gc-sections
# Every QEMU run: no display, no monitor, no UART; semihosting to the host's
# stdio; deterministic virtual time (1 instruction = 1 ns, idle time skipped).
QEMU_M4F  := $(QEMU_ARM) -M mps2-an386 -display none -monitor none -serial null \
             -icount shift=0,sleep=off -semihosting-config enable=on,target=native
# The Unity programs need no virtual clock: plain TCG, which runs faster.
QEMU_M4F_TEST := $(QEMU_ARM) -M mps2-an386 -display none -monitor none -serial null \
             -semihosting-config enable=on,target=native
QEMU_TIMEOUT ?= 300

# --- the library: every firmware/src/*.c, once per SNAKE_MAX_LINKS variant ---
# $(1) = object folder, $(2) = the archive, $(3) = extra -D flags
define M4F_LIB_VARIANT
$(1)/%.o: firmware/src/%.c mk/50-target.mk
	@mkdir -p $$(@D)
	$(M4F_CC) $(M4F_CFLAGS) $(3) $$(M4F_OPT_$$(notdir $$*)) -Ifirmware/src -c $$< -o $$@

$(2): $(patsubst firmware/src/%.c,$(1)/%.o,$(FW_SRCS))
	@rm -f $$@
	$(M4F_AR) rcs $$@ $$^

-include $(patsubst firmware/src/%.c,$(1)/%.d,$(FW_SRCS))
endef

M4F_LIB     := $(M4F_DIR)/libsnake.a
M4F_LIB_N20 := $(M4F_DIR)/n20/libsnake.a
$(eval $(call M4F_LIB_VARIANT,$(M4F_DIR)/obj,$(M4F_LIB),))
$(eval $(call M4F_LIB_VARIANT,$(M4F_DIR)/n20/obj,$(M4F_LIB_N20),-DSNAKE_MAX_LINKS=20))

# The 3-D library (firmware/src/3d/), by the same object rule, in its own archive.
M4F_LIB3D      := $(M4F_DIR)/libsnake3d.a
M4F_LIB3D_OBJS := $(patsubst firmware/src/%.c,$(M4F_DIR)/obj/%.o,$(FW3D_SRCS))
$(M4F_LIB3D): $(M4F_LIB3D_OBJS)
	@rm -f $@
	$(M4F_AR) rcs $@ $^
-include $(M4F_LIB3D_OBJS:.o=.d)

# The bus nodes (firmware/src/bus/), likewise in their own archive.
M4F_LIBBUS      := $(M4F_DIR)/libsnakebus.a
M4F_LIBBUS_OBJS := $(patsubst firmware/src/%.c,$(M4F_DIR)/obj/%.o,$(FWBUS_SRCS))
$(M4F_LIBBUS): $(M4F_LIBBUS_OBJS)
	@rm -f $@
	$(M4F_AR) rcs $@ $^
-include $(M4F_LIBBUS_OBJS:.o=.d)

# The environment-adaptive generator (firmware/src/env/), its own archive too.
M4F_LIBENV      := $(M4F_DIR)/libsnakeenv.a
M4F_LIBENV_OBJS := $(patsubst firmware/src/%.c,$(M4F_DIR)/obj/%.o,$(FWENV_SRCS))
$(M4F_LIBENV): $(M4F_LIBENV_OBJS)
	@rm -f $@
	$(M4F_AR) rcs $@ $^
-include $(M4F_LIBENV_OBJS:.o=.d)

# The adaptive controller image's build (apps/m4f_adaptive/, below): every
# library for N = 20 (a controller node of 19 joints), a 32-SCP curve
# ring (which holds the 4.2 m body with room to spare) and room for one
# contact per link a tick (its sensors report at most one; more would be
# dropped, envmap.h section 6), the planar one by the variant rule above
# and the environment generator and the bus nodes by the same object rule.
# The image is linked with link-time optimisation (M4F_G431_LTO, measured in
# docs/target.md): its objects carry GCC's IR as well as code (fat, so nm and
# the symbol check read them as any other), each function keeps the -O level
# of its module, and -ffp-contract=off / no fast-math hold at the link as at
# the compile, so a result does not change (the frames of a run are compared
# with the objects' own code, make test-adaptive-lto).
M4F_G431_DEFS       := -DSNAKE_MAX_LINKS=20 -DSNAKE_CN_MAX_JOINTS=19 -DSNAKE_CURVE_CAPACITY=32 \
                       -DSNAKE_POSE_MAX_CONTACTS=20u
M4F_G431_LTO        ?= -flto=1 -ffat-lto-objects
M4F_G431            := $(M4F_DIR)/g431
M4F_LIB_G431        := $(M4F_G431)/libsnake.a
$(eval $(call M4F_LIB_VARIANT,$(M4F_G431)/obj,$(M4F_LIB_G431),$(M4F_G431_DEFS) $(M4F_G431_LTO)))
M4F_LIBENV_G431      := $(M4F_G431)/libsnakeenv.a
M4F_LIBENV_G431_OBJS := $(patsubst firmware/src/%.c,$(M4F_G431)/obj/%.o,$(FWENV_SRCS))
M4F_LIBBUS_G431      := $(M4F_G431)/libsnakebus.a
M4F_LIBBUS_G431_OBJS := $(patsubst firmware/src/%.c,$(M4F_G431)/obj/%.o,$(FWBUS_SRCS))
$(M4F_LIBENV_G431): $(M4F_LIBENV_G431_OBJS)
	@rm -f $@
	$(M4F_AR) rcs $@ $^
$(M4F_LIBBUS_G431): $(M4F_LIBBUS_G431_OBJS)
	@rm -f $@
	$(M4F_AR) rcs $@ $^
-include $(M4F_LIBENV_G431_OBJS:.o=.d) $(M4F_LIBBUS_G431_OBJS:.o=.d)

# --- the board support, the demo application and the demo image ---
# Both kinds of object go to build/m4f/port/ (the image's objects outside the
# library: `snaketools m4f-budget` (tools/snaketools/target/budget.py) reads their stack usage there).
M4F_APP       := apps/m4f_demo
M4F_PORT_SRCS := $(wildcard $(M4F_PORT)/*.c)
M4F_APP_SRCS  := $(wildcard $(M4F_APP)/*.c)
M4F_PORT_OBJS := $(patsubst $(M4F_PORT)/%.c,$(M4F_DIR)/port/%.o,$(M4F_PORT_SRCS))
M4F_APP_OBJS  := $(patsubst $(M4F_APP)/%.c,$(M4F_DIR)/port/%.o,$(M4F_APP_SRCS))
M4F_DEMO_OBJS := $(M4F_PORT_OBJS) $(M4F_APP_OBJS)
$(M4F_DIR)/port/%.o: $(M4F_PORT)/%.c mk/50-target.mk
	@mkdir -p $(@D)
	$(M4F_CC) $(M4F_CFLAGS) -I$(M4F_PORT) -c $< -o $@
$(M4F_DIR)/port/%.o: $(M4F_APP)/%.c mk/50-target.mk
	@mkdir -p $(@D)
	$(M4F_CC) $(M4F_CFLAGS) -I$(M4F_PORT) -I$(M4F_APP) -c $< -o $@
# The tests' start-up: librdimon's console set-up before main, newlib's exit().
$(M4F_DIR)/port-newlib/startup.o: $(M4F_PORT)/startup.c mk/50-target.mk
	@mkdir -p $(@D)
	$(M4F_CC) $(M4F_CFLAGS) -DM4F_WITH_NEWLIB -I$(M4F_PORT) -c $< -o $@
-include $(M4F_DEMO_OBJS:.o=.d) $(M4F_DIR)/port-newlib/startup.d

# No syscalls library at all: anything that needed newlib's stdio, sbrk or
# exit would fail to link. libm/libc/libgcc give sinf & co., memcpy, helpers.
$(M4F_DIR)/snake_demo.elf: $(M4F_DEMO_OBJS) $(M4F_LIB) $(M4F_LD)
	$(M4F_CC) $(M4F_LDFLAGS) -Wl,-Map=$(M4F_DIR)/snake_demo.map -o $@ \
	    $(M4F_DEMO_OBJS) $(M4F_LIB) -lm -lc -lgcc
	$(M4F_SIZE) $@

.PHONY: firmware run-demo
firmware: $(M4F_LIB) $(M4F_LIB3D) $(M4F_LIBBUS) $(M4F_LIBENV) $(M4F_DIR)/snake_demo.elf \
          $(M4F_DIR)/snake_adaptive.elf $(M4F_DIR)/snake_adaptive_flight.elf

DEMO_TICKS ?= 300
run-demo: $(M4F_DIR)/snake_demo.elf
	timeout $(QEMU_TIMEOUT) $(QEMU_M4F),arg=snake_demo,arg=--ticks,arg=$(DEMO_TICKS) \
	    -kernel $< > $(M4F_DIR)/demo_frames.log < /dev/null
	@head -n 5 $(M4F_DIR)/demo_frames.log
	@echo "... $$(wc -l < $(M4F_DIR)/demo_frames.log) frames in $(M4F_DIR)/demo_frames.log"

# --- the Unity suite on the target ---
# tests/firmware/test_<module>.c and tests/system/target/test_target_*.c; one
# compile rule and one link rule for both (build/m4f/tests/<path under tests/>).
M4F_TEST_SRCS := $(sort $(wildcard tests/firmware/test_*.c)) $(sort $(wildcard tests/system/target/test_target_*.c))
M4F_TEST_ELFS := $(patsubst tests/%.c,$(M4F_DIR)/tests/%.elf,$(M4F_TEST_SRCS))
# Tests are built as the host builds them (-Werror off: a portability warning
# of a test on a 32-bit target is reported, not fatal); the library under
# test keeps the full firmware flags.
# test_longrun's 10^6 ticks take over a minute under QEMU; 2*10^5 (33 min
# of control) on the target, the full run stays on the host.
M4F_TEST_DEFS   ?= -DLONGRUN_TICKS=200000L
M4F_TEST_CFLAGS := $(M4F_ARCH) -std=c99 -Wall -Wextra $(M4F_OPT) -ffunction-sections -fdata-sections \
                   $(M4F_TEST_DEFS) $(UNITY_DEFS) $(UNITY_INC) $(FW_INC) -Ifirmware/src -Itests/firmware -I$(M4F_PORT) -MMD -MP
M4F_TEST_LIBS   := -lm -Wl,--start-group -lc -lrdimon -Wl,--end-group -lgcc
M4F_TEST_SUPPORT := $(M4F_DIR)/unity/unity.o $(M4F_DIR)/port-newlib/startup.o $(M4F_DIR)/port/semihost.o \
                    $(M4F_DIR)/port/can_port_m4f.o $(M4F_DIR)/port/candump_fmt.o

$(M4F_DIR)/unity/unity.o: $(UNITY_SRC)
	@mkdir -p $(@D)
	$(M4F_CC) $(M4F_TEST_CFLAGS) -c $< -o $@

$(M4F_DIR)/tests/%.o: tests/%.c $(UNITY_SRC) mk/50-target.mk
	@mkdir -p $(@D)
	$(M4F_CC) $(M4F_TEST_CFLAGS) -c $< -o $@
$(M4F_DIR)/tests/%.elf: $(M4F_DIR)/tests/%.o $(M4F_TEST_SUPPORT) $(M4F_LIBBUS) $(M4F_LIBENV) $(M4F_LIB3D) $(M4F_LIB) $(M4F_LD)
	$(M4F_CC) $(M4F_LDFLAGS) $(M4F_TEST_WRAP) -Wl,--defsym=M4F_STACK_SIZE=0x40000 -o $@ \
	    $(filter %.o %.a,$^) $(M4F_TEST_LIBS)
-include $(M4F_TEST_ELFS:.elf=.d)

.PHONY: test-target
test-target: $(M4F_TEST_ELFS)
	@tests/system/target/run_target_tests.sh "$(QEMU_M4F_TEST)" $(QEMU_TIMEOUT) $(M4F_DIR)/tests/logs $^

# --- symbols: no double-precision helper, no heap ---
.PHONY: test-target-symbols
test-target-symbols: $(M4F_LIB) $(M4F_LIB_N20) $(M4F_LIB3D) $(M4F_LIBBUS) $(M4F_LIBENV) $(M4F_DIR)/snake_demo.elf \
                     $(M4F_LIB_G431) $(M4F_LIBENV_G431) $(M4F_LIBBUS_G431) $(M4F_DIR)/snake_adaptive.elf \
                     $(M4F_DIR)/snake_adaptive_flight.elf \
                     $(M4F_DIR)/snake_joint.elf
	@tools/scripts/m4f_symcheck.sh --self-test $(M4F_CC) "$(M4F_ARCH)" $(M4F_NM) $(M4F_DIR)/symcheck
	@tools/scripts/m4f_symcheck.sh $(M4F_NM) $^

# --- host twin of the demo and the frame comparison ---
# tests/system/target/host_frames.c with the demo's scenario code, built with
# the host cc and linked with the host -O2 library (mk/10-firmware.mk).
M4F_HOST_DIR  := $(M4F_DIR)/host
M4F_HOST_OBJS := $(M4F_HOST_DIR)/obj/host_frames.o $(M4F_HOST_DIR)/obj/demo_scenario.o \
                 $(M4F_HOST_DIR)/obj/candump_fmt.o
M4F_HOST_CFLAGS := $(CSTD) $(FW_WARN) $(OPT) -ffp-contract=off $(FW_INC) -I$(M4F_PORT) -I$(M4F_APP) -MMD -MP
$(M4F_HOST_DIR)/obj/host_frames.o: tests/system/target/host_frames.c mk/50-target.mk
	@mkdir -p $(@D)
	$(CC) $(M4F_HOST_CFLAGS) -c $< -o $@
$(M4F_HOST_DIR)/obj/demo_scenario.o: $(M4F_APP)/demo_scenario.c mk/50-target.mk
	@mkdir -p $(@D)
	$(CC) $(M4F_HOST_CFLAGS) -c $< -o $@
$(M4F_HOST_DIR)/obj/candump_fmt.o: $(M4F_PORT)/candump_fmt.c mk/50-target.mk
	@mkdir -p $(@D)
	$(CC) $(M4F_HOST_CFLAGS) -c $< -o $@
$(M4F_HOST_DIR)/host_frames: $(M4F_HOST_OBJS) $(FW_HOST_LIB)
	$(CC) $^ -lm -o $@
-include $(M4F_HOST_OBJS:.o=.d)

# Frames (and, for the float-level report, raw references) of K ticks, from
# the target under QEMU and from the host twin: build/m4f/frames/{target,host}_K.{log,raw}
M4F_FRAMES := $(M4F_DIR)/frames
$(M4F_FRAMES)/target_%.log: $(M4F_DIR)/snake_demo.elf
	@mkdir -p $(@D)
	timeout $(QEMU_TIMEOUT) $(QEMU_M4F),arg=snake_demo,arg=--ticks,arg=$* -kernel $< > $@.tmp < /dev/null
	mv $@.tmp $@
$(M4F_FRAMES)/target_%.raw: $(M4F_DIR)/snake_demo.elf
	@mkdir -p $(@D)
	timeout $(QEMU_TIMEOUT) $(QEMU_M4F),arg=snake_demo,arg=--ticks,arg=$*,arg=--raw -kernel $< > $@.tmp < /dev/null
	mv $@.tmp $@
$(M4F_FRAMES)/host_%.log: $(M4F_HOST_DIR)/host_frames
	@mkdir -p $(@D)
	$< --ticks $* > $@.tmp
	mv $@.tmp $@
$(M4F_FRAMES)/host_%.raw: $(M4F_HOST_DIR)/host_frames
	@mkdir -p $(@D)
	$< --ticks $* --raw > $@.tmp
	mv $@.tmp $@

# The required check: the first 3 s (300 ticks). Also the whole 70 s of the
# main scenario (7000 ticks), and the floats before encoding, reported.
M4F_CMP_LONG ?= 7000
.PHONY: test-target-frames
test-target-frames: $(M4F_FRAMES)/target_$(DEMO_TICKS).log $(M4F_FRAMES)/host_$(DEMO_TICKS).log \
                    $(M4F_FRAMES)/target_$(M4F_CMP_LONG).log $(M4F_FRAMES)/host_$(M4F_CMP_LONG).log \
                    $(M4F_FRAMES)/target_$(M4F_CMP_LONG).raw $(M4F_FRAMES)/host_$(M4F_CMP_LONG).raw \
                    $(VENV)/.stamp
	$(PY) tests/system/target/compare_frames.py --dbc firmware/can/snake.dbc \
	    --target $(M4F_FRAMES)/target_$(DEMO_TICKS).log --host $(M4F_FRAMES)/host_$(DEMO_TICKS).log \
	    --target $(M4F_FRAMES)/target_$(M4F_CMP_LONG).log --host $(M4F_FRAMES)/host_$(M4F_CMP_LONG).log \
	    --target-raw $(M4F_FRAMES)/target_$(M4F_CMP_LONG).raw --host-raw $(M4F_FRAMES)/host_$(M4F_CMP_LONG).raw \
	    --report $(M4F_DIR)/frames_report.txt

# --- stack: no recursion, worst case of a control tick <= 1 KiB (static) ---
M4F_STACK_ARGS := --objdump $(M4F_OBJDUMP) --elf $(M4F_DIR)/snake_demo.elf \
    --objdir $(M4F_DIR)/obj --objdir $(M4F_DIR)/port --limit 1024 \
    --indirect snake_can_send_frames=m4f_can_send --indirect m4f_can_send=m4f_can_candump_sink \
    --root demo_scenario_step --root demo_scenario_send --root snake_mg_step
.PHONY: test-target-stack
test-target-stack: $(M4F_LIB) $(M4F_DIR)/snake_demo.elf $(VENV)/.stamp
	@$(SNAKETOOLS) m4f-stack --self-test $(M4F_CC) "$(M4F_ARCH) -O2" $(M4F_DIR)/stack-selftest \
	    $(M4F_DIR)/snake_demo.elf $(M4F_OBJDUMP)
	$(SNAKETOOLS) m4f-stack $(M4F_STACK_ARGS)

# --- budgets ---
# sizeof(snake_mg_t) for N = 20, read from a probe object's symbol size.
$(M4F_DIR)/n20/probe_sizes.o: bench/target/m4f_probe_sizes.c mk/50-target.mk
	@mkdir -p $(@D)
	$(M4F_CC) $(M4F_CFLAGS) -DSNAKE_MAX_LINKS=20 -c $< -o $@
$(M4F_DIR)/probe_sizes.o: bench/target/m4f_probe_sizes.c mk/50-target.mk
	@mkdir -p $(@D)
	$(M4F_CC) $(M4F_CFLAGS) -c $< -o $@

# Per-function instruction profile of the tick (not part of make bench: it
# streams QEMU's exec log, ~2 minutes): make profile-target PROFILE_LINKS=20
PROFILE_LINKS ?= 20
.PHONY: profile-target
profile-target: $(M4F_DIR)/snake_demo.elf $(VENV)/.stamp
	$(SNAKETOOLS) m4f-profile --qemu "$(QEMU_M4F)" --elf $< --links $(PROFILE_LINKS) \
	    --ticks 3600 --from-tick 3401 --top 30 | tee $(M4F_DIR)/profile_n$(PROFILE_LINKS).txt

# The adaptive image's tick (control_tick), on its objects linked without LTO
# (function names as the sources have them): ticks 1690-1700 by default, two
# scans with a full map; ADAPT_PROFILE_FROM=1820 ADAPT_PROFILE_TICKS=1820 the
# worst tick alone (several minutes: QEMU logs every block from the start).
ADAPT_PROFILE_FROM  ?= 1690
ADAPT_PROFILE_TICKS ?= 1700
.PHONY: profile-adaptive
profile-adaptive: $(M4F_DIR)/snake_adaptive_nolto.elf $(VENV)/.stamp
	$(SNAKETOOLS) m4f-profile --qemu "$(QEMU_M4F)" --elf $< --image snake_adaptive --root control_tick \
	    --ticks $(ADAPT_PROFILE_TICKS) --from-tick $(ADAPT_PROFILE_FROM) --top 40 \
	    | tee $(M4F_DIR)/profile_adaptive.txt

.PHONY: bench-target
bench-target: $(M4F_LIB) $(M4F_LIB_N20) $(M4F_DIR)/snake_demo.elf \
              $(M4F_DIR)/n20/probe_sizes.o $(M4F_DIR)/probe_sizes.o $(VENV)/.stamp
	$(SNAKETOOLS) m4f-budget --build $(M4F_DIR) --qemu "timeout $(QEMU_TIMEOUT) $(QEMU_M4F)" \
	    --size $(M4F_SIZE) --nm $(M4F_NM) --objdump $(M4F_OBJDUMP) \
	    --report $(M4F_DIR)/budget.txt

# The same figures as a test: fails when any budget is over its goal.
.PHONY: test-target-budget
test-target-budget: $(M4F_LIB) $(M4F_LIB_N20) $(M4F_DIR)/snake_demo.elf \
                    $(M4F_DIR)/n20/probe_sizes.o $(M4F_DIR)/probe_sizes.o $(VENV)/.stamp
	@$(SNAKETOOLS) m4f-budget --build $(M4F_DIR) --qemu "timeout $(QEMU_TIMEOUT) $(QEMU_M4F)" \
	    --size $(M4F_SIZE) --nm $(M4F_NM) --objdump $(M4F_OBJDUMP) --gate \
	    --report $(M4F_DIR)/budget.txt > $(M4F_DIR)/budget.log \
	    || { cat $(M4F_DIR)/budget.log; exit 1; }
	@sed -n '/Summary against the goals/,$$p' $(M4F_DIR)/budget.log

TESTS   += test-target test-target-symbols test-target-frames test-target-stack test-target-budget
BENCHES += bench-target

# --- the joint node's own image: apps/m4f_joint/ ---
#   make joint-node        build/m4f/snake_joint.elf, run under QEMU (watchdog checks inside)
#   make bench-joint-node  its flash/RAM, stack and instructions per tick
M4F_JOINT_APP  := apps/m4f_joint
M4F_JOINT_OBJ  := $(M4F_DIR)/joint/joint_main.o
M4F_JOINT_ELF  := $(M4F_DIR)/snake_joint.elf
$(M4F_JOINT_OBJ): $(M4F_JOINT_APP)/joint_main.c mk/50-target.mk
	@mkdir -p $(@D)
	$(M4F_CC) $(M4F_CFLAGS) -I$(M4F_PORT) -c $< -o $@
-include $(M4F_JOINT_OBJ:.o=.d)
$(M4F_JOINT_ELF): $(M4F_JOINT_OBJ) $(M4F_PORT_OBJS) $(M4F_LIBBUS) $(M4F_LIB) $(M4F_LD)
	$(M4F_CC) $(M4F_LDFLAGS) -Wl,-Map=$(M4F_DIR)/snake_joint.map -o $@ \
	    $(M4F_JOINT_OBJ) $(M4F_PORT_OBJS) $(M4F_LIBBUS) $(M4F_LIB) -lm -lc -lgcc
	$(M4F_SIZE) $@

.PHONY: joint-node bench-joint-node
joint-node: $(M4F_JOINT_ELF)
	timeout $(QEMU_TIMEOUT) $(QEMU_M4F),arg=snake_joint,arg=--ticks,arg=400 -kernel $< \
	    > $(M4F_DIR)/joint_frames.log < /dev/null
	@echo "joint-node: $$(wc -l < $(M4F_DIR)/joint_frames.log) feedback frames in $(M4F_DIR)/joint_frames.log"

bench-joint-node: $(M4F_JOINT_ELF) $(VENV)/.stamp
	timeout $(QEMU_TIMEOUT) $(QEMU_M4F),arg=snake_joint,arg=--bench,arg=--ticks,arg=400 -kernel $< \
	    > $(M4F_DIR)/joint_bench.txt < /dev/null
	$(PY) bench/target/joint_node_budget.py --rows $(M4F_DIR)/joint_bench.txt --elf $< \
	    --size $(M4F_SIZE) --objdir $(M4F_DIR)/obj --report $(M4F_DIR)/joint_budget.txt

TESTS   += joint-node
BENCHES += bench-joint-node

# --- the full adaptive controller image: apps/m4f_adaptive/ ---
# The planar library, the environment-adaptive generator, the controller
# node and the port, in the build above, and the application
# (a synthetic robot's frames and contacts drive its tick).
#   make adaptive-node   build/m4f/snake_adaptive.elf, 300 ticks under QEMU, frames to
#                        build/m4f/adaptive_frames.log
#   make test-adaptive-lto  3000 ticks of the adaptive image's frames, with and without
#                        LTO, the same byte for byte
M4F_ADAPT_APP := apps/m4f_adaptive
# The controller (adaptive_ctrl.c, what flies) and the test harness
# (adaptive_robot.c: the synthetic robot; adaptive_main.c: the run and its
# semihosting output) in their own objects; snake_adaptive_flight.elf links the
# controller with flight_main.c (inputs from drivers' buffers, no harness): its
# flash is the controller's figure (docs/target.md).
# libm_guard.o with --wrap: every sinf/cosf argument beyond 100 rad folded first,
# so newlib's large-argument reduction is unreachable and kept out of both
# (libm_guard.c; a call of it would fault).
M4F_ADAPT_CTRL := $(M4F_DIR)/adaptive/adaptive_ctrl.o $(M4F_DIR)/adaptive/libm_guard.o
M4F_TRIG_WRAP  := -Wl,--wrap=sinf,--wrap=cosf
M4F_ADAPT_OBJS := $(M4F_DIR)/adaptive/adaptive_main.o $(M4F_DIR)/adaptive/adaptive_robot.o $(M4F_ADAPT_CTRL)
# The flight link's start-up and guard are built with -DM4F_FLIGHT: no
# semihosting (a fault or a returning main resets the board, startup.c), so
# the port's console code stays out of the controller's figure too.
M4F_FLIGHT_OBJS := $(M4F_DIR)/adaptive/flight_main.o $(M4F_DIR)/adaptive/adaptive_ctrl.o \
                   $(M4F_DIR)/flight/libm_guard.o
M4F_FLIGHT_PORT := $(M4F_DIR)/flight/startup.o $(filter-out $(M4F_DIR)/port/startup.o $(M4F_DIR)/port/semihost.o,$(M4F_PORT_OBJS))
$(M4F_DIR)/flight/startup.o: $(M4F_PORT)/startup.c mk/50-target.mk
	@mkdir -p $(@D)
	$(M4F_CC) $(M4F_CFLAGS) -DM4F_FLIGHT -I$(M4F_PORT) -c $< -o $@
$(M4F_DIR)/flight/libm_guard.o: $(M4F_ADAPT_APP)/libm_guard.c mk/50-target.mk
	@mkdir -p $(@D)
	$(M4F_CC) $(M4F_CFLAGS) $(M4F_G431_DEFS) $(M4F_G431_LTO) -DM4F_FLIGHT -I$(M4F_PORT) -I$(M4F_ADAPT_APP) -c $< -o $@
M4F_ADAPT_ELF := $(M4F_DIR)/snake_adaptive.elf
M4F_FLIGHT_ELF := $(M4F_DIR)/snake_adaptive_flight.elf
$(M4F_DIR)/adaptive/%.o: $(M4F_ADAPT_APP)/%.c mk/50-target.mk
	@mkdir -p $(@D)
	$(M4F_CC) $(M4F_CFLAGS) $(M4F_G431_DEFS) $(M4F_G431_LTO) -I$(M4F_PORT) -I$(M4F_ADAPT_APP) -c $< -o $@
-include $(M4F_ADAPT_OBJS:.o=.d) $(M4F_DIR)/adaptive/flight_main.d
# The target test of the sinf/cosf guard is linked as the images are: a large
# argument must go through the guard (a call of the trap would fault the test).
$(M4F_DIR)/tests/system/target/test_target_trig_guard.elf: $(M4F_DIR)/adaptive/libm_guard.o
$(M4F_DIR)/tests/system/target/test_target_trig_guard.elf: M4F_TEST_WRAP := $(M4F_TRIG_WRAP)
M4F_ADAPT_LIBS = $(M4F_PORT_OBJS) $(M4F_LIBENV_G431) $(M4F_LIBBUS_G431) $(M4F_LIB_G431) -lm -lc -lgcc
M4F_ADAPT_LINK = $(M4F_ADAPT_OBJS) $(M4F_ADAPT_LIBS)
M4F_ADAPT_DEPS = $(M4F_PORT_OBJS) $(M4F_LIBENV_G431) $(M4F_LIBBUS_G431) $(M4F_LIB_G431) $(M4F_LD)
# (the link's own code generation: the compile's flags that matter to it)
M4F_LTO_LINK := $(M4F_OPT) -ffp-contract=off -fno-math-errno -fno-inline-functions
$(M4F_ADAPT_ELF): $(M4F_ADAPT_OBJS) $(M4F_ADAPT_DEPS)
	$(M4F_CC) $(M4F_LDFLAGS) $(if $(M4F_G431_LTO),$(M4F_G431_LTO) $(M4F_LTO_LINK)) \
	    $(M4F_TRIG_WRAP) -Wl,-Map=$(M4F_DIR)/snake_adaptive.map -o $@ $(M4F_ADAPT_LINK)
	$(M4F_SIZE) $@
$(M4F_FLIGHT_ELF): $(M4F_FLIGHT_OBJS) $(M4F_FLIGHT_PORT) $(M4F_ADAPT_DEPS)
	$(M4F_CC) $(M4F_LDFLAGS) $(if $(M4F_G431_LTO),$(M4F_G431_LTO) $(M4F_LTO_LINK)) \
	    $(M4F_TRIG_WRAP) -Wl,-Map=$(M4F_DIR)/snake_adaptive_flight.map -o $@ $(M4F_FLIGHT_OBJS) \
	    $(M4F_FLIGHT_PORT) $(M4F_LIBENV_G431) $(M4F_LIBBUS_G431) $(M4F_LIB_G431) -lm -lc -lgcc
	$(M4F_SIZE) $@
# The same objects linked without LTO (their fat part: the code each module
# compiled to), for the comparison of the two images' frames.
$(M4F_DIR)/snake_adaptive_nolto.elf: $(M4F_ADAPT_OBJS) $(M4F_ADAPT_DEPS)
	$(M4F_CC) $(M4F_LDFLAGS) -fno-lto $(M4F_TRIG_WRAP) -o $@ $(M4F_ADAPT_LINK)

# make test-adaptive-lto: 3000 ticks of the adaptive image's frames (candump)
# with and without LTO must be the same, byte for byte.
.PHONY: test-adaptive-lto
test-adaptive-lto: $(M4F_ADAPT_ELF) $(M4F_DIR)/snake_adaptive_nolto.elf
	@for v in snake_adaptive snake_adaptive_nolto; do \
	    timeout $(QEMU_TIMEOUT) $(QEMU_M4F),arg=snake_adaptive,arg=--candump,arg=--ticks,arg=3000 \
	        -kernel $(M4F_DIR)/$$v.elf > $(M4F_DIR)/$$v.frames < /dev/null || exit 1; done
	@cmp $(M4F_DIR)/snake_adaptive.frames $(M4F_DIR)/snake_adaptive_nolto.frames \
	    || { echo "test-adaptive-lto: the LTO image's frames differ"; exit 1; }
	@echo "test-adaptive-lto: $$(wc -l < $(M4F_DIR)/snake_adaptive.frames) frames over 3000 ticks, the same with and without LTO"
TESTS += test-adaptive-lto

.PHONY: adaptive-node
adaptive-node: $(M4F_ADAPT_ELF)
	timeout $(QEMU_TIMEOUT) $(QEMU_M4F),arg=snake_adaptive,arg=--candump,arg=--ticks,arg=300 -kernel $< \
	    > $(M4F_DIR)/adaptive_frames.log < /dev/null
	@echo "adaptive-node: $$(wc -l < $(M4F_DIR)/adaptive_frames.log) frames in $(M4F_DIR)/adaptive_frames.log"

# --- budgets of the linked images (docs/target.md, "Budgets of the images") ---
# Against goals and the limits of each image's part (docs/target.md, "Budgets
# of the images"). Flash = what the image loads (vectors, code, read-only data,
# the load image of .data); RAM = .data + .bss + the painted stack's
# high-water mark of a whole run under QEMU (startup.c), not the linker's heap
# gap. Instructions per tick of the adaptive image at N = 20.
#   make target-budgets        measure; write the figures into docs/target.md
#   make target-budgets-md     print the content of that block (from the measurement's
#                              file, build/m4f/image_budgets.md, made first if missing)
#   make test-target-budgets   (in make test) measure; fail when a figure is over its goal
#                              (its limit while the goal is missed, images.py GATED_ON_LIMIT)
M4F_IMG_ARGS = --qemu "timeout $(QEMU_TIMEOUT) $(QEMU_M4F)" --size $(M4F_SIZE) \
    --adaptive $(M4F_ADAPT_ELF) --adaptive-flight $(M4F_FLIGHT_ELF) --demo $(M4F_DIR)/snake_demo.elf --joint $(M4F_JOINT_ELF)
M4F_IMG_REPORT := $(M4F_DIR)/image_budgets.md
$(M4F_IMG_REPORT): $(M4F_ADAPT_ELF) $(M4F_FLIGHT_ELF) $(M4F_DIR)/snake_demo.elf $(M4F_JOINT_ELF) $(VENV)/.stamp \
                  tools/snaketools/target/images.py
	@$(PY) -m snaketools.target.images $(M4F_IMG_ARGS) --markdown --report $@ > /dev/null
.PHONY: target-budgets target-budgets-md test-target-budgets
target-budgets: $(M4F_IMG_REPORT)
	$(PY) -m snaketools.target.images $(M4F_IMG_ARGS) --report $(M4F_IMG_REPORT) --write-doc docs/target.md
# (its stdout is the block's content alone: the file is made first, quietly)
target-budgets-md:
	@$(MAKE) -s --no-print-directory $(M4F_IMG_REPORT) > /dev/null
	@cat $(M4F_IMG_REPORT)
test-target-budgets: $(M4F_IMG_REPORT)
	@cat $<
	@if grep -q '(OVER)' $<; then \
	    echo "test-target-budgets: over what it is held to: $$(grep '(OVER)' $< | cut -d'|' -f2,3 | tr -s ' ' | paste -sd';')"; \
	    exit 1; fi
	@echo "test-target-budgets: every figure within what it is held to (its goal, or its limit while the goal is missed); goals: $$(grep -c '| met |' $<) met, $$(grep -c 'MISSED' $<) missed"

TESTS   += adaptive-node test-target-budgets
BENCHES += target-budgets
