// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// From a sphere packing to the spheres the engine moves: masses from the phase densities, the
// stiffness and law of each sphere's contact with a rigid wall, and a spatial order of the spheres
// that keeps neighbours close in memory (results are reported by packing id, whatever the order).
#include "dem/engine/particles.hpp"
#include "dem/laws/wall_contact.hpp"
#include "dem/model/parameters.hpp"
#include "packing/packing.hpp"

#include <optional>

namespace tomodem::dem::model {

struct SpecimenOptions {
    /// Material density per phase code (untagged, mortar, aggregate), kg/m³. Spheres get
    /// ρ / solid fraction so the specimen keeps the material's mass (docs/model.md).
    std::array<double, 3> density{2300, 2300, 2650};
    /// k_w = factor · E_micro · π R (a link to the sphere's mirror image, half as long).
    /// Unset: 1. The gauge strains do not depend on it; stiffer walls only shorten the time
    /// step (docs/model.md, "Walls").
    std::optional<double> wall_stiffness_factor;
};

struct Specimen {
    engine::Particles particles;
    double solid_fraction = 0; // sphere volume / box volume
    engine::Vec3 low, high;    // extent of the sphere surfaces, m
    double mean_radius = 0;    // m
    /// The wall contact law per phase code, from the sphere's own material; empty when no
    /// material consolidates (linear wall contacts).
    std::vector<laws::WallContactLaw> wall_law_by_phase;
};

Specimen build_specimen(const packing::Packing& packing, const ModelParameters& parameters,
                        const SpecimenOptions& options);

/// The material of the interactions between two spheres of a sphere's own phase.
inline const InteractionMaterial& own_material(const ModelParameters& p, std::uint8_t phase) {
    return p.pair[phase == Phase::aggregate ? aggregate_aggregate : mortar_mortar];
}

} // namespace tomodem::dem::model
