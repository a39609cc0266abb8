// SPDX-License-Identifier: GPL-3.0-or-later
// The loading scenes against the physics: energy balance (boundary work = stored + dissipated +
// kinetic within 1 %) in an elastic test and in tests that break links, quasi-static behaviour
// (halving the strain rate moves the peak by < 2 %, wall and internal stresses agree within
// 2 %), determinism, what each scene must hold (hydrostatic target, triaxial confinement), and
// the rate control, which loads faster only where the loading stays quasi-static.
#include "core/error.hpp"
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

model::InteractionMaterial mortar(bool breakable) {
    return breakable ? test::illustrative_mortar() : test::unbreakable_mortar();
}

/// A scene whose strain rate reaches `strain` in about `steps` steps.
Scene make_scene(LoadingType type, const model::InteractionMaterial& m, const packing::Packing& pk,
                 double strain, double steps) {
    Scene s = test::uniform_scene(m);
    s.loading.type = type;
    s.loading.stop_axial_strain = strain;
    s.output.history_interval = 50;
    Scene probe = s;
    probe.loading.axial_strain_rate = 1;
    auto sim = prepare(probe, pk);
    sim.engine->prepare();
    s.loading.axial_strain_rate = strain / (steps * sim.engine->time_step());
    return s;
}

struct Run {
    std::vector<HistoryRecord> history;
    loading::RunSummary summary;
};

Run run(const Scene& s, const packing::Packing& pk) {
    auto sim = prepare(s, pk);
    Run r;
    loading::RunCallbacks cb;
    cb.history = [&](const HistoryRecord& h) { r.history.push_back(h); };
    r.summary = sim.protocol->run(s.output, cb);
    return r;
}

double imbalance(const HistoryRecord& h) {
    return h.boundary_work -
           (h.elastic + h.kinetic + h.damping + h.friction + h.fracture + h.compaction);
}

void expect_energy_balance(const std::vector<HistoryRecord>& history, double tolerance) {
    ASSERT_FALSE(history.empty());
    const double final_work = history.back().boundary_work;
    ASSERT_GT(final_work, 0.0);
    for (const auto& h : history)
        if (h.boundary_work > 0.01 * final_work) {
            ASSERT_LT(std::abs(imbalance(h)), tolerance * h.boundary_work)
                << "step " << h.step << ": work " << h.boundary_work;
        }
}

const packing::Packing& specimen() {
    static const auto pk = test::jittered_fcc(4, 1e-3, 0.2, 0.25, 3);
    return pk;
}

} // namespace

TEST(EnergyBalance, HoldsInAnElasticCompression) {
    omp_set_num_threads(1);
    const auto s =
        make_scene(LoadingType::uniaxial_compression, mortar(false), specimen(), 5e-4, 3000);
    const auto r = run(s, specimen());
    expect_energy_balance(r.history, 0.01);
    const auto& last = r.history.back();
    EXPECT_EQ(last.fracture, 0.0);
    EXPECT_EQ(last.links_broken_tension + last.links_broken_shear, 0);
    EXPECT_GT(last.elastic, 0.95 * last.boundary_work); // quasi-static: little is damped
}

TEST(EnergyBalance, HoldsWhenLinksBreakInCompression) {
    omp_set_num_threads(1);
    auto s = make_scene(LoadingType::uniaxial_compression, mortar(true), specimen(), 0.004, 20000);
    s.loading.stop_post_peak_fraction = 0.5;
    s.loading.post_peak_min_strain = 2e-4;
    const auto r = run(s, specimen());
    EXPECT_EQ(r.summary.stop_reason, "post_peak_stress_fraction");
    expect_energy_balance(r.history, 0.01);
    const auto& last = r.history.back();
    EXPECT_GT(last.links_broken_tension + last.links_broken_shear, 100);
    EXPECT_GT(last.fracture, 0.05 * last.boundary_work);
}

