// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Normal law in compression of cohesive links and contacts (paper §3.2, eqs. 2-4 and Fig. 6;
// docs/model.md, "Normal law in compression"). δ = D_ref − D is the closing, F ≥ 0 the compressive
// force:
//   envelope  F(δ) = K_N δ                                             0 ≤ δ ≤ δ_el      (2)
//                  = K_N δ_el + K_N2 (δ − δ_el)                         δ_el < δ ≤ δ_cons (3)
//                  = K_N δ_el + K_N2 (δ_cons − δ_el) + K_N3 (δ − δ_cons)   δ > δ_cons     (4)
// Compaction is irreversible: with δ_max the largest closing reached and F_max = F(δ_max),
// unloading and reloading follow F = F_max − K_u (δ_max − δ), K_u = K_N while δ_max ≤ δ_cons and
// K_N3 once consolidated, down to F = 0 at the plastic closing δ_p = δ_max − F_max / K_u.
// (The unloading rule is not published; this is the design of docs/model.md, as in YADE's
// InelastCohFrictPM.) Energies are state functions of δ_max: the recoverable part F² / (2 K_u)
// and the dissipated compaction work ∫₀^δmax F dδ − F_max² / (2 K_u).
#include <algorithm>
#include <cmath>

namespace tomodem::dem::laws {

struct CompressionParameters {
    double kn = 0;                // K_N, N/m
    double kn2 = 0;               // K_N2 (compaction), N/m, ≥ 0
    double kn3 = 0;               // K_N3 (consolidated), N/m
    double delta_el = INFINITY;   // δ_el = D_init − D_el, m (infinite: no compaction)
    double delta_cons = INFINITY; // δ_cons = D_init − D_cons ≥ δ_el, m
};

struct CompressionState {
    double delta_max = 0; // largest closing reached, m
};

/// The loading envelope F(δ) of eqs. 2-4, N.
inline double compression_envelope(const CompressionParameters& p, double delta) {
    if (delta <= p.delta_el)
        return p.kn * delta;
    const double at_el = p.kn * p.delta_el;
    if (delta <= p.delta_cons)
        return at_el + p.kn2 * (delta - p.delta_el);
    return at_el + p.kn2 * (p.delta_cons - p.delta_el) + p.kn3 * (delta - p.delta_cons);
}

/// Work along the envelope from 0 to δ, ∫₀^δ F dδ, J.
inline double compression_envelope_work(const CompressionParameters& p, double delta) {
    const double d1 = std::min(delta, p.delta_el);
    double w = 0.5 * p.kn * d1 * d1;
    if (delta > p.delta_el) {
        const double f_el = p.kn * p.delta_el;
        const double d2 = std::min(delta, p.delta_cons) - p.delta_el;
        w += f_el * d2 + 0.5 * p.kn2 * d2 * d2;
        if (delta > p.delta_cons) {
            const double f_cons = f_el + p.kn2 * (p.delta_cons - p.delta_el);
            const double d3 = delta - p.delta_cons;
            w += f_cons * d3 + 0.5 * p.kn3 * d3 * d3;
        }
    }
    return w;
}

/// K_u, the unloading and reloading stiffness after a largest closing δ_max, N/m.
inline double compression_unloading_stiffness(const CompressionParameters& p, double delta_max) {
    return delta_max > p.delta_cons ? p.kn3 : p.kn;
}

/// δ_p, the closing at which the force returns to zero after compaction, m (0 if never compacted).
inline double compression_plastic_closing(const CompressionParameters& p,
                                          const CompressionState& s) {
    if (s.delta_max <= p.delta_el)
        return 0.0;
    return s.delta_max -
           compression_envelope(p, s.delta_max) / compression_unloading_stiffness(p, s.delta_max);
}

struct CompressionResult {
    double force = 0;     // F ≥ 0, N
    double stiffness = 0; // the largest slope the state can follow from here, N/m (time step)
};

/// The force at closing δ; raises δ_max (compaction) when δ goes past it.
inline CompressionResult compression_force(const CompressionParameters& p, CompressionState& s,
                                           double delta) {
    if (delta >= s.delta_max) {
        s.delta_max = delta;
        const double f = compression_envelope(p, delta);
        // On the envelope the next step may load (K_N2 or K_N3) or unload (K_u).
        return {f, delta > p.delta_cons ? p.kn3 : p.kn};
    }
    const double ku = compression_unloading_stiffness(p, s.delta_max);
    const double f = compression_envelope(p, s.delta_max) - ku * (s.delta_max - delta);
    return {std::max(f, 0.0), ku};
}

/// From this fraction of δ_cons on, the time step counts K_N3: consolidation may come between two
/// time-step updates.
inline constexpr double consolidation_margin = 0.9;

/// Recoverable (stored) energy at force F, F² / (2 K_u), J.
inline double compression_stored_energy(const CompressionParameters& p, const CompressionState& s,
                                        double force) {
    return 0.5 * force * force / compression_unloading_stiffness(p, s.delta_max);
}

/// Work dissipated by compaction so far, J (0 while δ_max ≤ δ_el).
inline double compression_dissipated_energy(const CompressionParameters& p,
                                            const CompressionState& s) {
    if (s.delta_max <= p.delta_el)
        return 0.0;
    const double f = compression_envelope(p, s.delta_max);
    return compression_envelope_work(p, s.delta_max) -
           0.5 * f * f / compression_unloading_stiffness(p, s.delta_max);
}

} // namespace tomodem::dem::laws
