// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/aggregates.hpp"

#include "core/constants.hpp"
#include "core/error.hpp"
#include "segment/components.hpp"
#include "segment/distance.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace tomodem::segment {

using Gray = volume::Volume<std::uint16_t>;
using Mask = volume::Volume<std::uint8_t>;

namespace {

// t_core^2 = sa^2 (1 - z sqrt(2/n)) + k (s1^2 - sa^2), with sa the aggregate peak, s1 the std of
// a window one face layer of which is mortar at the aggregate's mean level (its most
// aggregate-like mortar), n the window's voxel count. k places t_core between a homogeneous
// window and such a window; the z term keeps the sampling error of a window's variance
// (sa^2 sqrt(2/n) for Gaussian noise) from letting mortar-contaminated windows pass on noisy
// scans. Calibrated on 256^3 make-phantom scans of noise 600, 900 and 1200 (seeds 11-14): their
// aggregate fractions came within 0.4 % (absolute) of the truth.
constexpr double core_layer_weight = 0.55;
constexpr double core_noise_margin = 0.5;
// Mean depth, in units of the window's half-width, at which a homogeneous cubic window leaves a
// convex aggregate (between 1 face-on and sqrt(3) corner-on; a few tolerated corner voxels
// bring it to sqrt(2)).
const double restore_radius_per_half_width = std::sqrt(2.0);

double core_threshold(double low_peak, double high_peak, double threshold, const BoxWindow& w) {
    const double n = static_cast<double>(w.side_x()) * w.side_y() * w.side_z();
    const double layer = 1.0 / std::max({w.side_x(), w.side_y(), w.side_z()});
    const double sa2 = low_peak * low_peak;
    const double s1_2 = (1 - layer) * sa2 + layer * high_peak * high_peak;
    const double t2 = sa2 * (1 - core_noise_margin * std::sqrt(2 / n)) +
                      core_layer_weight * std::max(0.0, s1_2 - sa2);
    return std::min(threshold, std::sqrt(std::max(t2, sa2)));
}

std::uint64_t count_set(const Mask& m) {
    return static_cast<std::uint64_t>(
        std::count_if(m.values.begin(), m.values.end(), [](std::uint8_t v) { return v != 0; }));
}

/// Histogram of the filtered volume in the material over [0, the `quantile` of its values).
Histogram filtered_histogram(const volume::Volume<float>& filtered, const Mask& material,
                             std::size_t bins, double quantile_fraction) {
    float top = 0;
    for (std::size_t i = 0; i < filtered.size(); ++i)
        if (material.values[i])
            top = std::max(top, filtered.values[i]);
    if (!(top > 0))
        top = 1; // a uniform material: every voxel falls in the first bin
    const Histogram fine = value_histogram(filtered, &material, 0, top * (1 + 1e-6), 4096);
    const double hi = std::max(quantile(fine, quantile_fraction), fine.bin_width);
    return value_histogram(filtered, &material, 0, hi, bins);
}

/// The modes of the smoothed histogram on either side of a given threshold.
void modes_around(TwoPeaks& p, const Histogram& h, double threshold) {
    const auto split = static_cast<std::size_t>(
        std::clamp((threshold - h.lo) / h.bin_width, 0.0, static_cast<double>(h.bins())));
    const auto& s = p.smoothed;
    const auto mid = s.begin() + static_cast<std::ptrdiff_t>(split);
    p.low_peak =
        split > 0 ? static_cast<std::size_t>(std::max_element(s.begin(), mid) - s.begin()) : 0;
    p.high_peak = split < h.bins()
                      ? static_cast<std::size_t>(std::max_element(mid, s.end()) - s.begin())
                      : h.bins() - 1;
    p.valley = std::min(split, h.bins() - 1);
}

} // namespace

BoxWindow cubic_window_mm(int side_voxels, const std::array<double, 3>& vs) {
    if (side_voxels < 1 || side_voxels % 2 == 0)
        throw std::invalid_argument("the window must be an odd number of voxels");
    const double length = side_voxels * vs[0];
    auto radius = [&](double size) {
        return std::max(0, static_cast<int>(std::lround((length / size - 1) / 2)));
    };
    return {side_voxels / 2, radius(vs[1]), radius(vs[2])};
}

