// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli/option_checks.hpp"

#include "core/text.hpp"

#include <cmath>
#include <fmt/format.h>

namespace tomodem::cli {

namespace {

CLI::Validator number_check(std::string description, double lo, double hi, bool open_low) {
    return CLI::Validator(
        [=](std::string& text) -> std::string {
            double v = 0;
            if (!parse_double(text, v) || !std::isfinite(v) || v < lo || v > hi ||
                (open_low && v == lo))
                return "must be a finite number" + (description.empty() ? "" : " " + description) +
                       ", not '" + text + "'";
            return {};
        },
        description.empty() ? "FINITE" : description);
}

} // namespace

CLI::Validator positive() {
    return number_check("> 0", 0, HUGE_VAL, true);
}

CLI::Validator non_negative() {
    return number_check(">= 0", 0, HUGE_VAL, false);
}

CLI::Validator finite() {
    return number_check("", -HUGE_VAL, HUGE_VAL, false);
}

CLI::Validator in_range(double lo, double hi) {
    return number_check(fmt::format("in [{:g}, {:g}]", lo, hi), lo, hi, false);
}

} // namespace tomodem::cli
