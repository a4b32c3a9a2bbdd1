# SPDX-License-Identifier: MIT
# The docs' generated figures and their quoted commands (docs/README.md,
# "Generated figures" and "Quoted commands").
#
#   make docs               rewrite every generated block of README.md and docs/*.md
#                           from this build (tools/scripts/docs_generated.py --write)
#   make test-docs          (in make test) fail, with a unified diff naming the file
#                           and the block, when a committed block differs from what
#                           this build prints
#   make test-doc-commands  (in make test) every command the docs quote exists and
#                           takes the options quoted; simulator lines run for 2 s
#                           (tools/scripts/docs_commands.py)
#   make docs-list          every generated block: FILE:LINE: COMMAND
#
# The blocks' commands, one table each (tools/scripts/docs_figures.py):
#   make docs-m4f-budget    the M4F budgets against their goals (test-target-budget's report)
#   make docs-m4f-flash     flash and RAM of each firmware archive on the M4F
#   make docs-m4f-report    the demo image's parts, the state, instructions per tick
#   make docs-target-frames the host-vs-target frames comparison (test-target-frames)
#   make docs-fwenv-tick    the adaptive generator's tick on the M4F (test-fwenv-budget)
#   make docs-fwpose-tick   the pose estimator's update on the M4F (test-fwpose-budget)
#   make docs-fw3d-stack    the 3-D tick's static stack on the M4F
#   make docs-coverage      line and branch coverage per library (test-coverage)
#   make docs-coverage-named  the branches not reached, named with their reasons
#   make docs-soak          the soak's figures of test-soak, without timings
#   make docs-suites        the suites of make test
#   make docs-compare       shape curve against serpenoid (make compare's table)
#   make docs-ref-step      every scenario's largest reference step per tick (test-ref-step)
#   make docs-bus-budget    protocol 2's frames/s and bus load
#   make docs-host-tick     the host tick's instructions (callgrind) and state size
#
# A block is <!-- BEGIN GENERATED: COMMAND --> ... <!-- END GENERATED -->;
# its content is COMMAND's stdout. The commands below (docs-*) print one
# table each from what the build made. Quick ones build their inputs
# themselves; a figure a suite of make test measures slowly (QEMU, the
# soak, coverage) is read from the file that suite writes, and the suite is
# named in DOCS_SUITES, so make test measures it once and test-docs only
# reads it.

