// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/pores.hpp"

#include "core/error.hpp"
#include "segment/components.hpp"
#include "segment/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>
#include <optional>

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
    std::vector<std::uint64_t> cumulative(inside.counts.size());
    std::partial_sum(inside.counts.begin(), inside.counts.end(), cumulative.begin());
    const auto level_reaching = [&](std::uint64_t volume) {
        return static_cast<int>(std::lower_bound(cumulative.begin(), cumulative.end(), volume) -
                                cumulative.begin());
    };
    const int first = std::min(level_reaching(target), 65535);
    const std::uint64_t below_first =
        first > 0 ? cumulative[static_cast<std::size_t>(first - 1)] : 0;
    if (min_pore_voxels <= 1)
        return first == 0 ? 0
                          : closer(first - 1, below_first, first,
                                   cumulative[static_cast<std::size_t>(first)], target);

    // The kept volume grows with t (pores only grow and merge), and it is below the cumulative
    // histogram, so the level sought lies in the bracket (lo, hi] with kept(lo) < target <=
    // kept(hi), lo = first - 1 to start with. Each labelling of the candidates is costly, so the
    // probes are guesses: the voxels the size filter takes change slowly with t, and the level
    // at which the histogram reaches the target plus the loss last seen below is close to the
    // one sought. Bisection takes over when two guesses in a row do not halve the bracket.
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
    std::optional<std::uint64_t> at_lo;
    std::uint64_t lost_below = 0;
    int poor_guesses = 0;
    while (hi - lo > 1) {
        const int width = hi - lo;
        const int probe = poor_guesses >= 2
                              ? lo + width / 2
                              : std::clamp(level_reaching(target + lost_below), lo + 1, hi - 1);
        const std::uint64_t at_probe = kept_at(probe);
        if (at_probe >= target) {
            hi = probe;
            at_hi = at_probe;
        } else {
            lo = probe;
            at_lo = at_probe;
            lost_below = cumulative[static_cast<std::size_t>(probe)] - at_probe;
        }
        poor_guesses = 2 * (hi - lo) > width ? poor_guesses + 1 : 0;
    }
    if (lo < 0)
        return hi;
    return closer(lo, at_lo ? *at_lo : kept_at(lo), hi, at_hi, target);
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
