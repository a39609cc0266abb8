# SPDX-License-Identifier: GPL-3.0-or-later
# pipelines/tests.mk: the loading tests of one specimen with dem-run, one folder per test.
#
# Included by concrete.mk, mortar.mk and rock.mk after they set SPECIMEN (the packing to load),
# the material fragments (MATERIALS_*) and TESTS. Test names give the loading:
#   uc  uniaxial compression   ut  uniaxial tension   hydro  hydrostatic   tx<N>  triaxial, N MPa
#   hydrocycle  hydrostatic with an unloading cycle   oedo  oedometric (both loading paths)
# Each test's scene, $(TESTS_DIR)/<test>/scene.toml, is written from the material fragments and
# the parameters below; it is rewritten only when its text changes, and it is the parameter file
# of the test: editing a fragment or a parameter reruns exactly the tests it changes.

ifndef TESTS_MK_INCLUDED
TESTS_MK_INCLUDED := 1
include $(dir $(lastword $(MAKEFILE_LIST)))common.mk

DEM_RUN   := $(BIN)/dem-run
$(call tool_rules,dem-run)
TESTS_DIR ?= $(OUT)/06-tests

## Loading tests (tests.mk; parameters of every test unless suffixed _<test>):
##   STRAIN_RATE=<1/s>          axial strain rate                            [0.2]
STRAIN_RATE ?= 0.2
##   PRESSURE_RATE=<Pa/s>       rate of the hydrostatic ramp                 [20e9]
PRESSURE_RATE ?= 20e9
##   HYDRO_PRESSURE=<Pa>        target of the hydrostatic test               [650e6]
HYDRO_PRESSURE ?= 650e6
##   HYDRO_UNLOAD_PRESSURE=<Pa> hydrocycle: the pressure its unloading goes down to   [65e6]
HYDRO_UNLOAD_PRESSURE ?= 65e6
##   OEDO_STRESS=<Pa>           oedo: the compressive axial stress that ends it       [650e6]
OEDO_STRESS ?= 650e6
##   STOP_STRAIN_<test>         axial strain that ends a test  [uc 0.006, ut 0.0015, tx<N> 0.01+N/1e4]
STOP_STRAIN_uc ?= 0.006
STOP_STRAIN_ut ?= 0.0015
##   POST_PEAK_FRACTION         end a test once the stress falls below this fraction of its peak
##                              (none: run to the strain)                   [0.5]
POST_PEAK_FRACTION ?= 0.5
##   LIMIT_STATE=yes|no         triaxial tests end at their limit state (a peak or plateau, and
##                              the contractancy-dilatancy transition), STOP_STRAIN then being
##                              the cap (docs/model.md, "Stopping at the limit state")  [yes]
LIMIT_STATE ?= yes
$(call yes_or_no,LIMIT_STATE)
##   UC_PLATENS=walls|clamped   uniaxial compression between frictionless walls or clamped layers
UC_PLATENS ?= walls
##   TIME_STEP_SAFETY, DAMPING  numerics                         [dem-run's: docs/scene.md]
TIME_STEP_SAFETY ?=
DAMPING ?=
##   MAX_RATE_FACTOR=<x>        rate control: the axial strain rate and the pressure ramps'
##                              rate may rise up to x times STRAIN_RATE and PRESSURE_RATE while
##                              the loading stays quasi-static
##                              (numerics.max_rate_factor, docs/model.md)          [1: none]
MAX_RATE_FACTOR ?=
##   DENSITY_SCALING=yes|no     quasi-static runs: the smallest spheres' inertia scaled up so
##                              that they no longer set the time step
##                              (numerics.density_scaling, docs/model.md)           [no]
DENSITY_SCALING ?= no
##   HISTORY_INTERVAL=<steps>   history sampling                 [dem-run's: docs/scene.md]
HISTORY_INTERVAL ?=
##   SNAPSHOT_STRAINS="a b"     ParaView snapshots at these axial strains    [none]
SNAPSHOT_STRAINS ?=
##   DEM_LAUNCH='<command>'     prefix of every dem-run command line, to spread the runs of
##                              make -jN over a cluster: DEM_LAUNCH='srun -n1 -c2'   [none]
DEM_LAUNCH ?=
##   DEM_THREADS=<n>|auto       threads per dem-run (0: all; auto: 1 under make -jN, else all)
##                              (results do not depend on it)                [auto]
DEM_THREADS ?= auto
# Under make -jN several runs share the cores: OpenMP's spinning threads then slow each run
# about fivefold (measured), so `auto` gives each run one thread.
dem_threads = $$(case '$(DEM_THREADS)' in auto) case "$$MAKEFLAGS" in *-j*) echo 1;; *) echo 0;; esac;; \
  *) echo '$(DEM_THREADS)';; esac)

