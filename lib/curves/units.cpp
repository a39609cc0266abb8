// SPDX-License-Identifier: GPL-3.0-or-later
#include "curves/units.hpp"

#include "core/text.hpp"

#include <cctype>
#include <cmath>

namespace tomodem::curves {

std::optional<double> stress_unit_to_pa(std::string_view unit) {
    if (unit == "Pa")
        return 1.0;
    if (unit == "kPa")
        return 1e3;
    if (unit == "MPa")
        return 1e6;
    if (unit == "GPa")
        return 1e9;
    return std::nullopt;
}

std::optional<double> strain_unit_to_ratio(std::string_view unit) {
    if (unit.empty() || unit == "1" || unit == "-" || unit == "m/m")
        return 1.0;
    if (unit == "%" || unit == "pct")
        return 0.01;
    return std::nullopt;
}

std::optional<StressText> parse_stress_text(std::string_view text) {
    text = trim(text);
    std::size_t split = text.size();
    while (split > 0 && std::isalpha(static_cast<unsigned char>(text[split - 1])))
        --split;
    StressText out;
    if (!parse_double(trim(text.substr(0, split)), out.value) || !std::isfinite(out.value))
        return std::nullopt;
    out.has_unit = split < text.size();
    if (out.has_unit) {
        const auto factor = stress_unit_to_pa(text.substr(split));
        if (!factor)
            return std::nullopt;
        out.value *= *factor;
    }
    return out;
}

} // namespace tomodem::curves
