# The front door: `make demo` and `make test` (see README.md). Every target
# installs what is missing first, so each works on a fresh Debian 12 machine.
SHELL := /bin/bash
# Debian's python3 (the one that sees rospy) must win over any other on PATH.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export PYTHONDONTWRITEBYTECODE := 1

ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
WS := $(ROOT)/catkin_ws
CATKIN_ARGS := -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=Release

.PHONY: deps build test demo bench bench-accuracy lint clean

deps:
	@$(ROOT)/tools/install-deps

build: deps
	@$(ROOT)/tools/link-workspace
	cd $(WS) && catkin_make $(CATKIN_ARGS)

test: build
	@$(ROOT)/tools/run-tests

demo: build
	@$(ROOT)/tools/demo

bench: build
	@$(ROOT)/bench/run

bench-accuracy: build
	@$(ROOT)/bench/accuracy

lint: deps
	catkin_lint --strict -W2 $(ROOT)

clean:
	rm -rf $(WS)
