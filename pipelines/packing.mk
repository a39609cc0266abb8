# SPDX-License-Identifier: GPL-3.0-or-later
# pipelines/packing.mk: the specimen cube's tetrahedral mesh (03-mesh, mesh-cube) and its
# sphere packing (04-packing, pack-spheres, Jerier et al. 2009). Included by concrete.mk (which
# then tags the spheres with the scan's phases) and by the homogeneous mortar.mk and rock.mk
# (whose spheres stay untagged: one material).

ifndef PACKING_MK_INCLUDED
PACKING_MK_INCLUDED := 1
include $(dir $(lastword $(MAKEFILE_LIST)))common.mk

## Specimen cube and packing (packing.mk):
##   CUBE_EDGE=<m>      edge of the specimen cube                            [0.018]
CUBE_EDGE ?= 0.018
##   SPHERES=<n>        spheres wanted in the packing (the paper: 9449)       [9449]
SPHERES ?= 9449
##   RADIUS_RATIO=<r>   rmax / rmin of the packing                             [4]
RADIUS_RATIO ?= 4
##   PACKING_SEED=<n>   seed of the packing                                    [1]
PACKING_SEED ?= 1

$(call tool_rules,mesh-cube pack-spheres)
MESH_DIR    := $(OUT)/03-mesh
PACKING_DIR := $(OUT)/04-packing
PACKING     := $(PACKING_DIR)/packing.h5

MESH_ARGS = --cube $(CUBE_EDGE) --spheres $(SPHERES) --radius-ratio $(RADIUS_RATIO)
$(MESH_DIR)/params: FORCE
	$(call write_params,$(MESH_ARGS))
$(MESH_DIR)/mesh.h5: $(MESH_DIR)/params $(call tool,mesh-cube)
	$(BIN)/mesh-cube -o $@ $(MESH_ARGS) --vtu $(@D)/mesh.vtu --report $(@D)/report.json -q

PACKING_ARGS = --spheres $(SPHERES) --radius-ratio $(RADIUS_RATIO) --seed $(PACKING_SEED)
$(PACKING_DIR)/params: FORCE
	$(call write_params,$(PACKING_ARGS))
$(PACKING): $(MESH_DIR)/mesh.h5 $(PACKING_DIR)/params $(call tool,pack-spheres)
	$(BIN)/pack-spheres -m $< -o $@ $(PACKING_ARGS) --vtp $(@D)/packing.vtp \
	  --report $(@D)/report.json -q

.PHONY: packing
##   packing     the sphere packing (04-packing/packing.h5)
packing: $(PACKING)

endif
