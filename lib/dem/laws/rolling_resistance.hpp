// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Rolling resistance of contacts: not in the paper's model, off unless a material sets it
// (docs/model.md, "Rolling resistance"). The elastic-plastic rolling spring of Iwashita & Oda
// (1998), as Ai et al. (2011) review it and LIGGGHTS' "epsd2" model has it, with β_r scaling its
// stiffness:
//   M_r ← R M_r − k_r Δθ_r,   |M_r| ≤ η_r r̄ F_N for F_N > 0, else 0,
//   k_r = β_r K_S r̄²,   r̄ = R_a R_b / (R_a + R_b),
// where Δθ_r = (ω_b − ω_a) dt less its component along the normal (a twist is not resisted) and
// R carries M_r into the current tangent plane (kinematics, done by the caller). M_r acts on
// sphere b, −M_r on a. Slip returns radially, with the dissipation of the shear law's
// shear_return_mapping, whose algebra is that of any linear spring bounded by a limit.
#include "dem/laws/shear_mohr_coulomb.hpp"

#include <Eigen/Core>
#include <cmath>

namespace tomodem::dem::laws {

struct RollingParameters {
    double kr = 0;          // k_r, N·m/rad
    double limit_lever = 0; // η_r r̄, m: the largest couple per unit normal force
};

/// k_r and η_r r̄ of a pair of radii R_a, R_b (m) with shear stiffness K_S (N/m).
inline RollingParameters rolling_parameters(double stiffness_ratio, double friction, double ks,
                                            double ra, double rb) {
    const double r = ra * rb / (ra + rb);
    return {stiffness_ratio * ks * r * r, friction * r};
}

/// Largest rolling couple under normal force F_N (compression positive), N·m.
inline double rolling_strength(const RollingParameters& p, double normal_force) {
    return normal_force > 0 ? p.limit_lever * normal_force : 0.0;
}

struct RollingUpdate {
    Eigen::Vector3d couple; // on sphere b, N·m
    double dissipated = 0;  // by rolling slip over the step, J
};

/// The couple after a relative rolling rotation `increment` (rad, in the tangent plane), from the
/// previous couple `carried` (already in the current tangent plane).
inline RollingUpdate rolling_couple(const RollingParameters& p, const Eigen::Vector3d& carried,
                                    const Eigen::Vector3d& increment, double normal_force) {
    Eigen::Vector3d trial = carried - p.kr * increment;
    const double trial_squared = trial.squaredNorm();
    const double limit = rolling_strength(p, normal_force);
    if (trial_squared <= limit * limit)
        return {trial, 0.0};
    const auto rm = shear_return_mapping(std::sqrt(trial_squared), carried.dot(trial), limit, p.kr);
    return {trial * rm.scale, rm.dissipated};
}

inline double rolling_stored_energy(const RollingParameters& p, double couple_squared) {
    return p.kr > 0 ? 0.5 * couple_squared / p.kr : 0.0;
}

} // namespace tomodem::dem::laws
