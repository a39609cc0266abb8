# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_dem_run_tool SOURCES test_dem_run.cpp
  DEPS tomodem::h5 tomodem::packing tomodem_dem_test_packings tomodem_dem_test_xdmf
  nlohmann_json::nlohmann_json
  LABELS dem tools)
add_dependencies(test_dem_run_tool dem-run)
tomodem_test(test_dem_run_checkpoint SOURCES test_dem_run_checkpoint.cpp
  DEPS tomodem::h5 tomodem::packing tomodem_dem_test_packings nlohmann_json::nlohmann_json
  LABELS dem tools)
add_dependencies(test_dem_run_checkpoint dem-run)
