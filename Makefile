# The front door: `make demo` and `make test` (see README.md). Every target
# installs what is missing first, so each works on a fresh Debian 12 machine.
SHELL := /bin/bash
# Debian's python3 (the one that sees rospy) must win over any other on PATH.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export PYTHONDONTWRITEBYTECODE := 1

ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
WS := $(ROOT)/catkin_ws
CATKIN_ARGS := -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=Release

.PHONY: deps build test test-repeat test-loaded demo bench bench-accuracy bench-accuracy-live bench-stack soak lint clean

# How many runs test-repeat and test-loaded make (make test-repeat RUNS=20).
RUNS ?= 10
LOADED_RUNS ?= 5

deps:
	@$(ROOT)/tools/install-deps

build: deps
	@$(ROOT)/tools/link-workspace
	cd $(WS) && catkin_make $(CATKIN_ARGS)

test: build
	@$(ROOT)/tools/run-tests

# The suite RUNS times in a row, each failure listed with its run and test name.
test-repeat: build
	@$(ROOT)/tools/run-tests --repeat $(RUNS)

# The suite LOADED_RUNS times while two busy-loop processes keep both cores busy.
test-loaded: build
	@$(ROOT)/tools/run-tests --repeat $(LOADED_RUNS) --busy-cores 2

demo: build
	@$(ROOT)/tools/demo

bench: build
	@$(ROOT)/bench/run

# The wheelchair model against robot_localization's configuration over randomized held-out worlds, offline:
# ATE, GPS against no GPS, compass flags, Monte-Carlo NEES, the targets (ARGS="--runs 10" for fewer).
bench-accuracy: build
	@$(ROOT)/bench/accuracy $(ARGS)

# The same comparison through the live stack (simulator, drivers and nodes on a roscore), a few seeds.
bench-accuracy-live: build
	@$(ROOT)/bench/accuracy_live

# What the whole stack costs: each node's CPU and RSS in real time, IMU at 100 Hz and at 1 kHz.
bench-stack: build
	@$(ROOT)/bench/stack

# A benchmark, not a test: two simulated hours of the long outdoor route (bench/soak --help).
soak: build
	@$(ROOT)/bench/soak

lint: deps
	catkin_lint --strict -W2 $(ROOT)
	$(ROOT)/tools/check-style

clean:
	rm -rf $(WS)
