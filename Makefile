# perceptive_mpc: `make demo`, `make test`, `make bench`. Release by default.
SHELL := /bin/bash
.DEFAULT_GOAL := demo

# catkin needs Debian's python3 (catkin_pkg, empy); a pyenv shim earlier in PATH would shadow it.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export PYTHONNOUSERSITE := 1
JOBS ?= 2
# colcon's make gets its own -j (the outer make's jobserver is not passed through colcon).
COLCON := env -u MAKEFLAGS -u MFLAGS MAKEFLAGS=-j$(JOBS) colcon
export CCACHE_DIR ?= $(HOME)/.cache/perceptive_mpc/ccache

BUILD_TYPE ?= Release
PMPC_CACHE_DIR ?= $(HOME)/.cache/perceptive_mpc
ROBOT_DATA_DIR := $(PMPC_CACHE_DIR)/example-robot-data-6.0.0
PMPC := install/perceptive_mpc/lib/perceptive_mpc/pmpc
COLCON_CMAKE_ARGS := -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DPYTHON_EXECUTABLE=/usr/bin/python3 \
	-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCATKIN_ENABLE_TESTING=ON \
	-DPMPC_ROBOT_DATA_DIR=$(ROBOT_DATA_DIR)

.PHONY: setup build demo test bench format clean

setup:
	PMPC_CACHE_DIR=$(PMPC_CACHE_DIR) scripts/setup.sh

build: setup
	$(COLCON) build --event-handlers console_cohesion+ --cmake-args $(COLCON_CMAKE_ARGS)

# ANYmal C on the stepping stones (rviz when DISPLAY is set, else headless lockstep); ends with a
# summary (distance, steps, missteps, MPC timing). DEMO_DURATION [s of sim time], DEMO_SEED.
demo: build
	PMPC_CACHE_DIR=$(PMPC_CACHE_DIR) scripts/demo.sh

test: build
	rm -rf build/perceptive_mpc/test_results
	$(COLCON) test --event-handlers console_cohesion+ --return-code-on-test-failure || true
	@$(COLCON) test-result --all > /dev/null || true
	@scripts/test_summary.py build/perceptive_mpc/test_results

bench: build
	$(PMPC) bench model
	@for b in qp mpc wbc sim sdf perception; do \
	  if $(PMPC) help bench $$b > /dev/null 2>&1; then $(PMPC) bench $$b; fi; \
	done

# Every closed-loop scenario (`pmpc scenario NAME`, issue 9; the seeded terrains for each of
# SCENARIO_SEEDS) and the flat scenario with every other gait (pace, dynamic_walk, static_walk,
# flying_trot, gallop), as one table (pass/fell, distance, steps, missteps, MPC timing) headed by
# the commit. Long (about 1.5 h on 2 loaded cores); JSON lines in scenarios.jsonl.
SCENARIO_SEEDS ?= 0 1 2
.PHONY: scenarios
scenarios: build
	@scripts/scenario_table.py --pmpc $(PMPC) --seeds $(SCENARIO_SEEDS)

format:
	find include src ocs2_core perception wbc sim_ode test -name '*.h' -o -name '*.cpp' 2>/dev/null \
	  | xargs -r clang-format -i

clean:
	rm -rf build install log
