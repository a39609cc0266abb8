# SPDX-License-Identifier: GPL-3.0-or-later
# pipelines/curves.mk: curves, limit states and figures from dem-run results.
#
#   make -f pipelines/curves.mk RESULTS_DIR=<dir> [OUT=<dir>] [BIN=<dir>] [PARAM=value ...]
#
# Reads <RESULTS_DIR>/<test>/result.h5 for every test in TESTS; a test's name gives its type:
#   uc  uniaxial compression     ut     uniaxial tension
#   hydro  hydrostatic           tx<N>  triaxial at N MPa (tx50, tx650, ...)
#   hydrocycle, oedo  loading paths (hydrostatic with an unloading cycle, oedometric)
# and writes
#   $(CURVES_DIR)/<test>/   curves.csv, limits.json, curves.{png,svg,gnu}   (one test)
#   $(FIGURES_DIR)/         <type>.{png,svg,gnu} (every test of a type on one figure),
#                           limit-states.csv/.json (against confinement),
#                           limit-states.{png,svg}, stress-paths.{png,svg,gnu} (q-p, every test
#                           but the paths), stages.csv (the paths' stages)
# concrete.mk includes it with RESULTS_DIR = its 06-tests folder; alone it draws results
# made by hand or elsewhere.

ifndef CURVES_MK_INCLUDED
CURVES_MK_INCLUDED := 1

