# Andabata workspace. On a fresh machine `make demo` and `make test` are the only two commands:
# every target does the set-up it needs.
SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c
WS := $(CURDIR)
PY := $(WS)/.venv/bin/python3
JOBS ?= 2
# OFF leaves the closed-loop mission rostests out of make test (make test-missions runs them alone).
MISSION_TESTS ?= ON
# ROS must reach its own XML-RPC servers even where the host name does not resolve.
export ROS_HOSTNAME ?= localhost
export ROS_MASTER_URI ?= http://localhost:11311
export PYTHONDONTWRITEBYTECODE := 1
# Tools with a `#!/usr/bin/env python3` shebang (roslaunch-check, rostest) must get the
# interpreter that sees rospy, not a pyenv one that may come first on PATH.
export PATH := $(WS)/.venv/bin:$(PATH)
ROS := source scripts/ros_env.sh
CATKIN = catkin_make -j$(JOBS) -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-Wall \
	-DPYTHON_EXECUTABLE=$(PY) -DPython3_EXECUTABLE=$(PY) -DCATKIN_ENABLE_TESTING=ON \
	-DANDABATA_MISSION_TESTS=$(MISSION_TESTS)

.PHONY: setup build install-check test test-missions demo bench bench-scale faults model lint clean

setup:
	scripts/setup.sh

build: setup
	$(ROS) && $(CATKIN)
	@# Debian 13: the first configure caches an empty PYTHONPATH for run_tests; configure once more.
	@if [ ! -f build/.reconfigured ]; then $(ROS) && $(CATKIN) --force-cmake >/dev/null && touch build/.reconfigured; fi

# The install space a user gets: catkin_make install into install/ (ignored by git), then
# scripts/install_check.sh with install/ and without devel/ in the environment (2-4 min).
install-check: build
	rm -rf install
	$(ROS) && $(CATKIN) install >build/install.log 2>&1 || { tail -n 40 build/install.log; exit 1; }
	scripts/install_check.sh $(PY)

test: build install-check
	rm -rf build/test_results
	$(ROS) && source devel/setup.bash && catkin_lint -q -W0 src
	$(ROS) && source devel/setup.bash && $(CATKIN) run_tests -j1 -l1
	$(ROS) && source devel/setup.bash && catkin_test_results --verbose build/test_results

# The closed-loop mission rostests (and the other rostests of andabata_bringup) alone.
test-missions: MISSION_TESTS = ON
test-missions: build
	rm -rf build/test_results/andabata_bringup
	$(ROS) && source devel/setup.bash && $(CATKIN) run_tests_andabata_bringup_rostest -j1
	$(ROS) && source devel/setup.bash && catkin_test_results build/test_results/andabata_bringup

demo: build
	$(ROS) && source devel/setup.bash && scripts/demo.sh

bench: build
	$(ROS) && source devel/setup.bash && scripts/bench.sh

# andabata_evaluate's scaling: the same missions on 1 and on 2 Dask workers (~10-20 min, so not
# in make bench; its JSON is merged into results/bench.json by the next make bench).
bench-scale: build
	mkdir -p results/bench
	$(ROS) && source devel/setup.bash && $(PY) src/andabata_evaluate/bench/scale.py \
		--out results/bench/eval_scale.json --missions $${BENCH_SCALE_MISSIONS:-4}

# Fault schedules of andabata_bringup/test/faults on a test seed (issue 15; ~5-10 min each, so
# not in make bench; results/bench/reliability.json is merged by the next make bench).
faults: build
	mkdir -p results/bench
	$(ROS) && source devel/setup.bash && $(PY) src/andabata_bringup/bench/faults.py \
		--out results/bench/reliability.json

# Retrains the traversability forest from the simulator (about 30 min): seeded worlds, recorded
# clouds of the C++ nodes levelled by the runtime odometry, ablation, sizing, metrics
# (src/andabata_perception/README.md).
model: build
	$(ROS) && source devel/setup.bash && $(PY) src/andabata_training/scripts/train_model.py all

lint:
	$(ROS) && catkin_lint -W1 src

clean:
	rm -rf build devel install results
