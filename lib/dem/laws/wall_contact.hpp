// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Contact of a sphere with a rigid frictionless wall (docs/model.md, "Walls"). The wall is the
// apparatus: elastic, never dissipating and never pulling. A sphere overlapping it by h feels
//   F = k_w h                                  h ≤ h_cons
//     = k_w h_cons + (K_N3/K_N) k_w (h − h_cons)   h > h_cons,     h_cons = ε_cons R
// with k_w = f E_micro π R (a link to the sphere's mirror image, half as long, D_init = R; f =
// wall_stiffness_factor) and K_N3/K_N, ε_cons those of the sphere's material (eq. 4): the wall
// stiffens as the consolidated links around the sphere do, so at 1 GPa a soft mortar's spheres
// stay in the box. Its energy is ∫₀^h F dh, all of it recoverable.
#include "dem/laws/normal_compression.hpp"

#include <algorithm>
#include <cmath>

namespace tomodem::dem::laws {

struct WallContactLaw {
    double consolidation_stiffness_ratio = 1; // K_N3 / K_N of the sphere's material
    double consolidation_strain = INFINITY;   // ε_cons of the sphere's material

    /// False for a linear wall contact.
    bool stiffens() const {
        return std::isfinite(consolidation_strain) && consolidation_stiffness_ratio != 1;
    }
};

struct WallContactResult {
    double force = 0;     // F ≥ 0, N
    double stiffness = 0; // dF/dh, N/m (0 apart)
    double energy = 0;    // J
};

inline WallContactResult wall_contact_force(const WallContactLaw& law, double wall_stiffness,
                                            double radius, double overlap) {
    if (overlap <= 0)
        return {};
    const double h_cons = law.consolidation_strain * radius;
    if (overlap <= h_cons)
        return {wall_stiffness * overlap, wall_stiffness, 0.5 * wall_stiffness * overlap * overlap};
    const double k3 = law.consolidation_stiffness_ratio * wall_stiffness;
    const double past = overlap - h_cons;
    const double at_cons = wall_stiffness * h_cons;
    return {at_cons + k3 * past, k3,
            0.5 * at_cons * h_cons + at_cons * past + 0.5 * k3 * past * past};
}

/// The slope that bounds the time step until the next update, N/m: the stiffened one from
/// consolidation_margin · h_cons on (as for the links), the larger of the two.
inline double wall_contact_time_step_stiffness(const WallContactLaw& law, double wall_stiffness,
                                               double radius, double overlap) {
    const bool near = overlap > consolidation_margin * law.consolidation_strain * radius;
    return near ? std::max(1.0, law.consolidation_stiffness_ratio) * wall_stiffness
                : wall_stiffness;
}

} // namespace tomodem::dem::laws