## Curves and figures (curves.mk):
include $(dir $(lastword $(MAKEFILE_LIST)))common.mk
OUT ?= out/curves
.PHONY: curves figures
##   RESULTS_DIR=<dir>        where <test>/result.h5 are         [$(OUT)/06-tests]
RESULTS_DIR ?= $(OUT)/06-tests
##   TESTS="uc tx50 ..."      tests to draw                       [every <test>/result.h5 there]
TESTS ?= $(call order_tests,$(found_tests))
# A blank in a folder's name splits it into words that match no test: refused, never dropped.
found_tests = $(foreach r,$(wildcard $(RESULTS_DIR)/*/result.h5),\
  $(if $(filter $(RESULTS_DIR)/%/result.h5,$(r)),$(patsubst $(RESULTS_DIR)/%/result.h5,%,$(r)),\
  $(error $(RESULTS_DIR) holds a result folder whose name has a blank \
  $(open)near '$(r)'$(close): rename it)))
CURVES_DIR  ?= $(OUT)/07-curves
FIGURES_DIR ?= $(OUT)/08-figures
##   CURVES_FIT_RANGE=a:b     elastic fit, fractions of the peak q or stresses [0.1:0.4]
CURVES_FIT_RANGE ?= 0.1:0.4
##   CURVES_HYDRO_FIT_RANGE   bulk modulus fit of hydrostatic tests            [5MPa:40MPa]
CURVES_HYDRO_FIT_RANGE ?= 5MPa:40MPa
##   CURVES_STRESS=walls|internal                                              [walls]
CURVES_STRESS ?= walls
##   CURVES_STRAIN=gauges|platens  gauges: the specimen's middle; platens: wall positions [gauges]
CURVES_STRAIN ?= gauges
##   CURVES_SMOOTHING=N       Savitzky-Golay window, 0 = from the noise        [0]
CURVES_SMOOTHING ?= 0
##   EXPERIMENTAL_<type>=csv  measured curves overlaid on the <type> figure (docs/formats.md)
##                            <type>: uniaxial_compression uniaxial_tension hydrostatic triaxial
EXPERIMENTAL_uniaxial_compression ?=
EXPERIMENTAL_uniaxial_tension ?=
EXPERIMENTAL_hydrostatic ?=
EXPERIMENTAL_triaxial ?=

EXTRACT_CURVES := $(BIN)/extract-curves
$(call tool_rules,extract-curves)
##   FIGURE_CAPTION="..."     a line under every figure's title (concrete.mk: where the
##                            micro-parameters come from)                       [none]
FIGURE_CAPTION ?=
# The caption reaches the tools through a file of its own, rewritten only when it changes, with
# every character the shell or gnuplot would read inside quotes taken out.
CAPTION_FILE := $(FIGURES_DIR)/caption.txt
$(CAPTION_FILE): FORCE
	@mkdir -p $(@D)
	@printf '%s\n' $(call shell_quote,$(FIGURE_CAPTION)) | tr -d "'\"\\\\\`\$$" > $@.new
	@if cmp -s $@.new $@; then rm $@.new; else mv $@.new $@; fi
caption_args = $(if $(strip $(FIGURE_CAPTION)),--caption "$$(cat $(CAPTION_FILE))")

curves_args_of = $(if $(filter hydrostatic,$(call test_type,$(1))),\
  --hydrostatic-fit-range $(CURVES_HYDRO_FIT_RANGE),--fit-range $(CURVES_FIT_RANGE)) \
  --stress $(CURVES_STRESS) --strain $(CURVES_STRAIN) --smoothing $(CURVES_SMOOTHING)
FIGURE_TYPES := $(sort $(foreach t,$(TESTS),$(call test_type,$(t))))
tests_of_type = $(foreach t,$(TESTS),$(if $(filter $(1),$(call test_type,$(t))),$(t)))
result_of = $(RESULTS_DIR)/$(1)/result.h5

# Each test's curve parameters: the file changes (and the test's curves are redrawn) only when
# its own parameters do.
$(CURVES_DIR)/%/params: FORCE
	$(call write_params,$(call curves_args_of,$*))

$(CURVES_DIR)/%/curves.csv $(CURVES_DIR)/%/limits.json $(CURVES_DIR)/%/curves.png: \
    $(RESULTS_DIR)/%/result.h5 $(CURVES_DIR)/%/params $(call tool,extract-curves)
	$(EXTRACT_CURVES) $< -o $(@D)/curves.csv --limits $(@D)/limits.json \
	  --plot $(@D)/curves $(call curves_args_of,$*) -q $(keep_warnings)

# $(FIGURES_DIR)/<type>.params: the figure's parameters, including its measured curves.
$(FIGURES_DIR)/%.params: FORCE
	$(call write_params,$(call figure_args_of,$*) $(if $(filter limit-states,$*),$(WEAKENED_RESULTS)))
figure_args_of = $(if $(filter limit-states,$(1)),--fit-range $(CURVES_FIT_RANGE) \
  --hydrostatic-fit-range $(CURVES_HYDRO_FIT_RANGE) --stress $(CURVES_STRESS) \
  --strain $(CURVES_STRAIN) \
  --smoothing $(CURVES_SMOOTHING),\
  $(call curves_args_of,$(firstword $(call tests_of_type,$(1)))) \
  $(foreach e,$(EXPERIMENTAL_$(1)),--experimental $(e)))

# One figure per test type, every test of that type on it.
define figure_rule
$(FIGURES_DIR)/$(1).png $(FIGURES_DIR)/$(1).svg $(FIGURES_DIR)/$(1).gnu &: \
    $(foreach t,$(call tests_of_type,$(1)),$(call result_of,$(t))) \
    $(FIGURES_DIR)/$(1).params $(call tool,extract-curves) $(EXPERIMENTAL_$(1)) $(CAPTION_FILE)
	$(EXTRACT_CURVES) $(foreach t,$(call tests_of_type,$(1)),$(call result_of,$(t))) \
	  --plot $(FIGURES_DIR)/$(1) $(call figure_args_of,$(1)) $$(caption_args) -q $$(keep_warnings)
endef
$(foreach type,$(FIGURE_TYPES),$(eval $(call figure_rule,$(type))))

# The limit states of every test against confinement: table, JSON, the stress paths of every
# test in the q-p plane, and a plot of q at the limit state and at the contractancy-dilatancy
# transition.
# Loading paths have stages, not one limit state: they are tabulated stage by stage instead.
STRESS_PATHS := $(addprefix $(FIGURES_DIR)/stress-paths.,png svg gnu)
SUMMARY_TESTS = $(foreach t,$(TESTS),$(if $(filter path,$(call test_type,$(t))),,$(t)))
PATH_TESTS = $(filter-out $(SUMMARY_TESTS),$(TESTS))
# With the weakened-mortar tests of tests.mk (WEAKENED_MORTAR), their finding too.
$(FIGURES_DIR)/limit-states.csv $(FIGURES_DIR)/limit-states.json $(STRESS_PATHS) &: \
    $(foreach t,$(SUMMARY_TESTS),$(call result_of,$(t))) $(FIGURES_DIR)/limit-states.params \
    $(call tool,extract-curves) $(WEAKENED_RESULTS) $(CAPTION_FILE)
	$(EXTRACT_CURVES) $(foreach t,$(SUMMARY_TESTS),$(call result_of,$(t))) \
	  --summary $(FIGURES_DIR)/limit-states.csv --limits $(FIGURES_DIR)/limit-states.json \
	  --stress-paths $(FIGURES_DIR)/stress-paths $(call figure_args_of,limit-states) $(caption_args) \
	  $(if $(WEAKENED_RESULTS),--weakened-mortar $(WEAKENED_RESULTS)) -q $(keep_warnings)

$(FIGURES_DIR)/limit-states.png $(FIGURES_DIR)/limit-states.svg &: \
    $(FIGURES_DIR)/limit-states.csv $(PIPELINES)/limit-states.gnu $(CAPTION_FILE)
	gnuplot -e "summary='$<'; png_out='$(FIGURES_DIR)/limit-states.tmp.png'; \
	  svg_out='$(FIGURES_DIR)/limit-states.tmp.svg'; caption='$$(cat $(CAPTION_FILE))'" \
	  $(PIPELINES)/limit-states.gnu
	mv $(FIGURES_DIR)/limit-states.tmp.png $(FIGURES_DIR)/limit-states.png
	mv $(FIGURES_DIR)/limit-states.tmp.svg $(FIGURES_DIR)/limit-states.svg

$(FIGURES_DIR)/stages.csv: $(foreach t,$(PATH_TESTS),$(call result_of,$(t))) \
    $(FIGURES_DIR)/limit-states.params $(call tool,extract-curves)
	$(EXTRACT_CURVES) $(foreach t,$(PATH_TESTS),$(call result_of,$(t))) --stages $@ \
	  $(call figure_args_of,limit-states) -q $(keep_warnings)

CURVES_OUTPUTS  := $(foreach t,$(TESTS),$(CURVES_DIR)/$(t)/curves.csv)
FIGURES_OUTPUTS := $(foreach type,$(FIGURE_TYPES),$(FIGURES_DIR)/$(type).png) \
                   $(if $(SUMMARY_TESTS),$(FIGURES_DIR)/limit-states.csv \
                     $(FIGURES_DIR)/limit-states.png $(FIGURES_DIR)/stress-paths.png) \
                   $(if $(PATH_TESTS),$(FIGURES_DIR)/stages.csv)

##   curves      the curves of every test (07-curves/<test>/)
curves: $(CURVES_OUTPUTS)
##   figures     one figure per test type and the limit states (08-figures/)
figures: $(FIGURES_OUTPUTS)

endif
