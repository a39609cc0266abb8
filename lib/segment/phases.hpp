// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The three-phase label volume (the paper's Figure 3b) and its phase fractions.
#include "volume/volume.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace tomodem::segment {

/// volume::Phase codes: background outside the specimen, then pore, aggregate, mortar.
volume::Volume<std::uint8_t> combine_phases(const volume::Volume<std::uint8_t>& specimen,
                                            const volume::Volume<std::uint8_t>& pores,
                                            const volume::Volume<std::uint8_t>& aggregates);

/// Voxels per phase code 0..3; throws InputError for a label above 3.
std::array<std::uint64_t, 4> phase_counts(const volume::Volume<std::uint8_t>& labels);

/// Fractions of the specimen (phases 1..3 over their sum); index 0 is unused (0).
std::array<double, 4> specimen_fractions(const std::array<std::uint64_t, 4>& counts);

/// Histogram of equivalent diameters: bins of `bin_width_m` from 0, with the count and the
/// volume fraction (of the listed aggregates) in each.
struct SizeDistribution {
    double bin_width_m = 0;
    std::vector<std::uint64_t> count;
    std::vector<double> volume_fraction;
};
SizeDistribution size_distribution(const std::vector<double>& diameters_m, double bin_width_m);

} // namespace tomodem::segment
