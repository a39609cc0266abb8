# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_packer SOURCES test_sphere_geometry.cpp test_jerier_packer.cpp test_packing_stats.cpp
  DEPS tomodem::packer tomodem::mesh LABELS packer)
target_include_directories(test_packer PRIVATE ${CMAKE_SOURCE_DIR}/tests/mesh)