# A parameter of test t: VAR_t if set, else VAR.
param_name = $(if $(filter-out undefined,$(origin $(1)_$(2))),$(1)_$(2),$(1))
param = $($(call param_name,$(1),$(2)))
loading_of = $(call test_type,$(1))
is_axial = $(filter-out hydrostatic path,$(call loading_of,$(1)))
is_pressure = $(filter hydrostatic triaxial,$(call loading_of,$(1)))
confinement_pa = $(if $(filter hydro,$(1)),$(call param,HYDRO_PRESSURE,$(1)),$(patsubst tx%,%,$(1))e6)
stop_strain = $(strip $(if $(filter tx%,$(1)),$(if $(filter-out undefined,$(origin STOP_STRAIN_$(1))),\
  $(STOP_STRAIN_$(1)),$(shell awk 'BEGIN { print 0.01 + $(patsubst tx%,%,$(1)) / 1e4 }')),\
  $(STOP_STRAIN_$(1))))
# The stages of the path tests: hydrocycle ramps to HYDRO_PRESSURE, unloads to
# HYDRO_UNLOAD_PRESSURE and reloads (the unloading shows the compaction left); oedo shortens
# the specimen between fixed lateral walls to OEDO_STRESS.
hydrostatic_stage = '[[loading.stage]]' 'kind = "hydrostatic"' 'mean_stress = $(2)' \
  'stress_rate = $(call param,PRESSURE_RATE,$(1))'
path_stages = $(if $(filter hydrocycle,$(1)),\
    $(call hydrostatic_stage,$(1),$(call param,HYDRO_PRESSURE,$(1))) \
    $(call hydrostatic_stage,$(1),$(call param,HYDRO_UNLOAD_PRESSURE,$(1))) \
    $(call hydrostatic_stage,$(1),$(call param,HYDRO_PRESSURE,$(1))),\
  '[[loading.stage]]' 'kind = "oedometric"' 'axial_strain_rate = $(call param,STRAIN_RATE,$(1))' \
    'stop_axial_stress = $(call param,OEDO_STRESS,$(1))')
# DENSITY_SCALING_<test> or DENSITY_SCALING, yes or no.
density_scaling = $(call yes_or_no,$(call param_name,DENSITY_SCALING,$(1)))$(call \
  param,DENSITY_SCALING,$(1))
# The scene lines after the material fragments, one shell word each.
scene_lines = \
  '[numerics]' $(if $(call param,DAMPING,$(1)),'damping = $(call param,DAMPING,$(1))') \
  $(if $(call param,TIME_STEP_SAFETY,$(1)),\
    'time_step_safety = $(call param,TIME_STEP_SAFETY,$(1))') \
  $(if $(call param,MAX_RATE_FACTOR,$(1)),\
    'max_rate_factor = $(call param,MAX_RATE_FACTOR,$(1))') \
  $(if $(filter yes,$(call density_scaling,$(1))),'density_scaling = true') \
  '[loading]' 'type = "$(call loading_of,$(1))"' \
  $(if $(filter uc,$(1)),'platens = "$(call param,UC_PLATENS,$(1))"') \
  $(if $(call is_axial,$(1)),'axial_strain_rate = $(call param,STRAIN_RATE,$(1))') \
  $(if $(call is_pressure,$(1)),'confining_pressure = $(call confinement_pa,$(1))' \
    'pressure_rate = $(call param,PRESSURE_RATE,$(1))') \
  $(if $(filter path,$(call loading_of,$(1))),$(call path_stages,$(1))) \
  '[stop]' \
  $(if $(call is_axial,$(1)),'axial_strain = $(call stop_strain,$(1))' \
    $(if $(filter-out none,$(call param,POST_PEAK_FRACTION,$(1))),\
      'post_peak_stress_fraction = $(call param,POST_PEAK_FRACTION,$(1))')) \
  $(if $(and $(filter tx%,$(1)),$(filter yes,$(call param,LIMIT_STATE,$(1)))),'limit_state = true') \
  '[output]' $(if $(call param,HISTORY_INTERVAL,$(1)),\
    'history_interval = $(call param,HISTORY_INTERVAL,$(1))') \
  $(if $(call param,SNAPSHOT_STRAINS,$(1)),\
    'snapshot_strains = [$(subst $(space),$(comma)$(space),$(strip $(call param,SNAPSHOT_STRAINS,$(1))))]')

