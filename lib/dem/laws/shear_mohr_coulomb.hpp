// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Shear law of links and contacts (paper §3.2, Fig. 7 "modified Mohr-Coulomb"; Tran et al. 2011
// as drawn in Stránský 2018; docs/model.md, "Shear law"). The shear force is incremental,
// F_s ← R F_s − K_S Δu_s (the rotation R into the current tangent plane is kinematics, done by
// the caller), and bounded by
//   link:     |F_s| ≤ C0 S_int + F_N tan φ_i          (F_N compression positive, ≥ −F_max)
//   contact:  |F_s| ≤ C1 S_int + F_N tan φ_c  for F_N > 0, else 0
// C1 has two readings (docs/model.md), selectable:
//   contact_cohesion (default): C1 is a residual cohesion of contacts, as above (C1 = 0 gives the
//     Tran figure);
//   bilinear_link: contacts have no cohesion and the link envelope is C0 S + F_N tan φ_i up to
//     F_N* = S (C0 − C1) / (tan φ_c − tan φ_i), then C1 S + F_N tan φ_c.
// A link whose trial force leaves its envelope breaks (the caller turns it into a contact, as in
// YADE JCFpm); a contact slides with radial return (the dissipated energy is documented at
// shear_return_mapping).
#include <algorithm>
#include <cmath>

namespace tomodem::dem::laws {

enum class CohesionReading : unsigned char { contact_cohesion, bilinear_link };

struct ShearParameters {
    double ks = 0;                   // K_S, N/m
    double link_cohesion = 0;        // C0 S_int, N
    double residual_cohesion = 0;    // C1 S_int, N
    double tan_link_friction = 0;    // tan φ_i
    double tan_contact_friction = 0; // tan φ_c
    CohesionReading reading = CohesionReading::contact_cohesion;
};

/// Largest shear force an intact link carries under normal force F_N, N (may be ≤ 0).
inline double link_shear_strength(const ShearParameters& p, double normal_force) {
    const double first = p.link_cohesion + normal_force * p.tan_link_friction;
    if (p.reading == CohesionReading::contact_cohesion)
        return first;
    const double knee =
        (p.link_cohesion - p.residual_cohesion) / (p.tan_contact_friction - p.tan_link_friction);
    return normal_force <= knee ? first
                                : p.residual_cohesion + normal_force * p.tan_contact_friction;
}

/// Largest shear force a contact carries under normal force F_N, N.
inline double contact_shear_strength(const ShearParameters& p, double normal_force) {
    if (normal_force <= 0)
        return 0.0;
    const double cohesion =
        p.reading == CohesionReading::contact_cohesion ? p.residual_cohesion : 0.0;
    return cohesion + normal_force * p.tan_contact_friction;
}

/// Radial return of the trial shear force onto |F_s| ≤ limit: the factor to scale the trial by,
/// and the energy the slip dissipated, J.
struct ReturnMapping {
    double scale = 1;
    double dissipated = 0;
};

/// `old_dot_trial` is F_old · F_trial (F_old already rotated into the current tangent plane).
/// The dissipation is the work of a force varying linearly over the step minus the change of
/// stored energy, ½(1 − s)(F_old·F_trial + s |F_trial|²)/K_S, floored by the backward-Euler slip
/// work (|F_trial| − limit)·limit/K_S: exact when sliding at a constant limit, when the limit
/// drops (a contact opening releases its shear spring) and when the force reverses in one step.
inline ReturnMapping shear_return_mapping(double trial_magnitude, double old_dot_trial,
                                          double limit, double ks) {
    if (trial_magnitude <= limit)
        return {};
    const double capped = std::max(limit, 0.0);
    const double s = capped / trial_magnitude;
    const double linear =
        0.5 * (1 - s) * (old_dot_trial + s * trial_magnitude * trial_magnitude) / ks;
    const double backward_euler = (trial_magnitude - capped) * capped / ks;
    return {s, std::max(linear, backward_euler)};
}

inline double shear_stored_energy(const ShearParameters& p, double magnitude_squared) {
    return p.ks > 0 ? 0.5 * magnitude_squared / p.ks : 0.0;
}

} // namespace tomodem::dem::laws
