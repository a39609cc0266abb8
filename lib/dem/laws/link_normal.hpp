// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Normal law of a cohesive link, both signs (paper §3.2, Fig. 6; docs/model.md, "Tensile law of
// links"): the compression law (normal_compression.hpp) and the tensile law (tension_softening.hpp)
// joined at one zero-force distance, so the force is continuous whatever the history:
//   D_0 = D_init + u_0 − δ_p       (u_0 permanent tensile opening, δ_p plastic closing)
//   D ≤ D_0:  F_N = +compression(δ = D_init + u_0 − D)     (compression positive)
//   D > D_0:  F_N = −tension(u = D − (D_init − δ_p))
// Each side measures its variable from the other's permanent offset, so
// a compacted link keeps its cohesion and a softened link closes on a shifted reference.
#include "dem/laws/normal_compression.hpp"
#include "dem/laws/tension_softening.hpp"

namespace tomodem::dem::laws {

struct LinkNormalState {
    CompressionState compression;
    TensionState tension;
};

struct LinkNormalResult {
    double force = 0;     // F_N, N, compression positive
    double stiffness = 0; // largest slope available from this state, N/m
    bool broke = false;   // the link passed u_r during this evaluation
};

inline LinkNormalResult link_normal_force(const CompressionParameters& c,
                                          const TensionParameters& t, LinkNormalState& s,
                                          double d_init, double distance) {
    // A link that never left its elastic range and stays in it (most links, most steps):
    // F_N = K_N (D_init − D), the same as the general path below.
    const double closing = d_init - distance;
    if (s.compression.delta_max <= c.delta_el && s.tension.u_max * t.kn <= t.f_max &&
        closing <= c.delta_el && -closing * t.kn <= t.f_max) {
        if (closing > s.compression.delta_max)
            s.compression.delta_max = closing;
        if (-closing > s.tension.u_max)
            s.tension.u_max = -closing;
        return {c.kn * closing, c.kn, false};
    }
    const double u0 = tension_permanent_opening(t, s.tension);
    const double dp = compression_plastic_closing(c, s.compression);
    if (distance <= d_init + u0 - dp) {
        const auto r = compression_force(c, s.compression, d_init + u0 - distance);
        return {r.force, r.stiffness, false};
    }
    const bool was_broken = s.tension.broken;
    const double f = tension_force(t, s.tension, distance - (d_init - dp));
    return {-f, c.kn, s.tension.broken && !was_broken};
}

/// Recoverable energy of the normal spring at force F_N, J.
inline double link_normal_stored_energy(const CompressionParameters& c, const TensionParameters& t,
                                        const LinkNormalState& s, double force) {
    return force >= 0 ? compression_stored_energy(c, s.compression, force)
                      : tension_stored_energy(t, -force);
}

} // namespace tomodem::dem::laws
