# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_test(test_segment SOURCES test_local_std.cpp test_histogram.cpp test_components.cpp
  test_distance.cpp test_grains.cpp test_background.cpp test_pores.cpp test_aggregates.cpp test_scoring.cpp
  test_figures.cpp test_ring_removal.cpp
  DEPS tomodem::segment tomodem::phantom OpenMP::OpenMP_CXX ${OpenCV_LIBS} LABELS segment)
