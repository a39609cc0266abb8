// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The micro-parameters of an interaction type as one table: the scene file's key, the paper's
// symbol, the unit in the file, the member of InteractionMaterial it sets, its range and its
// meaning. The scene parser, the range checks, the interface overrides and docs/scene.md all
// read this table; a default is the value of a default-constructed InteractionMaterial.
#include "core/bounds.hpp"
#include "core/constants.hpp"
#include "dem/model/parameters.hpp"

#include <array>
#include <cstddef>
#include <string_view>

namespace tomodem::dem::model {

struct MaterialKey {
    std::string_view name;   // key in [materials.*] and [interface]
    std::string_view symbol; // the paper's notation
    std::string_view unit;   // in the scene file
    double InteractionMaterial::*member;
    double unit_in_si; // value in the file × this = SI value
    bool required;     // in [materials.*]; otherwise the InteractionMaterial default applies
    Bounds bounds;     // of the SI value
    std::string_view doc;
};

inline constexpr double degree = pi / 180;

inline constexpr std::array<MaterialKey, material_key_count> material_keys{{
    {"micro_young_modulus", "E_micro", "Pa", &InteractionMaterial::micro_young_modulus, 1, true,
     Bounds::positive(), "K_N = E_micro S_int / D_init"},
    {"shear_normal_stiffness_ratio", "K_S/K_N", "–",
     &InteractionMaterial::shear_normal_stiffness_ratio, 1, true, Bounds::non_negative(),
     "shear over normal stiffness (0: no shear force, and no rotations are integrated)"},
    {"tensile_strength", "T", "Pa", &InteractionMaterial::tensile_strength, 1, true,
     Bounds::positive(true), "F_max = T S_int (`inf`: links never break in tension)"},
    {"softening", "ζ", "–", &InteractionMaterial::softening, 1, true, Bounds::non_negative(),
     "softening opening over elastic opening (0: brittle)"},
    {"cohesion", "C0", "Pa", &InteractionMaterial::cohesion, 1, true, Bounds::non_negative(true),
     "link cohesion (`inf`: links never break in shear)"},
    {"link_friction_angle", "φ_i", "degrees", &InteractionMaterial::link_friction_angle, degree,
     true, Bounds::between(0, 90 * degree, false, true), "friction angle of links"},
    {"contact_friction_angle", "φ_c", "degrees", &InteractionMaterial::contact_friction_angle,
     degree, true, Bounds::between(0, 90 * degree, false, true), "friction angle of contacts"},
    {"residual_cohesion", "C1", "Pa", &InteractionMaterial::residual_cohesion, 1, false,
     Bounds::non_negative(), "see `c1_reading`"},
    {"compaction_onset_strain", "ε_el", "–", &InteractionMaterial::compaction_onset_strain, 1,
     false, Bounds::positive(true),
     "(D_init − D_el)/D_init, start of the K_N2 branch (`inf`: no compaction)"},
    {"consolidation_strain", "ε_cons", "–", &InteractionMaterial::consolidation_strain, 1, false,
     Bounds::positive(true), "(D_init − D_cons)/D_init ≥ ε_el, start of the K_N3 branch"},
    {"compaction_stiffness_ratio", "K_N2/K_N", "–",
     &InteractionMaterial::compaction_stiffness_ratio, 1, false, Bounds::non_negative(),
     "stiffness of the compaction branch over K_N"},
    {"consolidation_stiffness_ratio", "K_N3/K_N", "–",
     &InteractionMaterial::consolidation_stiffness_ratio, 1, false, Bounds::positive(),
     "stiffness of the consolidated branch over K_N"},
    {"rolling_stiffness_ratio", "β_r", "–", &InteractionMaterial::rolling_stiffness_ratio, 1, false,
     Bounds::non_negative(),
     "rolling stiffness of contacts, k_r = β_r K_S r̄² with r̄ = R_a R_b/(R_a + R_b) (not in the "
     "paper; 0: no rolling resistance)"},
    {"rolling_friction", "η_r", "–", &InteractionMaterial::rolling_friction, 1, false,
     Bounds::non_negative(),
     "rolling couple of contacts bounded by η_r r̄ F_N (not in the paper; 0: contacts roll "
     "freely, as in the paper)"},
}};

/// The index of a key in material_keys (and in InterfaceOverrides::value).
constexpr std::size_t material_key_index(std::string_view name) {
    for (std::size_t i = 0; i < material_keys.size(); ++i)
        if (material_keys[i].name == name)
            return i;
    return material_keys.size();
}

} // namespace tomodem::dem::model
