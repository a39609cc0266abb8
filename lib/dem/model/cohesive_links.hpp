// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Cohesive links created before any motion between spheres with λ_coh (R_a + R_b) ≥ D_init
// (paper eq. 1). λ_coh is given, or chosen so that the mean number of links per sphere is a
// target (12 after Hentz et al. 2004, paper §3.1), at most 3. The mean is over all spheres, as
// the paper counts it; spheres near a face have no neighbours beyond it, so the interior ones
// have more, and λ_coh grows with the share of boundary spheres (docs/model.md): the interior
// mean is reported beside it.
#include "dem/engine/neighbour_grid.hpp"

#include <optional>
#include <vector>

namespace tomodem::dem::model {

inline constexpr double largest_auto_factor = 3;

struct CohesiveLinks {
    std::vector<engine::Pair> pairs;   // a < b, sorted
    double cohesive_radius_factor = 1; // λ_coh used
    double links_per_sphere = 0;       // 2 · links / spheres
    /// Mean links of the interior spheres (centres farther than the link reach λ (R_i + R_max)
    /// from every face of the bounding box), and how many they are.
    double interior_links_per_sphere = 0;
    std::size_t interior_spheres = 0;
};

/// Throws InputError if `factor` is below 1 or the target cannot be reached by λ_coh ≤ 3.
CohesiveLinks create_cohesive_links(const std::vector<engine::Vec3>& position,
                                    const std::vector<double>& radius, std::optional<double> factor,
                                    double target_links_per_sphere = 12);

} // namespace tomodem::dem::model
