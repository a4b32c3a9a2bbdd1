# SPDX-License-Identifier: MIT
# The 24-hour soak, compressed: snakesim's closed loop (its run
# loop, host_sim/snakesim/run.c) for a day of 100 Hz control ticks per
# scenario, lateral undulation with a heading schedule that keeps turning and
# concertina; checks no refused tick, no non-finite value, heading tracked,
# curve values bounded, resident memory flat (tests/system/soak/soak.c).
#
#   make soak        8.64e6 ticks (24 h) per scenario; figures in docs/soak.md
#   make test-soak   1e6 ticks per scenario (in make test)

SOAK     := $(BUILD)/host/tests/system/soak
SOAK_OUT := $(BUILD)/soak

$(SOAK): tests/system/soak/soak.c $(SNAKESIM_LIB) $(MODEL_LIB_A) $(FWBUS_HOST_LIB) $(FWENV_HOST_LIB) $(FW_HOST_LIB) $(SNAKESIM_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(SNAKESIM_DEFS) $(OPT) $(SNAKESIM_INC) $< $(SNAKESIM_LIB) $(MODEL_LIB_A) $(FWBUS_HOST_LIB) $(FWENV_HOST_LIB) $(FW_HOST_LIB) \
	    -lm -o $@

.PHONY: soak test-soak
soak: $(SOAK)
	@mkdir -p $(SOAK_OUT)
	$(SOAK) --ticks 8640000 > $(SOAK_OUT)/soak-24h.md; st=$$?; cat $(SOAK_OUT)/soak-24h.md; exit $$st

test-soak: $(SOAK)
	@mkdir -p $(SOAK_OUT)
	$(SOAK) --ticks 1000000 > $(SOAK_OUT)/soak-1e6.md; st=$$?; cat $(SOAK_OUT)/soak-1e6.md; exit $$st

TESTS += test-soak
