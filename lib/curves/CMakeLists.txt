# SPDX-License-Identifier: GPL-3.0-or-later
tomodem_module(curves
  SOURCES units.cpp history.cpp curve_table.cpp history_csv.cpp curve.cpp smoothing.cpp
          limit_states.cpp path_stages.cpp curve_csv.cpp findings.cpp plot.cpp figure.cpp
  DEPS tomodem::h5 tomodem::core Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt)
