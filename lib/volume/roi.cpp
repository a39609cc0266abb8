// SPDX-License-Identifier: GPL-3.0-or-later
#include "volume/roi.hpp"

#include "core/error.hpp"
#include "core/text.hpp"

#include <cmath>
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

namespace {

/// "x0:x1,y0:y1,z0:z1" with either bound of an axis left out; `index(field, axis, bad)` turns
/// a bound into a voxel index, or calls bad.
template <class Index>
RoiSpec parse_box(const std::string& text, const char* option, const char* units, Index index) {
    const auto bad = [&](const std::string& why) {
        throw InputError(fmt::format("{} '{}': {}; expected x0:x1,y0:y1,z0:z1 ({}, x1 excluded)",
                                     option, text, why, units));
    };
    const auto axes = split_all(text, ',');
    if (axes.size() != 3)
        bad(fmt::format("{} axes", axes.size()));
    RoiSpec roi;
    for (std::size_t a = 0; a < 3; ++a) {
        const auto bounds = split_all(axes[a], ':');
        if (bounds.size() != 2)
            bad(fmt::format("axis {} is not a range lo:hi", axis_names[a]));
        for (std::size_t i = 0; i < 2; ++i) {
            const auto field = trim(bounds[i]);
            if (field.empty())
                continue;
            const std::int64_t v = index(field, a, bad);
            if (i == 0)
                roi.begin[a] = v;
            else
                roi.end[a] = v;
        }
    }
    return roi;
}

} // namespace

RoiSpec parse_roi(const std::string& text) {
    return parse_box(
        text, "--roi", "voxel indices", [](std::string_view field, std::size_t, const auto& bad) {
            std::int64_t v = 0;
            if (!parse_int64(field, v) || v < 0)
                bad(fmt::format("'{}' is not a voxel index (a non-negative integer)", field));
            return v;
        });
}

RoiSpec parse_roi_mm(const std::string& text, const std::array<double, 3>& voxel_size_m) {
    return parse_box(text, "--roi-mm", "mm from the scan's corner",
                     [&](std::string_view field, std::size_t a, const auto& bad) {
                         double mm = 0;
                         if (!parse_double(field, mm) || !std::isfinite(mm) || mm < 0 || mm > 1e9)
                             bad(fmt::format("'{}' is not a length in mm (a number >= 0)", field));
                         return static_cast<std::int64_t>(
                             std::llround(mm * 1e-3 / voxel_size_m[a]));
                     });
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
