// SPDX-License-Identifier: GPL-3.0-or-later
#include "packing/packing.hpp"

#include "core/error.hpp"
#include "h5/file.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <unordered_set>

namespace tomodem::packing {

void Packing::add(const std::array<double, 3>& centre, double r) {
    position.push_back(centre);
    radius.push_back(r);
    id.push_back(id.empty() ? 0 : id.back() + 1);
    phase.push_back(0);
    if (!aggregate_id.empty())
        aggregate_id.push_back(-1);
}

void validate(const Packing& p, const std::string& source) {
    const std::size_t n = p.radius.size();
    auto bad = [&](const std::string& what) { throw InputError("'" + source + "': " + what); };
    if (p.position.size() != n)
        bad("/spheres/position and /spheres/radius differ in length");
    if (p.id.size() != n)
        bad("/spheres/id and /spheres/radius differ in length");
    if (p.phase.size() != n)
        bad("/spheres/phase and /spheres/radius differ in length");
    if (!p.aggregate_id.empty() && p.aggregate_id.size() != n)
        bad("/spheres/aggregate_id and /spheres/radius differ in length");
    for (std::size_t i = 0; i < n; ++i) {
        for (double c : p.position[i])
            if (!std::isfinite(c))
                bad(fmt::format("/spheres/position row {} is not finite", i));
        if (!std::isfinite(p.radius[i]) || p.radius[i] <= 0)
            bad(fmt::format("/spheres/radius[{}] = {} is not a positive finite length", i,
                            p.radius[i]));
        if (!p.aggregate_id.empty() && p.aggregate_id[i] < -1)
            bad(fmt::format("/spheres/aggregate_id[{}] = {} is not -1 (none) or an aggregate "
                            "number",
                            i, p.aggregate_id[i]));
        if (p.phase[i] > 2)
            bad(fmt::format("/spheres/phase[{}] = {} is not 0 (untagged), 1 (mortar) or 2 "
                            "(aggregate)",
                            i, p.phase[i]));
    }
    std::unordered_set<std::int64_t> seen;
    seen.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
        if (!seen.insert(p.id[i]).second)
            bad(fmt::format("/spheres/id {} appears twice", p.id[i]));
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(p.box.min[a]) || !std::isfinite(p.box.max[a]) ||
            !(p.box.max[a] > p.box.min[a]))
            bad("/box/min must be below /box/max on every axis");
}

void write_packing(const std::filesystem::path& path, const Packing& p,
                   const std::string& provenance_json) {
    auto f = h5::File::create(path);
    f.set_attribute("/", "format", std::string(packing_format));
    f.set_attribute("/", "format_version", packing_format_version);
    f.set_attribute("/", "length_unit", std::string("m"));
    f.set_attribute("/", "provenance", provenance_json);
    const std::size_t n = p.size();
    std::vector<double> xyz(3 * n);
    for (std::size_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a)
            xyz[3 * i + a] = p.position[i][a];
    f.write("/spheres/position", xyz, {n, 3}, "m", true);
    f.write("/spheres/radius", p.radius, "m", true);
    f.write("/spheres/id", p.id, "", true);
    f.write("/spheres/phase", p.phase, "", true);
    f.set_attribute("/spheres/phase", "codes", std::string("0 untagged, 1 mortar, 2 aggregate"));
    if (!p.aggregate_id.empty()) {
        f.write("/spheres/aggregate_id", p.aggregate_id, "", true);
        f.set_attribute("/spheres/aggregate_id", "codes",
                        std::string("-1 not an aggregate sphere, k >= 0 aggregate number"));
    }
    f.write("/box/min", std::vector<double>(p.box.min.begin(), p.box.min.end()), "m");
    f.write("/box/max", std::vector<double>(p.box.max.begin(), p.box.max.end()), "m");
    f.set_attribute("/", "sphere_count", static_cast<std::int64_t>(n));
    f.close();
}

namespace {

constexpr const char* metres_only = "tomodem packings are in metres (a text packing in "
                                    "another unit converts with import-packing --unit)";

void require_unit(const h5::File& f, const std::string& dataset) {
    if (!f.has_attribute(dataset, "unit"))
        return;
    const std::string unit = f.string_attribute(dataset, "unit");
    if (unit != "m")
        throw InputError("'" + f.path() + "': " + dataset + " is in '" + unit +
                         "', expected 'm': " + metres_only);
}

} // namespace

Packing read_packing(const std::filesystem::path& path) {
    const auto f = h5::File::open_read(path);
    auto bad = [&](const std::string& what) { throw InputError("'" + f.path() + "': " + what); };
    if (!f.has_attribute("/", "format") || f.string_attribute("/", "format") != packing_format)
        bad("not a tomodem packing (root attribute format != '" + std::string(packing_format) +
            "')");
    Packing p;
    std::vector<std::size_t> dims;
    const auto xyz = f.read<double>("/spheres/position", &dims);
    if (dims.size() != 2 || dims[1] != 3)
        bad(fmt::format("/spheres/position must have shape [N][3], found {} dimensions",
                        dims.size()));
    const std::size_t n = dims[0];
    for (const char* name : {"/spheres/radius", "/spheres/id", "/spheres/phase"}) {
        const auto s = f.shape(name);
        if (s.size() != 1 || s[0] != n)
            bad(fmt::format("{} must have shape [{}] like /spheres/position", name, n));
    }
    // Lengths are metres throughout; a file that says otherwise is refused, not misread.
    if (f.has_attribute("/", "length_unit")) {
        const std::string unit = f.string_attribute("/", "length_unit");
        if (unit != "m")
            bad("root attribute length_unit is '" + unit + "', expected 'm': " + metres_only);
    }
    require_unit(f, "/spheres/position");
    require_unit(f, "/spheres/radius");
    require_unit(f, "/box/min");
    require_unit(f, "/box/max");
    p.position.resize(n);
    for (std::size_t i = 0; i < n; ++i)
        p.position[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
    p.radius = f.read<double>("/spheres/radius");
    p.id = f.read<std::int64_t>("/spheres/id");
    p.phase = f.read<std::uint8_t>("/spheres/phase");
    if (f.exists("/spheres/aggregate_id")) {
        const auto s = f.shape("/spheres/aggregate_id");
        if (s.size() != 1 || s[0] != n)
            bad(fmt::format("/spheres/aggregate_id must have shape [{}]", n));
        p.aggregate_id = f.read<std::int32_t>("/spheres/aggregate_id");
    }
    const auto lo = f.read<double>("/box/min");
    const auto hi = f.read<double>("/box/max");
    if (lo.size() != 3 || hi.size() != 3)
        bad("/box/min and /box/max must hold 3 values");
    p.box = {{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
    validate(p, f.path());
    return p;
}

bool has_phase(const Packing& packing, std::uint8_t phase) {
    return std::find(packing.phase.begin(), packing.phase.end(), phase) != packing.phase.end();
}

} // namespace tomodem::packing
