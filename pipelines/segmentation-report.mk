# SPDX-License-Identifier: GPL-3.0-or-later
# pipelines/segmentation-report.mk: accuracy of the segmentation (paper §2.1) against its run
# time, measured on make-phantom scans against their ground truth. For each scan (CASES: noise
# level and seed), the segmentation runs with several standard-deviation windows, with the
# restored boundary and with the paper's plain window threshold, and with background removal
# slice by slice and on the volume; each run is scored (Dice per phase, phase-fraction errors)
# and timed. A case with ring artefacts (-r<amplitude>) also runs on the scan with its rings
# removed (convert-scan --remove-rings, mode "rings"). Called from the repository root as
# `make segmentation-report`, or
#   make -f pipelines/segmentation-report.mk BIN=<abs build>/bin OUT=<dir> [SIZE=256] ...
# Outputs in OUT: runs.csv (one row per run), accuracy-vs-time.{png,svg}, summary.txt (the issue's
# targets on the default settings), and every run's files under <case>/.
SRMK := $(lastword $(MAKEFILE_LIST))
include $(dir $(SRMK))common.mk

## Segmentation report:
##   OUT=<dir>          where the report goes                        [out/segmentation-report]
OUT ?= out/segmentation-report
$(call tool_rules,make-phantom convert-scan segment-pores segment-aggregates score-segmentation)
##   SIZE=<n>           phantom size, voxels per side                [256]
SIZE ?= 256
##   CASES="..."        phantoms as n<noise std>-s<seed>[-r<ring amplitude, gray levels>]
##                      [n600-s6101 n1200-s6102 n600-s6103 n600-s6104-r2500]
CASES ?= n600-s6101 n1200-s6102 n600-s6103 n600-s6104-r2500
##   WINDOWS="..."      standard-deviation windows, voxels (odd)     [3 5 7 9 11]
WINDOWS ?= 3 5 7 9 11
##   DEFAULT_WINDOW=<n> the tools' default, also run in volume mode [5]
DEFAULT_WINDOW ?= 5

.DEFAULT_GOAL := report
.PHONY: report

noise_of = $(patsubst n%,%,$(word 1,$(subst -, ,$(1))))
seed_of  = $(patsubst s%,%,$(word 2,$(subst -, ,$(1))))
rings_of = $(patsubst r%,%,$(word 3,$(subst -, ,$(1))))
time_fmt := %e %U %S %M

# Runs of a case: <mode>-w<window>-<boundary>. The window sweep uses slice mode, both boundaries;
# the default window also runs in volume mode, and for a case with rings on the scan with its
# rings removed ("rings": slice mode on that scan).
runs_of = $(foreach w,$(WINDOWS),slice-w$(w)-restore slice-w$(w)-window) \
          volume-w$(DEFAULT_WINDOW)-restore $(if $(call rings_of,$(1)),rings-w$(DEFAULT_WINDOW)-restore)
run_mode     = $(word 1,$(subst -, ,$(1)))
pores_mode   = $(if $(filter rings,$(1)),slice,$(1))
scan_of      = $(OUT)/$(1)/$(if $(filter rings,$(2)),scan-rr.vdb,scan)
run_window   = $(patsubst w%,%,$(word 2,$(subst -, ,$(1))))
run_boundary = $(word 3,$(subst -, ,$(1)))

# $(call case_rules,CASE): the phantom and the pore masks of each mode.
define case_rules
$(OUT)/$(1)/truth.vdb: $(call tool,make-phantom)
	@mkdir -p $$(@D)
	$(BIN)/make-phantom --size $(SIZE) --noise $(call noise_of,$(1)) --seed $(call seed_of,$(1)) \
	  $(if $(call rings_of,$(1)),--rings 12 --ring-amplitude $(call rings_of,$(1))) \
	  -o $(OUT)/$(1)/scan -t $$@ -q
$(OUT)/$(1)/scan-rr.vdb: $(OUT)/$(1)/truth.vdb $(call tool,convert-scan)
	$(BIN)/convert-scan $(OUT)/$(1)/scan $$@ --remove-rings -q
$(foreach m,slice volume $(if $(call rings_of,$(1)),rings),
$(OUT)/$(1)/pores-$(m).vdb: $(OUT)/$(1)/truth.vdb $(if $(filter rings,$(m)),$(OUT)/$(1)/scan-rr.vdb) \
    $(call tool,segment-pores)
	/usr/bin/time -f '$(time_fmt)' -o $(OUT)/$(1)/pores-$(m).time \
	  $(BIN)/segment-pores $(call scan_of,$(1),$(m)) -o $$@ --mode $(call pores_mode,$(m)) -q)
