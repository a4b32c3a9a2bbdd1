# SPDX-License-Identifier: MIT
# libFuzzer targets against the firmware sources (clang, ASan + UBSan):
#   tests/fuzz/fuzz_can_msg.c     (a) CAN frame decoder, decode -> encode round trip
#   tests/fuzz/fuzz_motion.c      (b) curve / virtual snake / motion generator by a byte stream
#   tests/fuzz/fuzz_joint_ctrl.c  (c) joint controller, reference clamp, serpenoid
#   tests/fuzz/fuzz_can_bus.c     protocol-2 frames off the wire into the joint node
#                                 and the controller node, their ticks, the can_bus.h
#                                 decoders and encoders (links firmware/src/bus/*.c)
#   tests/fuzz/fuzz_snakesim_args.c  snakesim's argument parser and the set-up it
#                                 feeds, never the simulation (one argument list per
#                                 input, arguments separated by NUL bytes)
#   tests/fuzz/fuzz_envmap.c      environment-adaptive generator (envmap.h): init, contacts,
#                                 observations, scans, ticks, placement by a byte stream
#   tests/fuzz/fuzz_obstacles.c   snakesim's obstacle-file reader (--obstacles) and the
#                                 world it builds: bytes -> a file -> the reader -> the
#                                 model's contacts (links the simulator, as snakesim_args)
#   tests/fuzz/fuzz_env_pose.c    the body pose estimator (env_pose.h): init and updates
#                                 (angles, rates, yaw, dt, contacts) by a byte stream
#   tests/fuzz/fuzz_steer3d.c     the steered 3-D rolling tick (steer3d.h): heading PI,
#                                 conical arc, 3-D curve deformation, by sessions
#   tests/fuzz/fuzz_reflex.c      the decentralized contact reflex (reflex.h): init and
#                                 steps (angles, contacts, heading) by a byte stream
# Seeds: tests/fuzz/corpus/<target>/ (committed, small); a crash found is
# kept there as a regression input. New inputs a run finds go to
# build/fuzz/work/<target>/ (not committed), crashes to build/fuzz/artifacts/.
#
#   make fuzz FUZZ_SECONDS=N   exploration: each target for N seconds (default 60),
#                              random seeds, two at once
#   make test-fuzz             (in make test) replay of the whole corpus, then a fixed
#                              number of inputs per target (FUZZ_CI_RUNS_<target>),
#                              two at once, repeatable: seed FUZZ_CI_SEED, no corpus
#                              reload, an empty work folder, and no compare tracing
#                              (-use_cmp=0 -use_memmem=0: the values it feeds back
#                              into mutations include stack and heap addresses, which
#                              differ with the build folder and the environment). The
#                              same commit runs the same inputs anywhere (fuzz_motion:
#                              one of two input sets, cause not found; docs/testing.md),
#                              so CI's verdict is the code's, not luck's. Exploration, compare
#                              tracing included, is make fuzz; what it finds is
#                              committed to the corpus. FUZZ_CI_CAP seconds bound a
#                              slow machine: a run cut there says so.
#   make fuzz-replay           every committed input once (the first step of test-fuzz)
#   make fuzz-run-NAME         make fuzz of one target (fuzz-run-motion)
#   make fuzz-ci-NAME          test-fuzz's fixed run of one target
#
# Toolchain: Debian's clang and libclang-rt-14-dev (.ci/apt-packages.txt).

FUZZ_CC         ?= clang
FUZZ_SECONDS    ?= 60
FUZZ_CI_SEED    ?= 1
FUZZ_CI_CAP     ?= 240
# 15-50 s each with two at once on the 2-core CI machine (docs/testing.md)
FUZZ_CI_RUNS_can_msg       ?= 2400000
FUZZ_CI_RUNS_motion        ?= 30000
FUZZ_CI_RUNS_joint_ctrl    ?= 2400000
FUZZ_CI_RUNS_snakesim_args ?= 1200000
FUZZ_CI_RUNS_envmap        ?= 50000
FUZZ_CI_RUNS_can_bus       ?= 500000
FUZZ_CI_RUNS_obstacles     ?= 200000
FUZZ_CI_RUNS_env_pose      ?= 300000
FUZZ_CI_RUNS_reflex        ?= 60000
FUZZ_CI_RUNS_steer3d       ?= 20000
FUZZ_NAMES      := can_msg motion joint_ctrl snakesim_args envmap can_bus obstacles env_pose reflex steer3d
FUZZ_DIR        := $(BUILD)/fuzz
FUZZ_BINS       := $(addprefix $(FUZZ_DIR)/fuzz_,$(FUZZ_NAMES))
FUZZ_SAN        := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_CFLAGS     := $(CSTD) $(FW_INC) -Itests/fuzz -O1 -g $(FUZZ_SAN) -MMD -MP
FUZZ_FW_OBJS    := $(patsubst firmware/src/%.c,$(FUZZ_DIR)/obj/%.o,$(FW_SRCS))
# Per target: the libFuzzer options (max_len covers the longest stream a target reads).
FUZZ_OPTS_can_msg     := -max_len=768
FUZZ_OPTS_motion      := -max_len=2048
FUZZ_OPTS_joint_ctrl  := -max_len=4096
FUZZ_OPTS_snakesim_args := -max_len=4096 -timeout=10 -dict=tests/fuzz/snakesim_args.dict
FUZZ_OPTS_envmap      := -max_len=4096
FUZZ_OPTS_can_bus     := -max_len=4096 -timeout=10
FUZZ_OPTS_obstacles   := -max_len=4096 -timeout=10
FUZZ_OPTS_env_pose    := -max_len=4096
FUZZ_OPTS_reflex      := -max_len=4096
FUZZ_OPTS_steer3d     := -max_len=4096

