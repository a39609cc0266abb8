# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_calibrate_tool SOURCES test_calibrate_tool.cpp
  DEPS tomodem::dem tomodem::packing tomodem_dem_test_packings nlohmann_json::nlohmann_json
  LABELS calibrate tools)
add_dependencies(test_calibrate_tool calibrate)
