# pipelines/homogeneous.mk: the stages shared by mortar.mk and rock.mk, a one-material specimen
# (the untagged packing itself) through the tests, curves and figures.
include $(dir $(lastword $(MAKEFILE_LIST)))packing.mk

.PHONY: all status
.DEFAULT_GOAL := all

SPECIMEN := $(PACKING)
MATERIALS_AGGREGATE :=
MATERIALS_INTERFACE :=
include $(PIPELINES)/tests.mk
RESULTS_DIR := $(TESTS_DIR)
include $(PIPELINES)/curves.mk

TESTS_OK  := $(and $(PACKING_OK),$(wildcard $(BIN)/dem-run))
CURVES_OK := $(and $(TESTS_OK),$(wildcard $(BIN)/extract-curves))
MISSING   := $(strip $(foreach t,mesh-cube pack-spheres dem-run extract-curves,$(if $(wildcard $(BIN)/$(t)),,$(t))))

## Targets:
##   all         every stage whose tool is built (default)
all: $(if $(CURVES_OK),$(CURVES_OUTPUTS) $(FIGURES_OUTPUTS),$(if $(TESTS_OK),$(TESTS_OUTPUTS),\
  $(if $(PACKING_OK),$(PACKING))))
##   status      which stages can run with the tools in BIN
status:
	@echo "tools not built yet: $(or $(MISSING),none)"
