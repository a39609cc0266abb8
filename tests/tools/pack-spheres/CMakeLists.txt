# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_pack_spheres_tool SOURCES test_pack_spheres.cpp
  DEPS tomodem::mesh tomodem::packing nlohmann_json::nlohmann_json LABELS tools packer)
target_include_directories(test_pack_spheres_tool PRIVATE ${CMAKE_SOURCE_DIR}/tests/mesh)
add_dependencies(test_pack_spheres_tool mesh-cube pack-spheres)
