# SPDX-License-Identifier: GPL-3.0-or-later
# pipelines/concrete.mk: from a CT scan of concrete to triaxial curves, one stage per folder.
#
#   make -f pipelines/concrete.mk [-j2] [SCAN=...] [OUT=...] [BIN=...] [PARAM=value ...]
#   make -f pipelines/concrete.mk help
#
# Stages (tools in $(BIN)), each writing one folder of $(OUT) (03-04: packing.mk, 06: tests.mk,
# 07-08: curves.mk):
#   00-scan        convert-scan (only with ROI, ROI_MM, BINNING, VOXEL_SIZE or REMOVE_RINGS=yes)
#   01-pores       segment-pores        02-aggregates  segment-aggregates
#   03-mesh        mesh-cube            04-packing     pack-spheres
#   05-specimen    tag-phases           06-tests/<t>   dem-run, one folder per test
#   07-curves/<t>  extract-curves       08-figures     one figure per test type, limit states
# Tests: uc (uniaxial compression), ut (uniaxial tension), hydro (hydrostatic) and tx<N>
# (triaxial at N MPa) for N in CONFINEMENTS. With -j, independent stages and tests run in
# parallel. Each stage writes the parameters it runs with to <folder>/params (rewritten only
# when they change) and depends on it: a changed parameter reruns exactly the stages downstream.

## Inputs and locations (override on the command line):
include $(dir $(lastword $(MAKEFILE_LIST)))common.mk
##   SCAN=<path>        the CT scan: slice directory, .tif, .mhd or .vdb [sample_data/scan]
SCAN ?= $(ROOT)/sample_data/scan
##   OUT=<dir>          where every stage writes its folder        [out/concrete]
OUT  ?= out/concrete
$(call tool_rules,convert-scan segment-pores segment-aggregates tag-phases)
##   LABELS=<file>      phase labels to tag the spheres with, instead of segmenting SCAN: a
##                      .vdb (e.g. sample_data/truth.vdb, the phantom's ground truth) or an
##                      8-bit .tif/.tiff or .mhd of codes 0-3 (a segmentation from Fiji)
LABELS ?=
##   AGGREGATE_IDS=<file> the aggregates' ids beside a .tif/.mhd LABELS, one integer per grain
##                      (segment-aggregates --aggregate-ids, a porespy or MorphoLibJ watershed);
##                      without them each connected cluster of aggregate voxels is one aggregate
AGGREGATE_IDS ?=
##   CONFINEMENTS="..." triaxial confining pressures, MPa          [50 100 200 400 650]
CONFINEMENTS ?= 50 100 200 400 650
##   TESTS="..."        the tests to run                           [uc ut hydro tx<each>]
TESTS ?= uc ut hydro $(addprefix tx,$(CONFINEMENTS))

## The scan as read (00-scan, only when one of these is given; docs/own-scan.md):
##   VOXEL_SIZE=<m>     voxel size, m (one value, or "x y z"), for a scan that does not state
##                      it or states it wrong
VOXEL_SIZE ?=
##   ROI=x0:x1,y0:y1,z0:z1  the voxels to keep (indices from 0, x1 excluded; a missing bound is
##                      the scan's edge); positions such as CUBE_CENTRE are then in the box's
##                      frame, whose corner is 00-scan/report.json's source_origin_m
ROI ?=
##   ROI_MM=x0:x1,y0:y1,z0:z1  the same box in mm from the scan's corner (instead of ROI)
ROI_MM ?=
##   BINNING=<b>        mean over b x b x b blocks, voxels b times larger (the box a multiple
##                      of b on every axis)                          [1]
BINNING ?= 1
##   REMOVE_RINGS=yes|no  take ring artefacts out before the segmentation (convert-scan
##                      --remove-rings, about the scan's centre or RING_CENTRE)   [no]
REMOVE_RINGS ?= no
$(call yes_or_no,REMOVE_RINGS)
##   RING_CENTRE="x y"  axis of rotation in the scan's slice, voxels     [the slice's centre]
RING_CENTRE ?=
# Like DEM_LAUNCH, these reach recipes from the environment too.
$(foreach v,VOXEL_SIZE ROI ROI_MM BINNING RING_CENTRE,$(if $(filter environment%,$(origin $(v))),\
  $(call check_words,$(v))))