TEST(RunSummary, TheStrainAtThePeakIsTheGaugesNotThePlatens) {
    omp_set_num_threads(1);
    auto s = make_scene(LoadingType::uniaxial_compression, mortar(true), specimen(), 0.004, 20000);
    s.specimen.wall_stiffness_factor =
        0.2; // compliant walls: the platens' strain is not the gauges'
    s.loading.stop_post_peak_fraction = 0.8;
    s.loading.post_peak_min_strain = 2e-4;
    const auto r = run(s, specimen());
    ASSERT_EQ(r.summary.stop_reason, "post_peak_stress_fraction");
    const auto peak =
        std::max_element(r.history.begin(), r.history.end(), [](const auto& a, const auto& b) {
            return std::abs(a.stress_walls[2]) < std::abs(b.stress_walls[2]);
        });
    EXPECT_GT(r.summary.strain_at_peak, 0.0); // compression positive
    EXPECT_DOUBLE_EQ(r.summary.strain_at_peak, -peak->strain_gauges[2]);
    EXPECT_GT(-peak->strain_platens[2], 1.05 * r.summary.strain_at_peak);
}

TEST(EnergyBalance, HoldsInTensionWithClampedPlatens) {
    omp_set_num_threads(1);
    auto s = make_scene(LoadingType::uniaxial_tension, mortar(true), specimen(), 4e-4, 6000);
    s.loading.stop_post_peak_fraction = 0.2;
    s.loading.post_peak_min_strain = 5e-5;
    const auto r = run(s, specimen());
    expect_energy_balance(r.history, 0.01);
    EXPECT_GT(r.history.back().links_broken_tension, 20);
    EXPECT_GT(r.summary.peak_stress, 0.0);
    for (const auto& h : r.history)
        EXPECT_GE(h.stress_walls[2], -1e-3 * r.summary.peak_stress); // tension positive
}

TEST(QuasiStatic, HalvingTheStrainRateMovesThePeakByLessThanTwoPercent) {
    omp_set_num_threads(1);
    // Under a small confinement, since the unconfined peak of so small a specimen is chaotic: a
    // round-off change of the kinematics moves it by up to 7 % at any rate, while this one moves
    // by 0.01 %, and halving the rate moves it by 0.2 %. The peak comes after several hundred wave
    // transits across the specimen.
    auto s = make_scene(LoadingType::triaxial, mortar(true), specimen(), 0.012, 96000);
    s.loading.confining_pressure = 3e6;
    s.loading.pressure_rate = 3e6 / 5e-4;
    s.loading.stop_post_peak_fraction = 0.9;
    s.loading.post_peak_min_strain = 2e-4;
    const auto fast = run(s, specimen());
    s.loading.axial_strain_rate /= 2;
    const auto slow = run(s, specimen());
    EXPECT_EQ(fast.summary.stop_reason, "post_peak_stress_fraction");
    EXPECT_EQ(slow.summary.stop_reason, "post_peak_stress_fraction");
    ASSERT_GT(fast.summary.peak_stress, 20e6);
    EXPECT_NEAR(fast.summary.peak_stress, slow.summary.peak_stress,
                0.02 * slow.summary.peak_stress);
}

TEST(QuasiStatic, WallAndInternalStressesAgreeBeforeThePeak) {
    omp_set_num_threads(1);
    for (auto type : {LoadingType::uniaxial_compression, LoadingType::triaxial}) {
        auto s = make_scene(type, mortar(true), specimen(), 5e-4, 4000);
        s.loading.confining_pressure = 20e6;
        s.loading.pressure_rate = 20e6 / (4000 * 1e-7);
        const auto r = run(s, specimen());
        int checked = 0;
        for (const auto& h : r.history) {
            for (int a = 0; a < 3; ++a) {
                const double wall = h.stress_walls[static_cast<std::size_t>(a)];
                if (std::abs(wall) < 1e6)
                    continue; // free faces and the first steps
                EXPECT_NEAR(h.stress_internal[static_cast<std::size_t>(a)], wall,
                            0.02 * std::abs(wall))
                    << loading::loading_name(type) << " step " << h.step << " axis " << a;
                ++checked;
            }
        }
        EXPECT_GT(checked, 20);
    }
}