$(FUZZ_DIR)/obj/%.o: firmware/src/%.c mk/70-fuzz.mk
	@mkdir -p $(@D)
	$(FUZZ_CC) $(CSTD) $(FW_WARN) $(FW_INC) -O1 -g $(FUZZ_SAN) -fsanitize=fuzzer-no-link -MMD -MP -c $< -o $@

$(FUZZ_DIR)/fuzz_%.o: tests/fuzz/fuzz_%.c mk/70-fuzz.mk
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -c $< -o $@

$(FUZZ_DIR)/fuzz_%: $(FUZZ_DIR)/fuzz_%.o $(FUZZ_FW_OBJS)
	$(FUZZ_CC) $(FUZZ_SAN) -fsanitize=fuzzer $^ -lm -o $@

# The argument parser's and the obstacle reader's targets also link the
# simulator program (but its main) and the model, instrumented the same way.
FUZZ_SIM_SRCS := $(filter-out $(SNAKESIM_DIR)/main.c,$(SNAKESIM_SRCS)) $(MODEL_SRCS) $(FWENV_SRCS) $(FWBUS_SRCS)
FUZZ_SIM_OBJS := $(patsubst %.c,$(FUZZ_DIR)/obj/sim/%.o,$(FUZZ_SIM_SRCS))
$(FUZZ_DIR)/obj/sim/%.o: %.c mk/70-fuzz.mk
	@mkdir -p $(@D)
	$(FUZZ_CC) $(CSTD) $(SNAKESIM_DEFS) $(SNAKESIM_INC) -O1 -g $(FUZZ_SAN) -fsanitize=fuzzer-no-link -MMD -MP -c $< -o $@
$(FUZZ_DIR)/fuzz_snakesim_args.o $(FUZZ_DIR)/fuzz_obstacles.o: FUZZ_CFLAGS += $(SNAKESIM_DEFS) $(SNAKESIM_INC)
$(FUZZ_DIR)/fuzz_snakesim_args $(FUZZ_DIR)/fuzz_obstacles: $(FUZZ_SIM_OBJS)

# Two targets link one more library each, compiled as the planar sources:
# the adaptive generator's (firmware/src/env/) and the bus nodes' (firmware/src/bus/).
FUZZ_ENV_OBJS   := $(patsubst firmware/src/%.c,$(FUZZ_DIR)/obj/%.o,$(FWENV_SRCS))
FUZZ_FWBUS_OBJS := $(patsubst firmware/src/%.c,$(FUZZ_DIR)/obj/%.o,$(FWBUS_SRCS))
$(FUZZ_DIR)/fuzz_envmap: $(FUZZ_ENV_OBJS)
$(FUZZ_DIR)/fuzz_env_pose: $(FUZZ_ENV_OBJS)
$(FUZZ_DIR)/fuzz_reflex: $(FUZZ_ENV_OBJS)
# A singular refusal of a tick is checked whole too (snake_mg_step is all or
# nothing), in the replay, the CI run and the exploration alike.
$(FUZZ_DIR)/fuzz_envmap.o: FUZZ_CFLAGS += -DFZ_STRICT_SINGULAR
$(FUZZ_DIR)/fuzz_can_bus: $(FUZZ_FWBUS_OBJS)
# The 3-D target links the 3-D library (firmware/src/3d/), compiled the same way.
FUZZ_FW3D_OBJS  := $(patsubst firmware/src/%.c,$(FUZZ_DIR)/obj/%.o,$(FW3D_SRCS))
$(FUZZ_DIR)/fuzz_steer3d: $(FUZZ_FW3D_OBJS)

-include $(FUZZ_ENV_OBJS:.o=.d) $(FUZZ_FWBUS_OBJS:.o=.d) $(FUZZ_FW3D_OBJS:.o=.d) $(FUZZ_FW_OBJS:.o=.d) $(FUZZ_SIM_OBJS:.o=.d) $(FUZZ_BINS:=.d)

