// SPDX-License-Identifier: GPL-3.0-or-later
// The strength step of calibrate (calibrate/strength.hpp) on a 1000-sphere random packing: the
// T and C0 it finds give, in independent runs at half the rate (peaks taken here as the largest
// wall stress), the target compressive and tensile strengths; inconsistent targets and a ratio
// σ_c/σ_t no C0/T gives are refused.
#include "calibrate/strength.hpp"
#include "core/error.hpp"
#include "test_materials.hpp"
#include "test_packings.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>

using namespace tomodem;
using namespace tomodem::dem;

namespace {

const packing::Packing& specimen() {
    static const auto pk = test::random_packing(1000, 0.010, 3);
    return pk;
}

/// The illustrative mortar without its compaction branch, which from 0.2 % link strain caps
/// its uniaxial compressive strength near 30 MPa whatever C0 (step 3 identifies it later).
Scene strength_scene() {
    auto m = test::illustrative_mortar();
    m.compaction_onset_strain = INFINITY;
    m.consolidation_strain = INFINITY;
    return test::uniform_scene(m);
}

/// The largest |σ_a| of a uniaxial run of `s` to `strain` over `steps` steps, stopped after
/// the peak.
double peak(Scene s, loading::LoadingType type, double strain, double steps) {
    s.loading.type = type;
    if (type == loading::LoadingType::uniaxial_tension)
        s.loading.platens = loading::Platens::clamped;
    s.loading.stop_axial_strain = strain;
    s.loading.stop_post_peak_fraction = 0.9;
    s.loading.axial_strain_rate = strain / (steps * test::first_time_step(s, specimen()));
    auto sim = prepare(s, specimen());
    loading::RunCallbacks cb;
    return sim.protocol->run(s.output, cb).peak_stress;
}

} // namespace

TEST(CalibrateStrength, TheStrengthsItFindsHoldInIndependentSlowerRuns) {
    omp_set_num_threads(1); // ctest runs two tests at once on two cores
    const Scene scene = strength_scene();
    calibrate::StrengthTargets t;
    t.compressive_strength = 30e6;
    t.tensile_strength = 5e6;
    const double young = 25e9;
    const auto c = calibrate::calibrate_strength(
        scene, specimen(), young, t, [](const auto& l) { std::printf("  %s\n", l.c_str()); });
    std::printf("found T %.4g MPa C0 %.4g MPa in %zu pairs of runs, %.1f s\n",
                c.tensile_link_strength / 1e6, c.cohesion / 1e6, c.evaluations.size(),
                c.wall_time_s);
    Scene s = scene;
    for (auto& p : s.parameters.pair) {
        p.tensile_strength = c.tensile_link_strength;
        p.cohesion = c.cohesion;
    }
    const double steps_per_strain = 2 * t.steps_per_strain;
    const double compression_strain = 2.5 * t.compressive_strength / young,
                 tension_strain = 2.5 * t.tensile_strength / young;
    const double sc = peak(s, loading::LoadingType::uniaxial_compression, compression_strain,
                           steps_per_strain * compression_strain);
    const double st = peak(s, loading::LoadingType::uniaxial_tension, tension_strain,
                           steps_per_strain * tension_strain);
    std::printf("independent runs at half the rate: sigma_c %.4g MPa (%+.2f %%), sigma_t %.4g MPa "
                "(%+.2f %%)\n",
                sc / 1e6, 100 * (sc / t.compressive_strength - 1), st / 1e6,
                100 * (st / t.tensile_strength - 1));
    EXPECT_NEAR(sc, t.compressive_strength, 0.05 * t.compressive_strength);
    EXPECT_NEAR(st, t.tensile_strength, 0.05 * t.tensile_strength);
}

// On two threads the compression and tension runs of a pair run side by side, one thread each:
// the pair must give what the same runs give one after the other on one thread.
TEST(CalibrateStrength, APairRunSideBySideGivesTheSerialResult) {
    static const auto pk = test::random_packing(500, 0.008, 3);
    calibrate::StrengthTargets t;
    t.compressive_strength = 30e6;
    t.tensile_strength = 5e6;
    t.tolerance = 0.5; // the first pair is enough
    omp_set_num_threads(1);
    const auto serial = calibrate::calibrate_strength(strength_scene(), pk, 25e9, t, {});
    omp_set_num_threads(2);
    const auto side_by_side = calibrate::calibrate_strength(strength_scene(), pk, 25e9, t, {});
    EXPECT_EQ(omp_get_max_threads(), 2);
    omp_set_num_threads(1);
    ASSERT_EQ(serial.evaluations.size(), side_by_side.evaluations.size());
    for (std::size_t i = 0; i < serial.evaluations.size(); ++i) {
        EXPECT_EQ(serial.evaluations[i].compressive_strength,
                  side_by_side.evaluations[i].compressive_strength);
        EXPECT_EQ(serial.evaluations[i].tensile_strength,
                  side_by_side.evaluations[i].tensile_strength);
    }
    EXPECT_NE(serial.evaluations[0].compressive_strength, serial.evaluations[0].tensile_strength);
}

TEST(CalibrateStrength, InconsistentTargetsAreRefused) {
    calibrate::StrengthTargets t;
    t.compressive_strength = 3e6;
    t.tensile_strength = 4e6;
    EXPECT_THROW(calibrate::calibrate_strength(strength_scene(), specimen(), 25e9, t), InputError);
}

// A ratio σ_c/σ_t of 30 that no C0/T gives: refused by default, and with the compressive strength's
// priority σ_c is matched at the scene's C0/T while σ_t is left over, as the paper's rock (§4.2).
TEST(CalibrateStrength, WithTheCompressivePriorityAnUnreachableRatioLeavesTheTensileStrengthOver) {
    omp_set_num_threads(1);
    static const auto pk = test::random_packing(500, 0.008, 3);
    const Scene scene = strength_scene();
    calibrate::StrengthTargets t;
    t.compressive_strength = 90e6;
    t.tensile_strength = 3e6;
    EXPECT_THROW(calibrate::calibrate_strength(scene, pk, 25e9, t), InputError);
    t.priority = calibrate::StrengthPriority::compressive;
    const auto c = calibrate::calibrate_strength(scene, pk, 25e9, t);
    std::printf("sigma_c %.4g MPa, sigma_t %.4g MPa left over, reachable ratio %.3g to %.3g, %zu "
                "pairs of runs\n",
                c.compressive_strength / 1e6, c.tensile_strength / 1e6, c.reachable_ratio_low,
                c.reachable_ratio_high, c.evaluations.size());
    EXPECT_TRUE(c.tensile_left_over);
    EXPECT_NEAR(c.compressive_strength, t.compressive_strength,
                t.tolerance * t.compressive_strength);
    EXPECT_LT(c.reachable_ratio_high, 30.0);
    EXPECT_GT(c.tensile_strength, 90e6 / c.reachable_ratio_high * (1 - t.tolerance));
    const auto& start = scene.parameters.pair[model::mortar_mortar];
    EXPECT_NEAR(c.cohesion / c.tensile_link_strength, start.cohesion / start.tensile_strength,
                1e-12);
}
