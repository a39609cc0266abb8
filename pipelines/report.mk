# SPDX-License-Identifier: GPL-3.0-or-later
# pipelines/report.mk: `make report`, the error of the simulated test results against run time.
#
#   make -f pipelines/report.mk [BIN=...] [REPORT_OUT=out/report] [PARAM=value ...]
#
# For a uniaxial compression (uc) and a 200 MPa triaxial compression (tx200) of the sample
# concrete, Young's modulus, Poisson's ratio and the peak (or limit) deviatoric stress are
# computed over three one-factor sweeps around a base setting, each against its most accurate
# run (its reference):
#   (a) the number of spheres, REPORT_SPHERES, at the base rate and safety factor;
#       reference: the most spheres;
#   (b) the axial strain rate, REPORT_RATES, on the base specimen; reference: the slowest;
#   (c) the time-step safety factor, REPORT_SAFETY, on the base specimen; reference: the smallest.
# Outputs in REPORT_OUT: runs.csv (every run: settings, wall time, results), errors.csv (relative
# errors against each sweep's reference), error-vs-time.{png,svg} (log-log), report.md (which
# settings reach 1 %, 2 % and 5 % at least cost, and the caveats). The costs are dem-run's own
# wall times on this machine: rerun on yours before choosing settings.

REPORT_MK := $(lastword $(MAKEFILE_LIST))
## Error against run time (report.mk):
##   REPORT_OUT=<dir>          where the report goes                        [out/report]
REPORT_OUT ?= out/report
OUT := $(REPORT_OUT)
##   REPORT_SPHERES="..."      sweep (a): spheres                 [2000 5000 10000 20000]
REPORT_SPHERES ?= 2000 5000 10000 20000
##   REPORT_RATES="..."        sweep (b): axial strain rates, 1/s [0.625 1.25 2.5 5 10 20]
REPORT_RATES ?= 0.625 1.25 2.5 5 10 20
##   REPORT_SAFETY="..."       sweep (c): time-step safety factors          [0.1 0.2 0.4 0.8]
REPORT_SAFETY ?= 0.1 0.2 0.4 0.8
##   REPORT_TURNS="..."        sweep (a): below the reference, also load each packing along
##                             its x (2) and y (3) axes: the error is the RMS over them  [2 3]
REPORT_TURNS ?= 2 3
##   REPORT_BASE="N rate s"    the base: spheres of sweeps (b), (c); rate and factor of (a), (c), (a), (b)
REPORT_BASE ?= 2000 5 0.4
##   REPORT_TESTS="uc tx200"   the tests                                    [uc tx200]
REPORT_TESTS ?= uc tx200
# The tests stop soon after the quantities compared: uc just past its peak, tx200 at 0.3 %
# axial strain (its "peak" is then the largest q up to there: at 200 MPa the curve still
# hardens further on).
STOP_STRAIN_uc ?= 0.004
POST_PEAK_FRACTION_uc ?= 0.8
STOP_STRAIN_tx200 ?= 0.003
POST_PEAK_FRACTION_tx200 ?= none
PRESSURE_RATE ?= 1e12
# One thread per run, several runs at once (make -j): the cheaper way to fill the cores.
DEM_THREADS ?= 1
HISTORY_INTERVAL ?= 20
CUBE_EDGE ?= 0.016
TESTS := $(REPORT_TESTS)
include $(dir $(REPORT_MK))concrete.mk
.DEFAULT_GOAL := report

base_spheres := $(word 1,$(REPORT_BASE))
base_rate    := $(word 2,$(REPORT_BASE))
base_safety  := $(word 3,$(REPORT_BASE))
R := $(REPORT_OUT)

# --- specimens: n<N>/, and n<N>/o<k>/ the same packing turned so that its x (k = 2) or y (k = 3)
# axis becomes z, the loaded one. pack-spheres is deterministic (its seed only draws the radii
# of long-edge spheres, and CGAL meshes a box the same way whatever its seed), so turning is
# how one sphere count gets several specimens: another loaded direction through the packing
# and other spheres on each phase. -----------------------------------------------------------
$(R)/specimens/params: FORCE
	$(call write_params,--cube $(CUBE_EDGE) --radius-ratio $(RADIUS_RATIO) --seed $(PACKING_SEED) \
	  $(TAG_ARGS))
$(R)/specimens/n%/mesh.h5: $(R)/specimens/params $(call tool,mesh-cube)
	@mkdir -p $(@D)
	$(BIN)/mesh-cube -o $@ --cube $(CUBE_EDGE) --radius-ratio $(RADIUS_RATIO) --spheres $* -q
$(R)/specimens/n%/packing.h5: $(R)/specimens/n%/mesh.h5 $(call tool,pack-spheres)
	$(BIN)/pack-spheres -m $< -o $@ --radius-ratio $(RADIUS_RATIO) --spheres $* \
	  --seed $(PACKING_SEED) --report $(@D)/packing.json -q
turn_columns_2 := $$$$2,$$$$3,$$$$1
turn_columns_3 := $$$$3,$$$$1,$$$$2
$(call tool_rules,import-packing)
# $(call turned_rules,K): n<N>/o<K>/packing.h5, through import-packing's CSV.
define turned_rules
$(R)/specimens/n%/o$(1)/packing.h5: $(R)/specimens/n%/packing.h5 $(call tool,import-packing)
	@mkdir -p $$(@D)
	$(BIN)/import-packing $$< $$(@D)/unturned.csv -q
	awk -F, -v OFS=, '/^#|^x_m/ { next } { print $(turn_columns_$(1)),$$$$4 }' $$(@D)/unturned.csv \
	  > $$(@D)/turned.csv
	$(BIN)/import-packing $$(@D)/turned.csv $$@ --box 0 0 0 $(CUBE_EDGE) $(CUBE_EDGE) $(CUBE_EDGE) -q
	rm $$(@D)/unturned.csv $$(@D)/turned.csv
