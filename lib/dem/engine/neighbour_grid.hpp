// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Pair search on a uniform cell grid. Cells are sized for the typical sphere (90th percentile
// radius) so wide size distributions stay fast: spheres larger than that search the box of cells
// their range covers instead of the 27 neighbours.
#include "dem/engine/particles.hpp"

#include <cstdint>
#include <utility>
#include <vector>

namespace tomodem::dem::engine {

using Pair = std::pair<std::int32_t, std::int32_t>;

struct PairWithRatio {
    Pair pair;
    double ratio; // D / (R_a + R_b)
};

/// Every pair a < b with D ≤ factor (R_a + R_b) + margin, sorted, with its D / (R_a + R_b),
/// among the spheres that `left_out` (empty, or one flag per sphere) does not mark.
std::vector<PairWithRatio> find_close_pairs(const std::vector<Vec3>& position,
                                            const std::vector<double>& radius, double factor,
                                            double margin,
                                            const std::vector<std::uint8_t>& left_out = {});

} // namespace tomodem::dem::engine
