# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_segment_pores_tool SOURCES test_segment_pores.cpp
  DEPS tomodem::segment tomodem::phantom nlohmann_json::nlohmann_json LABELS tools segment)
add_dependencies(test_segment_pores_tool make-phantom segment-pores)
