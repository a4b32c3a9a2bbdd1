# SPDX-License-Identifier: MIT
# The robot model: planar snake model (1) and its integrators, host_sim/model/,
# built once per configuration:
#   $(BUILD)/host/libsnakemodel.a   -O2 archive (snakesim, bench/)
#   $(BUILD)/lib/libsnakemodel.so   -fPIC shared library (pytest cross-validation
#                                   through ctypes, SNAKE_MODEL_LIB)
#   sanitized objects               for the Unity tests
#
#   make test-sim-model   Unity tests (tests/host_sim/test_model.c, test_world.c) under
#                         ASan+UBSan, the no-heap symbol check, then the pytest
#                         cross-validation against the numpy twin (via the .so)
#   make bench-model      speed of the C model vs N and vs numpy (-O2)
#   make bench-contact    cost of obstacle contacts vs flat ground (docs/obstacles.md)
#   make model-study      step-size / friction-eps / gain studies (README figures)
#   make sim-model-lib    the model's .so and archive only

MODEL_DIR      := host_sim/model
MODEL_SRCS     := $(sort $(wildcard $(MODEL_DIR)/*.c))
MODEL_HDRS     := $(wildcard $(MODEL_DIR)/*.h) firmware/include/snake/status.h
MODEL_INC      := -I$(MODEL_DIR) $(FW_INC)
MODEL_OBJ_DIR  := $(BUILD)/host/model
MODEL_OBJS     := $(patsubst $(MODEL_DIR)/%.c,$(MODEL_OBJ_DIR)/%.o,$(MODEL_SRCS))
MODEL_PIC_OBJS := $(patsubst $(MODEL_DIR)/%.c,$(MODEL_OBJ_DIR)/pic/%.o,$(MODEL_SRCS))
MODEL_SAN_OBJS := $(patsubst $(MODEL_DIR)/%.c,$(MODEL_OBJ_DIR)/san/%.o,$(MODEL_SRCS))
MODEL_LIB_A    := $(BUILD)/host/libsnakemodel.a
SIM_MODEL_LIB  := $(BUILD)/lib/libsnakemodel.so

# The stand-in serpenoid + PD load of the model tests, benchmark and study.
MODEL_DEMO_SRCS := bench/model/model_demo.c
MODEL_DEMO_HDRS := bench/model/model_demo.h

SIM_MODEL_TEST  := $(BUILD)/host/tests/host_sim/test_model
SIM_WORLD_TEST  := $(BUILD)/host/tests/host_sim/test_world
SIM_MODEL_BENCH := $(BUILD)/host/bench/bench_model
SIM_MODEL_STUDY := $(BUILD)/host/bench/model_study
SIM_CONTACT_BENCH := $(BUILD)/host/bench/bench_contact

$(MODEL_OBJ_DIR)/%.o: $(MODEL_DIR)/%.c $(MODEL_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(OPT) $(MODEL_INC) -c $< -o $@

$(MODEL_OBJ_DIR)/pic/%.o: $(MODEL_DIR)/%.c $(MODEL_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(OPT) -fPIC $(MODEL_INC) -c $< -o $@

$(MODEL_OBJ_DIR)/san/%.o: $(MODEL_DIR)/%.c $(MODEL_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CSTD) -O1 -g $(SANITIZE) $(MODEL_INC) -c $< -o $@

$(MODEL_LIB_A): $(MODEL_OBJS)
	@mkdir -p $(@D)
	rm -f $@
	ar rcs $@ $^

# The .so keeps the ABI pytest loads: the model, the integrator and the demo load.
$(SIM_MODEL_LIB): $(MODEL_PIC_OBJS) $(MODEL_DEMO_SRCS) $(MODEL_DEMO_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CSTD) $(OPT) -fPIC -shared $(MODEL_INC) -Ibench/model $(MODEL_PIC_OBJS) $(MODEL_DEMO_SRCS) -lm -o $@

$(SIM_MODEL_TEST): tests/host_sim/test_model.c $(MODEL_SAN_OBJS) $(MODEL_DEMO_SRCS) $(MODEL_DEMO_HDRS) $(UNITY_SRC)
	@mkdir -p $(@D)
	$(CC) $(CSTD) -O1 -g $(SANITIZE) $(UNITY_DEFS) $(UNITY_INC) $(MODEL_INC) -Ibench/model \
	    tests/host_sim/test_model.c $(MODEL_SAN_OBJS) $(MODEL_DEMO_SRCS) $(UNITY_SRC) -lm -o $@

$(SIM_WORLD_TEST): tests/host_sim/test_world.c $(MODEL_SAN_OBJS) $(UNITY_SRC)
	@mkdir -p $(@D)
	$(CC) $(CSTD) -O1 -g $(SANITIZE) $(UNITY_DEFS) $(UNITY_INC) $(MODEL_INC) \
	    tests/host_sim/test_world.c $(MODEL_SAN_OBJS) $(UNITY_SRC) -lm -o $@

$(SIM_MODEL_BENCH) $(SIM_MODEL_STUDY) $(SIM_CONTACT_BENCH): $(BUILD)/host/bench/%: bench/model/%.c $(MODEL_LIB_A) $(MODEL_DEMO_SRCS) $(MODEL_DEMO_HDRS)
	@mkdir -p $(@D)
	$(CC) $(CSTD) -O2 $(MODEL_INC) -Ibench/model $< $(MODEL_DEMO_SRCS) $(MODEL_LIB_A) -lm -o $@

.PHONY: test-sim-model bench-model bench-contact model-study sim-model-lib
sim-model-lib: $(SIM_MODEL_LIB) $(MODEL_LIB_A)

test-sim-model: $(SIM_MODEL_TEST) $(SIM_WORLD_TEST) $(SIM_MODEL_LIB) $(MODEL_LIB_A) $(VENV)/.stamp
	$(SIM_MODEL_TEST)
	$(SIM_WORLD_TEST)
	@bad=$$( (nm -D --undefined-only $(SIM_MODEL_LIB); nm -u $(MODEL_LIB_A)) | grep -E '\b(malloc|calloc|realloc|free)\b' || true); \
	if [ -n "$$bad" ]; then echo "the model references the heap:"; echo "$$bad"; exit 1; fi; \
	echo "test-sim-model: the model library (.a and .so) references no malloc/calloc/realloc/free"
	SNAKE_MODEL_LIB=$(abspath $(SIM_MODEL_LIB)) $(PY) -m pytest -q -p no:cacheprovider \
	    $(sort $(wildcard tests/host_sim/test_model_*.py))

bench-model: $(SIM_MODEL_BENCH) $(VENV)/.stamp
	$(PY) bench/model/bench_model.py --c-bench $(SIM_MODEL_BENCH)

# Obstacle contact cost: flat vs 0 / 100 / 10^4 pegs at N = 10 and 50
# (bench/model/bench_contact.c; goal <= 1.5x flat at 10^4 pegs).
bench-contact: $(SIM_CONTACT_BENCH)
	$(SIM_CONTACT_BENCH)

model-study: $(SIM_MODEL_STUDY)
	$(SIM_MODEL_STUDY)

TESTS   += test-sim-model
BENCHES += bench-model bench-contact