# One exploration run: $(1) = target name, $(2) = work folder, $(3) = how it
# is bounded (libFuzzer options). Fresh inputs go to the work folder, listed
# first so the committed corpus is only read.
fuzz_run = mkdir -p $(2) $(FUZZ_DIR)/artifacts/$(1) && \
    $(FUZZ_DIR)/fuzz_$(1) $(FUZZ_OPTS_$(1)) $(3) -print_final_stats=1 \
        -artifact_prefix=$(FUZZ_DIR)/artifacts/$(1)/ $(2) tests/fuzz/corpus/$(1) \
        > $(FUZZ_DIR)/$(1).log 2>&1 || { tail -40 $(FUZZ_DIR)/$(1).log; echo "fuzz_$(1): FAILED (log $(FUZZ_DIR)/$(1).log)"; exit 1; }; \
    echo "fuzz_$(1): $$(grep -o 'stat::number_of_executed_units: *[0-9]*' $(FUZZ_DIR)/$(1).log | grep -o '[0-9]*$$') runs, \
$$(grep -o 'exec/s: [0-9]*' $(FUZZ_DIR)/$(1).log | tail -1), corpus $$(ls tests/fuzz/corpus/$(1) | wc -l) committed + $$(ls $(2) | wc -l) new, no crash"

# The repeatable CI run: a fresh work folder, and an empty working folder
# (snakesim's set-up opens the files an argument list names, relative to it).
FUZZ_ABS = $(abspath $(FUZZ_DIR))
fuzz_ci = rm -rf $(FUZZ_DIR)/ci/$(1) $(FUZZ_DIR)/ci/cwd_$(1) && \
    mkdir -p $(FUZZ_DIR)/ci/$(1) $(FUZZ_DIR)/ci/cwd_$(1) $(FUZZ_DIR)/artifacts/$(1) && \
    ( cd $(FUZZ_DIR)/ci/cwd_$(1) && $(FUZZ_ABS)/fuzz_$(1) $(subst tests/,$(CURDIR)/tests/,$(FUZZ_OPTS_$(1))) \
        -seed=$(FUZZ_CI_SEED) -runs=$(FUZZ_CI_RUNS_$(1)) -reload=0 -use_cmp=0 -use_memmem=0 \
        -max_total_time=$(FUZZ_CI_CAP) -print_final_stats=1 -artifact_prefix=$(FUZZ_ABS)/artifacts/$(1)/ \
        $(FUZZ_ABS)/ci/$(1) $(CURDIR)/tests/fuzz/corpus/$(1) ) > $(FUZZ_DIR)/$(1).log 2>&1 \
    || { tail -40 $(FUZZ_DIR)/$(1).log; echo "fuzz_$(1): FAILED (log $(FUZZ_DIR)/$(1).log)"; exit 1; }; \
    n=$$(grep -o 'stat::number_of_executed_units: *[0-9]*' $(FUZZ_DIR)/$(1).log | grep -o '[0-9]*$$'); \
    echo "fuzz_$(1): $$n runs, $$(grep -o 'exec/s: [0-9]*' $(FUZZ_DIR)/$(1).log | tail -1), \
corpus $$(ls tests/fuzz/corpus/$(1) | wc -l) committed + $$(ls $(FUZZ_DIR)/ci/$(1) | wc -l) new, no crash"; \
    if [ "$$n" -lt $(FUZZ_CI_RUNS_$(1)) ]; then \
        echo "fuzz_$(1): cut at the $(FUZZ_CI_CAP)-s cap after $$n of $(FUZZ_CI_RUNS_$(1)) inputs (a slow machine)"; fi

FUZZ_RUNS    := $(addprefix fuzz-run-,$(FUZZ_NAMES))
FUZZ_CI_RUNS := $(addprefix fuzz-ci-,$(FUZZ_NAMES))
.PHONY: fuzz test-fuzz fuzz-replay $(FUZZ_RUNS) $(FUZZ_CI_RUNS)

$(FUZZ_RUNS): fuzz-run-%: $(FUZZ_DIR)/fuzz_%
	@$(call fuzz_run,$*,$(FUZZ_DIR)/work/$*,-max_total_time=$(FUZZ_SECONDS))
$(FUZZ_CI_RUNS): fuzz-ci-%: $(FUZZ_DIR)/fuzz_%
	@$(call fuzz_ci,$*)

# Every committed input, once each (crashes kept as regressions included).
fuzz-replay: $(FUZZ_BINS)
	@for t in $(FUZZ_NAMES); do \
	    n=$$(ls tests/fuzz/corpus/$$t | wc -l); \
	    $(FUZZ_DIR)/fuzz_$$t $(FUZZ_OPTS_$$t) -runs=0 tests/fuzz/corpus/$$t > $(FUZZ_DIR)/replay_$$t.log 2>&1 \
	        || { tail -40 $(FUZZ_DIR)/replay_$$t.log; echo "fuzz replay $$t: FAILED"; exit 1; }; \
	    echo "fuzz replay $$t: $$n committed inputs, all pass"; \
	done

# Two at once (2 cores), whatever -j make was given.
fuzz: $(FUZZ_BINS)
	@printf '%s\n' $(FUZZ_RUNS) | xargs -P2 -I{} $(MAKE) --no-print-directory {}

test-fuzz: $(FUZZ_BINS) fuzz-replay
	@printf '%s\n' $(FUZZ_CI_RUNS) | xargs -P2 -I{} $(MAKE) --no-print-directory {}
	@echo "test-fuzz: $(words $(FUZZ_NAMES)) fuzz targets passed"

TESTS += test-fuzz
