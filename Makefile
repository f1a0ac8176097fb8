# The two commands a user needs (both set up whatever is missing first):
#   make run    set up, then run the main job on its default case
#   make test   set up, then run every test (CTest and pytest) with one summary
SHELL := /bin/bash
BUILD_DIR ?= $(CURDIR)/build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
export BUILD_DIR JOBS

.PHONY: setup run test clean

setup:
	@bash cmake/setup.sh

run: setup
	@bash cmake/run_main.sh

test: setup
	@bash tests/run_all.sh

clean:
	rm -rf $(BUILD_DIR)/plugin
