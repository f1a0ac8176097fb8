# The two commands a user needs (both set up whatever is missing first):
#   make run    set up, then run the main job on its default case
#   make test   set up, then run every test (CTest and pytest) with one summary
# and, apart from them, the data checks of the committed results under results/:
#   make check-results   make results, then run tests/results/ (tests/check_results.sh), one summary
SHELL := /bin/bash
BUILD_DIR ?= $(CURDIR)/build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
export BUILD_DIR JOBS

.PHONY: setup run test check-results reproduce results clean

setup:
	@bash cmake/setup.sh

run: setup
	@bash cmake/run_main.sh

test: setup
	@bash tests/run_all.sh

# the data checks of every committed result (re-read, re-run): tests/results/ and the tests marked
# results_data, on the files luding-analysis derive makes; not part of make test. It does not
# rewrite index.csv or the curves.csv.gz (make results does): the checks hold those to what comes back
check-results: setup
	@source $(BUILD_DIR)/env.sh && luding-analysis derive results --jobs $(JOBS)
	@bash tests/check_results.sh

# the paper's runs: make reproduce ARGS="fig2mu --jobs 2" (see inputs/reproduce.py --help)
reproduce: setup
	@source $(BUILD_DIR)/env.sh && python inputs/reproduce.py $(ARGS)

# the derived files of every kept run in results/ (curves, fits, g(r) pictures; git-ignored),
# results/index.csv and the studies' curves.csv.gz, made again from what the runs keep
results: setup
	@source $(BUILD_DIR)/env.sh && luding-analysis derive results --jobs $(JOBS) && python inputs/reproduce.py --index --curves

clean:
	rm -rf $(BUILD_DIR)/plugin
