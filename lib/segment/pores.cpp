// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/pores.hpp"

#include "core/error.hpp"
#include "segment/components.hpp"
#include "segment/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace tomodem::segment {

using Gray = volume::Volume<std::uint16_t>;
using Mask = volume::Volume<std::uint8_t>;

namespace {

std::uint64_t count_set(const Mask& m) {
    return static_cast<std::uint64_t>(
        std::count_if(m.values.begin(), m.values.end(), [](std::uint8_t v) { return v != 0; }));
}

/// Specimen voxels with gray <= threshold, labelled into face-connected pores.
struct Candidates {
    Mask mask;
    Components parts;
};

Candidates candidates_at(const Gray& gray, const Mask& specimen, int threshold) {
    Mask m(gray.dims, gray.voxel_size_m, 0);
    const auto n = static_cast<std::int64_t>(gray.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
        const auto u = static_cast<std::size_t>(i);
        m.values[u] = specimen.values[u] && gray.values[u] <= threshold;
    }
    Components parts(m);
    return {std::move(m), std::move(parts)};
}

std::uint64_t kept_voxels(const Components& parts, std::uint64_t min_voxels) {
    std::uint64_t kept = 0;
    for (std::size_t c = 0; c < parts.count(); ++c)
        if (parts.voxels(c) >= min_voxels)
            kept += parts.voxels(c);
    return kept;
}

/// Of two thresholds, the one whose pore volume is closer to the target (the lower on a tie).
int closer(int below, std::uint64_t at_below, int above, std::uint64_t at_above,
           std::uint64_t target) {
    const auto gap = [target](std::uint64_t v) { return v > target ? v - target : target - v; };
    return gap(at_below) <= gap(at_above) ? below : above;
}

/// The threshold whose kept pore volume comes closest to `target` voxels.
int matched_threshold(const Gray& gray, const Mask& specimen, const Histogram& inside,
                      std::uint64_t target, std::uint64_t min_pore_voxels) {
    // Without a size filter the pore volume at t is the cumulative histogram.
    std::uint64_t cumulative = 0;
    int first = 0;
    for (; first < 65535; ++first) {
        if (cumulative + inside.counts[static_cast<std::size_t>(first)] >= target)
            break;
        cumulative += inside.counts[static_cast<std::size_t>(first)];
    }
    const std::uint64_t at_first = cumulative + inside.counts[static_cast<std::size_t>(first)];
    if (min_pore_voxels <= 1)
        return first == 0 ? 0 : closer(first - 1, cumulative, first, at_first, target);

    // The size filter only removes voxels, so the kept volume at `first - 1` is below target.
    auto kept_at = [&](int t) {
        return kept_voxels(candidates_at(gray, specimen, t).parts, min_pore_voxels);
    };
    int lo = first - 1;
    int hi = 65535;
    while (hi > 0 && inside.counts[static_cast<std::size_t>(hi)] == 0)
        --hi;
    std::uint64_t at_hi = kept_at(hi);
    if (at_hi < target)
        return hi;
    while (hi - lo > 1) {
        const int mid = lo + (hi - lo) / 2;
        const std::uint64_t at_mid = kept_at(mid);
        if (at_mid >= target) {
            hi = mid;
            at_hi = at_mid;
        } else {
            lo = mid;
        }
    }
    if (lo < 0)
        return hi;
    return closer(lo, kept_at(lo), hi, at_hi, target);
}

} // namespace

PoreSegmentation segment_pores(const Gray& gray, const PoreOptions& o) {
    if (!(o.porosity >= 0 && o.porosity < 1))
        throw InputError(fmt::format("the target porosity must lie in [0, 1), not {}", o.porosity));
    if (gray.size() == 0)
        throw InputError("the scan holds no voxel");
    PoreSegmentation r;
    const Histogram scan = gray_histogram(gray);
    const auto nonzero = [](std::uint64_t c) { return c != 0; };
    const auto lowest = std::find_if(scan.counts.begin(), scan.counts.end(), nonzero);
    const auto highest = std::find_if(scan.counts.rbegin(), scan.counts.rend(), nonzero);
    if (lowest == highest.base() - 1)
        throw InputError(fmt::format("the scan is uniform (every voxel has gray level {}): there "
                                     "is no air, material or pore to tell apart",
                                     lowest - scan.counts.begin()));

    if (o.remove_background) {
        int air = 0;
        if (o.air_threshold_gray) {
            air = *o.air_threshold_gray;
        } else {
            const OtsuSplit split = otsu_split(scan);
            r.air_split_effectiveness = split.effectiveness;
            if (split.effectiveness < min_air_split_effectiveness)
                throw InputError(fmt::format(
                    "the gray levels do not split into air and material (Otsu effectiveness "
                    "{:.2f} < {:.2f}): no specimen with air around it; if the scan is cut inside "
                    "the specimen use --background keep, or set --air-threshold",
                    split.effectiveness, min_air_split_effectiveness));
            air = static_cast<int>(split.last_low_bin);
        }
        r.air_threshold_gray = air;
        r.specimen = specimen_mask(gray, air, o.mode);
    } else {
        r.specimen = Mask(gray.dims, gray.voxel_size_m, 1);
    }
    r.specimen_voxels = count_set(r.specimen);
    if (r.specimen_voxels == 0)
        throw InputError(fmt::format("no specimen left after background removal: every voxel is "
                                     "air (gray <= {}) connected to the sides of the scan",
                                     *r.air_threshold_gray));
    r.side_coverage = side_coverage(r.specimen);
    if (o.remove_background && r.side_coverage > 0.5)
        r.warnings.push_back(fmt::format(
            "the specimen covers {:.0f} % of the scan's sides: pores reaching a side are taken "
            "as background; if the scan is cut inside the specimen use --background keep",
            100 * r.side_coverage));

    if (o.threshold_gray) {
        r.threshold_gray = *o.threshold_gray;
    } else if (o.porosity > 0) {
        const Histogram inside = gray_histogram(gray, &r.specimen);
        const auto target = static_cast<std::uint64_t>(
            std::llround(o.porosity * static_cast<double>(r.specimen_voxels)));
        if (target > 0)
            r.threshold_gray =
                matched_threshold(gray, r.specimen, inside, target, o.min_pore_voxels);
    }

    if (r.threshold_gray) {
        Candidates c = candidates_at(gray, r.specimen, *r.threshold_gray);
        std::vector<bool> small(c.parts.count());
        for (std::size_t i = 0; i < c.parts.count(); ++i) {
            small[i] = c.parts.voxels(i) < o.min_pore_voxels;
            if (small[i]) {
                ++r.removed_pore_count;
                r.removed_pore_voxels += c.parts.voxels(i);
            }
        }
        c.parts.paint(c.mask, small, 0);
        r.pores = std::move(c.mask);
        r.pore_count = c.parts.count() - r.removed_pore_count;
    } else {
        r.pores = Mask(gray.dims, gray.voxel_size_m, 0);
    }
    r.pore_voxels = count_set(r.pores);
    r.porosity = static_cast<double>(r.pore_voxels) / static_cast<double>(r.specimen_voxels);
    return r;
}

} // namespace tomodem::segment