double equivalent_diameter_m(std::uint64_t voxels, const std::array<double, 3>& vs) {
    const double volume = static_cast<double>(voxels) * vs[0] * vs[1] * vs[2];
    return std::cbrt(6 * volume / pi);
}

AggregateSegmentation segment_aggregates(const Gray& gray, const Mask& material,
                                         const AggregateOptions& o) {
    if (material.dims != gray.dims)
        throw InputError(fmt::format("the pore/specimen masks are {}x{}x{} voxels but the scan is "
                                     "{}x{}x{}",
                                     material.dims.nx, material.dims.ny, material.dims.nz,
                                     gray.dims.nx, gray.dims.ny, gray.dims.nz));
    AggregateSegmentation r;
    r.material_voxels = count_set(material);
    if (r.material_voxels == 0)
        throw InputError("the specimen holds no material outside the pores");

    Mask cores(gray.dims, gray.voxel_size_m, 0);
    {
        const volume::Volume<float> filtered = local_std(gray, o.window, &material);
        r.std_histogram =
            filtered_histogram(filtered, material, o.histogram_bins, o.histogram_quantile);
        const Histogram& h = r.std_histogram;
        r.peaks = find_two_peaks(h);
        if (o.threshold_std) {
            r.threshold_std = *o.threshold_std;
            if (!r.peaks.found)
                modes_around(r.peaks, h, r.threshold_std);
        } else if (r.peaks.found) {
            r.threshold_std = h.bin_centre(r.peaks.valley);
        } else {
            throw InputError(fmt::format(
                "the histogram of the {}x{}x{}-voxel standard-deviation filter inside the "
                "specimen has no two peaks ({}); the aggregates cannot be told from the mortar "
                "automatically: set the threshold with --threshold (filtered gray levels; "
                "--histogram-png shows the histogram) or try another --window",
                o.window.side_x(), o.window.side_y(), o.window.side_z(), r.peaks.failure));
        }
        r.low_peak_std = h.bin_centre(r.peaks.low_peak);
        r.high_peak_std = h.bin_centre(r.peaks.high_peak);
        r.core_threshold_std =
            o.boundary == AggregateBoundary::restore
                ? core_threshold(r.low_peak_std, r.high_peak_std, r.threshold_std, o.window)
                : r.threshold_std;
        const auto n = static_cast<std::int64_t>(gray.size());
        const auto t = static_cast<float>(r.core_threshold_std);
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) {
            const auto u = static_cast<std::size_t>(i);
            cores.values[u] = material.values[u] && filtered.values[u] <= t;
        }
    }

    if (o.boundary == AggregateBoundary::restore) {
        const double radius = restore_radius_per_half_width * o.window.rx; // x voxels
        r.restore_radius_m = radius * gray.voxel_size_m[0];
        r.aggregates = within_distance(cores, radius);
        cores = {};
        const auto n = static_cast<std::int64_t>(gray.size());
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) {
            const auto u = static_cast<std::size_t>(i);
            r.aggregates.values[u] = r.aggregates.values[u] && material.values[u];
        }
    } else {
        r.aggregates = std::move(cores);
    }

    // Small components are debris, removed before the split so that no grain disappears.
    {
        const Components parts(r.aggregates);
        std::vector<bool> small(parts.count());
        for (std::size_t c = 0; c < parts.count(); ++c) {
            small[c] = equivalent_diameter_m(parts.voxels(c), gray.voxel_size_m) < o.min_diameter_m;
            if (small[c]) {
                ++r.removed_count;
                r.removed_voxels += parts.voxels(c);
            }
        }
        parts.paint(r.aggregates, small, 0);
    }
    r.aggregate_voxels = count_set(r.aggregates);
    r.aggregate_ids = o.grain_h_m > 0 ? separate_grains(r.aggregates, o.grain_h_m, o.min_diameter_m)
                                      : Components(r.aggregates).ids();
    r.grains = measure_objects(r.aggregate_ids);
    for (const auto& g : r.grains)
        r.diameters_m.push_back(g.equivalent_diameter_m);
    return r;
}

} // namespace tomodem::segment
