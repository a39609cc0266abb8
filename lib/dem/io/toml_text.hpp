// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// TOML text as the scene and the calibration targets read it: refused in one line, naming the
// file and line, when it is not UTF-8, nests deeper than any of ours, or does not parse.
#include <string>
#include <toml.hpp>

namespace tomodem::dem::io {

/// Parses `text`, named `file` in its errors; throws InputError.
toml::value parse_toml(const std::string& text, const std::string& file);

} // namespace tomodem::dem::io
