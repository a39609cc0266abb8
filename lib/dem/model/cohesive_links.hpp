#pragma once
// Cohesive links created before any motion between spheres with λ_coh (R_a + R_b) ≥ D_init
// (paper eq. 1). λ_coh is given, or chosen so that the mean number of links per sphere is a
// target (12 after Hentz et al. 2004, paper §3.1).
#include "dem/engine/neighbour_grid.hpp"

#include <optional>
#include <vector>

namespace tomodem::dem::model {

struct CohesiveLinks {
    std::vector<engine::Pair> pairs;   // a < b, sorted
    double cohesive_radius_factor = 1; // λ_coh used
    double links_per_sphere = 0;       // 2 · links / spheres
};

/// Throws InputError if `factor` is below 1 or the target cannot be reached by λ_coh ≤ 3.
CohesiveLinks create_cohesive_links(const std::vector<engine::Vec3>& position,
                                    const std::vector<double>& radius, std::optional<double> factor,
                                    double target_links_per_sphere = 12);

} // namespace tomodem::dem::model
