# SPDX-License-Identifier: GPL-3.0-or-later
# The paper's identification of the micro-parameters (§3.3), run on the library's own model.
tomodem_module(calibrate SOURCES hentz.cpp measure.cpp search.cpp elastic.cpp strength.cpp compaction.cpp friction.cpp interface.cpp targets_file.cpp report.cpp DEPS
                   tomodem::dem tomodem::curves tomodem_toml Boost::headers nlohmann_json::nlohmann_json fmt::fmt)
