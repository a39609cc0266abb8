# pipelines/concrete.mk: from a CT scan of concrete to triaxial curves, one stage per folder.
#
#   make -f pipelines/concrete.mk [-j2] [SCAN=...] [OUT=...] [BIN=...] [PARAM=value ...]
#   make -f pipelines/concrete.mk help
#
# Stages (tools in $(BIN)), each writing one folder of $(OUT):
#   01-pores       segment-pores        02-aggregates  segment-aggregates
#   03-mesh        mesh-cube            04-packing     pack-spheres
#   05-specimen    tag-phases           06-tests/<t>   dem-run, one folder per test
#   07-curves/<t>  extract-curves       08-figures     one figure per test type, limit states
# Tests: uc (uniaxial compression), ut (uniaxial tension), hydro (hydrostatic) and tx<N>
# (triaxial at N MPa) for N in CONFINEMENTS. With -j, independent tests run in parallel.
# Each stage writes the parameters it runs with to <folder>/params (rewritten only when they
# change) and depends on it: a changed parameter reruns exactly the stages downstream of it.
# A stage whose tool is not built yet is skipped with everything after it (`make status`).

## Inputs and locations (override on the command line):
include $(dir $(lastword $(MAKEFILE_LIST)))common.mk
##   SCAN=<path>        the CT scan: slice directory, .mhd or .vdb [sample_data/scan]
SCAN ?= $(ROOT)/sample_data/scan
##   OUT=<dir>          where every stage writes its folder        [out/concrete]
OUT  ?= out/concrete
##   CONFINEMENTS="..." triaxial confining pressures, MPa          [50 100 200 400 650]
CONFINEMENTS ?= 50 100 200 400 650
##   TESTS="..."        the tests to run                           [uc ut hydro tx<each>]
TESTS ?= uc ut hydro $(addprefix tx,$(CONFINEMENTS))

.PHONY: all status
.DEFAULT_GOAL := all

# The stage chain, in order; a stage runs only when its tool and those of every earlier stage
# exist, so the pipeline runs (partly) while the suite is being built.
CHAIN_TOOLS := segment-pores segment-aggregates mesh-cube pack-spheres tag-phases dem-run \
               extract-curves
have_tool = $(wildcard $(BIN)/$(1))
available_prefix = $(if $(1),$(if $(call have_tool,$(firstword $(1))),$(firstword $(1)) \
                   $(call available_prefix,$(wordlist 2,999,$(1)))))
AVAILABLE := $(strip $(call available_prefix,$(CHAIN_TOOLS)))
MISSING   := $(filter-out $(AVAILABLE),$(CHAIN_TOOLS))
stage_available = $(filter $(1),$(AVAILABLE))

RESULTS_DIR := $(OUT)/06-tests
include $(PIPELINES)/curves.mk

# Final outputs of the stages that can run.
PIPELINE_OUTPUTS := $(if $(call stage_available,extract-curves),$(CURVES_OUTPUTS) $(FIGURES_OUTPUTS))

## Targets:
##   all         every stage whose tool is built (default)
all: $(PIPELINE_OUTPUTS)

##   status      which stages can run with the tools in BIN
status:
	@echo "stages whose tool is built: $(or $(AVAILABLE),none)"
	@echo "stages not available yet:   $(or $(MISSING),none)"