endef
$(foreach k,$(REPORT_TURNS),$(eval $(call turned_rules,$(k))))
$(R)/specimens/%/specimen.h5: $(R)/specimens/%/packing.h5 $(LABELS_FILE) $(call tool,tag-phases)
	$(BIN)/tag-phases -p $< -l $(LABELS_FILE) -o $@ $(TAG_ARGS) --report $(@D)/tags.json -q

# --- the runs: <test>/n<spheres>_r<rate>_s<safety>[_o<turn>] ---------------------------------
run_id = n$(1)_r$(2)_s$(3)
reference_spheres := $(shell printf '%s\n' $(REPORT_SPHERES) | sort -n | tail -n 1)
RUN_IDS := $(sort \
  $(foreach n,$(REPORT_SPHERES),$(call run_id,$(n),$(base_rate),$(base_safety))) \
  $(foreach n,$(filter-out $(reference_spheres),$(REPORT_SPHERES)),\
    $(foreach k,$(REPORT_TURNS),$(call run_id,$(n),$(base_rate),$(base_safety))_o$(k))) \
  $(foreach r,$(REPORT_RATES),$(call run_id,$(base_spheres),$(r),$(base_safety))) \
  $(foreach s,$(REPORT_SAFETY),$(call run_id,$(base_spheres),$(base_rate),$(s))))
run_field = $(patsubst $(1)%,%,$(filter $(1)%,$(subst _, ,$(2))))
run_turn = $(or $(call run_field,o,$(1)),1)
run_specimen = $(R)/specimens/n$(call run_field,n,$(1))/$(if $(call run_field,o,$(1)),o$(call run_field,o,$(1))/)specimen.h5

# $(call run_rules,TEST,RUN_ID): its scene (the test's scene with the run's rate and safety
# factor), dem-run, and its row of runs.csv.
define run_rules
$(R)/runs/$(1)/$(2)/scene.toml: STRAIN_RATE_$(1) := $(call run_field,r,$(2))
$(R)/runs/$(1)/$(2)/scene.toml: TIME_STEP_SAFETY_$(1) := $(call run_field,s,$(2))
$(R)/runs/$(1)/$(2)/scene.toml: FORCE $(MATERIAL_FRAGMENTS)
	$$(call write_scene,$(1))
$(R)/runs/$(1)/$(2)/result.h5 $(R)/runs/$(1)/$(2)/report.json &: $(R)/runs/$(1)/$(2)/scene.toml \
    $(call run_specimen,$(2)) $(call tool,dem-run)
	$(DEM_LAUNCH) $(DEM_RUN) $$< -o $$(@D)/result.h5 --packing $(call run_specimen,$(2)) \
	  --threads $(DEM_THREADS) --report $$(@D)/report.json -q
$(R)/runs/$(1)/$(2)/row.csv: $(R)/runs/$(1)/$(2)/result.h5 $(R)/runs/$(1)/$(2)/report.json \
    $(call tool,extract-curves) $(PIPELINES)/report/row.awk
	$(EXTRACT_CURVES) $$< --summary $$(@D)/summary.csv --plot $$(@D)/curves -q
	awk -F, -v test=$(1) -v spheres=$(call run_field,n,$(2)) -v rate=$(call run_field,r,$(2)) \
	  -v safety=$(call run_field,s,$(2)) -v turn=$(call run_turn,$(2)) -f $(PIPELINES)/report/row.awk \
	  $$(@D)/report.json $$(@D)/summary.csv > $$@
endef
$(foreach t,$(REPORT_TESTS),$(foreach id,$(RUN_IDS),$(eval $(call run_rules,$(t),$(id)))))
ROWS := $(foreach t,$(REPORT_TESTS),$(foreach id,$(RUN_IDS),$(R)/runs/$(t)/$(id)/row.csv))

# --- the report ---------------------------------------------------------------------------------
REPORT_SETTINGS = -v base_spheres=$(base_spheres) -v base_rate=$(base_rate) \
                  -v base_safety=$(base_safety)
$(R)/runs.csv: $(ROWS)
	{ echo "test,spheres,strain_rate_per_s,time_step_safety,wall_time_s,steps,young_modulus_GPa,poisson_ratio,q_peak_MPa,limit_kind,packing_turn"; \
	  cat $^; } > $@
$(R)/errors.csv: $(R)/runs.csv $(PIPELINES)/report/errors.awk
	awk -F, $(REPORT_SETTINGS) -f $(PIPELINES)/report/errors.awk $< > $@
$(R)/error-vs-time.png $(R)/error-vs-time.svg &: $(R)/errors.csv $(PIPELINES)/report/error-vs-time.gnu
	gnuplot -e "errors='$<'; png_out='$(R)/error-vs-time.png'; svg_out='$(R)/error-vs-time.svg'" \
	  $(PIPELINES)/report/error-vs-time.gnu
$(R)/report.md: $(R)/errors.csv $(R)/runs.csv $(PIPELINES)/report/recommend.awk \
    $(R)/error-vs-time.png
	awk -F, $(REPORT_SETTINGS) -v cube_mm=$(shell awk 'BEGIN { print $(CUBE_EDGE) * 1000 }') \
	  -v threads=$(DEM_THREADS) \
	  -f $(PIPELINES)/report/recommend.awk $(R)/errors.csv > $@.tmp
	mv $@.tmp $@

.PHONY: report
##   report      runs every sweep, writes runs.csv, errors.csv, error-vs-time.png, report.md
report: $(R)/report.md
	@echo "report: $(abspath $(R))/report.md (figure: error-vs-time.png, tables: runs.csv, errors.csv)"
