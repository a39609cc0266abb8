// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/io/material_file.hpp"

#include "dem/model/material_keys.hpp"

#include <cmath>
#include <fmt/format.h>

namespace tomodem::dem::io {

namespace {

std::string toml_number(double x) {
    if (std::isinf(x))
        return x > 0 ? "inf" : "-inf";
    return fmt::format("{}", x); // the shortest text that reads back to the same double
}

} // namespace

std::string material_file_text(const model::InteractionMaterial& m, double density_kg_m3,
                               const std::string& header) {
    std::string out = header;
    out += fmt::format("{:<31} = {:<24} # kg/m^3\n", "density", toml_number(density_kg_m3));
    for (const auto& k : model::material_keys)
        out += fmt::format("{:<31} = {:<24} # {}, {}\n", k.name,
                           toml_number(m.*k.member / k.unit_in_si), k.symbol, k.unit);
    return out;
}

} // namespace tomodem::dem::io
