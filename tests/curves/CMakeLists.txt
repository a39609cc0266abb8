# SPDX-License-Identifier: GPL-3.0-or-later
# Synthetic dem-run results with known slopes, peaks and transitions, shared with the tool and
# pipeline tests.
add_library(tomodem_curves_test_support STATIC synthetic_result.cpp)
target_include_directories(tomodem_curves_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(tomodem_curves_test_support PRIVATE ${TOMODEM_WARNINGS})
target_link_libraries(tomodem_curves_test_support PUBLIC tomodem::curves tomodem::h5)

tomodem_test(test_curves
  SOURCES test_smoothing.cpp test_findings.cpp test_history.cpp test_history_csv.cpp test_limit_states.cpp
          test_path_stages.cpp test_curve_csv.cpp test_plot.cpp test_gnuplot_escaping.cpp test_figure.cpp
  DEPS tomodem::curves tomodem_curves_test_support LABELS curves)
