# SPDX-License-Identifier: MIT
# Studies at scale (docs/studies.md): sweeps described by the TOML files in
# studies/, run on Dask by snaketools study, tuned with Optuna by snaketools tune.
#
#   make study STUDY=studies/smoke.toml   run one study (STUDY_ARGS: more options,
#                      e.g. --scheduler tcp://HOST:PORT); report in build/study/NAME/
#   make test-study    pytest: a real scheduler and two workers on the loopback
#                      interface, the LocalCluster, a killed worker, resume, failed
#                      rows, bad files, a tiny tune (tests/tools/test_study*.py)
#   make bench-study   runs per second with 1 and 2 workers, overhead per run
#                      against a bare subprocess loop (docs/benchmarks.md)
#   make bus-sweep-study  the bus loss/latency table (studies/bus-sweep.toml)
#
# Only these targets need the study group's packages (dask, optuna, rich):
# $(VENV)/.stamp-study (mk/00-python.mk), so nothing else waits for them.

STUDY       ?= studies/smoke.toml
STUDY_ARGS  ?=
STUDY_OUT   := $(BUILD)/study

.PHONY: study test-study bench-study bus-sweep-study
study: $(VENV)/.stamp-study $(SNAKESIM)
	$(SNAKETOOLS) study $(STUDY) --bin-dir $(dir $(SNAKESIM)) $(STUDY_ARGS)

test-study: $(VENV)/.stamp-study $(SNAKESIM)
	SNAKESIM=$(abspath $(SNAKESIM)) MPLBACKEND=Agg $(PY) -m pytest -q -p no:cacheprovider \
	    tests/tools/test_study.py tests/tools/test_study_tune.py

bench-study: $(VENV)/.stamp-study $(SNAKESIM)
	$(PY) -m snaketools.study.bench --snakesim $(SNAKESIM) --out $(STUDY_OUT)/bench

bus-sweep-study: $(VENV)/.stamp-study $(SNAKESIM)
	$(SNAKETOOLS) study studies/bus-sweep.toml --bin-dir $(dir $(SNAKESIM)) $(STUDY_ARGS)

TESTS   += test-study
BENCHES += bench-study