TEST(Determinism, SameOutputTwiceAndForOneOrTwoThreads) {
    // Large enough for every loop to run in parallel; loaded fast, to break links early.
    const auto pk = test::jittered_fcc(8, 1e-3, 0.2, 0.25, 5);
    ASSERT_GE(pk.size(), engine::min_parallel_items);
    auto s = make_scene(LoadingType::uniaxial_compression, mortar(true), pk, 0.003, 1500);
    s.loading.max_steps = 1500;
    omp_set_num_threads(2);
    const auto a = run(s, pk);
    const auto b = run(s, pk);
    omp_set_num_threads(1);
    const auto c = run(s, pk);
    ASSERT_EQ(a.history.size(), b.history.size());
    ASSERT_EQ(a.history.size(), c.history.size());
    ASSERT_GT(a.history.back().links_broken_tension, 0);
    for (std::size_t i = 0; i < a.history.size(); ++i) {
        for (const auto* other : {&b, &c}) {
            const auto& x = a.history[i];
            const auto& y = other->history[i];
            EXPECT_EQ(x.stress_walls, y.stress_walls) << i;
            EXPECT_EQ(x.stress_internal, y.stress_internal) << i;
            EXPECT_EQ(x.strain_gauges, y.strain_gauges) << i;
            EXPECT_EQ(x.elastic, y.elastic) << i;
            EXPECT_EQ(x.links_broken_tension, y.links_broken_tension) << i;
            // Sums over spheres and interactions add fixed chunks in order, whatever the
            // thread count (engine/chunked_sums.hpp).
            EXPECT_EQ(x.kinetic, y.kinetic) << i;
            EXPECT_EQ(x.damping, y.damping) << i;
            EXPECT_EQ(x.unbalanced_force_ratio, y.unbalanced_force_ratio) << i;
        }
    }
}

TEST(Scenes, HydrostaticRampReachesItsTarget) {
    omp_set_num_threads(1);
    // Below the compaction onset, so the cubic-symmetric packing deforms isotropically.
    auto s = make_scene(LoadingType::hydrostatic, mortar(true), specimen(), 1, 1);
    const double pressure = 40e6;
    s.loading.confining_pressure = pressure;
    s.loading.pressure_rate = pressure / 1e-3;
    const auto r = run(s, specimen());
    EXPECT_EQ(r.summary.stop_reason, "pressure_reached");
    const auto& last = r.history.back();
    EXPECT_LT(last.compaction, 0.01 * last.boundary_work);
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(-last.stress_walls[static_cast<std::size_t>(a)], pressure, 0.01 * pressure);
        EXPECT_NEAR(last.strain_platens[static_cast<std::size_t>(a)], last.strain_platens[0],
                    0.05 * std::abs(last.strain_platens[0]));
    }
    expect_energy_balance(r.history, 0.01);
}

TEST(Scenes, TriaxialHoldsTheConfinementDuringAxialLoading) {
    omp_set_num_threads(1);
    auto s = make_scene(LoadingType::triaxial, mortar(true), specimen(), 0.002, 8000);
    s.loading.confining_pressure = 30e6;
    s.loading.pressure_rate = 30e6 / 5e-4;
    const auto r = run(s, specimen());
    EXPECT_EQ(r.summary.stop_reason, "axial_strain");
    int axial = 0;
    for (const auto& h : r.history) {
        if (h.phase != loading::LoadingPhase::axial)
            continue;
        ++axial;
        EXPECT_NEAR(-h.stress_walls[0], 30e6, 0.01 * 30e6) << h.step;
        EXPECT_NEAR(-h.stress_walls[1], 30e6, 0.01 * 30e6) << h.step;
    }
    EXPECT_GT(axial, 50);
    // The deviator grows beyond the confinement.
    EXPECT_GT(r.summary.peak_stress, 10e6);
    expect_energy_balance(r.history, 0.01);
}

