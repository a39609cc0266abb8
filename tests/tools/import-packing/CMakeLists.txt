# SPDX-License-Identifier: GPL-3.0-or-later
# import-packing's text formats, and the peer codes that read and write them (LIGGGHTS, LAMMPS
# and YADE, each tested when installed).
tomodem_test(test_import_packing SOURCES test_import_packing.cpp
  DEPS tomodem::packing nlohmann_json::nlohmann_json LABELS tools packing)
add_dependencies(test_import_packing import-packing)
target_include_directories(test_import_packing PRIVATE ${CMAKE_SOURCE_DIR}/tests/packing)
