# SPDX-License-Identifier: GPL-3.0-or-later
# tomodem: the two commands a newcomer needs.
#   make demo   install missing Debian packages, build, run the pipeline on the bundled sample
#   make test   install missing Debian packages, build, run every test (what .ci/run calls)
# Other targets: build, bench, fuzz, format, clean, help.

# Make exports every variable given on the command line to every recipe, expanded, so a value
# holding a Make reference ($(shell ...)) would run at the first recipe, before the pipelines
# check their parameters: such values are refused here, before anything runs.
$(foreach v,$(.VARIABLES),$(if $(filter command line,$(origin $(v))),$(if $(findstring $$,$(value \
  $(v))),$(error $(v) holds a '$$', which Make would expand and run: choose another value))))

BUILD_DIR ?= build
JOBS      ?= 2
CMAKE_FLAGS ?=
MAKEFLAGS += --no-print-directory

PREFIX    ?= /usr/local
FUZZ_SECONDS ?= 300
.PHONY: all deps configure build test demo bench fuzz install format clean help

all: build

## deps      : install the missing Debian 12 packages (idempotent)
deps:
	@bash scripts/install-deps.sh

## configure : configure the Release build in $(BUILD_DIR)/
configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null
	@echo "configured $(BUILD_DIR)/ (Release)"

## build     : build every tool, test and benchmark
build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

## test      : build and run every test through ctest
test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

## demo      : build and run the main pipeline on sample_data/
demo: build
	@$(MAKE) --no-print-directory -f pipelines/demo.mk BIN=$(abspath $(BUILD_DIR))/bin

.PHONY: concrete
## concrete  : build and run the whole pipeline on your own scan (docs/own-scan.md):
##             make concrete SCAN=<scan> [VOXEL_SIZE=<m>] [ROI=x0:x1,y0:y1,z0:z1] [BINNING=<b>]
##             [ROI_MM=x0:x1,y0:y1,z0:z1 in mm] [REMOVE_RINGS=yes]
##             [OUT=<dir>, default out/concrete] [any pipelines/concrete.mk parameter]
concrete: build
	$(if $(value SCAN),,$(error make concrete needs SCAN=<your scan> (docs/own-scan.md); `make demo` \
	  runs the bundled sample))
	@$(MAKE) --no-print-directory -f pipelines/concrete.mk BIN=$(abspath $(BUILD_DIR))/bin

.PHONY: campaign
## campaign  : build, calibrate the mortar, the rock and the interface from their targets, then
##             run the concrete campaign with them (docs/calibration.md, "Campaign"); the
##             bundled sample unless SCAN=
##             [OUT=<dir>, default out/campaign] [any pipelines/campaign.mk parameter]
campaign: build
	@$(MAKE) --no-print-directory -f pipelines/campaign.mk BIN=$(abspath $(BUILD_DIR))/bin

## bench     : build and run every benchmark in $(BUILD_DIR)/bench/ (figures on stdout)
bench: build
	@set -e; for b in $(BUILD_DIR)/bench/*; do \
	  [ -f "$$b" ] && [ -x "$$b" ] || continue; echo "== $$(basename $$b)"; "$$b"; done

## fuzz      : build the libFuzzer harnesses of tests/fuzz/ (clang, ASan, UBSan) in
##             $(BUILD_DIR)/fuzz/ and run each for FUZZ_SECONDS (300); `make test` runs each
##             briefly. A failing input is kept in $(BUILD_DIR)/fuzz/artifacts/<reader>/
fuzz: deps
	@JOBS=$(JOBS) scripts/fuzz build $(BUILD_DIR)/fuzz
	@set -e; for h in $(BUILD_DIR)/fuzz/bin/fuzz_*; do \
	  echo "== $$(basename $$h) ($(FUZZ_SECONDS) s)"; \
	  scripts/fuzz run $(BUILD_DIR)/fuzz $${h##*/fuzz_} $(FUZZ_SECONDS); done

.PHONY: segmentation-report
## segmentation-report : segmentation accuracy against run time on 256^3 phantoms (CSV, plot,
##                       summary of the targets in $(BUILD_DIR)/segmentation-report/)
segmentation-report: build
	@$(MAKE) -f pipelines/segmentation-report.mk BIN=$(abspath $(BUILD_DIR))/bin \
	  OUT=$(abspath $(BUILD_DIR))/segmentation-report

.PHONY: report
## report    : error of E, Poisson's ratio and peak stress against dem-run time over spheres,
##             strain rate and time-step factor (CSV, log-log plot, report.md in out/report/)
report: build
	@$(MAKE) --no-print-directory -j $(JOBS) -f pipelines/report.mk BIN=$(abspath $(BUILD_DIR))/bin

## install   : build, then install tools, pipelines, docs and man pages under $(PREFIX)
##             (packagers: CMAKE_FLAGS="-DTOMODEM_NATIVE=OFF -DBUILD_TESTING=OFF", DESTDIR)
install: build
	@cmake --install $(BUILD_DIR) --prefix $(PREFIX)

## format    : clang-format every C++ source in place
format:
	@git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

## clean     : remove the build directory
clean:
	rm -rf $(BUILD_DIR)

## help      : this list
help:
	@sed -n 's/^## //p' $(MAKEFILE_LIST)
