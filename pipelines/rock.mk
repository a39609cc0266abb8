# SPDX-License-Identifier: GPL-3.0-or-later
# pipelines/rock.mk: the homogeneous rock specimen of the paper's §4.2 (Figure 10), the
# quartzite sandstone of the aggregates: uniaxial compression, triaxial compression at 50 MPa
# and hydrostatic compression, to identify the aggregate-aggregate parameters
# (pipelines/materials/rock.toml) against measured curves (EXPERIMENTAL_<type>=...).
#
#   make -f pipelines/rock.mk [-j2] [OUT=out/rock] [PARAM=value ...]
#
# The spheres are untagged and dem-run gives untagged spheres the [materials.mortar] set, so
# the scenes carry the rock's parameters under that name: the specimen is one material.

## Homogeneous rock specimen (rock.mk):
include $(dir $(lastword $(MAKEFILE_LIST)))common.mk
##   OUT=<dir>          where every stage writes its folder        [out/rock]
OUT ?= out/rock
##   TESTS="..."        the tests to run                           [uc tx50 hydro]
TESTS ?= uc hydro tx50
MATERIALS_MODEL  ?= $(PIPELINES)/materials/model.toml
MATERIALS_MORTAR ?= $(PIPELINES)/materials/rock.toml
include $(PIPELINES)/homogeneous.mk