TEST(Scenes, UniaxialCompressionWithClampedPlatensPeaks) {
    omp_set_num_threads(1);
    auto s = make_scene(LoadingType::uniaxial_compression, mortar(true), specimen(), 0.004, 16000);
    s.loading.platens = loading::Platens::clamped;
    s.loading.stop_post_peak_fraction = 0.7;
    s.loading.post_peak_min_strain = 2e-4;
    const auto r = run(s, specimen());
    EXPECT_EQ(r.summary.stop_reason, "post_peak_stress_fraction");
    EXPECT_GT(r.summary.peak_stress, 5e6);
    expect_energy_balance(r.history, 0.01);
}

TEST(LeaveOut, AnElasticRunNeverSearchesContactsNorIntegratesRotations) {
    omp_set_num_threads(1);
    auto m = mortar(false);
    m.shear_normal_stiffness_ratio = 0;
    const auto s = make_scene(LoadingType::uniaxial_compression, m, specimen(), 5e-4, 2000);
    auto sim = prepare(s, specimen());
    EXPECT_FALSE(sim.engine->particles().has_rotations());
    sim.protocol->run(s.output, {});
    EXPECT_FALSE(sim.engine->contact_detection_active());
    EXPECT_EQ(sim.engine->model().list().size(), sim.links.pairs.size());
}

TEST(LeaveOut, ContactDetectionStartsWhenALinkBreaks) {
    omp_set_num_threads(1);
    auto s = make_scene(LoadingType::uniaxial_compression, mortar(true), specimen(), 0.004, 20000);
    s.loading.stop_post_peak_fraction = 0.5;
    s.loading.post_peak_min_strain = 2e-4;
    auto sim = prepare(s, specimen());
    EXPECT_TRUE(sim.engine->particles().has_rotations());
    bool dormant_before_breakage = true;
    std::int64_t contacts = 0;
    loading::RunCallbacks cb;
    cb.history = [&](const HistoryRecord& h) {
        if (h.links_broken_tension + h.links_broken_shear == 0)
            dormant_before_breakage =
                dormant_before_breakage && !sim.engine->contact_detection_active();
        contacts = std::max(contacts, h.contacts);
    };
    sim.protocol->run(s.output, cb);
    EXPECT_TRUE(dormant_before_breakage);
    EXPECT_TRUE(sim.engine->contact_detection_active());
    EXPECT_GT(contacts, 0); // broken links closing again, and new pairs touching
}

TEST(Scenes, AClampedLayerThatHoldsNoSphereIsBadInput) {
    auto s = make_scene(LoadingType::uniaxial_tension, mortar(true), specimen(), 1e-3, 1000);
    s.loading.clamped_layer_thickness = 1e-6; // thinner than any sphere's distance to the face
    EXPECT_THROW(prepare(s, specimen()), InputError);
}

