# SPDX-License-Identifier: GPL-3.0-or-later
# pipelines/campaign.mk: the paper's result in one target. The constituents are identified
# first, then the concrete is loaded (paper §4-5; docs/calibration.md, "Campaign"):
#   1. the mortar's micro-parameters, by calibrate from TARGETS_MORTAR on the specimen's own
#      packing with every sphere mortar;
#   2. the rock's, the same way from TARGETS_ROCK;
#   3. the interface's ITZ degradation factor, by calibrate on the tagged specimen with those
#      two materials, so the concrete's uniaxial strength is CONCRETE_STRENGTH, and its friction
#      angles so that its triaxial limits are CONCRETE_TRIAXIAL's;
#   4. the concrete tests (concrete.mk) with the three calibrated fragments, then the curves,
#      the figures, the limit states against confinement and the paper's findings (with uc and
#      the highest-confinement test run again on a weakened mortar, for the one on the mortar).
#
#   make -f pipelines/campaign.mk [-j2] [OUT=out/campaign] [PARAM=value ...]
#
# Every concrete.mk parameter applies (SCAN, SPHERES, CONFINEMENTS, ...). A calibration reruns
# when its targets, start values, packing or CALIBRATE_FLAGS change, and the tests after it.
# Calibrations take the longest and run quiet; each logs its runs as they end, to follow with
# tail -f $(OUT)/05-calibration/{mortar,rock,interface}.log.

## The campaign (campaign.mk):
include $(dir $(lastword $(MAKEFILE_LIST)))common.mk
##   OUT=<dir>          where every stage writes its folder        [out/campaign]
OUT ?= out/campaign
##   TARGETS_MORTAR=<toml> the mortar's targets, each with its source
##                      [pipelines/targets/r30a7-mortar.toml]
TARGETS_MORTAR ?= $(PIPELINES)/targets/r30a7-mortar.toml
##   TARGETS_ROCK=<toml> the rock's targets                [pipelines/targets/r30a7-rock.toml]
TARGETS_ROCK ?= $(PIPELINES)/targets/r30a7-rock.toml
##   CONCRETE_STRENGTH=<Pa> the concrete's uniaxial compressive strength, the interface's target
##                      (R30A7: 29 MPa, Malecot, Vu and Daudeville, DYMAT 2009)     [29e6]
CONCRETE_STRENGTH ?= 29e6
##   CONCRETE_TRIAXIAL="..." the concrete's triaxial limit deviators, CONFINEMENT:DEVIATOR, on
##                      which the interface's friction angles are found (paper §5.1); empty: the
##                      interface keeps the mortar's angles. R30A7: assumptions, the middles of
##                      unconfirmed readings of published curves    [50MPa:175MPa 650MPa:1000MPa]
CONCRETE_TRIAXIAL ?= 50MPa:175MPa 650MPa:1000MPa
##   CONFINEMENTS="..." triaxial confining pressures, MPa    [50 100 200 400 500 650]
CONFINEMENTS ?= 50 100 200 400 500 650
##   TESTS="..."        the tests to run: R30A7's campaign  [uc ut hydrocycle oedo tx<each>]
TESTS ?= uc ut hydrocycle oedo $(addprefix tx,$(CONFINEMENTS))
##   STOP_STRAIN_tx<N>  a triaxial test's cap (it ends at its limit state)   [0.05 + N/4000]
# The campaigns' concrete limits came at 3.6 % (50 MPa) to 15.5 % (650 MPa) axial strain, and a
# limit is confirmed over a quarter more (docs/calibration.md, "Campaign"): tests.mk's caps,
# 7.5 % at 650 MPa, would leave lower bounds.
$(foreach t,$(filter tx%,$(TESTS)),$(if $(call test_type,$(t)),$(eval STOP_STRAIN_$(t) ?= \
  $(shell awk 'BEGIN { print 0.05 + $(patsubst tx%,%,$(t)) / 4000 }'))))
# The paper's finding on the mortar's strength at high confinement (tests.mk WEAKENED_MORTAR):
# uc and the highest-confinement test again with the calibrated mortar's T and C0 halved.
WEAKENED_MORTAR ?= yes
##   CALIBRATE_FLAGS='...'  more calibrate options for every calibration (tolerances, run
##                      counts, steps, caps: calibrate --help)  [--triaxial-strain-cap 0.2]
# R30A7's 650 MPa limits come at about 10 % axial strain (the mortar's peak at 9.8-10.9 % at
# demo size), beyond calibrate's 5 % default cap.
CALIBRATE_FLAGS ?= --triaxial-strain-cap 0.2

CALIBRATION_DIR := $(OUT)/05-calibration
##   SHEARED_LINK_REFERENCE=touching_distance|initial_distance  where the contact of a link
##                      broken in shear starts (docs/model.md, "Links that break"): the campaign
##                      rebases it to the touching distance, since with D_init no friction angle
##                      brings R30A7's 50 MPa limit within reach (docs/calibration.md,
##                      "Campaign")                                      [touching_distance]
SHEARED_LINK_REFERENCE ?= touching_distance
$(if $(filter-out touching_distance initial_distance,$(SHEARED_LINK_REFERENCE)),$(error \
  SHEARED_LINK_REFERENCE='$(call printable,$(SHEARED_LINK_REFERENCE))': choose touching_distance \
  or initial_distance))
# The pipelines' [model] with that reference, rewritten only when it changes.
MATERIALS_MODEL ?= $(CALIBRATION_DIR)/model.toml
$(CALIBRATION_DIR)/model.toml: FORCE $(PIPELINES)/materials/model.toml
	@mkdir -p $(@D)
	@sed 's/^sheared_link_reference = .*/sheared_link_reference = "$(SHEARED_LINK_REFERENCE)"  # make campaign: SHEARED_LINK_REFERENCE/' \
	  $(PIPELINES)/materials/model.toml > $@.new
	@if cmp -s $@.new $@; then rm $@.new; else mv $@.new $@; fi
