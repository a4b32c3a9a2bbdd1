# SPDX-License-Identifier: MIT
# The 3-D simulator: the firmware's 3-D library (firmware/src/3d/, built by
# mk/10-firmware.mk and mk/50-target.mk; its Unity tests run in test-fw and
# test-target) in closed loop with a MuJoCo robot.
#
#   make snakesim3d    build/bin/snakesim3d (links the PyPI wheel's libmujoco)
#   make test-sim3d    pytest: 3-D undulation vs snakesim, rolling, sidewinding; the CLI; the CAN log
#   make sim3d         CSVs, figures and one GIF per gait (MuJoCo's renderer, EGL) in build/sim3d/
#   make sim3d-docs    docs/sim3d.md's option list from snakesim3d --help-markdown
#   make bench-sim3d   step cost and real-time factor at N = 10, 20, beside a bare MuJoCo chain
#   make size-fw3d     the 3-D modules on the Cortex-M4F: flash, frames, no double/heap symbols
#   make test-fw3d-stack  static worst-case stack of a 3-D control tick <= 1 KiB
#   make test-can-pitch   the CAN pitch channel (firmware/can/snake_pitch.dbc) vs the C encoder

# --- the simulator: C, linked against the PyPI wheel's libmujoco ---
# the wheel ships include/ and libmujoco.so.X beside its Python package
MUJOCO_DIR ?= $(firstword $(wildcard $(VENV)/lib/python3*/site-packages/mujoco))
MUJOCO_LIB  = $(firstword $(wildcard $(MUJOCO_DIR)/libmujoco.so*))
SNAKESIM3D  := $(BUILD)/bin/snakesim3d
SIM3D_DIR   := host_sim/sim3d
# the CAN output: the SocketCAN port (CAN_PORT_SRC, mk/40-can.mk) and the candump line writer
SIM3D_CAN   := $(CAN_PORT_SRC) firmware/port/m4f/candump_fmt.c
SIM3D_SRCS  := $(sort $(wildcard $(SIM3D_DIR)/*.c)) $(SIM_COMMON_SRCS) $(SIM3D_CAN)
SIM3D_HDRS  := $(wildcard $(SIM3D_DIR)/*.h) $(SIM_COMMON_HDRS) $(wildcard firmware/include/snake/*.h) \
               firmware/port/socketcan/socketcan_port.h firmware/port/m4f/candump_fmt.h

$(SNAKESIM3D): $(SIM3D_SRCS) $(SIM3D_HDRS) $(FW3D_HOST_LIB) $(FW_HOST_LIB) $(VENV)/.stamp
	@mkdir -p $(@D)
	@test -n "$(MUJOCO_LIB)" || { echo "no libmujoco under $(MUJOCO_DIR)"; exit 1; }
	$(CC) $(CSTD) -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE $(OPT) \
	    -I$(SIM3D_DIR) $(SIM_COMMON_INC) $(FW_INC) $(CAN_PORT_INC) -Ifirmware/port/m4f -isystem $(MUJOCO_DIR)/include \
	    $(SIM3D_SRCS) $(FW3D_HOST_LIB) $(FW_HOST_LIB) $(MUJOCO_LIB) -Wl,-rpath,$(abspath $(MUJOCO_DIR)) -lm -o $@

.PHONY: snakesim3d
snakesim3d: $(SNAKESIM3D)

# --- checks, runs, figures, benchmark ---
SIM3D_PY  := MPLBACKEND=Agg $(PY)
SIM3D_OUT := $(BUILD)/sim3d

.PHONY: test-sim3d sim3d bench-sim3d
test-sim3d: $(SNAKESIM3D) $(SNAKESIM) $(VENV)/.stamp
	SNAKESIM3D=$(abspath $(SNAKESIM3D)) SNAKESIM=$(abspath $(SNAKESIM)) $(SIM3D_PY) -m pytest -q \
	    -p no:cacheprovider tests/system/test_sim3d.py tests/system/test_sim3d_cli.py tests/system/test_sim3d_can.py
	SNAKESIM3D=$(abspath $(SNAKESIM3D)) $(PY) -m pytest -q -p no:cacheprovider -k snakesim3d \
	    tests/host_sim/test_cli_help.py

# The option list in docs/sim3d.md, between its GENERATED markers
# (test_sim3d_cli.py fails while it differs from the program's).
SIM3D_DOCS_BEGIN := <!-- BEGIN GENERATED: snakesim3d --help-markdown -->
SIM3D_DOCS_END   := <!-- END GENERATED -->
.PHONY: sim3d-docs
sim3d-docs: $(SNAKESIM3D)
	$(SNAKESIM3D) --help-markdown > $(BUILD)/snakesim3d-options.md
	awk -v f=$(BUILD)/snakesim3d-options.md -v b='$(SIM3D_DOCS_BEGIN)' -v e='$(SIM3D_DOCS_END)' \
	    'BEGIN { while ((getline l < f) > 0) g = g l "\n" } \
	     $$0 == b { print; printf "\n%s\n", g; skip = 1; next } $$0 == e { skip = 0 } !skip' \
	    docs/sim3d.md > $(BUILD)/sim3d.md.new
	mv $(BUILD)/sim3d.md.new docs/sim3d.md

sim3d: $(SNAKESIM3D) $(SNAKESIM) $(VENV)/.stamp
	@mkdir -p $(SIM3D_OUT)
	$(SNAKESIM) --scenario lateral-undulation --duration 70 --csv $(SIM3D_OUT)/planar-undulation.csv
	@set -e; for sc in lateral-undulation lateral-rolling sidewinding; do \
	    $(SNAKESIM3D) --scenario $$sc --csv $(SIM3D_OUT)/$$sc.csv --qpos-csv $(SIM3D_OUT)/$$sc.qpos.csv; \
	    $(SNAKESIM3D) --scenario $$sc --print-mjcf > $(SIM3D_OUT)/$$sc.xml; \
	    MPLBACKEND=Agg $(SNAKETOOLS) sim3d-plot $(SIM3D_OUT)/$$sc.csv --out $(SIM3D_OUT); \
	    MPLBACKEND=Agg $(SNAKETOOLS) sim3d-render $(SIM3D_OUT)/$$sc.csv --qpos $(SIM3D_OUT)/$$sc.qpos.csv \
	        --mjcf $(SIM3D_OUT)/$$sc.xml --out $(SIM3D_OUT); done
	$(SNAKESIM3D) --scenario lateral-rolling --steer 0.45 --csv $(SIM3D_OUT)/lateral-rolling-steer.csv
	MPLBACKEND=Agg $(SNAKETOOLS) sim3d-plot $(SIM3D_OUT)/lateral-rolling-steer.csv --out $(SIM3D_OUT)
	$(SNAKETOOLS) sim3d-report $(SIM3D_OUT) > $(SIM3D_OUT)/report.md
	$(SNAKETOOLS) sim3d-steer --sim $(SNAKESIM3D) --out $(SIM3D_OUT) >> $(SIM3D_OUT)/report.md
	@cat $(SIM3D_OUT)/report.md
	@echo "make sim3d: CSVs, figures and report.md in $(SIM3D_OUT)/"

# The yardstick of bench-sim3d: a bare MuJoCo capsule chain of the same size
# (host_sim/sim3d_chain/bare_chain.c: no controller, MuJoCo's default options).
BARE_CHAIN := $(BUILD)/bin/bare_chain
$(BARE_CHAIN): host_sim/sim3d_chain/bare_chain.c $(VENV)/.stamp-sim3d
	@mkdir -p $(@D)
	$(CC) $(CSTD) -D_POSIX_C_SOURCE=200809L $(OPT) -isystem $(MUJOCO_DIR)/include $< $(MUJOCO_LIB) \
	    -Wl,-rpath,$(abspath $(MUJOCO_DIR)) -lm -o $@

# Step cost and real-time factor (wall clock and CPU time of the whole closed
# loop: MuJoCo, the firmware tick every 10 steps, the CSV off) at N = 10 and
# 20, each N beside the bare chain measured in the same run, with the ratio.
bench-sim3d: $(SNAKESIM3D) $(BARE_CHAIN) $(VENV)/.stamp
	$(SNAKETOOLS) sim3d-bench --snakesim3d $(SNAKESIM3D) --chain $(BARE_CHAIN)

TESTS   += test-sim3d

# The vcan suite's sim3d_pitch case (tests/system/vcan/) runs snakesim3d --can.
test-vcan: $(SNAKESIM3D)
BENCHES += bench-sim3d

# The 3-D library on the Cortex-M4F: its flash and stack, and no
# double-precision helper or heap function referenced.
.PHONY: size-fw3d
size-fw3d: $(M4F_LIB3D_OBJS)
	$(M4F_SIZE) -t $^
	@for o in $^; do sort -t'	' -k2 -n -r $${o%.o}.su | head -2 | sed 's/^/  stack: /'; done
	@bad=$$($(M4F_NM) -u $^ | grep -E '__aeabi_d|\b(malloc|calloc|realloc|free)\b' || true); \
	if [ -n "$$bad" ]; then echo "double-precision or heap symbols:"; echo "$$bad"; exit 1; fi; \
	echo "size-fw3d: no double-precision helper, no heap function"

# Static worst-case stack of a 3-D control tick (<= 1 KiB, no recursion),
# with the same tool as test-target-stack, on an image that links the ticks.
FW3D_M4F_DIR  := $(M4F_DIR)/fw3d
FW3D_TICK_ELF := $(FW3D_M4F_DIR)/tick3d.elf
$(FW3D_M4F_DIR)/probe/m4f_tick3d.o: tests/system/target/m4f_tick3d.c mk/55-sim3d.mk
	@mkdir -p $(@D)
	$(M4F_CC) $(M4F_CFLAGS) -c $< -o $@
$(FW3D_TICK_ELF): $(FW3D_M4F_DIR)/probe/m4f_tick3d.o $(M4F_LIB3D) $(M4F_LIB) $(M4F_DIR)/port/startup.o $(M4F_DIR)/port/semihost.o $(M4F_LD)
	$(M4F_CC) $(M4F_LDFLAGS) -o $@ $(M4F_DIR)/port/startup.o $(M4F_DIR)/port/semihost.o $(FW3D_M4F_DIR)/probe/m4f_tick3d.o \
	    $(M4F_LIB3D) $(M4F_LIB) -lm -lc -lgcc

.PHONY: test-fw3d-stack
test-fw3d-stack: $(FW3D_TICK_ELF) $(VENV)/.stamp
	$(SNAKETOOLS) m4f-stack --objdump $(M4F_OBJDUMP) --elf $(FW3D_TICK_ELF) \
	    --objdir $(M4F_DIR)/obj/3d --objdir $(FW3D_M4F_DIR)/probe --objdir $(M4F_DIR)/obj --limit 1024 \
	    --root tick3d_mg --root tick3d_roll
TESTS += test-fw3d-stack

# The pitch channel on CAN (firmware/can/snake_pitch.dbc, beside snake.dbc):
# the C encoder/decoder through a -fPIC shared build of both libraries.
FW3D_SO := $(BUILD)/lib/libsnake3d.so
$(FW3D_SO): $(FW3D_HOST_OBJS) $(FW_HOST_OBJS)
	@mkdir -p $(@D)
	$(CC) -shared $^ -lm -o $@

.PHONY: test-can-pitch
test-can-pitch: $(FW3D_SO) $(VENV)/.stamp
	SNAKE3D_LIB=$(abspath $(FW3D_SO)) $(PY) -m pytest -q -p no:cacheprovider tests/system/test_can_pitch.py

TESTS += test-can-pitch
