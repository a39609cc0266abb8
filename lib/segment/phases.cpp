// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/phases.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace tomodem::segment {

using Mask = volume::Volume<std::uint8_t>;

Mask combine_phases(const Mask& specimen, const Mask& pores, const Mask& aggregates) {
    if (specimen.dims != pores.dims || specimen.dims != aggregates.dims)
        throw std::invalid_argument("combine_phases: masks of different sizes");
    Mask labels(specimen.dims, specimen.voxel_size_m, volume::Phase::background);
    const auto n = static_cast<std::int64_t>(labels.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
        const auto u = static_cast<std::size_t>(i);
        if (!specimen.values[u])
            continue;
        labels.values[u] = pores.values[u]        ? volume::Phase::pore
                           : aggregates.values[u] ? volume::Phase::aggregate
                                                  : volume::Phase::mortar;
    }
    return labels;
}

std::array<std::uint64_t, 4> phase_counts(const Mask& labels) {
    std::array<std::uint64_t, 4> c{0, 0, 0, 0};
    for (const auto v : labels.values) {
        if (v > volume::Phase::pore)
            throw InputError(fmt::format("phase label {} is not one of 0..3", int{v}));
        ++c[v];
    }
    return c;
}

std::array<double, 4> specimen_fractions(const std::array<std::uint64_t, 4>& c) {
    const double specimen = static_cast<double>(c[1] + c[2] + c[3]);
    std::array<double, 4> f{0, 0, 0, 0};
    if (specimen > 0)
        for (int p = 1; p < 4; ++p)
            f[static_cast<std::size_t>(p)] =
                static_cast<double>(c[static_cast<std::size_t>(p)]) / specimen;
    return f;
}

SizeDistribution size_distribution(const std::vector<double>& diameters_m, double bin_width_m) {
    if (!(bin_width_m > 0))
        throw std::invalid_argument("size_distribution: the bin width must be positive");
    SizeDistribution s;
    s.bin_width_m = bin_width_m;
    double total = 0;
    for (double d : diameters_m) {
        const auto b = static_cast<std::size_t>(d / bin_width_m);
        if (b >= s.count.size()) {
            s.count.resize(b + 1, 0);
            s.volume_fraction.resize(b + 1, 0.0);
        }
        ++s.count[b];
        s.volume_fraction[b] += d * d * d;
        total += d * d * d;
    }
    if (total > 0)
        for (auto& v : s.volume_fraction)
            v /= total;
    return s;
}

} // namespace tomodem::segment
