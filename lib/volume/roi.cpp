// SPDX-License-Identifier: GPL-3.0-or-later
#include "volume/roi.hpp"

#include "core/error.hpp"
#include "core/text.hpp"

#include <fmt/format.h>
#include <vector>

namespace tomodem::volume {

namespace {

constexpr const char* axis_names[3] = {"x", "y", "z"};

/// Splits at every separator, keeping empty fields (an empty bound means the scan's edge).
std::vector<std::string_view> split_all(std::string_view s, char separator) {
    std::vector<std::string_view> out;
    for (std::size_t start = 0;;) {
        const auto at = s.find(separator, start);
        out.push_back(s.substr(start, at == std::string_view::npos ? at : at - start));
        if (at == std::string_view::npos)
            return out;
        start = at + 1;
    }
}

} // namespace

std::string Box::text() const {
    return fmt::format("{}:{},{}:{},{}:{}", begin[0], end[0], begin[1], end[1], begin[2], end[2]);
}

RoiSpec parse_roi(const std::string& text) {
    const auto bad = [&](const std::string& why) {
        throw InputError("--roi '" + text + "': " + why +
                         "; expected x0:x1,y0:y1,z0:z1 (voxel indices, x1 excluded)");
    };
    const auto axes = split_all(text, ',');
    if (axes.size() != 3)
        bad(fmt::format("{} axes", axes.size()));
    RoiSpec roi;
    for (std::size_t a = 0; a < 3; ++a) {
        const auto bounds = split_all(axes[a], ':');
        if (bounds.size() != 2)
            bad(fmt::format("axis {} is not a range lo:hi", axis_names[a]));
        std::int64_t v[2] = {0, 0};
        for (std::size_t i = 0; i < 2; ++i) {
            const auto field = trim(bounds[i]);
            if (field.empty())
                continue;
            if (!parse_int64(field, v[i]) || v[i] < 0)
                bad(fmt::format("'{}' is not a voxel index (a non-negative integer)", field));
        }
        roi.begin[a] = v[0];
        if (!trim(bounds[1]).empty())
            roi.end[a] = v[1];
    }
    return roi;
}

std::array<std::int64_t, 2> resolve_axis(const RoiSpec& roi, int axis, std::int64_t n) {
    const auto a = static_cast<std::size_t>(axis);
    const std::int64_t lo = roi.begin[a], hi = roi.end[a].value_or(n);
    if (hi <= lo)
        throw InputError(fmt::format("--roi: the {} range {}:{} is empty", axis_names[a], lo, hi));
    if (hi > n)
        throw InputError(fmt::format("--roi: the {} range {}:{} reaches past the scan, which has "
                                     "{} voxels along {} (indices 0 to {})",
                                     axis_names[a], lo, hi, n, axis_names[a], n - 1));
    return {lo, hi};
}

Box resolve_roi(const RoiSpec& roi, const Dims& dims) {
    const std::int64_t n[3] = {dims.nx, dims.ny, dims.nz};
    Box box;
    for (int a = 0; a < 3; ++a) {
        const auto r = resolve_axis(roi, a, n[a]);
        box.begin[static_cast<std::size_t>(a)] = r[0];
        box.end[static_cast<std::size_t>(a)] = r[1];
    }
    return box;
}

std::array<double, 3> box_origin_m(const Box& box, const std::array<double, 3>& voxel_size_m) {
    return {static_cast<double>(box.begin[0]) * voxel_size_m[0],
            static_cast<double>(box.begin[1]) * voxel_size_m[1],
            static_cast<double>(box.begin[2]) * voxel_size_m[2]};
}

void check_binning(const Dims& dims, std::int64_t b) {
    if (b < 1)
        throw InputError(fmt::format("--bin {}: the binning factor must be an integer >= 1", b));
    const std::int64_t n[3] = {dims.nx, dims.ny, dims.nz};
    for (std::size_t a = 0; a < 3; ++a)
        if (b > n[a])
            throw InputError(fmt::format("--bin {}: larger than the {} voxels along {}", b, n[a],
                                         axis_names[a]));
    for (std::size_t a = 0; a < 3; ++a)
        if (n[a] % b != 0)
            throw InputError(fmt::format(
                "--bin {}: the {} voxels along {} are not a multiple of {} (partial blocks are "
                "refused): choose an --roi {} voxels long, e.g. {}",
                b, n[a], axis_names[a], b, axis_names[a], n[a] / b * b));
}

} // namespace tomodem::volume
