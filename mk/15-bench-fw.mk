# Controller cost per tick on the host, its instruction count (callgrind), and
# the state's size for the default build and a 20-link build.
BENCH_FW      := $(BUILD)/host/bench/bench_fw
BENCH_FW_N20  := $(BUILD)/host/bench/bench_fw_n20

$(BENCH_FW): tests/bench/bench_fw.c $(FW_SRCS) $(wildcard firmware/include/snake/*.h) firmware/src/fw_internal.h
	@mkdir -p $(@D)
	$(CC) $(CSTD) -O2 $(FW_INC) $< $(FW_SRCS) -lm -o $@

$(BENCH_FW_N20): tests/bench/bench_fw.c $(FW_SRCS) $(wildcard firmware/include/snake/*.h) firmware/src/fw_internal.h
	@mkdir -p $(@D)
	$(CC) $(CSTD) -O2 -DSNAKE_MAX_LINKS=20 -DSNAKE_CURVE_CAPACITY=32 $(FW_INC) $< $(FW_SRCS) -lm -o $@

.PHONY: bench-fw
bench-fw: $(BENCH_FW) $(BENCH_FW_N20)
	@echo "== bench-fw: controller tick (host, -O2)"
	@$(BENCH_FW) time
	@echo "== bench-fw: instructions per tick (callgrind, measured ticks only, after warm-up)"
	@for n in 10 20 50; do \
	    valgrind --tool=callgrind --callgrind-out-file=$(BUILD)/host/bench/cg.$$n.out \
	        --toggle-collect=bench_ticks $(BENCH_FW) count $$n 2000 >/dev/null 2>&1 || exit 1; \
	    ir=$$(callgrind_annotate $(BUILD)/host/bench/cg.$$n.out 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",","",$$1); print $$1}'); \
	    echo "N = $$n: $$ir instructions for 2000 ticks = $$((ir / 2000)) per tick"; \
	done
	@echo "== bench-fw: controller state"
	@$(BENCH_FW) size
	@$(BENCH_FW_N20) size
	@echo "goal: <= 4096 bytes for N = 20 with its ring buffer"

BENCHES += bench-fw