# The starting values of the searches, and what calibrate leaves as it is.
START_MORTAR    ?= $(PIPELINES)/materials/mortar.toml
START_ROCK      ?= $(PIPELINES)/materials/rock.toml
START_INTERFACE ?= $(PIPELINES)/materials/interface.toml
MATERIALS_MORTAR    := $(CALIBRATION_DIR)/mortar.toml
MATERIALS_AGGREGATE := $(CALIBRATION_DIR)/rock.toml
MATERIALS_INTERFACE := $(CALIBRATION_DIR)/interface.toml
CALIBRATE := $(BIN)/calibrate
$(call tool_rules,calibrate)
# The figures say how much of what the materials were calibrated on is assumed.
count_in = $(shell grep -c $(call shell_quote,$(1)) $(2) 2>/dev/null || echo 0)
FIGURE_CAPTION ?= micro-parameters calibrated (05-calibration) on targets of which \
  $(call count_in,^source = "assumption,$(TARGETS_MORTAR)) of \
  $(call count_in,^source =,$(TARGETS_MORTAR)) (mortar) and \
  $(call count_in,^source = "assumption,$(TARGETS_ROCK)) of \
  $(call count_in,^source =,$(TARGETS_ROCK)) (rock) are assumptions$(if $(CONCRETE_TRIAXIAL),$(comma) \
  as are the concrete triaxial limits): pipelines/targets and docs/calibration.md
include $(PIPELINES)/concrete.mk

# A calibration scene: the model, the materials as the step starts from them, and a loading
# that calibrate replaces with its own.
define calibration_scene
	@mkdir -p $(@D)
	@{ echo '# calibration scene written by pipelines/campaign.mk'; \
	   echo '[model]'; cat $(MATERIALS_MODEL); \
	   echo '[materials.mortar]'; cat $(1); \
	   $(if $(2),echo '[materials.aggregate]'; cat $(2);) \
	   $(if $(3),echo '[interface]'; cat $(3);) \
	   printf '%s\n' '[loading]' 'type = "uniaxial_compression"' 'axial_strain_rate = 1' \
	     '[stop]' 'axial_strain = 0.01'; } > $@.new
	@if cmp -s $@.new $@; then rm $@.new; else mv $@.new $@; fi
endef

$(CALIBRATION_DIR)/mortar-scene.toml: FORCE $(MATERIALS_MODEL) $(START_MORTAR)
	$(call calibration_scene,$(START_MORTAR))
$(CALIBRATION_DIR)/rock-scene.toml: FORCE $(MATERIALS_MODEL) $(START_ROCK)
	$(call calibration_scene,$(START_ROCK))
$(CALIBRATION_DIR)/interface-scene.toml: FORCE $(MATERIALS_MODEL) $(CALIBRATION_DIR)/mortar.toml \
    $(CALIBRATION_DIR)/rock.toml $(START_INTERFACE)
	$(call calibration_scene,$(CALIBRATION_DIR)/mortar.toml,$(CALIBRATION_DIR)/rock.toml,\
	  $(START_INTERFACE))
$(CALIBRATION_DIR)/params: FORCE
	$(call write_params,$(CALIBRATE_FLAGS))
$(CALIBRATION_DIR)/interface-params: FORCE
	$(call write_params,$(CONCRETE_STRENGTH) $(CONCRETE_TRIAXIAL))

# Steps 1 and 2 on the packing before tagging: the specimen's own spheres, all of one material.
# Calibrations go through DEM_LAUNCH as the tests do: their runs are dem-run's.
targets_of.mortar = $(TARGETS_MORTAR)
targets_of.rock = $(TARGETS_ROCK)
$(CALIBRATION_DIR)/mortar.toml: $(TARGETS_MORTAR)
$(CALIBRATION_DIR)/rock.toml: $(TARGETS_ROCK)
$(CALIBRATION_DIR)/%.toml: $(CALIBRATION_DIR)/%-scene.toml $(PACKING) $(CALIBRATION_DIR)/params \
    $(call tool,calibrate)
	$(DEM_LAUNCH) $(CALIBRATE) $< --packing $(PACKING) --targets $(targets_of.$*) -o $@ \
	  --threads $(dem_threads) --report $(@D)/$*-report.json -q --log $(@D)/$*.log \
	  $(CALIBRATE_FLAGS) $(keep_warnings)

$(CALIBRATION_DIR)/interface.toml: $(CALIBRATION_DIR)/interface-scene.toml $(SPECIMEN) \
    $(CALIBRATION_DIR)/params $(CALIBRATION_DIR)/interface-params $(call tool,calibrate)
	$(DEM_LAUNCH) $(CALIBRATE) $< --packing $(SPECIMEN) --concrete-compressive-strength $(CONCRETE_STRENGTH) \
	  $(foreach t,$(CONCRETE_TRIAXIAL),--triaxial-limit $(t)) \
	  -o $@ --threads $(dem_threads) --report $(@D)/interface-report.json -q \
	  --log $(@D)/interface.log $(CALIBRATE_FLAGS) $(keep_warnings)

.PHONY: calibration campaign
##   calibration the three calibrated fragments (05-calibration/{mortar,rock,interface}.toml)
calibration: $(MATERIALS_MORTAR) $(MATERIALS_AGGREGATE) $(MATERIALS_INTERFACE)
##   campaign    the calibration, then every test, curve and figure (default)
campaign: all
.DEFAULT_GOAL := campaign
