// SPDX-License-Identifier: GPL-3.0-or-later
// The press holds its loading and sees every contact, at the paper's highest confinement on a
// random packing (as pack-spheres makes them): the lateral walls stay within 0.2 % of 650 MPa
// and of 1 GPa through the axial loading, a hydrostatic ramp ends at its target by an independent
// measure (the Love–Weber stress of the contact forces), no pair of spheres ever overlaps without
// an interaction at a cohesive radius factor of 1, and the guards stored with the run say when the
// loading did not hold.
#include "dem/engine/neighbour_grid.hpp"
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
    static const auto pk = test::random_packing(1000, 0.010, 3);
    return pk;
}

/// A triaxial test at `pressure`: the ramp in about 15k steps, then 1 % axial strain in 20k.
Scene triaxial(double pressure) {
    Scene s = test::uniform_scene(test::illustrative_mortar());
    s.loading.type = LoadingType::triaxial;
    s.loading.confining_pressure = pressure;
    s.output.history_interval = 100;
    const double dt = test::first_time_step(s, specimen());
    s.loading.pressure_rate = pressure / (15000 * dt);
    s.loading.stop_axial_strain = 0.01;
    s.loading.axial_strain_rate = 0.01 / (5000 * dt);
    return s;
}

} // namespace

class LateralConfinement : public ::testing::TestWithParam<double> {};

TEST_P(LateralConfinement, HoldsWithinTwoPerMilleThroughTheAxialLoading) {
    omp_set_num_threads(1);
    const double pressure = GetParam();
    const auto s = triaxial(pressure);
    auto sim = prepare(s, specimen());
    // (step, largest lateral error) of each sample of the axial loading.
    std::vector<std::pair<std::int64_t, double>> errors;
    loading::RunCallbacks cb;
    cb.history = [&](const HistoryRecord& h) {
        if (h.phase != loading::LoadingPhase::axial)
            return;
        double e = 0;
        for (int a = 0; a < 2; ++a)
            e = std::max(e, std::abs(-h.stress_walls[static_cast<std::size_t>(a)] / pressure - 1));
        errors.emplace_back(h.step, e);
    };
    const auto summary = sim.protocol->run(s.output, cb);
    EXPECT_EQ(summary.stop_reason, "axial_strain");
    ASSERT_GT(errors.size(), 50u);
    // In the second half the specimen swells steadily: a servo without integral action lags it
    // there by a constant error.
    const std::int64_t half = (errors.front().first + errors.back().first) / 2;
    double worst = 0, worst_steady = 0;
    for (const auto& [step, e] : errors) {
        worst = std::max(worst, e);
        if (step > half)
            worst_steady = std::max(worst_steady, e);
    }
    EXPECT_LT(worst, 0.002);
    EXPECT_LT(worst_steady, 2e-4);
    // The guard sees every step, the history only its samples.
    EXPECT_LT(summary.guards.confinement_error, 0.002);
    EXPECT_GE(summary.guards.confinement_error, 0.5 * worst);
    EXPECT_TRUE(loading::guard_warnings(summary.guards).empty());
    EXPECT_GT(summary.peak_stress, 0.3 * pressure); // a deviator, not a hold
}

INSTANTIATE_TEST_SUITE_P(Confinement, LateralConfinement, ::testing::Values(650e6, 1e9));

TEST(Confinement, AHydrostaticRampEndsAtItsTargetByTheContactForces) {
    omp_set_num_threads(1);
    const double pressure = 650e6;
    auto s = triaxial(pressure);
    s.loading.type = LoadingType::hydrostatic;
    auto sim = prepare(s, specimen());
    const auto summary = sim.protocol->run(s.output, {});
    EXPECT_EQ(summary.stop_reason, "pressure_reached");
    // The internal stress does not come from the walls the stop rule watches.
    const auto& last = summary.last;
    const double mean =
        -(last.stress_internal[0] + last.stress_internal[1] + last.stress_internal[2]) / 3;
    EXPECT_NEAR(mean, pressure, 0.0015 * pressure);
    EXPECT_LT(summary.guards.confinement_error, s.loading.stress_tolerance);
}

TEST(Confinement, ASluggishServoIsCaughtByTheGuard) {
    omp_set_num_threads(1);
    auto s = triaxial(100e6);
    s.loading.stop_axial_strain = 0.004;
    s.loading.axial_strain_rate *= 8;
    s.loading.servo_transits = 400;
    s.loading.max_hold_fraction = 2;
    auto sim = prepare(s, specimen());
    const auto summary = sim.protocol->run(s.output, {});
    EXPECT_GT(summary.guards.confinement_error, loading::confinement_error_bound);
    const auto warnings = loading::guard_warnings(summary.guards);
    ASSERT_FALSE(warnings.empty());
    EXPECT_NE(warnings[0].find("left its goal"), std::string::npos) << warnings[0];
}

TEST(ContactDetection, NoPairOverlapsWithoutAnInteractionUpTo650MPaAtCohesiveFactorOne) {
    omp_set_num_threads(1);
    auto s = triaxial(650e6);
    s.loading.type = LoadingType::hydrostatic;
    s.cohesive_radius_factor = 1.0;
    s.output.history_interval = 100;
    auto sim = prepare(s, specimen());
    const auto& p = sim.engine->particles();
    std::size_t checks = 0, worst_missing = 0;
    loading::RunCallbacks cb;
    cb.history = [&](const HistoryRecord&) {
        ++checks;
        const auto& l = sim.engine->model().list();
        std::vector<engine::Pair> known;
        for (std::size_t k = 0; k < l.size(); ++k)
            known.push_back({l.first[k], l.second[k]});
        std::sort(known.begin(), known.end());
        std::size_t missing = 0;
        for (const auto& c : engine::find_close_pairs(p.position, p.radius, 1.0, 0.0))
            if (c.ratio < 1.0 && !std::binary_search(known.begin(), known.end(), c.pair))
                ++missing;
        worst_missing = std::max(worst_missing, missing);
    };
    const auto summary = sim.protocol->run(s.output, cb);
    EXPECT_EQ(summary.stop_reason, "pressure_reached");
    EXPECT_GT(checks, 100u);
    EXPECT_EQ(worst_missing, 0u);
    EXPECT_GT(summary.last.contacts, 0); // pairs that were apart came into contact
}
