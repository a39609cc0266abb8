// SPDX-License-Identifier: GPL-3.0-or-later
// What a scene does not use is not computed (rotations without a shear spring, the compaction
// branches without compaction, the rupture checks without strengths, the rolling couples without
// rolling resistance); each shortcut must give the full computation's result. The full one is
// forced by a parameter that changes nothing physical: a shear spring 1e-12 K_N (rotations
// integrated), ε_el = 1e3 (compaction branch compiled, never reached), T = 1e30 Pa (rupture
// compiled, never reached), β_r = η_r = 1e-12 (couples computed, vanishing).
#include "core/constants.hpp"
#include "dem/simulation.hpp"
#include "test_materials.hpp"
#include "test_packings.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>

using namespace tomodem;
using namespace tomodem::dem;
using loading::HistoryRecord;
using loading::LoadingType;

namespace {

struct Run {
    std::vector<HistoryRecord> history;
    bool rotations = false;
    bool couples = false; // the interactions hold rolling couples
};

const packing::Packing& specimen() {
    static const auto pk = test::random_packing(500, 0.005, 2);
    return pk;
}

Run run(const model::InteractionMaterial& m, LoadingType loading) {
    auto s = test::uniform_scene(m);
    s.loading.type = loading;
    s.output.history_interval = 20;
    s.loading.stop_axial_strain = loading == LoadingType::uniaxial_tension ? 6e-4 : 3e-3;
    s.loading.axial_strain_rate = 2e-3 / (6000 * test::first_time_step(s, specimen()));
    auto sim = prepare(s, specimen());
    Run r;
    r.rotations = sim.engine->particles().has_rotations();
    r.couples = !sim.model->list().couple.empty();
    loading::RunCallbacks cb;
    cb.history = [&](const HistoryRecord& h) { r.history.push_back(h); };
    sim.protocol->run(s.output, cb);
    return r;
}

// Until the first link breaks the histories agree to round-off (stresses within 1e-9 of the
// largest axial stress). Past it a rupture one step earlier or later is amplified (after the
// peak, with localisation, two runs that differ by round-off alone end 10-30 % apart in their
// broken links), so the peak must agree within 0.5 % and the breaks of each kind up to it
// within 5 % (and 2).
void expect_same_response(const Run& shortcut, const Run& full) {
    // A run that stops past its peak may stop a sample earlier or later on round-off alone.
    const std::size_t samples = std::min(shortcut.history.size(), full.history.size());
    EXPECT_NEAR(static_cast<double>(shortcut.history.size()),
                static_cast<double>(full.history.size()), 0.01 * static_cast<double>(samples));
    double peak_shortcut = 0, peak_full = 0;
    std::size_t at_peak = 0;
    for (std::size_t i = 0; i < samples; ++i) {
        peak_shortcut = std::max(peak_shortcut, std::abs(shortcut.history[i].stress_walls[2]));
        if (std::abs(full.history[i].stress_walls[2]) > peak_full) {
            peak_full = std::abs(full.history[i].stress_walls[2]);
            at_peak = i;
        }
    }
    const double scale = peak_full;
    ASSERT_GT(scale, 0.0);
    const auto broken = [](const HistoryRecord& h) {
        return h.links_broken_tension + h.links_broken_shear;
    };
    std::size_t intact_samples = 0;
    for (std::size_t i = 0; i < samples; ++i) {
        const auto& a = shortcut.history[i];
        const auto& b = full.history[i];
        if (broken(a) > 0 || broken(b) > 0)
            break;
        ++intact_samples;
        for (std::size_t c = 0; c < 3; ++c)
            ASSERT_NEAR(a.stress_walls[c], b.stress_walls[c], 1e-9 * scale) << "sample " << i;
    }
    EXPECT_GE(intact_samples, 3u);
    EXPECT_NEAR(peak_shortcut, peak_full, 0.005 * peak_full);
    const auto& a = shortcut.history[at_peak];
    const auto& b = full.history[at_peak];
    EXPECT_NEAR(a.links_broken_tension, b.links_broken_tension, 2 + 0.05 * b.links_broken_tension);
    EXPECT_NEAR(a.links_broken_shear, b.links_broken_shear, 2 + 0.05 * b.links_broken_shear);
}

model::InteractionMaterial without_shear_spring() {
    auto m = test::illustrative_mortar();
    m.shear_normal_stiffness_ratio = 0;
    return m;
}

} // namespace

class RotationsLeftOut : public ::testing::TestWithParam<LoadingType> {};

// Illustrative strengths, run past the peak so links break.
TEST_P(RotationsLeftOut, GiveTheResponseOfATinyShearSpring) {
    omp_set_num_threads(1);
    const auto m = without_shear_spring();
    auto full = m;
    full.shear_normal_stiffness_ratio = 1e-12;
    const auto a = run(m, GetParam());
    const auto b = run(full, GetParam());
    EXPECT_FALSE(a.rotations);
    EXPECT_TRUE(b.rotations);
    expect_same_response(a, b);
    EXPECT_GT(b.history.back().links_broken_tension + b.history.back().links_broken_shear, 0);
}

INSTANTIATE_TEST_SUITE_P(LeaveOuts, RotationsLeftOut,
                         ::testing::Values(LoadingType::uniaxial_compression,
                                           LoadingType::uniaxial_tension));

// C0 < T tan φ_i: a link pulled past −C0 S / tan φ_i has a negative shear strength and breaks in
// shear before its tensile strength, with or without a shear force.
TEST(LeaveOuts, RotationsLeftOutKeepTheShearRuptureOfALinkPulledApart) {
    omp_set_num_threads(1);
    auto m = without_shear_spring();
    m.cohesion = 0.25 * m.tensile_strength;
    m.link_friction_angle = degrees_to_radians(45);
    auto full = m;
    full.shear_normal_stiffness_ratio = 1e-12;
    const auto a = run(m, LoadingType::uniaxial_tension);
    const auto b = run(full, LoadingType::uniaxial_tension);
    expect_same_response(a, b);
    EXPECT_GT(b.history.back().links_broken_shear, 0);
}

TEST(LeaveOuts, CompactionLeftOutGivesTheResponseOfAnUnreachedOnset) {
    omp_set_num_threads(1);
    auto m = test::illustrative_mortar();
    m.compaction_onset_strain = INFINITY;
    m.consolidation_strain = INFINITY;
    auto full = m;
    full.compaction_onset_strain = 1e3;
    full.consolidation_strain = 2e3;
    expect_same_response(run(m, LoadingType::uniaxial_compression),
                         run(full, LoadingType::uniaxial_compression));
}

TEST(LeaveOuts, RuptureLeftOutGivesTheResponseOfUnreachedStrengths) {
    omp_set_num_threads(1);
    const auto m = test::unbreakable_mortar();
    auto full = m;
    full.tensile_strength = 1e30;
    full.cohesion = 1e30;
    expect_same_response(run(m, LoadingType::uniaxial_tension),
                         run(full, LoadingType::uniaxial_tension));
}

TEST(LeaveOuts, RollingResistanceLeftOutGivesTheResponseOfAVanishingOne) {
    omp_set_num_threads(1);
    const auto m = test::illustrative_mortar();
    auto full = m;
    full.rolling_stiffness_ratio = 1e-12;
    full.rolling_friction = 1e-12;
    const auto a = run(m, LoadingType::uniaxial_compression);
    const auto b = run(full, LoadingType::uniaxial_compression);
    EXPECT_FALSE(a.couples);
    EXPECT_TRUE(b.couples);
    expect_same_response(a, b);
    EXPECT_GT(b.history.back().contacts, 0);
}
