// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The units extract-curves accepts on input (HDF5 "unit" attributes, CSV column suffixes) and
// their factors to SI, so a file written in MPa or in percent is converted rather than misread.
#include <optional>
#include <string_view>

namespace tomodem::curves {

/// Factor to Pa for "Pa", "kPa", "MPa", "GPa"; nothing for anything else.
std::optional<double> stress_unit_to_pa(std::string_view unit);

/// Factor to a dimensionless strain for "", "1", "-", "m/m" (1) and "%" or "pct" (0.01).
std::optional<double> strain_unit_to_ratio(std::string_view unit);

/// A finite number optionally followed by a stress unit ("50MPa", "5e7"), in Pa when it has one;
/// nothing for anything else.
struct StressText {
    double value = 0;
    bool has_unit = false;
};
std::optional<StressText> parse_stress_text(std::string_view text);

} // namespace tomodem::curves
