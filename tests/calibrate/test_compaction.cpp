// SPDX-License-Identifier: GPL-3.0-or-later
// The compaction step of calibrate (calibrate/compaction.hpp): the three-branch fit recovers an
// exact trilinear curve; a target curve made by the model itself on the packing is matched, the
// parameters that made it are found again, and an independent run at half the loading rate
// follows the target curve; curves the compaction law cannot follow are refused.
#include "calibrate/compaction.hpp"
#include "calibrate/measure.hpp"
#include "core/error.hpp"
#include "curves/curve.hpp"
#include "test_materials.hpp"
#include "test_packings.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>

using namespace tomodem;
using namespace tomodem::dem;

namespace {

/// p(ε) of three branches through the origin.
double trilinear(double e, double k1, double e1, double k2, double e2, double k3) {
    if (e <= e1)
        return k1 * e;
    if (e <= e2)
        return k1 * e1 + k2 * (e - e1);
    return k1 * e1 + k2 * (e2 - e1) + k3 * (e - e2);
}

const packing::Packing& specimen() {
    static const auto pk = test::random_packing(500, 0.008, 3);
    return pk;
}

/// The illustrative mortar, unbreakable: only the compaction branch bends its hydrostatic curve.
Scene compaction_scene() {
    auto m = test::unbreakable_mortar();
    return test::uniform_scene(m);
}

} // namespace

TEST(ThreeBranchFit, RecoversAnExactTrilinearCurve) {
    std::vector<double> eps, p;
    for (int i = 0; i <= 40; ++i) {
        eps.push_back(0.1 * i / 40);
        p.push_back(trilinear(eps.back(), 14e9, 0.00413, 2.5e9, 0.0617, 12e9));
    }
    const auto f = calibrate::fit_three_branches(eps, p);
    EXPECT_NEAR(f.bulk_modulus, 14e9, 1e-3 * 14e9);
    EXPECT_NEAR(f.compaction_modulus, 2.5e9, 1e-3 * 2.5e9);
    EXPECT_NEAR(f.consolidated_modulus, 12e9, 1e-3 * 12e9);
    EXPECT_NEAR(f.onset_strain, 0.00413, 1e-3 * 0.00413);
    EXPECT_NEAR(f.consolidation_strain, 0.0617, 1e-3 * 0.0617);
    EXPECT_NEAR(f.onset_pressure, 14e9 * 0.00413, 1e-3 * 14e9 * 0.00413);
    EXPECT_LT(f.rms_misfit_pa, 1e-4 * 600e6);
}

TEST(ThreeBranchFit, RefusesTooFewOrRepeatedPoints) {
    EXPECT_THROW(calibrate::fit_three_branches({0, 1e-3, 2e-3, 3e-3, 4e-3}, {0, 1, 2, 3, 4}),
                 InputError);
    EXPECT_THROW(calibrate::fit_three_branches({0, 0, 0, 0, 1e-3, 1e-3}, {0, 1, 2, 3, 4, 5}),
                 InputError);
}

TEST(CalibrateCompaction, CurvesTheLawCannotFollowAreRefused) {
    std::vector<double> eps, softening, no_stiffening;
    for (int i = 0; i <= 20; ++i) {
        eps.push_back(0.08 * i / 20);
        softening.push_back(trilinear(eps.back(), 14e9, 0.004, -1e9, 0.04, 10e9));
        no_stiffening.push_back(trilinear(eps.back(), 14e9, 0.004, 3e9, 0.04, 2e9));
    }
    calibrate::CompactionTargets t;
    t.volumetric_strain = eps;
    t.mean_stress = softening;
    EXPECT_THROW(calibrate::calibrate_compaction(compaction_scene(), specimen(), t), InputError);
    t.mean_stress = no_stiffening;
    EXPECT_THROW(calibrate::calibrate_compaction(compaction_scene(), specimen(), t), InputError);
}

TEST(CalibrateCompaction, SaysWhenTheConsolidatedStiffnessIsBelowTheElasticOne) {
    calibrate::CompactionCalibration c;
    c.target.bulk_modulus = 14e9;
    c.target.consolidated_modulus = 11.7e9;
    c.result.consolidation_stiffness_ratio = 0.8;
    const auto note = calibrate::consolidation_below_elastic(c);
    EXPECT_NE(note.find("K_N3/K_N 0.8 is below 1"), std::string::npos) << note;
    EXPECT_NE(note.find("11.7 GPa"), std::string::npos) << note;
    c.result.consolidation_stiffness_ratio = 1.0;
    EXPECT_EQ(calibrate::consolidation_below_elastic(c), "");
}

// The target is the ramp of a run with known compaction parameters: the calibration, started
// from the affine relations, must find its features, the parameters themselves, and a curve that
// its run at the default rate follows to within 2 % of the largest strain.
TEST(CalibrateCompaction, FindsTheParametersOfACurveTheModelMadeAtHalfTheRate) {
    omp_set_num_threads(1); // ctest runs two tests at once on two cores
    const Scene scene = compaction_scene();
    auto truth = scene.parameters.pair[model::mortar_mortar];
    truth.compaction_onset_strain = 0.0015;
    truth.compaction_stiffness_ratio = 0.25;
    truth.consolidation_strain = 0.012;
    truth.consolidation_stiffness_ratio = 3;
    Scene made = calibrate::homogeneous(scene, truth);
    made.loading.type = loading::LoadingType::hydrostatic;
    made.loading.confining_pressure = 400e6;
    calibrate::CompactionTargets t;
    const auto target_run = calibrate::measure_hydrostatic(made, specimen(), 2 * t.ramp_steps,
                                                           curves::LimitStateOptions{});
    const auto curve = curves::to_compression_positive(target_run.history);
    // The ramp only: the hold after it settles at one pressure.
    for (std::size_t i = 0;
         i < curve.size() && curve.p[i] < 0.999 * made.loading.confining_pressure; i += 8) {
        t.volumetric_strain.push_back(curve.eps_v[i]);
        t.mean_stress.push_back(curve.p[i]);
    }
    std::printf("target: %zu points to %.4g MPa, eps_v %.4g\n", t.mean_stress.size(),
                t.mean_stress.back() / 1e6, t.volumetric_strain.back());

    const auto c = calibrate::calibrate_compaction(
        scene, specimen(), t, [](const auto& l) { std::printf("  %s\n", l.c_str()); });
    std::printf("found eps_el %.4g K_N2/K_N %.4g eps_cons %.4g K_N3/K_N %.4g in %zu runs, %.1f s\n",
                c.result.compaction_onset_strain, c.result.compaction_stiffness_ratio,
                c.result.consolidation_strain, c.result.consolidation_stiffness_ratio,
                c.evaluations.size(), c.wall_time_s);
    for (double e : calibrate::compaction_feature_errors(c.target, c.achieved))
        EXPECT_LE(std::abs(e), t.tolerance);
    EXPECT_NEAR(c.result.compaction_onset_strain, truth.compaction_onset_strain,
                0.1 * truth.compaction_onset_strain);
    EXPECT_NEAR(c.result.compaction_stiffness_ratio, truth.compaction_stiffness_ratio,
                0.1 * truth.compaction_stiffness_ratio);
    EXPECT_NEAR(c.result.consolidation_strain, truth.consolidation_strain,
                0.1 * truth.consolidation_strain);
    EXPECT_NEAR(c.result.consolidation_stiffness_ratio, truth.consolidation_stiffness_ratio,
                0.1 * truth.consolidation_stiffness_ratio);
    EXPECT_LT(c.curve_strain_error, 0.02);
}