endef

# $(call run_rules,CASE,RUN): one segmentation, its score and its CSV row.
define run_rules
$(OUT)/$(1)/$(2)/phases.vdb: $(OUT)/$(1)/pores-$(call run_mode,$(2)).vdb $(call tool,segment-aggregates)
	@mkdir -p $$(@D)
	/usr/bin/time -f '$(time_fmt)' -o $$(@D)/aggregates.time \
	  $(BIN)/segment-aggregates $(call scan_of,$(1),$(call run_mode,$(2))) --pores $$< -o $$@ \
	  --window $(call run_window,$(2)) --boundary $(call run_boundary,$(2)) \
	  --report $$(@D)/aggregates.json -q
$(OUT)/$(1)/$(2)/score.json: $(OUT)/$(1)/$(2)/phases.vdb $(call tool,score-segmentation)
	$(BIN)/score-segmentation $$< -t $(OUT)/$(1)/truth.vdb --report $$@ -q > $$(@D)/score.txt
$(OUT)/$(1)/$(2)/row.csv: $(OUT)/$(1)/$(2)/score.json
	@read pw pu ps pm < $(OUT)/$(1)/pores-$(call run_mode,$(2)).time; \
	 read aw au as am < $$(@D)/aggregates.time; \
	 jq -r --arg case $(1) --argjson noise $(call noise_of,$(1)) --argjson seed $(call seed_of,$(1)) \
	   --arg mode $(call run_mode,$(2)) --argjson window $(call run_window,$(2)) \
	   --arg boundary $(call run_boundary,$(2)) --argjson pw $$$$pw --argjson aw $$$$aw \
	   --argjson cpu $$$$(awk "BEGIN {print $$$$pu + $$$$ps + $$$$au + $$$$as}") \
	   --argjson rss $$$$(( (pm > am ? pm : am) / 1024 )) '$$(ROW_JQ)' $$< > $$@
endef

$(foreach c,$(CASES),$(eval $(call case_rules,$(c))))
$(foreach c,$(CASES),$(foreach r,$(call runs_of,$(c)),$(eval $(call run_rules,$(c),$(r)))))

# One CSV row from a score report and the run's times (wall s, CPU s, peak RSS MiB).
ROW_JQ := .phases as $$p | [$$case, $$noise, $$seed, $$mode, $$window, $$boundary, \
  $$p.mortar.dice, $$p.aggregate.dice, $$p.pore.dice, $$p.mortar.fraction_error, \
  $$p.aggregate.fraction_error, $$p.pore.fraction_error, $$pw, $$aw, $$pw + $$aw, $$cpu, $$rss] \
  | map(tostring) | join(",")
ROWS := $(foreach c,$(CASES),$(foreach r,$(call runs_of,$(c)),$(OUT)/$(c)/$(r)/row.csv))
CSV_COLUMNS := case noise_std seed mode window_voxels boundary dice_mortar dice_aggregate \
  dice_pore fraction_error_mortar fraction_error_aggregate fraction_error_pore pores_wall_s \
  aggregates_wall_s total_wall_s total_cpu_s peak_rss_mib
CSV_HEADER := $(subst $(space),$(comma),$(strip $(CSV_COLUMNS)))

$(OUT)/runs.csv: $(ROWS)
	@{ echo "# segmentation accuracy against run time on $(SIZE)^3 make-phantom scans"; \
	   echo "# $$($(BIN)/segment-aggregates --version | sed -n 1,2p | paste -sd ' '); $$(nproc)" \
	        "cores; fraction errors are" \
	        "absolute (segmented - truth fraction of the specimen); times are wall seconds of" \
	        "segment-pores and segment-aggregates"; \
	   echo "$(CSV_HEADER)"; cat $^; } > $@
	@echo "segmentation-report: $@ ($(words $(ROWS)) runs)"

