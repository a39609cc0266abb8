# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_mesh_cube_tool SOURCES test_mesh_cube.cpp
  DEPS tomodem::mesh nlohmann_json::nlohmann_json LABELS tools mesh)
target_include_directories(test_mesh_cube_tool PRIVATE ${CMAKE_SOURCE_DIR}/tests/tools/pack-spheres)
add_dependencies(test_mesh_cube_tool mesh-cube)