TEST(QuasiStatic, TheUnbalancedForceGuardStopsAtTheSofteningOfABrittleFailure) {
    omp_set_num_threads(1);
    // A uniaxial compression slow enough to be quasi-static up to its peak, whose brittle
    // failure then releases energy faster than the platens take it. The guard covers the first,
    // the softening figure the second; the platens' start, where the forces are still too small
    // for their ratio to mean anything, is neither.
    auto s = make_scene(LoadingType::uniaxial_compression, mortar(true), specimen(), 0.006, 30000);
    s.loading.stop_post_peak_fraction = 0.5;
    s.output.history_interval = 20;
    const auto r = run(s, specimen());
    ASSERT_EQ(r.summary.stop_reason, "post_peak_stress_fraction");
    const auto& g = r.summary.guards;
    double peak = 0;
    for (const auto& h : r.history)
        peak = std::max(peak, std::abs(h.stress_walls[2]));
    // The loading part past its start transient (10 % of the peak, where the fit of E starts),
    // and the softening beyond 80 % of the peak.
    double loading = 0, deep_softening = 0, start_ratio = 0, peak_so_far = 0;
    for (const auto& h : r.history) {
        const double stress = std::abs(h.stress_walls[2]);
        peak_so_far = std::max(peak_so_far, stress);
        if (stress < 0.1 * peak && peak_so_far < 0.1 * peak)
            start_ratio = std::max(start_ratio, h.unbalanced_force_ratio);
        else if (stress >= peak_so_far)
            loading = std::max(loading, h.unbalanced_force_ratio);
        else if (stress < 0.8 * peak)
            deep_softening = std::max(deep_softening, h.unbalanced_force_ratio);
    }
    // Both ends of the run are far from quasi-static, the loading between them is not: the guard
    // reads the loading, up to the peak, where the ratio is near the bound at any rate (0.051 at
    // this rate and at half of it) as the failure starts.
    EXPECT_GT(start_ratio, 10 * g.unbalanced_force_ratio);
    EXPECT_GE(g.unbalanced_force_ratio, loading);
    EXPECT_LT(g.unbalanced_force_ratio, 1.2 * loading::unbalanced_force_ratio_bound);
    EXPECT_GE(g.unbalanced_force_ratio_softening, deep_softening);
    EXPECT_GT(g.unbalanced_force_ratio_softening, 2 * g.unbalanced_force_ratio);
}

TEST(RateControl, GrowsNearEquilibriumHoldsAroundItAndFallsInProportionToABurst) {
    using loading::next_rate_factor;
    EXPECT_DOUBLE_EQ(next_rate_factor(2, 0.4, 8), 2.2);
    EXPECT_DOUBLE_EQ(next_rate_factor(7.9, 0.1, 8), 8);
    EXPECT_DOUBLE_EQ(next_rate_factor(3, 0.7, 8), 3);
    EXPECT_DOUBLE_EQ(next_rate_factor(6, 3, 8), 2);
    EXPECT_DOUBLE_EQ(next_rate_factor(2, 10, 8), 1);
    EXPECT_DOUBLE_EQ(next_rate_factor(4, std::nan(""), 8), 1);
    EXPECT_DOUBLE_EQ(next_rate_factor(4, 0.1, 1), 1) << "1: a constant rate";
}

TEST(QuasiStatic, RateControlKeepsTheLoadingQuasiStaticWhereAFixedFastRateIsNot) {
    omp_set_num_threads(1);
    // 100 MPa, where the hardening is smooth: at the scene's rate the unbalanced force ratio
    // stays near 0.02, at 128 times that rate it passes the guard's 0.05.
    auto s = make_scene(LoadingType::triaxial, mortar(true), specimen(), 0.02, 40000);
    s.loading.confining_pressure = 100e6;
    s.loading.pressure_rate = 100e6 / 5e-4;
    s.output.history_interval = 20;
    const auto reference = run(s, specimen());
    auto controlled_scene = s;
    controlled_scene.loading.max_rate_factor = 128;
    const auto controlled = run(controlled_scene, specimen());
    auto fast_scene = s;
    fast_scene.loading.axial_strain_rate *= 128;
    const auto fast = run(fast_scene, specimen());

    for (const auto* r : {&reference, &controlled, &fast})
        ASSERT_EQ(r->summary.stop_reason, "axial_strain");
    ASSERT_GT(reference.summary.peak_stress, 100e6);
    EXPECT_LT(controlled.summary.steps, reference.summary.steps / 4);
    EXPECT_NEAR(controlled.summary.peak_stress, reference.summary.peak_stress,
                0.005 * reference.summary.peak_stress);
    EXPECT_LT(controlled.summary.guards.unbalanced_force_ratio,
              loading::unbalanced_force_ratio_bound);
    EXPECT_LT(controlled.summary.guards.confinement_error, loading::confinement_error_bound);
    // What the control held back: the same loading at the largest factor throughout.
    EXPECT_GT(fast.summary.guards.unbalanced_force_ratio, loading::unbalanced_force_ratio_bound);
    expect_energy_balance(controlled.history, 0.01);
}
