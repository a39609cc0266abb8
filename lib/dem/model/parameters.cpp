// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/model/parameters.hpp"

#include "core/error.hpp"
#include "dem/model/material_keys.hpp"

#include <fmt/format.h>

namespace tomodem::dem::model {

const char* pair_type_name(PairType t) {
    switch (t) {
    case mortar_mortar:
        return "mortar_mortar";
    case aggregate_aggregate:
        return "aggregate_aggregate";
    case interface:
        return "interface";
    }
    return "?";
}

namespace {

double harmonic_mean(double a, double b) {
    return a + b > 0 ? 2 * a * b / (a + b) : 0.0;
}

} // namespace

void apply_degradation_factor(InteractionMaterial& interface, const InteractionMaterial& mortar,
                              double degradation_factor) {
    interface.tensile_strength = mortar.tensile_strength / degradation_factor;
    interface.cohesion = mortar.cohesion / degradation_factor;
}

InteractionMaterial interface_material(const InteractionMaterial& m, const InteractionMaterial& a,
                                       const InterfaceOverrides& o) {
    InteractionMaterial i = m;
    // Eq. 5 on K_N = E S/D and K_S = r K_N: the pair's S and D cancel, so the harmonic mean
    // applies to E_micro and to r E_micro.
    i.micro_young_modulus = harmonic_mean(m.micro_young_modulus, a.micro_young_modulus);
    const double ks = harmonic_mean(m.shear_normal_stiffness_ratio * m.micro_young_modulus,
                                    a.shear_normal_stiffness_ratio * a.micro_young_modulus);
    i.shear_normal_stiffness_ratio = i.micro_young_modulus > 0 ? ks / i.micro_young_modulus : 0;
    apply_degradation_factor(i, m, o.degradation_factor);
    for (std::size_t k = 0; k < material_keys.size(); ++k)
        if (o.value[k])
            i.*material_keys[k].member = *o.value[k];
    return i;
}

void validate(const InteractionMaterial& m, const std::string& where,
              laws::CohesionReading reading) {
    auto bad = [&](const std::string& what) { throw InputError(where + ": " + what); };
    for (const auto& key : material_keys)
        if (!key.bounds.contains(m.*key.member))
            bad(fmt::format("{} ({}) must be {}{} (got {:g})", key.name, key.symbol,
                            key.bounds.text(key.unit_in_si),
                            key.unit == "–" ? "" : " " + std::string(key.unit),
                            m.*key.member / key.unit_in_si));
    if ((m.rolling_stiffness_ratio > 0) != (m.rolling_friction > 0))
        bad("rolling_stiffness_ratio and rolling_friction give the rolling resistance together: "
            "set both above 0, or neither");
    if (m.rolling_friction > 0 && !(m.shear_normal_stiffness_ratio > 0))
        bad("rolling resistance (rolling_friction) needs a shear spring "
            "(shear_normal_stiffness_ratio > 0): without one the spheres do not rotate");
    if (!(m.consolidation_strain >= m.compaction_onset_strain))
        bad("consolidation_strain must be >= compaction_onset_strain");
    if (reading == laws::CohesionReading::bilinear_link) {
        const double dt = std::tan(m.contact_friction_angle) - std::tan(m.link_friction_angle);
        const double knee = (m.cohesion - m.residual_cohesion) / dt;
        if (!std::isfinite(m.cohesion) || !(knee > 0) || !std::isfinite(knee))
            bad(fmt::format("the bilinear reading of C1 needs the lines C0 + sigma tan(phi_i) and "
                            "C1 + sigma tan(phi_c) to cross at a positive normal stress (C0 = {} "
                            "Pa, C1 = {} Pa)",
                            m.cohesion, m.residual_cohesion));
    }
}

} // namespace tomodem::dem::model