# Three panels, one curve per scan and boundary rule through the windows: aggregate Dice
# against the run's wall time (labels: window), then aggregate Dice and fraction error against
# the window.
define plot_script
set datafile separator ","
set multiplot layout 1,3 title "segmentation of $(SIZE)^3 make-phantom scans against their truth (slice mode unless marked; restored boundary: default, plain window threshold: the paper's)"
set grid
cases = "$(CASES)"
# The runs of one scan, mode and boundary rule, in window order.
runs(c, m, b) = sprintf("< awk -F, '$$1 == \"%s\" && $$4 == \"%s\" && $$6 == \"%s\"' $(OUT)/runs.csv", c, m, b)
set ylabel "Dice, aggregates"
set yrange [0:1]
set xlabel "wall time of segment-pores + segment-aggregates, s"
unset key
plot for [c in cases] runs(c, "slice", "restore") using 15:8 with linespoints pt 7, \
     for [c in cases] runs(c, "slice", "window") using 15:8 with linespoints pt 6 dt 2, \
     for [c in cases] runs(c, "volume", "restore") using 15:8 with points pt 5 ps 1.5, \
     for [c in cases] runs(c, "rings", "restore") using 15:8 with points pt 9 ps 1.5, \
     for [c in cases] runs(c, "slice", "restore") using 15:8:5 with labels offset 0,0.8, \
     0.9 with lines lc "red" dt 3
set xlabel "standard-deviation window, voxels"
set xtics ($(subst $(space),$(comma),$(strip $(WINDOWS))))
set key bottom left
plot for [c in cases] runs(c, "slice", "restore") using 5:8 with linespoints pt 7 title c." restored", \
     for [c in cases] runs(c, "slice", "window") using 5:8 with linespoints pt 6 dt 2 title c." window threshold", \
     for [c in cases] runs(c, "volume", "restore") using 5:8 with points pt 5 ps 1.5 title c." volume mode", \
     for [c in cases] runs(c, "rings", "restore") using 5:8 with points pt 9 ps 1.5 title c." rings removed", \
     0.9 with lines lc "red" dt 3 title "target 0.90"
set ylabel "aggregate fraction error, % of the specimen (absolute)"
set yrange [*:*]
unset key
plot for [c in cases] runs(c, "slice", "restore") using 5:(100*$$11) with linespoints pt 7, \
     for [c in cases] runs(c, "slice", "window") using 5:(100*$$11) with linespoints pt 6 dt 2, \
     for [c in cases] runs(c, "volume", "restore") using 5:(100*$$11) with points pt 5 ps 1.5, \
     for [c in cases] runs(c, "rings", "restore") using 5:(100*$$11) with points pt 9 ps 1.5, \
     1 with lines lc "red" dt 3, -1 with lines lc "red" dt 3
unset multiplot
endef
export plot_script

# The same figure as PNG and SVG, each drawn to a temporary renamed once gnuplot is done.
FIGURE := $(OUT)/accuracy-vs-time
$(FIGURE).png $(FIGURE).svg &: $(OUT)/runs.csv
	@{ echo 'set terminal pngcairo size 1600,560 font "sans,10"'; \
	   echo 'set output "$(FIGURE).tmp.png"'; echo "$$plot_script"; \
	   echo 'set terminal svg size 1600,560 font "sans,10" dynamic'; \
	   echo 'set output "$(FIGURE).tmp.svg"'; echo "$$plot_script"; } | gnuplot
	@mv $(FIGURE).tmp.png $(FIGURE).png && mv $(FIGURE).tmp.svg $(FIGURE).svg
	@echo "segmentation-report: $(FIGURE).png $(FIGURE).svg"

# The issue's targets on the tools' defaults (slice mode, window 5, restored boundary, and on a
# case with rings also with them removed): Dice >= 0.90 for pores and aggregates, each phase
# fraction within 1 % (absolute).
$(OUT)/summary.txt: $(OUT)/runs.csv
	@awk -F, '!/^#/ && ($$4 == "slice" || $$4 == "rings") && $$5 == $(DEFAULT_WINDOW) && \
	    $$6 == "restore" { \
	    ok = $$8 >= 0.9 && $$9 >= 0.9 && \
	      ($$10 < 0 ? -$$10 : $$10) < 0.01 && ($$11 < 0 ? -$$11 : $$11) < 0.01 && \
	      ($$12 < 0 ? -$$12 : $$12) < 0.01; fails += !ok; \
	    printf "%-22s Dice pore %.4f aggregate %.4f mortar %.4f | fraction error mortar %+.3f %% " \
	           "aggregate %+.3f %% pore %+.3f %% | %.1f s | %s\n", \
	           $$1 ($$4 == "rings" ? " rings out" : ""), $$9, $$8, $$7, 100 * $$10, \
	           100 * $$11, 100 * $$12, $$15, ok ? "meets the targets" : "MISSES the targets" } \
	    END { print fails ? "segmentation-report: targets MISSED on " fails " scan(s)" \
	                      : "segmentation-report: every scan meets the targets" }' $< > $@
	@cat $@

report: $(OUT)/runs.csv $(FIGURE).png $(FIGURE).svg $(OUT)/summary.txt