MATERIAL_FRAGMENTS = $(MATERIALS_MODEL) $(MATERIALS_MORTAR) $(MATERIALS_AGGREGATE) \
                     $(MATERIALS_INTERFACE)

# $(call write_scene,TEST[,MORTAR]): the recipe writing the target scene of test TEST (loading
# from its name, parameters VAR_TEST or VAR, also target-specific ones), with the mortar
# fragment MORTAR instead of MATERIALS_MORTAR if given.
define write_scene
	@mkdir -p $(@D)
	@{ echo '# dem-run scene of test $(1), written by pipelines/tests.mk from the fragments in'; \
	   echo '# pipelines/materials/ and the pipeline parameters: change those, not this file.'; \
	   echo '[model]'; cat $(MATERIALS_MODEL); \
	   echo '[materials.mortar]'; cat $(or $(2),$(MATERIALS_MORTAR)); \
	   $(if $(MATERIALS_AGGREGATE),echo '[materials.aggregate]'; cat $(MATERIALS_AGGREGATE);) \
	   $(if $(MATERIALS_INTERFACE),echo '[interface]'; cat $(MATERIALS_INTERFACE);) \
	   printf '%s\n' $(call scene_lines,$(1)); } > $@.new
	@if cmp -s $@.new $@; then rm $@.new; else mv $@.new $@; fi
endef

$(TESTS_DIR)/%/scene.toml: FORCE $(MATERIAL_FRAGMENTS)
	$(call write_scene,$*)

# The tests of a folder of scenes: $(call test_rule,DIR).
define test_rule
$(1)/%/result.h5 $(1)/%/report.json: $(1)/%/scene.toml $$(SPECIMEN) $$(call tool,dem-run)
	$$(DEM_LAUNCH) $$(DEM_RUN) $$< -o $$(@D)/result.h5 --packing $$(SPECIMEN) \
	  --threads $$(dem_threads) --report $$(@D)/report.json $$(DEM_RUN_FLAGS) $$(keep_warnings)
endef
$(eval $(call test_rule,$(TESTS_DIR)))
DEM_RUN_FLAGS ?= -q

##   WEAKENED_MORTAR=yes|no     also run uc and the triaxial test of highest confinement with
##                              the mortar's T and C0 halved (06-weakened-mortar/), for the
##                              paper's finding that the limit state at high confinement
##                              depends little on the mortar's strength (extract-curves
##                              --weakened-mortar, in the limit states)             [no]
WEAKENED_MORTAR ?= no
$(call yes_or_no,WEAKENED_MORTAR)
WEAKENED_DIR := $(OUT)/06-weakened-mortar
WEAKENED_TESTS = $(if $(filter yes,$(WEAKENED_MORTAR)),\
  $(filter uc,$(TESTS)) $(lastword $(filter tx%,$(call order_tests,$(TESTS)))))
WEAKENED_RESULTS = $(foreach t,$(WEAKENED_TESTS),$(WEAKENED_DIR)/$(t)/result.h5)
# The mortar fragment with its tensile strength and cohesion halved, every other line kept.
$(WEAKENED_DIR)/mortar.toml: $(MATERIALS_MORTAR)
	@mkdir -p $(@D)
	@awk '/^[ \t]*(tensile_strength|cohesion)[ \t]*=/ { \
	        key = $$0; sub(/^[ \t]*/, "", key); sub(/[ \t]*=.*/, "", key); \
	        value = $$0; sub(/^[^=]*=[ \t]*/, "", value); sub(/[ \t#].*/, "", value); \
	        printf "%s = %.17g  # halved for the weakened-mortar tests (%s)\n", key, value / 2, value; \
	        ++halved; next } { print } \
	      END { if (halved != 2) { print FILENAME ": no tensile_strength and cohesion to halve" \
	        > "/dev/stderr"; exit 1 } }' $< > $@.new && mv $@.new $@
$(WEAKENED_DIR)/%/scene.toml: FORCE $(MATERIAL_FRAGMENTS) $(WEAKENED_DIR)/mortar.toml
	$(call write_scene,$*,$(WEAKENED_DIR)/mortar.toml)
$(eval $(call test_rule,$(WEAKENED_DIR)))

# Longest first, each weakened-mortar test beside its full one (common.mk: longest_first).
TESTS_OUTPUTS = $(foreach t,$(call longest_first,$(TESTS)),$(TESTS_DIR)/$(t)/result.h5 \
  $(if $(filter $(t),$(WEAKENED_TESTS)),$(WEAKENED_DIR)/$(t)/result.h5))
.PHONY: tests
##   tests       every dem-run test (06-tests/<test>/result.h5)
tests: $(TESTS_OUTPUTS)

endif
