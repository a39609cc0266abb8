// SPDX-License-Identifier: GPL-3.0-or-later
// Density scaling (numerics.density_scaling): the smallest spheres of a packing of radius ratio
// 3 get the inertia that brings their critical step up to the median sphere's, so the time step
// rises while the quasi-static response, measured as extract-curves measures it, stays put.
#include "calibrate/measure.hpp"
#include "dem/simulation.hpp"
#include "test_materials.hpp"
#include "test_packings.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>

using namespace tomodem;
using namespace tomodem::dem;

namespace {

const packing::Packing& specimen() {
    static const auto pk = test::random_packing(1500, 0.010, 3);
    return pk;
}

Scene compression(const model::InteractionMaterial& m, double stop, bool scaled) {
    Scene s = test::uniform_scene(m);
    s.loading.type = loading::LoadingType::uniaxial_compression;
    s.loading.stop_axial_strain = stop;
    s.numerics.density_scaling = scaled;
    return s;
}

// The same strain rate per second for both: the scaled run takes fewer, longer steps.
calibrate::Measurement measure(Scene s, std::int64_t unscaled_steps, double step_ratio,
                               const curves::LimitStateOptions& options) {
    const auto steps = static_cast<std::int64_t>(static_cast<double>(unscaled_steps) /
                                                 (s.numerics.density_scaling ? step_ratio : 1.0));
    return calibrate::measure_uniaxial(std::move(s), specimen(), steps, options);
}

} // namespace

TEST(DensityScaling, RaisesTheStepToTheMedianSphereAndKeepsTheElasticResponse) {
    omp_set_num_threads(1);
    auto m = test::unbreakable_mortar();
    m.compaction_onset_strain = INFINITY;
    m.consolidation_strain = INFINITY;
    const Scene plain = compression(m, 2e-4, false), scaled = compression(m, 2e-4, true);
    const double ratio =
        test::first_time_step(scaled, specimen()) / test::first_time_step(plain, specimen());
    auto sim = prepare(scaled, specimen());
    sim.engine->prepare();
    EXPECT_GT(ratio, 1.5);
    EXPECT_GT(sim.engine->inertia_scaled_spheres(), specimen().size() / 3);
    EXPECT_GT(sim.engine->mass_increase(), 0.0);
    EXPECT_LT(sim.engine->mass_increase(), 0.5);
    curves::LimitStateOptions fit;
    fit.fit_range = {0.3, 1.0, false};
    const auto a = measure(plain, 6000, ratio, fit);
    const auto b = measure(scaled, 6000, ratio, fit);
    EXPECT_LT(b.summary.steps, a.summary.steps / 1.4);
    EXPECT_NEAR(b.states.elastic->young_modulus_pa, a.states.elastic->young_modulus_pa,
                0.01 * a.states.elastic->young_modulus_pa);
    EXPECT_NEAR(b.states.elastic->poisson_ratio, a.states.elastic->poisson_ratio,
                0.01 * a.states.elastic->poisson_ratio);
    EXPECT_LT(b.summary.guards.energy_balance_error, 0.01);
}

TEST(DensityScaling, KeepsTheQuasiStaticPeak) {
    omp_set_num_threads(1);
    const auto m = test::illustrative_mortar();
    Scene plain = compression(m, 4e-3, false), scaled = compression(m, 4e-3, true);
    for (Scene* s : {&plain, &scaled}) {
        s->loading.stop_post_peak_fraction = 0.8;
        s->loading.post_peak_min_strain = 4e-4;
    }
    const double ratio =
        test::first_time_step(scaled, specimen()) / test::first_time_step(plain, specimen());
    const auto a = measure(plain, 40000, ratio, {});
    const auto b = measure(scaled, 40000, ratio, {});
    ASSERT_EQ(a.states.limit_kind, curves::LimitKind::peak);
    ASSERT_EQ(b.states.limit_kind, curves::LimitKind::peak);
    EXPECT_NEAR(b.states.limit.sigma_a, a.states.limit.sigma_a,
                0.02 * std::abs(a.states.limit.sigma_a));
    EXPECT_LT(b.summary.guards.energy_balance_error, 0.01);
}
