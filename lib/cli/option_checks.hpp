// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Checks of numeric options, shared by every tool. CLI11's own Range and PositiveNumber let NaN
// through (every comparison with it is false), and CLI11 reads "-1" into an unsigned count as
// a huge number, so the value is checked on the text as given, before it is converted.
#include <CLI/CLI.hpp>

namespace tomodem::cli {

/// A finite number > 0: a length, a rate, a ratio, a count of steps or spheres.
CLI::Validator positive();
/// A finite number >= 0: a noise level, a fraction, a count where 0 means none or all.
CLI::Validator non_negative();
/// Any finite number (a position, a gray level).
CLI::Validator finite();
/// A finite number in [lo, hi].
CLI::Validator in_range(double lo, double hi);

} // namespace tomodem::cli
