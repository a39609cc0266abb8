// SPDX-License-Identifier: GPL-3.0-or-later
// The contact a link becomes when it breaks in shear (model::ShearedLinkReference): kept at its
// creation distance D_init, the links created across gaps (λ_coh 1.6 for 12 links per sphere)
// stay springs across those gaps, a network stiffer than the spheres' contacts, and even without
// friction or cohesion it carries a deviator under confinement; rebased to the touching distance
// it does not. Either way the energy balances within 1 % while most links break in shear.
#include "dem/simulation.hpp"
#include "test_materials.hpp"
#include "test_packings.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>

using namespace tomodem;
using namespace tomodem::dem;
using loading::HistoryRecord;
using loading::LoadingType;

namespace {

const packing::Packing& specimen() {
    static const auto pk = test::random_packing(500, 0.008, 3);
    return pk;
}

struct Outcome {
    std::vector<HistoryRecord> history;
    double largest_deviator = 0; // Pa, over the axial phase
};

/// A triaxial test at 20 MPa to 2 % axial strain of `m` under the given reference.
Outcome triaxial(const model::InteractionMaterial& m, model::ShearedLinkReference reference) {
    auto s = test::uniform_scene(m);
    s.parameters.sheared_link_reference = reference;
    s.loading.type = LoadingType::triaxial;
    s.loading.confining_pressure = 20e6;
    const double dt = test::first_time_step(s, specimen());
    s.loading.pressure_rate = 20e6 / (4000 * dt);
    s.loading.stop_axial_strain = 0.02;
    s.loading.axial_strain_rate = 0.02 / (30000 * dt);
    s.output.history_interval = 50;
    auto sim = prepare(s, specimen());
    Outcome o;
    loading::RunCallbacks cb;
    cb.history = [&](const HistoryRecord& h) {
        o.history.push_back(h);
        if (h.phase == loading::LoadingPhase::axial)
            o.largest_deviator = std::max(
                o.largest_deviator,
                std::abs(h.stress_walls[2] - 0.5 * (h.stress_walls[0] + h.stress_walls[1])));
    };
    sim.protocol->run(s.output, cb);
    return o;
}

void expect_balanced(const std::vector<HistoryRecord>& history) {
    ASSERT_FALSE(history.empty());
    const double final_work = history.back().boundary_work;
    for (const auto& h : history)
        if (h.boundary_work > 0.01 * final_work) {
            const double stored_and_lost =
                h.elastic + h.kinetic + h.damping + h.friction + h.fracture + h.compaction;
            ASSERT_NEAR(stored_and_lost, h.boundary_work, 0.01 * h.boundary_work)
                << "step " << h.step;
        }
}

/// Links that all break in shear at once and carry neither friction nor cohesion after.
model::InteractionMaterial frictionless_cohesionless() {
    auto m = test::illustrative_mortar();
    m.tensile_strength = 1;
    m.cohesion = 1;
    m.link_friction_angle = 0;
    m.contact_friction_angle = 0;
    return m;
}

} // namespace

TEST(ShearedLinks, KeptAtTheirCreationDistanceTheyCarryADeviatorWithoutFrictionRebasedTheyDoNot) {
    omp_set_num_threads(1);
    const auto kept =
        triaxial(frictionless_cohesionless(), model::ShearedLinkReference::initial_distance);
    const auto rebased =
        triaxial(frictionless_cohesionless(), model::ShearedLinkReference::touching_distance);
    std::printf("largest deviator at 20 MPa without friction or cohesion: %.4g MPa at D_init, "
                "%.4g MPa at the touching distance\n",
                kept.largest_deviator / 1e6, rebased.largest_deviator / 1e6);
    EXPECT_GT(kept.largest_deviator, 20e6);
    EXPECT_LT(rebased.largest_deviator, 0.5 * kept.largest_deviator);
    expect_balanced(kept.history);
    expect_balanced(rebased.history);
}

TEST(ShearedLinks, RebasedContactsKeepTheEnergyBalanceWhileMostLinksBreak) {
    omp_set_num_threads(1);
    const auto o =
        triaxial(test::illustrative_mortar(), model::ShearedLinkReference::touching_distance);
    const auto& last = o.history.back();
    EXPECT_GT(last.links_broken_shear, last.links_intact);
    EXPECT_GT(last.compaction, 0.0);
    expect_balanced(o.history);
}
