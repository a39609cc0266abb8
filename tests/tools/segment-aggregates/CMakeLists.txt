# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_segment_aggregates_tool SOURCES test_segment_aggregates.cpp
  DEPS tomodem::segment nlohmann_json::nlohmann_json ${OpenCV_LIBS} LABELS tools segment)
target_include_directories(test_segment_aggregates_tool PRIVATE
  ${CMAKE_SOURCE_DIR}/tests/tools/segment-pores)
add_dependencies(test_segment_aggregates_tool make-phantom segment-pores segment-aggregates
  score-segmentation convert-scan)
