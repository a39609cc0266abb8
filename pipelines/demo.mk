# pipelines/demo.mk: `make demo` runs the concrete pipeline on the bundled sample
# (sample_data/scan, a 128^3 phantom scan with 0.25 mm voxels) at a size that finishes in a few
# minutes on two cores, then prints where the figures are. Called from the repository root as
#   make -f pipelines/demo.mk BIN=<abs build>/bin
# Every concrete.mk parameter can still be overridden on the command line.

OUT  ?= out/demo
include $(dir $(lastword $(MAKEFILE_LIST)))concrete.mk

.DEFAULT_GOAL := demo
.PHONY: demo
##   demo        the pipeline on sample_data/ at demo size; prints where the results are
demo: all
	@echo "demo: scan $(SCAN)"
	@echo "demo: stages run: $(or $(AVAILABLE),none yet)"
	@$(if $(MISSING),echo "demo: stages whose tool is not built yet: $(MISSING)",true)
	@$(if $(wildcard $(FIGURES_DIR)/*.png),echo "demo: figures in $(abspath $(FIGURES_DIR))/:" \
	  $(notdir $(wildcard $(FIGURES_DIR)/*.png)),echo "demo: no figures yet (they need dem-run)")
