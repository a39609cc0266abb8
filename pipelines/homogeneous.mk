# SPDX-License-Identifier: GPL-3.0-or-later
# pipelines/homogeneous.mk: the stages shared by mortar.mk and rock.mk, a one-material specimen
# (the untagged packing itself) through the tests, curves and figures.
include $(dir $(lastword $(MAKEFILE_LIST)))packing.mk

.PHONY: all
.DEFAULT_GOAL := all

SPECIMEN := $(PACKING)
MATERIALS_AGGREGATE :=
MATERIALS_INTERFACE :=
include $(PIPELINES)/tests.mk
RESULTS_DIR := $(TESTS_DIR)
include $(PIPELINES)/curves.mk

## Targets:
##   all         every stage, up to the curves and figures (default)
all: $(TESTS_OUTPUTS) $(CURVES_OUTPUTS) $(FIGURES_OUTPUTS)
