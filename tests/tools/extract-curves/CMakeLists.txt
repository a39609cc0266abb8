# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_extract_curves SOURCES test_extract_curves.cpp test_csv_histories.cpp test_paths.cpp
  DEPS tomodem_curves_test_support tomodem::packing tomodem_dem_test_packings
       nlohmann_json::nlohmann_json LABELS curves tools)
add_dependencies(test_extract_curves extract-curves dem-run)
