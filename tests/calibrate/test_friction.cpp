// SPDX-License-Identifier: GPL-3.0-or-later
// The friction step of calibrate (calibrate/friction.hpp): the limit deviator of a triaxial test
// the model made with a known φ_i is matched from another start, with φ_i found again; targets
// that are not positive are refused; a low target φ_i alone cannot reach is matched once φ_c has
// moved.
#include "calibrate/friction.hpp"
#include "calibrate/measure.hpp"
#include "core/constants.hpp"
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
    static const auto pk = test::jittered_fcc(4, 1e-3, 0.2, 0.25, 3);
    return pk;
}

} // namespace

TEST(CalibrateFriction, FindsTheLinkFrictionAngleOfALimitDeviatorTheModelMade) {
    omp_set_num_threads(1); // ctest runs two tests at once on two cores
    const Scene scene = test::uniform_scene(test::illustrative_mortar()); // φ_i 30°
    calibrate::FrictionTargets t;
    auto truth = scene.parameters.pair[model::mortar_mortar];
    truth.link_friction_angle = 38 * pi / 180;
    Scene made = calibrate::homogeneous(scene, truth);
    made.loading.type = loading::LoadingType::triaxial;
    made.loading.confining_pressure = 10e6;
    // The target at half the rate of the calibration's runs.
    const auto target =
        calibrate::measure_triaxial(made, specimen(), 2 * t.ramp_steps, 2 * t.steps_per_strain,
                                    t.strain_cap, curves::LimitStateOptions{});
    ASSERT_EQ(target.states.limit_kind, curves::LimitKind::peak);
    t.tests = {{10e6, target.states.limit.q}};
    std::printf("target: q %.5g MPa at 10 MPa\n", target.states.limit.q / 1e6);
    const auto c = calibrate::calibrate_friction(
        scene, specimen(), t, [](const auto& l) { std::printf("  %s\n", l.c_str()); });
    std::printf("found phi_i %.3f deg in %zu runs, %.1f s\n", c.link_friction_angle * 180 / pi,
                c.evaluations.size(), c.wall_time_s);
    ASSERT_EQ(c.limit_deviators.size(), 1u);
    EXPECT_LE(std::abs(c.limit_deviators[0] / t.tests[0].limit_deviator - 1), t.tolerance);
    EXPECT_NEAR(c.link_friction_angle * 180 / pi, 38, 2.5);
    EXPECT_EQ(c.contact_friction_angle, scene.parameters.pair[0].contact_friction_angle);
}

TEST(CalibrateFriction, ALowTargetPhiIAloneCannotReachIsMatchedOncePhiCHasMoved) {
    omp_set_num_threads(1);
    // Weak links, so the contacts' friction holds the low confinement's limit too: from φ_c 45°,
    // no φ_i brings the 10 MPa limit down to the target the model made at φ_c 25°.
    auto m = test::illustrative_mortar();
    m.tensile_strength = 1e6;
    m.cohesion = 2e6;
    m.link_friction_angle = 20 * pi / 180;
    m.contact_friction_angle = 25 * pi / 180;
    const Scene truth = test::uniform_scene(m);
    calibrate::FrictionTargets t;
    t.ramp_steps /= 2; // coarser runs than the step's defaults, targets made alike
    t.steps_per_strain /= 2;
    for (const double confinement : {10e6, 40e6}) {
        Scene made = calibrate::homogeneous(truth, m);
        made.loading.type = loading::LoadingType::triaxial;
        made.loading.confining_pressure = confinement;
        const auto target =
            calibrate::measure_triaxial(made, specimen(), t.ramp_steps, t.steps_per_strain,
                                        t.strain_cap, curves::LimitStateOptions{});
        t.tests.push_back({confinement, target.states.limit.q});
        std::printf("target: q %.5g MPa at %.3g MPa\n", target.states.limit.q / 1e6,
                    confinement / 1e6);
    }
    m.contact_friction_angle = 45 * pi / 180;
    const auto c =
        calibrate::calibrate_friction(test::uniform_scene(m), specimen(), t,
                                      [](const auto& l) { std::printf("  %s\n", l.c_str()); });
    ASSERT_EQ(c.limit_deviators.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i)
        EXPECT_LE(std::abs(c.limit_deviators[i] / t.tests[i].limit_deviator - 1), t.tolerance);
    EXPECT_LT(c.contact_friction_angle, 35 * pi / 180);
}

TEST(CalibrateFriction, TargetsThatAreNotPositiveAreRefused) {
    const Scene scene = test::uniform_scene(test::illustrative_mortar());
    calibrate::FrictionTargets t;
    EXPECT_THROW(calibrate::calibrate_friction(scene, specimen(), t), InputError);
    t.tests = {{10e6, -5e6}};
    EXPECT_THROW(calibrate::calibrate_friction(scene, specimen(), t), InputError);
    t.tests = {{0, 50e6}};
    EXPECT_THROW(calibrate::calibrate_friction(scene, specimen(), t), InputError);
}
