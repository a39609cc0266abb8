# SPDX-License-Identifier: GPL-3.0-or-later
# pipelines/demo.mk: `make demo` runs the concrete pipeline on the bundled sample
# (sample_data/scan, a 128^3 phantom scan with 0.25 mm voxels) at a size that finishes in a few
# minutes on two cores, then prints where the figures are. Called from the repository root as
#   make -f pipelines/demo.mk BIN=<abs build>/bin
# Every concrete.mk parameter can still be overridden on the command line.
#
# Demo size: 1000 spheres in a 16 mm cube; uniaxial tests at 0.25 /s (compression) and
# 0.1 /s (tension), slow enough for the unbalanced force guard; triaxial tests at 10 /s, each
# run to its limit state (a peak and the contractancy-dilatancy transition, at 3.7 to 4.4 %
# axial strain); a 1.6 ms hydrostatic ramp to 650 MPa; uc and tx650 again with a weakened
# mortar. About 2.5 minutes on two cores, most of it dem-run. The strengths are those of the illustrative parameters (pipelines/materials/),
# not calibrated ones: `make report` shows how the error falls with slower loading, more
# spheres and a smaller time step.
OUT          ?= out/demo
SPHERES      ?= 1000
CUBE_EDGE    ?= 0.016
STRAIN_RATE  ?= 10
STRAIN_RATE_uc ?= 0.25
STRAIN_RATE_ut ?= 0.1
PRESSURE_RATE ?= 4e11
STOP_STRAIN_uc ?= 0.004
STOP_STRAIN_ut ?= 0.001
# The triaxial tests end at their limit state (LIMIT_STATE, tests.mk), this being the cap.
$(foreach n,50 100 200 400 650,$(eval STOP_STRAIN_tx$(n) ?= $(shell awk 'BEGIN { print 0.05 + $(n) / 2e4 }')))
HISTORY_INTERVAL ?= 20
# The paper's finding that at high confinement the limit state depends little on the mortar's
# strength: uc and tx650 again with the mortar's T and C0 halved (06-weakened-mortar/).
WEAKENED_MORTAR ?= yes
# What a test does not reach, extract-curves says: a triaxial test that reaches its cap before
# its limit state has a lower-bound strength and may have no contractancy-dilatancy transition;
# the uniaxial tests end at half their peak, before any residual strength. Those warnings are
# kept in <target>.warnings and summed up in one line at the end; any other warning is printed
# there in full.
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
	@$(if $(wildcard $(FIGURES_DIR)/limit-states.csv),sed -n 's/^# finding: /demo: finding: /p' \
	  $(FIGURES_DIR)/limit-states.csv,true)
	@find $(OUT) -name '*.warnings' -exec cat {} + | sort -u > $(OUT)/warnings.txt
	@expected=$$(grep -cE $(call shell_quote,$(DEMO_EXPECTED_WARNINGS)) $(OUT)/warnings.txt || true); \
	  [ "$$expected" -eq 0 ] || echo "demo: $$expected expected warnings about what its tests" \
	    "do not reach (residual strengths; limit states beyond a cap, as lower bounds)," \
	    "listed in $(abspath $(OUT))/warnings.txt"; \
	  grep -vE $(call shell_quote,$(DEMO_EXPECTED_WARNINGS)) $(OUT)/warnings.txt \
	    | sed 's/^/demo: not expected: /' >&2 || true
