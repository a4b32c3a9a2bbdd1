# SPDX-License-Identifier: MIT
# Controller cost per tick on the host, its instruction count (callgrind), and
# the state's size for the default build and a 20-link build.
#
#   make bench-fw   those figures (in make bench)
#
# bench/firmware/bench_fw.c links the -O2 library (mk/10-firmware.mk). The 20-link
# build needs the library compiled for SNAKE_MAX_LINKS=20 (a configuration of
# its own, once): build/host/n20/.
BENCH_DIR     := $(BUILD)/host/bench
BENCH_FW      := $(BENCH_DIR)/bench_fw
BENCH_FW_N20  := $(BENCH_DIR)/bench_fw_n20
FW_N20_DEFS   := -DSNAKE_MAX_LINKS=20 -DSNAKE_CURVE_CAPACITY=32
FW_N20_DIR    := $(BUILD)/host/n20/firmware
FW_N20_OBJS   := $(patsubst firmware/src/%.c,$(FW_N20_DIR)/%.o,$(FW_SRCS))
FW_N20_LIB    := $(BUILD)/host/n20/libsnake.a

$(FW_N20_DIR)/%.o: firmware/src/%.c mk/15-bench-fw.mk
	@mkdir -p $(@D)
	$(CC) $(FW_CFLAGS) $(OPT) $(FW_N20_DEFS) -c $< -o $@

$(FW_N20_LIB): $(FW_N20_OBJS)
	@rm -f $@
	ar rcs $@ $^

$(BENCH_DIR)/bench_fw.o: bench/firmware/bench_fw.c mk/15-bench-fw.mk
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(OPT) $(FW_INC) -MMD -MP -c $< -o $@
$(BENCH_DIR)/bench_fw_n20.o: bench/firmware/bench_fw.c mk/15-bench-fw.mk
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(OPT) $(FW_N20_DEFS) $(FW_INC) -MMD -MP -c $< -o $@

$(BENCH_FW): $(BENCH_DIR)/bench_fw.o $(FW_HOST_LIB)
	$(CC) $^ -lm -o $@
$(BENCH_FW_N20): $(BENCH_DIR)/bench_fw_n20.o $(FW_N20_LIB)
	$(CC) $^ -lm -o $@

-include $(FW_N20_OBJS:.o=.d) $(BENCH_DIR)/bench_fw.d $(BENCH_DIR)/bench_fw_n20.d

.PHONY: bench-fw
bench-fw: $(BENCH_FW) $(BENCH_FW_N20)
	@echo "== bench-fw: controller tick (host, -O2)"
	@$(BENCH_FW) time
	@echo "== bench-fw: instructions per tick (callgrind, measured ticks only, after warm-up)"
	@for n in 10 20 50; do \
	    valgrind --tool=callgrind --callgrind-out-file=$(BENCH_DIR)/cg.$$n.out \
	        --toggle-collect=bench_ticks $(BENCH_FW) count $$n 2000 >/dev/null 2>&1 || exit 1; \
	    ir=$$(callgrind_annotate $(BENCH_DIR)/cg.$$n.out 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",","",$$1); print $$1}'); \
	    echo "N = $$n: $$ir instructions for 2000 ticks = $$((ir / 2000)) per tick"; \
	done
	@echo "== bench-fw: controller state"
	@$(BENCH_FW) size
	@$(BENCH_FW_N20) size
	@echo "goal: <= 4096 bytes for N = 20 with its ring buffer"

BENCHES += bench-fw
