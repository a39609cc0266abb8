// SPDX-License-Identifier: GPL-3.0-or-later
// The interface step of calibrate (calibrate/interface.hpp): the concrete strength of a specimen
// the model made with a known ITZ factor is matched from another start, with the factor found
// again; a packing without aggregates and a scene that sets the interface's strengths itself
// are refused.
#include "calibrate/friction.hpp"
#include "calibrate/interface.hpp"
#include "calibrate/measure.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/phase.hpp"
#include "test_materials.hpp"
#include "test_packings.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>

using namespace tomodem;
using namespace tomodem::dem;

namespace {

const packing::Packing& concrete() {
    static const auto pk = [] {
        auto p = test::random_packing(500, 0.008, 3);
        test::tag_aggregates(p, 10, 0.0016, 11);
        return p;
    }();
    return pk;
}

/// The illustrative mortar without compaction, aggregates twice as stiff and strong, and the
/// interface of eq. 5 with ITZ factor `f`.
Scene concrete_scene(double f) {
    auto mortar = test::illustrative_mortar();
    mortar.compaction_onset_strain = INFINITY;
    mortar.consolidation_strain = INFINITY;
    auto aggregate = mortar;
    aggregate.micro_young_modulus *= 2;
    aggregate.tensile_strength *= 2;
    aggregate.cohesion *= 2;
    Scene s = test::uniform_scene(mortar);
    model::InterfaceOverrides o;
    o.degradation_factor = f;
    s.parameters.pair = {mortar, aggregate, model::interface_material(mortar, aggregate, o)};
    return s;
}

} // namespace

TEST(CalibrateInterface, FindsTheItzFactorOfAConcreteStrengthTheModelMade) {
    omp_set_num_threads(1); // ctest runs two tests at once on two cores
    ASSERT_GT(std::count(concrete().phase.begin(), concrete().phase.end(), Phase::aggregate), 50);
    calibrate::InterfaceTargets t;
    const double young = 30e9;
    // The target at half the rate of the calibration's runs.
    const auto made = calibrate::uniaxial_peak(concrete_scene(3), concrete(),
                                               loading::LoadingType::uniaxial_compression,
                                               3 * 30e6 / young, 2 * t.steps_per_strain);
    ASSERT_TRUE(made.found);
    t.compressive_strength = made.stress;
    t.tolerance = 0.01;
    const auto c =
        calibrate::calibrate_interface(concrete_scene(1.5), concrete(), young, t,
                                       [](const auto& l) { std::printf("  %s\n", l.c_str()); });
    std::printf("target %.4g MPa (factor 3): found factor %.4g in %zu runs, %.1f s\n",
                made.stress / 1e6, c.degradation_factor, c.evaluations.size(), c.wall_time_s);
    EXPECT_LE(std::abs(c.compressive_strength / t.compressive_strength - 1), t.tolerance);
    EXPECT_NEAR(c.degradation_factor, 3, 0.6);
}

TEST(CalibrateInterface, NoAggregatesOrAnInterfaceWithItsOwnStrengthsAreRefused) {
    calibrate::InterfaceTargets t;
    t.compressive_strength = 30e6;
    const auto plain = test::random_packing(300, 0.007, 3);
    EXPECT_THROW(calibrate::calibrate_interface(concrete_scene(1.5), plain, 30e9, t), InputError);
    auto own = concrete_scene(1.5);
    own.parameters.pair[model::interface].cohesion *= 2;
    EXPECT_THROW(calibrate::calibrate_interface(own, concrete(), 30e9, t), InputError);
}

// The interface's friction angles are searched on the concrete as it is (paper §5.1), not on a
// homogeneous specimen: a 30 MPa triaxial limit the model made with a weak interface (ITZ
// factor 4) whose φ_i is 50°, run the calibration's way, is met by the interface search's first
// run to the last bit, where the mortar's search runs a homogeneous mortar, another limit. (The
// angle itself is weakly identified on this small concrete: from 15° to 50° the limit moved by 3 %,
// measured.)
TEST(CalibrateInterface, TheInterfaceAnglesAreSearchedOnTheConcreteAsItIs) {
    omp_set_num_threads(1);
    Scene made = concrete_scene(4);
    made.parameters.pair[model::interface].link_friction_angle = 50 * pi / 180;
    calibrate::FrictionTargets t;
    Scene loaded = made;
    loaded.loading.type = loading::LoadingType::triaxial;
    loaded.loading.confining_pressure = 30e6;
    const auto target = calibrate::measure_triaxial(loaded, concrete(), t.ramp_steps,
                                                    t.steps_per_strain, t.strain_cap, {});
    t.tests = {{30e6, target.states.limit.q}};
    t.pair = model::interface;
    const auto c = calibrate::calibrate_friction(made, concrete(), t);
    ASSERT_EQ(c.evaluations.size(), 1u);
    EXPECT_EQ(c.evaluations[0].limit_deviator, target.states.limit.q);
    EXPECT_EQ(c.link_friction_angle, 50 * pi / 180);
    t.pair = model::mortar_mortar;
    t.tolerance = 1; // one run: its limit is the homogeneous mortar's
    const auto m = calibrate::calibrate_friction(made, concrete(), t);
    std::printf("concrete %.6g MPa, homogeneous mortar %.6g MPa\n", target.states.limit.q / 1e6,
                m.evaluations.at(0).limit_deviator / 1e6);
    EXPECT_NE(m.evaluations.at(0).limit_deviator, target.states.limit.q);
}
