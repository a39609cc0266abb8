#include "dem/model/parameters.hpp"

#include "core/error.hpp"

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

InteractionMaterial interface_material(const InteractionMaterial& m, const InteractionMaterial& a,
                                       const InterfaceOverrides& o) {
    InteractionMaterial i = m;
    // Eq. 5 on K_N = E S/D and K_S = r K_N: the pair's S and D cancel, so the harmonic mean
    // applies to E_micro and to r E_micro.
    i.micro_young_modulus = harmonic_mean(m.micro_young_modulus, a.micro_young_modulus);
    const double ks = harmonic_mean(m.shear_normal_stiffness_ratio * m.micro_young_modulus,
                                    a.shear_normal_stiffness_ratio * a.micro_young_modulus);
    i.shear_normal_stiffness_ratio = i.micro_young_modulus > 0 ? ks / i.micro_young_modulus : 0;
    i.tensile_strength = m.tensile_strength / o.degradation_factor;
    i.cohesion = m.cohesion / o.degradation_factor;
    auto set = [](double& v, const std::optional<double>& x) {
        if (x)
            v = *x;
    };
    set(i.micro_young_modulus, o.micro_young_modulus);
    set(i.shear_normal_stiffness_ratio, o.shear_normal_stiffness_ratio);
    set(i.compaction_stiffness_ratio, o.compaction_stiffness_ratio);
    set(i.consolidation_stiffness_ratio, o.consolidation_stiffness_ratio);
    set(i.compaction_onset_strain, o.compaction_onset_strain);
    set(i.consolidation_strain, o.consolidation_strain);
    set(i.tensile_strength, o.tensile_strength);
    set(i.softening, o.softening);
    set(i.cohesion, o.cohesion);
    set(i.residual_cohesion, o.residual_cohesion);
    set(i.link_friction_angle, o.link_friction_angle);
    set(i.contact_friction_angle, o.contact_friction_angle);
    return i;
}

void validate(const InteractionMaterial& m, const std::string& where,
              laws::CohesionReading reading) {
    auto bad = [&](const std::string& what) { throw InputError(where + ": " + what); };
    if (!(m.micro_young_modulus > 0) || !std::isfinite(m.micro_young_modulus))
        bad("micro_young_modulus must be a positive number of Pa");
    if (!(m.shear_normal_stiffness_ratio >= 0) || !std::isfinite(m.shear_normal_stiffness_ratio))
        bad("shear_normal_stiffness_ratio must be >= 0");
    if (!(m.compaction_stiffness_ratio >= 0) || !std::isfinite(m.compaction_stiffness_ratio))
        bad("compaction_stiffness_ratio (K_N2/K_N) must be >= 0");
    if (!(m.consolidation_stiffness_ratio > 0) || !std::isfinite(m.consolidation_stiffness_ratio))
        bad("consolidation_stiffness_ratio (K_N3/K_N) must be > 0");
    if (!(m.compaction_onset_strain > 0))
        bad("compaction_onset_strain must be > 0 (inf for no compaction)");
    if (!(m.consolidation_strain >= m.compaction_onset_strain))
        bad("consolidation_strain must be >= compaction_onset_strain");
    if (!(m.tensile_strength > 0))
        bad("tensile_strength must be > 0 Pa (inf for unbreakable links)");
    if (!(m.softening >= 0) || !std::isfinite(m.softening))
        bad("softening (zeta) must be >= 0");
    if (!(m.cohesion >= 0))
        bad("cohesion (C0) must be >= 0 Pa");
    if (!(m.residual_cohesion >= 0) || !std::isfinite(m.residual_cohesion))
        bad("residual_cohesion (C1) must be a finite number >= 0 Pa");
    for (double phi : {m.link_friction_angle, m.contact_friction_angle})
        if (!(phi >= 0 && phi < M_PI / 2))
            bad("friction angles must lie in [0, 90) degrees");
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
