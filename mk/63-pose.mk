# SPDX-License-Identifier: MIT
# The body pose estimator (firmware/src/env/env_pose.c, docs/pose.md): its
# errors against the simulator's truth, and its cost on the Cortex-M4F.
#
#   make test-pose          pytest: --pose-log through snakesim (tests/tools/test_pose.py)
#   make pose-error         snakesim --pose-log on flat ground and in peg fields, with and
#                           without sensor noise, against the truth: build/pose/pose-error.md
#   make bench-fwpose       instructions and stack of one update at N = 20 under QEMU
#                           (bench/target/m4f_pose_tick.c)
#   make test-fwpose-budget (in make test) the same, failing over POSE_TICK_INSN_BUDGET
#                           (8,000) instructions or 1 KiB of stack

POSE_OUT := $(BUILD)/pose

.PHONY: test-pose pose-error bench-fwpose test-fwpose-budget
test-pose: $(VENV)/.stamp $(SNAKESIM)
	SNAKESIM=$(abspath $(SNAKESIM)) $(PY) -m pytest -q -p no:cacheprovider tests/tools/test_pose.py

pose-error: $(VENV)/.stamp $(SNAKESIM)
	@mkdir -p $(POSE_OUT)
	$(SNAKETOOLS) pose-error --snakesim $(SNAKESIM) --out $(POSE_OUT)/pose-error.md \
	    --keep $(POSE_OUT)/runs --duration 60 --noise --gate

POSE_TICK_ELF := $(M4F_DIR)/pose_tick.elf
POSE_TICK_OBJ := $(M4F_DIR)/env/m4f_pose_tick.o
POSE_TICK_INSN_BUDGET ?= 8000
$(POSE_TICK_OBJ): bench/target/m4f_pose_tick.c mk/63-pose.mk
	@mkdir -p $(@D)
	$(M4F_CC) $(M4F_CFLAGS) -I$(M4F_PORT) -c $< -o $@
-include $(POSE_TICK_OBJ:.o=.d)
$(POSE_TICK_ELF): $(POSE_TICK_OBJ) $(M4F_PORT_OBJS) $(M4F_LIBENV) $(M4F_LIB) $(M4F_LD)
	$(M4F_CC) $(M4F_LDFLAGS) -o $@ $(POSE_TICK_OBJ) $(M4F_PORT_OBJS) $(M4F_LIBENV) $(M4F_LIB) \
	    -lm -lc -lgcc
$(M4F_DIR)/pose_tick.txt: $(POSE_TICK_ELF)
	timeout $(QEMU_TIMEOUT) $(QEMU_M4F),arg=pose_tick,arg=--ticks,arg=3000 \
	    -kernel $< > $@.tmp < /dev/null && mv $@.tmp $@

bench-fwpose: $(M4F_DIR)/pose_tick.txt $(VENV)/.stamp
	$(PY) bench/target/env_tick_budget.py --rows pose=$(M4F_DIR)/pose_tick.txt \
	    --report $(M4F_DIR)/pose_tick_budget.txt
test-fwpose-budget: $(M4F_DIR)/pose_tick.txt $(VENV)/.stamp
	$(PY) bench/target/env_tick_budget.py --rows pose=$(M4F_DIR)/pose_tick.txt \
	    --report $(M4F_DIR)/pose_tick_budget.txt --gate-insn $(POSE_TICK_INSN_BUDGET) --gate-stack 1024

TESTS   += test-pose test-fwpose-budget
BENCHES += bench-fwpose pose-error
