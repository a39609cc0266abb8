# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_tag_phases_tool SOURCES test_tag_phases.cpp
  DEPS tomodem::packing tomodem::volume nlohmann_json::nlohmann_json LABELS tools tag)
target_include_directories(test_tag_phases_tool PRIVATE ${CMAKE_SOURCE_DIR}/tests/tools/pack-spheres)
add_dependencies(test_tag_phases_tool mesh-cube pack-spheres tag-phases convert-scan)
