// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibrate/targets_file.hpp"

#include "core/error.hpp"
#include "dem/io/toml_text.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <set>
#include <sstream>

namespace tomodem::calibrate {

namespace {

/// A table of the file whose keys are all known.
class Entry {
public:
    Entry(const toml::value& v, std::string name, const std::string& file)
        : v_(v), name_(std::move(name)), file_(file) {
        if (!v_.is_table())
            fail(v_, fmt::format("'{}' must be a table", name_));
    }

    [[noreturn]] void fail(const toml::value& at, const std::string& what) const {
        throw InputError(fmt::format("{}:{}: {}", file_, at.location().line(), what));
    }

    const toml::value& required(const std::string& key) {
        known_.insert(key);
        if (v_.as_table().count(key) == 0)
            fail(v_, fmt::format("'{}' needs a '{}'", name_, key));
        return v_.as_table().at(key);
    }

    double number(const std::string& key, double lowest, double highest) {
        const auto& v = required(key);
        const double x = v.is_integer()    ? static_cast<double>(v.as_integer())
                         : v.is_floating() ? v.as_floating()
                                           : NAN;
        if (!(x >= lowest && x <= highest))
            fail(v, fmt::format("'{}.{}' must be a number from {} to {}", name_, key, lowest,
                                highest));
        return x;
    }

    std::string text(const std::string& key) {
        const auto& v = required(key);
        if (!v.is_string() || v.as_string().str.empty())
            fail(v, fmt::format("'{}.{}' must be a non-empty string", name_, key));
        return v.as_string().str;
    }

    void finish() const {
        for (const auto& [key, value] : v_.as_table())
            if (known_.count(key) == 0)
                fail(value, fmt::format("unknown key '{}.{}'", name_, key));
    }

private:
    const toml::value& v_;
    std::string name_;
    const std::string& file_;
    std::set<std::string> known_;
};

} // namespace

bool is_assumption(const std::string& source) {
    return source.rfind("assumption", 0) == 0;
}

TargetsFile read_targets_file(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in)
        throw InputError("cannot read targets file '" + path.string() + "'");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string file = path.string();
    const toml::value root = dem::io::parse_toml(ss.str(), file);
    TargetsFile out;
    // value bounds: SI, wide enough for any concrete, mortar or rock
    struct Scalar {
        const char* key;
        std::optional<SourcedValue> TargetsFile::*member;
        double lowest, highest;
    };
    const Scalar scalars[] = {
        {"young_modulus", &TargetsFile::young_modulus, 1e6, 1e12},
        {"poisson_ratio", &TargetsFile::poisson_ratio, 0, 0.5},
        {"compressive_strength", &TargetsFile::compressive_strength, 1e3, 1e10},
        {"tensile_strength", &TargetsFile::tensile_strength, 1e3, 1e10}};
    for (const auto& [key, v] : root.as_table()) {
        if (key == "material") {
            if (!v.is_string())
                throw InputError(
                    fmt::format("{}:{}: 'material' must be a string", file, v.location().line()));
            out.material = v.as_string().str;
            continue;
        }
        if (key == "hydrostatic_curve") {
            Entry e(v, key, file);
            out.hydrostatic_curve = std::filesystem::path(e.text("file"));
            if (out.hydrostatic_curve->is_relative())
                out.hydrostatic_curve = path.parent_path() / *out.hydrostatic_curve;
            out.hydrostatic_curve_source = e.text("source");
            e.finish();
            continue;
        }
        if (key == "strength_priority") {
            Entry e(v, key, file);
            out.strength_priority = e.text("value");
            if (*out.strength_priority != "both" && *out.strength_priority != "compressive")
                throw InputError(fmt::format("{}:{}: 'strength_priority.value' must be \"both\" or "
                                             "\"compressive\"",
                                             file, v.location().line()));
            out.strength_priority_source = e.text("source");
            e.finish();
            continue;
        }
        if (key == "triaxial_limit") {
            if (!v.is_array())
                throw InputError(fmt::format("{}:{}: 'triaxial_limit' must be an array of tables "
                                             "([[triaxial_limit]])",
                                             file, v.location().line()));
            std::size_t i = 0;
            for (const auto& x : v.as_array()) {
                Entry e(x, fmt::format("triaxial_limit[{}]", ++i), file);
                SourcedTriaxialLimit t;
                t.target.confining_pressure = e.number("confining_pressure", 1e3, 1e10);
                t.target.limit_deviator = e.number("limit_deviator", 1e3, 1e11);
                t.source = e.text("source");
                e.finish();
                out.triaxial_limits.push_back(t);
            }
            continue;
        }
        const auto s = std::find_if(std::begin(scalars), std::end(scalars),
                                    [&](const Scalar& c) { return key == c.key; });
        if (s == std::end(scalars))
            throw InputError(
                fmt::format("{}:{}: unknown key '{}'", file, v.location().line(), key));
        Entry e(v, key, file);
        out.*(s->member) = SourcedValue{e.number("value", s->lowest, s->highest), e.text("source")};
        e.finish();
    }
    return out;
}

} // namespace tomodem::calibrate
