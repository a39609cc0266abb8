# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_score_segmentation_tool SOURCES test_score_segmentation.cpp
  DEPS tomodem::volume nlohmann_json::nlohmann_json LABELS tools segment)
target_include_directories(test_score_segmentation_tool PRIVATE
  ${CMAKE_SOURCE_DIR}/tests/tools/segment-pores)
add_dependencies(test_score_segmentation_tool make-phantom score-segmentation convert-scan)
