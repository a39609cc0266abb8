# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_convert_scan_tool SOURCES test_convert_scan.cpp
  DEPS tomodem::volume TIFF::TIFF LABELS tools volume)
add_dependencies(test_convert_scan_tool convert-scan)
