// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Parameters of the discrete model per interaction type (paper §3.3 and §5.1; docs/model.md).
// A phase material gives micro-parameters; each interaction then derives its stiffnesses from
// its own geometry: K_N = E_micro · S_int / D_init, K_S = (K_S/K_N) · K_N, F_max = T · S_int.
// Interface interactions (mortar–aggregate, and aggregates of two different aggregates) take
// K_N and K_S as the harmonic mean of the two phases (eq. 5), T and C0 of the mortar divided by
// the ITZ degradation factor, the other values of the mortar; any of them may be overridden.
#include "core/phase.hpp"
#include "dem/laws/shear_mohr_coulomb.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

namespace tomodem::dem::model {

/// Micro-parameters of one interaction type, SI units, angles in radians (material_keys.hpp lists
/// them with their scene keys, units and ranges).
struct InteractionMaterial {
    double micro_young_modulus = 0;            // E_micro, Pa
    double shear_normal_stiffness_ratio = 0;   // K_S / K_N
    double compaction_stiffness_ratio = 1;     // K_N2 / K_N
    double consolidation_stiffness_ratio = 1;  // K_N3 / K_N
    double compaction_onset_strain = INFINITY; // ε_el = (D_init − D_el) / D_init
    double consolidation_strain = INFINITY;    // ε_cons = (D_init − D_cons) / D_init
    double tensile_strength = INFINITY;        // T, Pa
    double softening = 0;                      // ζ
    double cohesion = INFINITY;                // C0, Pa
    double residual_cohesion = 0;              // C1, Pa
    double link_friction_angle = 0;            // φ_i, rad
    double contact_friction_angle = 0;         // φ_c, rad
    double rolling_stiffness_ratio = 0;        // β_r: k_r = β_r K_S r̄² (not in the paper)
    double rolling_friction = 0;               // η_r: |M_r| ≤ η_r r̄ F_N (not in the paper)
};

inline constexpr std::size_t material_key_count = 14;

/// The values an [interface] table may set; unset ones follow the mixing rules. `value[i]` is
/// for material_keys[i].
struct InterfaceOverrides {
    double degradation_factor = 1; // ITZ factor dividing the mortar's T and C0
    std::array<std::optional<double>, material_key_count> value;
};

/// Interaction types, by the phases of the two spheres (paper §3.3, §5).
enum PairType : std::uint8_t { mortar_mortar = 0, aggregate_aggregate = 1, interface = 2 };
inline constexpr int pair_type_count = 3;
const char* pair_type_name(PairType t);

/// mortar–mortar, aggregate–aggregate of one aggregate, or interface. Spheres of aggregates with
/// unknown ids (−1) count as one aggregate.
inline PairType classify_pair(std::uint8_t phase_a, std::int32_t aggregate_a, std::uint8_t phase_b,
                              std::int32_t aggregate_b) {
    const bool agg_a = phase_a == Phase::aggregate, agg_b = phase_b == Phase::aggregate;
    if (!agg_a && !agg_b)
        return mortar_mortar;
    if (agg_a && agg_b && (aggregate_a == aggregate_b || aggregate_a < 0 || aggregate_b < 0))
        return aggregate_aggregate;
    return interface;
}

/// Sets the interface's T and C0 to the mortar's divided by the ITZ degradation factor (§5.1).
void apply_degradation_factor(InteractionMaterial& interface, const InteractionMaterial& mortar,
                              double degradation_factor);

/// The interface material of eq. 5 and §5.1 from the mortar and aggregate materials.
InteractionMaterial interface_material(const InteractionMaterial& mortar,
                                       const InteractionMaterial& aggregate,
                                       const InterfaceOverrides& overrides);

/// Checks the ranges of material_keys and ε_el ≤ ε_cons (and the bilinear reading's knee);
/// throws InputError naming `where`.
void validate(const InteractionMaterial& m, const std::string& where,
              laws::CohesionReading reading);

/// The reference distance of the contact a link becomes when it breaks in shear (docs/model.md,
/// "Links that break"): its creation distance D_init, as YADE's JCFpm keeps it, or the touching
/// distance R_a + R_b where that is shorter, so a link created across a gap leaves no spring
/// across it.
enum class ShearedLinkReference : unsigned char { initial_distance, touching_distance };

struct ModelParameters {
    std::array<InteractionMaterial, pair_type_count> pair; // indexed by PairType
    std::array<double, 3> density{0, 0, 0}; // particle density per phase code, kg/m³
    laws::CohesionReading cohesion_reading = laws::CohesionReading::contact_cohesion;
    ShearedLinkReference sheared_link_reference = ShearedLinkReference::initial_distance;
};

} // namespace tomodem::dem::model
