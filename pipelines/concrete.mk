# pipelines/concrete.mk: from a CT scan of concrete to triaxial curves, one stage per folder.
#
#   make -f pipelines/concrete.mk [-j2] [SCAN=dir] [OUT=dir] [BIN=dir] [PARAM=value ...]
#   make -f pipelines/concrete.mk help
#
# Stages (tools in $(BIN)), each writing one folder of $(OUT):
#   01-pores       segment-pores       02-aggregates  segment-aggregates
#   03-mesh        mesh-cube           04-packing     pack-spheres
#   05-specimen    tag-phases          06-tests/<t>   dem-run, one folder per test
#   07-curves/<t>  extract-curves      08-figures     one figure per test type + limit states
# Each stage writes the parameters it runs with to <folder>/params, rewritten only when they
# change, and depends on it: changing a parameter (here, in the including file or on the
# command line) reruns exactly the stages that depend on it.
# Stages whose tool is not built yet are skipped, and `make status` says which.

SHELL := bash
.SHELLFLAGS := -eu -o pipefail -c
.DELETE_ON_ERROR:
.SECONDARY:
.SUFFIXES:
MAKEFLAGS += --no-builtin-rules

PIPELINES := $(patsubst %/,%,$(dir $(lastword $(MAKEFILE_LIST))))
ROOT      := $(abspath $(PIPELINES)/..)

## Inputs and locations (override on the command line):
##   BIN=<dir>      the tomodem executables              [build/bin]
BIN  ?= $(ROOT)/build/bin
##   SCAN=<path>    the CT scan (slice directory, .mhd or .vdb)    [sample_data/scan]
SCAN ?= $(ROOT)/sample_data/scan
##   OUT=<dir>      where every stage writes its folder  [out/concrete]
OUT  ?= out/concrete

.PHONY: all status help FORCE
.DEFAULT_GOAL := all

# The stage chain, in order; a stage runs only when its tool and those of every earlier stage
# exist, so the pipeline works (partially) while the suite is being built.
CHAIN_TOOLS := segment-pores segment-aggregates mesh-cube pack-spheres tag-phases dem-run \
               extract-curves
have_tool = $(wildcard $(BIN)/$(1))
# The longest prefix of CHAIN_TOOLS that exists in BIN.
available_prefix = $(if $(1),$(if $(call have_tool,$(firstword $(1))),$(firstword $(1)) \
                   $(call available_prefix,$(wordlist 2,999,$(1)))))
AVAILABLE := $(strip $(call available_prefix,$(CHAIN_TOOLS)))
MISSING   := $(filter-out $(AVAILABLE),$(CHAIN_TOOLS))

# Final outputs of each available stage; stage sections below append to it.
PIPELINE_OUTPUTS :=

# $(call write-params,FILE,WORDS): a rule keeping FILE equal to WORDS (one per line), touching
# it only when they change.
define write-params
$(1): FORCE
	@mkdir -p $$(@D)
	@printf '%s\n' $(2) > $$@.new
	@if cmp -s $$@.new $$@; then rm $$@.new; else mv $$@.new $$@; fi
endef

## Targets:
##   all        every stage whose tool is built (default)
##   status     which stages can run with the tools in BIN
status:
	@echo "tools in $(BIN): $(or $(AVAILABLE),none of the pipeline's)"
	@echo "stages not available yet: $(or $(MISSING),none)"

##   help       this list
help:
	@sed -n 's/^## \{0,1\}//p' $(MAKEFILE_LIST)

all: $(PIPELINE_OUTPUTS)
