# SPDX-License-Identifier: GPL-3.0-or-later
# Command-line behaviour of the foundation tools: make-phantom, convert-scan, import-packing,
# tomodem-info (conventions shared by every tool: help, version, exit codes, atomic outputs).
tomodem_test(test_foundation_tools SOURCES test_conventions.cpp test_bad_input.cpp
  test_round_trips.cpp test_output_safety.cpp DEPS tomodem::volume tomodem::packing tomodem_hdf5 ${OpenCV_LIBS} nlohmann_json::nlohmann_json LABELS tools)
add_dependencies(test_foundation_tools make-phantom convert-scan import-packing tomodem-info)
