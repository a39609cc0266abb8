# SPDX-License-Identifier: GPL-3.0-or-later
# Segmentation of CT scans into the paper's phases (§2.1): local statistics filters, histogram
# and valley search, background removal, connected components, scoring against a truth volume.
tomodem_module(segment
  SOURCES local_std.cpp histogram.cpp components.cpp background.cpp pores.cpp distance.cpp aggregates.cpp grains.cpp phases.cpp scoring.cpp figures.cpp scan_input.cpp label_output.cpp ring_removal.cpp
  DEPS tomodem::volume tomodem::cli tomodem::core OpenMP::OpenMP_CXX fmt::fmt)
target_link_libraries(tomodem_segment PRIVATE ${OpenCV_LIBS})
# sqrt of values that are non-negative by construction: no errno, so loops over it vectorize.
target_compile_options(tomodem_segment PRIVATE -fno-math-errno)
