// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Tensile law of cohesive links (paper §3.2 "elastic brittle with damage", softening ζ; the
// Tran et al. 2011 law as drawn in Stránský 2018; docs/model.md). u ≥ 0 is the opening, F_t ≥ 0
// the tensile force, F_max = T · S_int:
//   u ≤ u_e = F_max / K_N               F_t = K_N u
//   u_e < u ≤ u_r = (1 + ζ) u_e         F_t = F_max − (K_N / ζ)(u − u_e)     (ζ = 0: brittle)
//   u > u_r                             rupture: F_t = 0 for good
// Unloading from the largest opening u* (force F*) follows the elastic slope K_N, not the
// secant: F_t = F* − K_N (u* − u), zero at the permanent opening u_0 = u* − F* / K_N.
// Energies: recoverable F_t² / (2 K_N); dissipated ∫₀^u* F_t du − F*² / (2 K_N), which is
// F_max u_r / 2 once broken.
#include <algorithm>

namespace tomodem::dem::laws {

struct TensionParameters {
    double kn = 0;    // K_N, N/m
    double f_max = 0; // F_max = T · S_int, N
    double zeta = 0;  // ζ ≥ 0, softening length over the elastic length
};

struct TensionState {
    double u_max = 0;    // largest opening reached, m
    bool broken = false; // past u_r
};

inline double tension_elastic_limit(const TensionParameters& p) {
    return p.f_max / p.kn;
}
inline double tension_rupture_opening(const TensionParameters& p) {
    return (1.0 + p.zeta) * tension_elastic_limit(p);
}

/// The envelope F_t(u), N.
inline double tension_envelope(const TensionParameters& p, double u) {
    const double ue = tension_elastic_limit(p);
    if (u <= ue)
        return p.kn * u;
    if (u > tension_rupture_opening(p))
        return 0.0;
    return p.f_max - (p.kn / p.zeta) * (u - ue);
}

/// u_0, the opening at which the force is zero after softening, m.
inline double tension_permanent_opening(const TensionParameters& p, const TensionState& s) {
    if (s.broken)
        return s.u_max;
    if (s.u_max <= tension_elastic_limit(p))
        return 0.0;
    return s.u_max - tension_envelope(p, s.u_max) / p.kn;
}

/// The tensile force at opening u ≥ u_0; raises u* and breaks the link past u_r.
inline double tension_force(const TensionParameters& p, TensionState& s, double u) {
    if (s.broken)
        return 0.0;
    if (u >= s.u_max) {
        s.u_max = u;
        if (u > tension_rupture_opening(p)) {
            s.broken = true;
            return 0.0;
        }
        return tension_envelope(p, u);
    }
    return std::max(tension_envelope(p, s.u_max) - p.kn * (s.u_max - u), 0.0);
}

inline double tension_stored_energy(const TensionParameters& p, double force) {
    return 0.5 * force * force / p.kn;
}

/// Work dissipated by tensile damage so far, J.
inline double tension_dissipated_energy(const TensionParameters& p, const TensionState& s) {
    const double ue = tension_elastic_limit(p);
    if (s.broken)
        return 0.5 * p.f_max * tension_rupture_opening(p);
    if (s.u_max <= ue)
        return 0.0;
    const double f = tension_envelope(p, s.u_max);
    const double work = 0.5 * p.f_max * ue + 0.5 * (p.f_max + f) * (s.u_max - ue);
    return work - 0.5 * f * f / p.kn;
}

} // namespace tomodem::dem::laws
