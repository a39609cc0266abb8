# SPDX-License-Identifier: GPL-3.0-or-later
# pipelines/demo.mk: `make demo` runs the concrete pipeline on the bundled sample
# (sample_data/scan, a 128^3 phantom scan with 0.25 mm voxels) at a size that finishes in a few
# minutes on two cores, then prints where the figures are. Called from the repository root as
#   make -f pipelines/demo.mk BIN=<abs build>/bin
# Every concrete.mk parameter can still be overridden on the command line.
#
# Demo size: 1000 spheres in a 16 mm cube, fast loading (strain rates of 2 /s for the uniaxial
# tests and 10 /s for the triaxial ones, a 1.6 ms hydrostatic ramp to 650 MPa) and short
# triaxial tests: about 1.5 minutes of dem-run on two cores. The lateral walls then hold the
# confinement within 1 %, but the uniaxial peak comes after only about 140 wave transits (some
# 5 % high, docs/scene.md), so the demo's strengths are not converged values: `make report`
# shows how the error falls with slower loading, more spheres and a smaller time step.

OUT          ?= out/demo
SPHERES      ?= 1000
CUBE_EDGE    ?= 0.016
STRAIN_RATE  ?= 10
STRAIN_RATE_uc ?= 2
STRAIN_RATE_ut ?= 2
PRESSURE_RATE ?= 4e11
STOP_STRAIN_uc ?= 0.004
STOP_STRAIN_ut ?= 0.001
$(foreach n,50 100 200 400 650,$(eval STOP_STRAIN_tx$(n) ?= $(shell awk 'BEGIN { print 0.005 + $(n) / 4e4 }')))
HISTORY_INTERVAL ?= 20
# Short tests are what make the demo quick, and extract-curves says what they leave out: a
# triaxial test ends at its limit state if it reaches it within its short cap, else at the cap,
# before its peak and dilatancy (strengths are lower bounds, no contractancy-dilatancy
# transition); the uniaxial ones end soon after their peak (no residual strength). Those warnings are kept in <target>.warnings and summed up in one line at the end;
# any other warning is printed there in full.
TOOL_WARNINGS ?= keep
DEMO_EXPECTED_WARNINGS ?= no peak or plateau|no contractancy-dilatancy transition|residual \
  strength is not reached

DEMO_MK := $(lastword $(MAKEFILE_LIST))
include $(dir $(DEMO_MK))common.mk
include $(dir $(DEMO_MK))concrete.mk

.DEFAULT_GOAL := demo
.PHONY: demo
##   demo        the pipeline on sample_data/ at demo size; prints where the results are
demo: all
	@echo "demo: scan $(SCAN)"
	@echo "demo: figures in $(abspath $(FIGURES_DIR))/:" $(notdir $(wildcard $(FIGURES_DIR)/*.png))
	@$(if $(wildcard $(FIGURES_DIR)/limit-states.csv),echo "demo: limit states against \
	  confinement: $(abspath $(FIGURES_DIR))/limit-states.csv",true)
	@find $(OUT) -name '*.warnings' -exec cat {} + | sort -u > $(OUT)/warnings.txt
	@expected=$$(grep -cE $(call shell_quote,$(DEMO_EXPECTED_WARNINGS)) $(OUT)/warnings.txt || true); \
	  [ "$$expected" -eq 0 ] || echo "demo: $$expected expected warnings from its short tests" \
	    "(triaxial strengths are lower bounds, no residual strength or dilatancy reached)," \
	    "listed in $(abspath $(OUT))/warnings.txt"; \
	  grep -vE $(call shell_quote,$(DEMO_EXPECTED_WARNINGS)) $(OUT)/warnings.txt \
	    | sed 's/^/demo: not expected: /' >&2 || true
