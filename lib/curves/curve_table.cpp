// SPDX-License-Identifier: GPL-3.0-or-later
#include "curves/curve_table.hpp"

#include "core/error.hpp"
#include "core/text.hpp"
#include "curves/units.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <optional>

namespace tomodem::curves {

namespace {

std::vector<std::string_view> split_commas(std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t start = 0;
    while (true) {
        const auto comma = line.find(',', start);
        out.push_back(trim(line.substr(start, comma - start)));
        if (comma == std::string_view::npos)
            return out;
        start = comma + 1;
    }
}

struct Column {
    Quantity quantity;
    double factor; // to SI
};

/// The quantity and unit factor a header name stands for; nothing for columns we ignore.
std::optional<Column> recognise(const std::string& path, std::string_view name,
                                const std::map<std::string, std::string>& metadata) {
    static const std::pair<const char*, Quantity> strains[] = {
        {"eps_a", Quantity::eps_a}, {"eps_t", Quantity::eps_t}, {"eps_v", Quantity::eps_v}};
    static const std::pair<const char*, Quantity> stresses[] = {{"sigma_a", Quantity::sigma_a},
                                                                {"sigma_l", Quantity::sigma_l},
                                                                {"q", Quantity::q},
                                                                {"p", Quantity::p}};
    if (name == "stage")
        return Column{Quantity::stage, 1.0};
    if (name == "step")
        return Column{Quantity::step, 1.0};
    if (name == "time_s")
        return Column{Quantity::time, 1.0};
    const auto suffix_of = [&](const char* base) -> std::optional<std::string_view> {
        const std::string_view b(base);
        if (name == b)
            return std::string_view();
        if (name.size() > b.size() + 1 && name.substr(0, b.size()) == b && name[b.size()] == '_')
            return name.substr(b.size() + 1);
        return std::nullopt;
    };
    for (const auto& [base, quantity] : strains)
        if (const auto suffix = suffix_of(base)) {
            const auto factor = strain_unit_to_ratio(*suffix);
            if (!factor)
                throw InputError(fmt::format("'{}': column '{}' has an unknown strain unit '{}' "
                                             "(use no suffix for a ratio, or _pct)",
                                             path, name, *suffix));
            return Column{quantity, *factor};
        }
    const auto stated = metadata.find("stress_unit");
    for (const auto& [base, quantity] : stresses)
        if (const auto suffix = suffix_of(base)) {
            const std::string unit =
                suffix->empty() && stated != metadata.end() ? stated->second : std::string(*suffix);
            const auto factor = stress_unit_to_pa(unit);
            if (!factor)
                throw InputError(fmt::format("'{}': column '{}' needs a stress unit suffix "
                                             "(_Pa, _kPa, _MPa or _GPa), or a '# stress_unit: "
                                             "MPa' line before the header",
                                             path, name));
            return Column{quantity, *factor};
        }
    return std::nullopt;
}

} // namespace

std::string CurveTable::header_list() const {
    std::string found;
    for (const auto& h : header)
        found += (found.empty() ? "" : ", ") + h;
    return found.empty() ? "none" : found;
}

CurveTable read_curve_table(const std::filesystem::path& path, const std::string& what) {
    std::ifstream in(path);
    if (!in)
        throw InputError("cannot read " + what + " '" + path.string() + "'");
    CurveTable t;
    t.source = path.string();
    const std::string& src = t.source;

    std::string line;
    std::size_t line_no = 0;
    std::vector<std::optional<Column>> columns;
    std::map<Quantity, std::string> seen; // quantity -> column name, to refuse duplicates
    while (std::getline(in, line)) {
        ++line_no;
        const std::string_view s = trim(line);
        if (s.empty())
            continue;
        if (s.front() == '#') {
            const std::string_view meta = trim(s.substr(1));
            const auto colon = meta.find(':');
            if (colon != std::string_view::npos)
                t.metadata.emplace(std::string(trim(meta.substr(0, colon))),
                                   std::string(trim(meta.substr(colon + 1))));
            continue;
        }
        const auto fields = split_commas(s);
        if (t.header.empty()) {
            for (const auto f : fields) {
                t.header.emplace_back(f);
                columns.push_back(recognise(src, f, t.metadata));
                if (columns.back()) {
                    auto [it, fresh] = seen.emplace(columns.back()->quantity, std::string(f));
                    if (!fresh)
                        throw InputError(fmt::format("'{}': columns '{}' and '{}' give the same "
                                                     "quantity",
                                                     src, it->second, f));
                }
            }
            continue;
        }
        if (fields.size() != t.header.size())
            throw InputError(fmt::format("'{}' line {}: {} fields, but the header has {}", src,
                                         line_no, fields.size(), t.header.size()));
        for (std::size_t k = 0; k < fields.size(); ++k) {
            if (!columns[k])
                continue;
            double v = 0;
            if (!parse_double(fields[k], v) || !std::isfinite(v))
                throw InputError(fmt::format("'{}' line {}: '{}' in column '{}' is not a finite "
                                             "number",
                                             src, line_no, fields[k], t.header[k]));
            t.values[columns[k]->quantity].push_back(v * columns[k]->factor);
        }
        ++t.rows;
    }
    return t;
}

} // namespace tomodem::curves
