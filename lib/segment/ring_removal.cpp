// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/ring_removal.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace tomodem::segment {

namespace {

/// Median of v (reordered); the lower middle value for an even count.
double median_of(std::vector<double>& v) {
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>((v.size() - 1) / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

} // namespace

RingRemoval remove_rings(const volume::Volume<std::uint16_t>& gray, const RingRemovalOptions& o) {
    const auto& d = gray.dims;
    if (o.radial_window < 3 || o.radial_window % 2 == 0)
        throw InputError(fmt::format("the rings' radial window must be odd and at least 3, not {}",
                                     o.radial_window));
    if (!(o.bin_voxels >= 0.05 && o.bin_voxels <= 1))
        throw InputError(
            fmt::format("the rings' bins must be 0.05 to 1 voxel wide, not {:g}", o.bin_voxels));
    if (o.slab < 1 || o.slab % 2 == 0)
        throw InputError(
            fmt::format("the rings' slab must be an odd number of slices, not {}", o.slab));
    const std::array<double, 2> c =
        o.centre_voxels.value_or(std::array<double, 2>{d.nx / 2.0, d.ny / 2.0});
    // The axis may lie outside a region of interest, but not so far that the bins outnumber
    // the slice's pixels many times.
    const auto nx = static_cast<double>(d.nx), ny = static_cast<double>(d.ny);
    if (!(c[0] >= -nx && c[0] <= 2 * nx && c[1] >= -ny && c[1] <= 2 * ny))
        throw InputError(fmt::format("the rings' centre ({:g}, {:g}) lies more than a slice's "
                                     "width away from the {}x{} slice",
                                     c[0], c[1], d.nx, d.ny));

    // Each pixel's bin (of bin_voxels in radius) and where it sits between two bin centres.
    const double to_bins = 1 / o.bin_voxels;
    const std::size_t pixels = gray.slice_size();
    std::vector<std::int32_t> bin(pixels), lower(pixels);
    std::vector<float> weight(pixels);
    std::int32_t bins = 0;
    for (std::int64_t y = 0; y < d.ny; ++y)
        for (std::int64_t x = 0; x < d.nx; ++x) {
            const auto i = static_cast<std::size_t>(x + d.nx * y);
            const double r = std::hypot(x + 0.5 - c[0], y + 0.5 - c[1]) * to_bins;
            bin[i] = static_cast<std::int32_t>(r);
            bins = std::max(bins, bin[i] + 1);
            const double below = std::max(0.0, r - 0.5);
            lower[i] = static_cast<std::int32_t>(below);
            weight[i] = static_cast<float>(below - lower[i]);
        }
    const auto nb = static_cast<std::size_t>(bins);
    std::vector<std::size_t> start(nb + 1, 0);
    for (auto b : bin)
        ++start[static_cast<std::size_t>(b) + 1];
    for (std::size_t b = 0; b < nb; ++b)
        start[b + 1] += start[b];
    std::vector<std::size_t> by_bin(pixels);
    {
        std::vector<std::size_t> fill(start.begin(), start.end() - 1);
        for (std::size_t i = 0; i < pixels; ++i)
            by_bin[fill[static_cast<std::size_t>(bin[i])]++] = i;
    }
    // Bins that no pixel centre falls in (near the axis, or short of a far axis) have no
    // profile; they borrow their ring value from the nearest bin that has one.
    std::vector<std::size_t> filled;
    for (std::size_t b = 0; b < nb; ++b)
        if (start[b + 1] > start[b])
            filled.push_back(b);

    const auto nz = static_cast<std::size_t>(d.nz), nf = filled.size();
    std::vector<double> slice_profile(nz * nf);
#pragma omp parallel
    {
        std::vector<double> values;
#pragma omp for schedule(dynamic)
        for (std::int64_t z = 0; z < d.nz; ++z) {
            const std::uint16_t* s = gray.values.data() + static_cast<std::size_t>(z) * pixels;
            for (std::size_t f = 0; f < nf; ++f) {
                values.clear();
                for (auto k = start[filled[f]]; k < start[filled[f] + 1]; ++k)
                    values.push_back(s[by_bin[k]]);
                slice_profile[static_cast<std::size_t>(z) * nf + f] = median_of(values);
            }
        }
    }

    RingRemoval out;
    out.centre_voxels = c;
    out.gray = volume::Volume<std::uint16_t>(d, gray.voxel_size_m);
    const auto half_slab = static_cast<std::int64_t>(o.slab / 2);
    // The running median spans radial_window voxels of radius.
    const auto half_window =
        static_cast<std::ptrdiff_t>(std::lround(0.5 * (o.radial_window - 1) * to_bins));
    double max_offset = 0, sum_squares = 0;
#pragma omp parallel reduction(max : max_offset) reduction(+ : sum_squares)
    {
        std::vector<double> values, profile(nf), rings(nb);
#pragma omp for schedule(dynamic)
        for (std::int64_t z = 0; z < d.nz; ++z) {
            const std::int64_t z0 = std::max<std::int64_t>(0, z - half_slab),
                               z1 = std::min<std::int64_t>(d.nz, z + half_slab + 1);
            for (std::size_t f = 0; f < nf; ++f) {
                values.clear();
                for (auto k = z0; k < z1; ++k)
                    values.push_back(slice_profile[static_cast<std::size_t>(k) * nf + f]);
                profile[f] = median_of(values);
            }
            std::size_t next = 0; // the first filled bin at or beyond b
            for (std::size_t b = 0; b < nb; ++b) {
                while (next + 1 < nf && filled[next] < b)
                    ++next;
                if (filled[next] != b) {
                    // Empty: the nearer of the filled bins on either side (set on a later pass
                    // for the right one).
                    rings[b] = NAN;
                    continue;
                }
                const auto f = static_cast<std::ptrdiff_t>(next);
                const auto lo = std::max<std::ptrdiff_t>(0, f - half_window);
                const auto hi =
                    std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(nf), f + half_window + 1);
                values.assign(profile.begin() + lo, profile.begin() + hi);
                rings[b] = profile[next] - median_of(values);
                max_offset = std::max(max_offset, std::abs(rings[b]));
                sum_squares += rings[b] * rings[b];
            }
            for (std::size_t b = 0; b < nb; ++b)
                if (std::isnan(rings[b])) {
                    std::size_t left = b, right = b;
                    while (left > 0 && std::isnan(rings[left]))
                        --left;
                    while (right + 1 < nb && std::isnan(rings[right]))
                        ++right;
                    const bool use_left = !std::isnan(rings[left]) &&
                                          (std::isnan(rings[right]) || b - left <= right - b);
                    rings[b] = use_left ? rings[left] : rings[right];
                }
            const auto offset = static_cast<std::size_t>(z) * pixels;
            const std::uint16_t* s = gray.values.data() + offset;
            std::uint16_t* t = out.gray.values.data() + offset;
            for (std::size_t i = 0; i < pixels; ++i) {
                const auto b = static_cast<std::size_t>(lower[i]);
                const double w = weight[i];
                const double ring = b + 1 < nb ? (1 - w) * rings[b] + w * rings[b + 1] : rings[b];
                t[i] = static_cast<std::uint16_t>(
                    std::clamp(std::lround(static_cast<double>(s[i]) - ring), 0L,
                               static_cast<long>(o.max_value)));
            }
        }
    }
    out.max_offset = max_offset;
    out.rms_offset = std::sqrt(sum_squares / static_cast<double>(nz * nf));
    return out;
}

} // namespace tomodem::segment
