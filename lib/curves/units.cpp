#include "curves/units.hpp"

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

} // namespace tomodem::curves