## Segmentation (01-pores, 02-aggregates; skipped when LABELS is given):
##   POROSITY=<f>       entrapped pore fraction of the concrete, measured (the paper: 3.5 %) [0.035]
POROSITY ?= 0.035
##   SEGMENT_WINDOW=<n> side of the standard-deviation window, voxels (odd) [segment-aggregates']
SEGMENT_WINDOW ?=
##   MIN_AGGREGATE_SIZE=<mm> smaller aggregates are removed            [segment-aggregates']
MIN_AGGREGATE_SIZE ?=

include $(PIPELINES)/packing.mk

## Phases of the spheres (05-specimen):
##   TAG_RULE=centre|volume|balanced  phase of a sphere: at its centre (the paper), by majority,
##                      or centre then balanced to the cube's fractions (tag-phases --help) [centre]
TAG_RULE ?= centre
##   CUBE_CENTRE="x y z" where the cube sits in the scan, m      [the specimen's centroid]
CUBE_CENTRE ?=

.PHONY: all specimen
.DEFAULT_GOAL := all

SPECIMEN_DIR := $(OUT)/05-specimen
SPECIMEN     := $(SPECIMEN_DIR)/specimen.h5

# --- 01-02: segmentation of the scan (paper §2.1) ----------------------------------------------
# The scan's files are the prerequisites: a slice directory's own date does not change with
# its slices' content.
SCAN_FILES := $(if $(wildcard $(SCAN)/.),$(wildcard $(SCAN)/*),$(SCAN) \
              $(wildcard $(basename $(SCAN)).raw))
# A slice whose name Make cannot read would split or run as syntax: refused, like SCAN itself.
$(foreach f,$(if $(wildcard $(SCAN)/.),$(SCAN_FILES)),$(if $(filter $(SCAN)/%,$(f)),\
  $(if $(call path_specials_in,$(f)),$(error the scan holds '$(call printable,$(f))', a file \
  name with $(call path_specials_in,$(f)) that Make cannot use: rename it)),$(error the scan \
  holds a file whose name has a blank $(open)near '$(f)'$(close) that Make cannot use: rename it)))
# 00-scan: the box, binned, with its voxel size, as a VDB the segmentation reads instead.
SCAN_DIR  := $(OUT)/00-scan
SCAN_ARGS = $(if $(VOXEL_SIZE),--voxel-size $(VOXEL_SIZE)) $(if $(ROI),--roi $(ROI)) \
            $(if $(ROI_MM),--roi-mm $(ROI_MM)) \
            $(if $(filter-out 1,$(BINNING)),--bin $(BINNING)) \
            $(if $(filter yes,$(REMOVE_RINGS)),--remove-rings \
              $(if $(RING_CENTRE),--ring-centre $(RING_CENTRE)))
SEGMENT_SCAN       := $(if $(strip $(SCAN_ARGS)),$(SCAN_DIR)/scan.vdb,$(SCAN))
SEGMENT_SCAN_FILES := $(if $(strip $(SCAN_ARGS)),$(SEGMENT_SCAN),$(SCAN_FILES))
$(SCAN_DIR)/params: FORCE
	$(call write_params,$(SCAN_ARGS))
$(SCAN_DIR)/scan.vdb: $(SCAN_FILES) $(SCAN_DIR)/params $(call tool,convert-scan)
	$(BIN)/convert-scan $(SCAN) $@ $(SCAN_ARGS) --report $(@D)/report.json -q
.PHONY: scan
##   scan        the scan as the segmentation reads it (00-scan/scan.vdb, with ROI, BINNING,
##               VOXEL_SIZE or REMOVE_RINGS=yes)
scan: $(SEGMENT_SCAN_FILES)
PORES_DIR      := $(OUT)/01-pores
AGGREGATES_DIR := $(OUT)/02-aggregates
PORES_ARGS = --porosity $(POROSITY)
AGGREGATES_ARGS = $(if $(SEGMENT_WINDOW),--window $(SEGMENT_WINDOW)) \
                  $(if $(MIN_AGGREGATE_SIZE),--min-aggregate-size $(MIN_AGGREGATE_SIZE))
# The scan read is a parameter too: giving or dropping ROI switches between two inputs.
$(PORES_DIR)/params: FORCE
	$(call write_params,$(SEGMENT_SCAN) $(PORES_ARGS))
$(PORES_DIR)/pores.vdb: $(SEGMENT_SCAN_FILES) $(PORES_DIR)/params $(call tool,segment-pores)
	$(BIN)/segment-pores $(SEGMENT_SCAN) -o $@ $(PORES_ARGS) --report $(@D)/report.json -q
$(AGGREGATES_DIR)/params: FORCE
	$(call write_params,$(AGGREGATES_ARGS))
$(AGGREGATES_DIR)/phases.vdb: $(SEGMENT_SCAN_FILES) $(PORES_DIR)/pores.vdb \
    $(AGGREGATES_DIR)/params $(call tool,segment-aggregates)
	$(BIN)/segment-aggregates $(SEGMENT_SCAN) --pores $(PORES_DIR)/pores.vdb -o $@ \
	  $(AGGREGATES_ARGS) --slice-png $(@D)/slice.png --histogram-png $(@D)/histogram.png \
	  --histogram-svg $(@D)/histogram.svg \
	  --report $(@D)/report.json -q
.PHONY: segmentation
##   segmentation  the phase labels of the scan (02-aggregates/phases.vdb)
segmentation: $(AGGREGATES_DIR)/phases.vdb
LABELS_FILE := $(or $(LABELS),$(AGGREGATES_DIR)/phases.vdb)

# --- 05: phases of the spheres from the segmented scan ------------------------------------------
TAG_ARGS = --rule $(TAG_RULE) $(if $(CUBE_CENTRE),--centre $(CUBE_CENTRE))
$(SPECIMEN_DIR)/params: FORCE
	$(call write_params,$(TAG_ARGS))
$(SPECIMEN): $(PACKING) $(LABELS_FILE) $(if $(LABELS),$(wildcard $(basename $(LABELS)).raw)) \
    $(AGGREGATE_IDS) $(if $(AGGREGATE_IDS),$(wildcard $(basename $(AGGREGATE_IDS)).raw)) \
    $(SPECIMEN_DIR)/params $(call tool,tag-phases)
	$(BIN)/tag-phases -p $< -l $(LABELS_FILE) -o $@ $(TAG_ARGS) --vtu $(@D)/cells.vtu \
	  $(if $(AGGREGATE_IDS),--aggregate-ids $(AGGREGATE_IDS)) --report $(@D)/report.json -q
##   specimen    the numerical concrete specimen (05-specimen/specimen.h5)
specimen: $(SPECIMEN)

# --- 06: loading tests; 07-08: curves and figures -----------------------------------------------
MATERIALS_MODEL     ?= $(PIPELINES)/materials/model.toml
MATERIALS_MORTAR    ?= $(PIPELINES)/materials/mortar.toml
MATERIALS_AGGREGATE ?= $(PIPELINES)/materials/rock.toml
MATERIALS_INTERFACE ?= $(PIPELINES)/materials/interface.toml
include $(PIPELINES)/tests.mk
RESULTS_DIR := $(TESTS_DIR)
# Every figure says where its micro-parameters come from (curves.mk FIGURE_CAPTION).
FIGURE_CAPTION ?= $(if $(filter $(PIPELINES)/materials/%,$(MATERIALS_MORTAR)),illustrative \
  micro-parameters (pipelines/materials) not calibrated: the model behaviour and not R30A7,\
  micro-parameters: $(notdir $(MATERIALS_MORTAR) $(MATERIALS_AGGREGATE) $(MATERIALS_INTERFACE)))
include $(PIPELINES)/curves.mk

## Targets:
##   all         every stage, up to the curves and figures (default)
all: $(TESTS_OUTPUTS) $(CURVES_OUTPUTS) $(FIGURES_OUTPUTS) $(if $(LABELS),,$(AGGREGATES_DIR)/phases.vdb)