DOCS_MD      := README.md $(sort $(wildcard docs/*.md))
DOCS_GEN     := PYTHONPATH=tools $(PYTHON) tools/scripts/docs_generated.py
DOCS_FIG     := $(PYTHON) tools/scripts/docs_figures.py
# The suites whose output files the blocks read.
DOCS_SUITES  := test-target-budget test-target-frames test-fwenv-budget test-fwpose-budget \
                test-coverage test-soak test-ref-step
# What the quick blocks build.
DOCS_BUILT   := $(M4F_LIB) $(M4F_LIB_N20) $(M4F_LIB3D) $(M4F_LIBBUS) $(M4F_LIBENV) $(FW3D_TICK_ELF) \
                $(BENCH_FW) $(BENCH_FW_N20) $(SNAKESIM) $(SNAKECTL) $(SNAKESIM3D) $(VENV)/.stamp

.PHONY: docs test-docs docs-list test-doc-commands
docs: $(DOCS_SUITES) $(DOCS_BUILT)
	@$(DOCS_GEN) --write $(DOCS_MD)

# Inside make test (tools/scripts/run_suites.sh runs each suite in a make of
# its own, DOCS_SUITES before test-docs) the suites have just run: the runner
# sets DOCS_SUITES_DEP empty, so test-docs reads their files instead of
# running them again; a suite that failed left no file, and test-docs fails too.
DOCS_SUITES_DEP ?= $(DOCS_SUITES)
test-docs: $(DOCS_SUITES_DEP) $(DOCS_BUILT)
	@$(DOCS_GEN) --check $(DOCS_MD)

docs-list:
	@$(DOCS_GEN) --list $(DOCS_MD)

# The programs and console commands the docs quote.
test-doc-commands: $(SNAKESIM) $(SNAKECTL) $(SNAKESIM3D) $(VENV)/.stamp
	@$(PYTHON) tools/scripts/docs_commands.py $(DOCS_MD)

TESTS += test-docs test-doc-commands

# --- the blocks' commands ---
.PHONY: docs-m4f-flash docs-m4f-budget docs-m4f-report docs-fw3d-stack docs-compare docs-bus-budget docs-host-tick docs-target-frames docs-fwenv-tick docs-fwpose-tick docs-coverage docs-coverage-named docs-soak docs-suites docs-ref-step

# Flash and RAM of each firmware archive on the Cortex-M4F (docs/benchmarks.md).
docs-m4f-flash: $(DOCS_BUILT)
	@$(DOCS_FIG) flash --size $(M4F_SIZE) "planar, N = 20=$(M4F_LIB_N20)" \
	    "planar, default (N = 64)=$(M4F_LIB)" "3-D=$(M4F_LIB3D)" "bus nodes=$(M4F_LIBBUS)" \
	    "adaptive generator=$(M4F_LIBENV)"

# The M4F budgets against their goals, from test-target-budget's report.
docs-m4f-budget:
	@$(DOCS_FIG) budget $(M4F_DIR)/budget.txt

# The adaptive generator's tick on the M4F, from test-fwenv-budget's report.
docs-fwenv-tick:
	@$(DOCS_FIG) text $(M4F_DIR)/env_tick_budget.txt

# The pose estimator's update on the M4F, from test-fwpose-budget's report.
docs-fwpose-tick:
	@$(DOCS_FIG) text $(M4F_DIR)/pose_tick_budget.txt

# Coverage of each library, from test-coverage's gcovr summaries.
docs-coverage:
	@$(DOCS_FIG) coverage \
	    "planar=$(COV_DIR)/gate_planar.txt=$(COV_MIN_LINE)=$(COV_MIN_BRANCH)" \
	    "bus nodes=$(COV_DIR)/gate_bus.txt=$(COV_MIN_LINE_BUS)=$(COV_MIN_BRANCH_BUS)" \
	    "adaptive generator=$(COV_DIR)/gate_env.txt=$(COV_MIN_LINE_ENV)=$(COV_MIN_BRANCH_ENV)" \
	    "3-D=$(COV_DIR)/gate_3d.txt=$(COV_MIN_LINE_3D)=$(COV_MIN_BRANCH_3D)"

# The branches not reached, named with their reasons (tests/firmware/coverage_unreached.txt).
docs-coverage-named: $(VENV)/.stamp
	@$(SNAKETOOLS) fw-coverage --named $(COV_NAMED) --markdown

# The soak's figures of test-soak (10^6 ticks), without the machine's timings.
docs-soak:
	@$(DOCS_FIG) soak $(SOAK_OUT)/soak-1e6.md

# The suites of make test, in order, and the firmware's Unity programs.
docs-suites:
	@$(DOCS_FIG) suites --unity $(words $(FW_TEST_NAMES)) $(TESTS)

# The rest of that report: the linked image, the state, the instructions.
docs-m4f-report:
	@$(DOCS_FIG) section $(M4F_DIR)/budget.txt "Linked into the demo image"
	@echo
	@$(DOCS_FIG) section $(M4F_DIR)/budget.txt "Caller-owned state"
	@echo
	@$(DOCS_FIG) section $(M4F_DIR)/budget.txt "Instructions per control tick"

# The 3-D tick's static stack on the M4F (docs/sim3d.md), as test-fw3d-stack prints it.
docs-fw3d-stack: $(FW3D_TICK_ELF) $(VENV)/.stamp
	@echo '```'
	@$(MAKE) -s --no-print-directory test-fw3d-stack
	@echo '```'

# The shape curve against the serpenoid (docs/results.md): make compare's table.
docs-compare: $(SNAKESIM) $(VENV)/.stamp
	@$(MAKE) -s --no-print-directory compare > /dev/null
	@grep '^|' $(COMPARE_MD)

# Every scenario's largest joint-reference step per tick, both starts
# (docs/results.md), from test-ref-step's file.
docs-ref-step: $(VENV)/.stamp
	@$(SNAKETOOLS) ref-step --table-from $(REF_STEP_JSON)

# The bus budget of protocol 2 (docs/bus.md): snaketools.can.budget's figures.
docs-bus-budget: $(VENV)/.stamp
	@mkdir -p $(BUILD)/docs
	@$(PY) -m snaketools.can.budget --json $(BUILD)/docs/bus_budget.json > /dev/null
	@$(DOCS_FIG) bus-budget $(BUILD)/docs/bus_budget.json

# The controller on the host (docs/benchmarks.md): instructions per tick under
# callgrind (measured ticks only, after warm-up, as bench-fw counts them) and
# the state's size, default and 20-link builds.
docs-host-tick: $(BENCH_FW) $(BENCH_FW_N20)
	@mkdir -p $(BUILD)/docs
	@echo '| N | instructions per tick (callgrind, 2000 ticks) |'
	@echo '|---:|---:|'
	@for n in 10 20 50; do \
	    valgrind --tool=callgrind --callgrind-out-file=$(BUILD)/docs/cg.$$n.out \
	        --toggle-collect=bench_ticks $(BENCH_FW) count $$n 2000 >/dev/null 2>&1 || exit 1; \
	    ir=$$(callgrind_annotate $(BUILD)/docs/cg.$$n.out 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",","",$$1); print $$1}'); \
	    printf '| %s | %s |\n' $$n "$$(echo $$((ir / 2000)) | sed ':a;s/\B[0-9]\{3\}\>/,&/;ta')"; \
	done
	@echo
	@$(BENCH_FW) size | sed 's/^/- /'
	@$(BENCH_FW_N20) size | sed 's/^/- /'

# The host-vs-target frames comparison (docs/target.md), from test-target-frames.
docs-target-frames:
	@$(DOCS_FIG) text $(M4F_DIR)/frames_report.txt
