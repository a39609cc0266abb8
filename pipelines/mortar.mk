# SPDX-License-Identifier: GPL-3.0-or-later
# pipelines/mortar.mk: the homogeneous mortar specimen of the paper's §4.1 (Figures 8 and 9):
# every sphere one material, loaded in uniaxial and triaxial compression, to identify the
# mortar-mortar parameters (pipelines/materials/mortar.toml) against measured curves
# (EXPERIMENTAL_uniaxial_compression=..., EXPERIMENTAL_triaxial=...).
#
#   make -f pipelines/mortar.mk [-j2] [OUT=out/mortar] [PARAM=value ...]
#
# Folders: 03-mesh, 04-packing (untagged spheres, which dem-run gives the [materials.mortar]
# set), 06-tests/<test>, 07-curves/<test>, 08-figures.

## Homogeneous mortar specimen (mortar.mk):
include $(dir $(lastword $(MAKEFILE_LIST)))common.mk
##   OUT=<dir>          where every stage writes its folder        [out/mortar]
OUT ?= out/mortar
##   CONFINEMENTS="..." triaxial confining pressures, MPa          [50 100 200 400 650]
CONFINEMENTS ?= 50 100 200 400 650
##   TESTS="..."        the tests to run                           [uc tx<each>]
TESTS ?= uc $(addprefix tx,$(CONFINEMENTS))
MATERIALS_MODEL  ?= $(PIPELINES)/materials/model.toml
MATERIALS_MORTAR ?= $(PIPELINES)/materials/mortar.toml
include $(PIPELINES)/homogeneous.mk
