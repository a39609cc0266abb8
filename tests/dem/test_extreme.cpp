// SPDX-License-Identifier: GPL-3.0-or-later
// Stiff and extreme cases: consolidation stiffness K_N3/K_N of 10 and 100 under hydrostatic ramps
// to 650 MPa and 1 GPa, a radius ratio of 10, a specimen where most links break (and with its
// contacts resisting rolling 250 times as stiffly as their shear springs do), time steps above the
// critical one, a sphere thrown out of the specimen (parked as a fragment at 20 m/s, an instability
// at 5000 m/s). Each run must stay finite, keep every sphere in the box but parked fragments (the
// engine throws otherwise) and balance its energy within 1 %.
#include "dem/io/checkpoint.hpp"
#include "dem/simulation.hpp"
#include "test_materials.hpp"
#include "test_packings.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

using namespace tomodem;
using namespace tomodem::dem;
using loading::HistoryRecord;
using loading::LoadingType;

namespace {

model::InteractionMaterial compacting(double kn3_ratio) {
    auto m = test::illustrative_mortar();
    m.consolidation_strain = 0.02;
    m.consolidation_stiffness_ratio = kn3_ratio;
    return m;
}

struct Outcome {
    std::vector<HistoryRecord> history;
    loading::RunSummary summary;
    double consolidated_fraction = 0;      // of the interactions, at the end
    double deepest_past_consolidation = 0; // largest (closing − δ_cons) / D_init, at the end
};

Outcome run(const Scene& s, const packing::Packing& pk) {
    auto sim = prepare(s, pk);
    Outcome o;
    loading::RunCallbacks cb;
    cb.history = [&](const HistoryRecord& h) { o.history.push_back(h); };
    o.summary = sim.protocol->run(s.output, cb);
    const auto& m = *sim.model;
    double consolidated = 0;
    for (std::size_t k = 0; k < m.list().size(); ++k) {
        const auto& law = m.law(m.type(k));
        const double d_cons = law.consolidation_strain * m.reference_distance(k);
        const double closing =
            m.reference_distance(k) - (sim.engine->particles().position[m.list().second[k]] -
                                       sim.engine->particles().position[m.list().first[k]])
                                          .norm();
        consolidated += closing > d_cons ? 1 : 0;
        o.deepest_past_consolidation =
            std::max(o.deepest_past_consolidation, (closing - d_cons) / m.reference_distance(k));
    }
    o.consolidated_fraction = consolidated / static_cast<double>(m.list().size());
    return o;
}

void expect_sound(const Outcome& o, double tolerance = 0.01) {
    ASSERT_FALSE(o.history.empty());
    const double final_work = o.history.back().boundary_work;
    ASSERT_GT(final_work, 0.0);
    for (const auto& h : o.history) {
        for (double v : h.stress_walls)
            ASSERT_TRUE(std::isfinite(v));
        for (double v : h.strain_gauges)
            ASSERT_TRUE(std::isfinite(v));
        const double balance = h.boundary_work - (h.elastic + h.kinetic + h.damping + h.friction +
                                                  h.fracture + h.compaction);
        if (h.boundary_work > 0.01 * final_work) {
            ASSERT_LT(std::abs(balance), tolerance * h.boundary_work) << "step " << h.step;
        }
    }
}

const packing::Packing& specimen() {
    static const auto pk = test::jittered_fcc(4, 1e-3, 0.2, 0.25, 3);
    return pk;
}

} // namespace

class Consolidation : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(Consolidation, HydrostaticRampStaysStableAndBalanced) {
    omp_set_num_threads(1);
    const auto [kn3_ratio, pressure] = GetParam();
    auto s = test::uniform_scene(compacting(kn3_ratio));
    s.loading.type = LoadingType::hydrostatic;
    s.loading.confining_pressure = pressure;
    s.loading.max_hold_fraction = 0.2;
    s.loading.pressure_rate = pressure / (20000 * test::first_time_step(s, specimen()));
    const auto o = run(s, specimen());
    expect_sound(o);
    const auto& last = o.history.back();
    for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(-last.stress_walls[static_cast<std::size_t>(a)], pressure, 0.02 * pressure);
    const double volumetric = last.strain_gauges[0] + last.strain_gauges[1] + last.strain_gauges[2];
    EXPECT_LT(volumetric, -0.03); // compacted, beyond the elastic range
    EXPECT_GT(o.consolidated_fraction, 0.2);
    EXPECT_GT(last.compaction, 0.1 * last.boundary_work);
    // The time step followed the stiffening: with walls as soft as the links (the default), the
    // consolidated interactions set it, and it falls by nearly √(K_N3/K_N).
    EXPECT_LT(last.time_step, o.history.front().time_step / (0.6 * std::sqrt(kn3_ratio)));
}

INSTANTIATE_TEST_SUITE_P(StiffAndExtreme, Consolidation,
                         ::testing::Values(std::make_tuple(10.0, 650e6), std::make_tuple(10.0, 1e9),
                                           std::make_tuple(100.0, 650e6),
                                           std::make_tuple(100.0, 1e9)));

// Deep past consolidation on a random packing, at the default time-step safety factor and at
// the top of its range: K_N3 = 100 K_N on a mortar soft enough (E_micro 0.015 GPa) that 1 GPa
// closes interactions 45 % of D_init past their consolidation (the deepest; 20 % asked). The
// walls have the default factor: they hold the spheres because they stiffen past ε_cons R as the
// links do (laws/wall_contact.hpp); linear walls let spheres through at safety factors above 0.5.
class DeepConsolidation : public ::testing::TestWithParam<double> {};

TEST_P(DeepConsolidation, StaysStableAndBalancedFarPastConsolidation) {
    omp_set_num_threads(1);
    static const auto pk = test::random_packing(400, 0.006, 3);
    auto m = compacting(100);
    m.micro_young_modulus = 0.015e9;
    auto s = test::uniform_scene(m);
    s.loading.type = LoadingType::hydrostatic;
    s.loading.confining_pressure = 1e9;
    s.loading.max_hold_fraction = 0.1;
    // One loading for every safety factor: the ramp in 8000 steps of the default one.
    s.loading.pressure_rate = 1e9 / (8000 * test::first_time_step(s, pk));
    s.numerics.time_step_safety = GetParam();
    const auto o = run(s, pk);
    expect_sound(o);
    EXPECT_GT(o.deepest_past_consolidation, 0.2);
    EXPECT_GT(o.consolidated_fraction, 0.4);
    // The consolidated links, stiffer than the walls, take over the step.
    EXPECT_LT(o.history.back().time_step, 0.5 * o.history.front().time_step);
    const auto& last = o.history.back();
    for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(-last.stress_walls[static_cast<std::size_t>(a)], 1e9, 0.02 * 1e9);
}

INSTANTIATE_TEST_SUITE_P(StiffAndExtreme, DeepConsolidation,
                         ::testing::Values(0.4,
                                           engine::IntegrationSettings::largest_time_step_safety));

TEST(StiffAndExtreme, RadiusRatioOfTenBreaksStably) {
    omp_set_num_threads(1);
    const auto pk = test::bidisperse(8, 1e-4, 10, 3); // the large sphere spans most of the box
    auto s = test::uniform_scene(compacting(4));
    s.loading.type = LoadingType::uniaxial_compression;
    s.loading.stop_axial_strain = 0.005;
    s.loading.stop_post_peak_fraction = 0.5;
    s.loading.post_peak_min_strain = 3e-4;
    s.loading.axial_strain_rate = 0.003 / (8000 * test::first_time_step(s, pk));
    const auto o = run(s, pk);
    expect_sound(o);
    EXPECT_EQ(o.summary.stop_reason, "post_peak_stress_fraction");
    EXPECT_GT(o.history.back().links_broken_tension + o.history.back().links_broken_shear, 50);
}

namespace {

/// Weak links under 5 MPa confinement, loaded to 4 % axial strain: most of them break.
model::InteractionMaterial weakly_linked() {
    auto m = compacting(4);
    m.tensile_strength = 0.3e6;
    m.cohesion = 0.6e6;
    return m;
}

Scene breaking_triaxial(const model::InteractionMaterial& m) {
    auto s = test::uniform_scene(m);
    s.loading.type = LoadingType::triaxial;
    s.loading.confining_pressure = 5e6;
    const double dt = test::first_time_step(s, specimen());
    s.loading.pressure_rate = 5e6 / (3000 * dt);
    s.loading.stop_axial_strain = 0.04;
    s.loading.axial_strain_rate = 0.04 / (30000 * dt);
    return s;
}

} // namespace

TEST(StiffAndExtreme, MostLinksBreakingUnderConfinementStaysBalanced) {
    omp_set_num_threads(1);
    const auto o = run(breaking_triaxial(weakly_linked()), specimen());
    expect_sound(o);
    const auto& last = o.history.back();
    const auto links = last.links_intact + last.links_broken_tension + last.links_broken_shear;
    EXPECT_GT(last.links_broken_tension + last.links_broken_shear, links / 2);
    EXPECT_GT(last.contacts, 0);
    EXPECT_GT(last.friction, 0.0);
}

TEST(StiffAndExtreme, ARollingStiffnessFarAboveTheShearSpringsStaysStableAndBalanced) {
    omp_set_num_threads(1);
    // The scene above, its broken links and contacts resisting rolling with β_r = 1000: k_r is
    // then 250 times the rotational stiffness of a shear spring on equal spheres, and the time
    // step must count it (left out of it, the energy balance fails).
    auto m = weakly_linked();
    m.rolling_stiffness_ratio = 1000;
    m.rolling_friction = 0.5;
    const auto o = run(breaking_triaxial(m), specimen());
    expect_sound(o);
    const auto& last = o.history.back();
    EXPECT_GT(last.contacts, 0);
    EXPECT_LT(last.time_step, 0.5 * o.history.front().time_step);
}

TEST(StiffAndExtreme, AFixedTimeStepAboveTheCriticalOneIsRefused) {
    omp_set_num_threads(1);
    auto s = test::uniform_scene(compacting(10));
    s.loading.type = LoadingType::uniaxial_compression;
    s.loading.stop_axial_strain = 1e-3;
    s.loading.axial_strain_rate = 1;
    const double dt = test::first_time_step(s, specimen());
    s.numerics.forced_time_step = 3 * dt / s.numerics.time_step_safety;
    auto sim = prepare(s, specimen());
    try {
        sim.protocol->run(s.output, {});
        FAIL() << "a time step of three critical steps ran";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("exceeds the critical time step"), std::string::npos)
            << e.what();
    }
}

TEST(StiffAndExtreme, ATimeStepThatConsolidationMakesTooLargeIsCaughtDuringTheRun) {
    omp_set_num_threads(1);
    auto s = test::uniform_scene(compacting(100));
    s.specimen.wall_stiffness_factor = 1; // so the walls do not set the first critical step
    s.loading.type = LoadingType::hydrostatic;
    s.loading.confining_pressure = 650e6;
    const double dt = test::first_time_step(s, specimen());
    s.numerics.forced_time_step = 0.9 * dt / s.numerics.time_step_safety; // below critical at start
    s.loading.pressure_rate = 650e6 / (20000 * dt);
    auto sim = prepare(s, specimen());
    std::int64_t steps = -1;
    loading::RunCallbacks cb;
    cb.progress = [&](const std::string&, double, const std::string&) {
        steps = sim.engine->steps();
    };
    try {
        sim.protocol->run(s.output, cb);
        FAIL() << "consolidation at K_N3 = 100 K_N did not lower the critical step below the fixed "
                  "one";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("exceeds the critical time step"), std::string::npos)
            << e.what();
        EXPECT_GT(steps, 100); // caught while running, not at the start
    }
}

namespace {

/// A uniaxial compression of the jittered fcc whose corner sphere farthest from the centre is
/// given `speed` (m/s) outwards at the start; its history and summary, or the run's error.
struct Kicked {
    Outcome outcome;
    std::size_t ejected = 0;
    double ejected_energy = 0, kick_energy = 0;
    engine::Vec3 final_velocity = engine::Vec3::Zero(), final_position = engine::Vec3::Zero();
    engine::Vec3 escape_low, escape_high;
};

/// The uniaxial compression of kick_a_corner_sphere().
Scene kick_scene() {
    auto s = test::uniform_scene(test::illustrative_mortar());
    s.loading.type = LoadingType::uniaxial_compression;
    s.loading.stop_axial_strain = 5e-4;
    s.loading.axial_strain_rate = 5e-4 / (20000 * test::first_time_step(s, specimen()));
    return s;
}

/// Gives the corner sphere of `sim` farthest from the centre `speed` outwards; returns it.
std::size_t kick_the_corner(Simulation& sim, double speed) {
    auto& p = sim.engine->particles();
    const engine::Vec3 centre = 0.5 * (sim.specimen.low + sim.specimen.high);
    std::size_t corner = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        if ((p.position[i] - centre).norm() > (p.position[corner] - centre).norm())
            corner = i;
    p.velocity[corner] = speed * (p.position[corner] - centre).normalized();
    return corner;
}

Kicked kick_a_corner_sphere(double speed) {
    const Scene s = kick_scene();
    auto sim = prepare(s, specimen());
    const std::size_t corner = kick_the_corner(sim, speed);
    const auto& p = sim.engine->particles();
    Kicked k;
    k.kick_energy = 0.5 * speed * speed / p.inverse_mass[corner];
    loading::RunCallbacks cb;
    cb.history = [&](const HistoryRecord& h) { k.outcome.history.push_back(h); };
    k.outcome.summary = sim.protocol->run(s.output, cb);
    k.ejected = sim.engine->ejected_spheres();
    k.ejected_energy = sim.engine->ejected_kinetic_energy();
    k.final_velocity = p.velocity[corner];
    k.final_position = p.position[corner];
    const engine::Vec3 size = sim.specimen.high - sim.specimen.low;
    k.escape_low = sim.specimen.low - size;
    k.escape_high = sim.specimen.high + size;
    return k;
}

} // namespace

// A sphere thrown out at a fragment's speed (20 m/s, a brittle failure's spalling) is parked
// where it leaves the escape box, its kinetic energy counted with the damping: the run goes on,
// and the energy put in (boundary work and the kick) balances within 1 %.
TEST(StiffAndExtreme, AFragmentThrownOutOfTheSpecimenIsParkedNotAnInstability) {
    omp_set_num_threads(1);
    const auto k = kick_a_corner_sphere(20);
    EXPECT_EQ(k.outcome.summary.stop_reason, "axial_strain");
    EXPECT_EQ(k.ejected, 1u);
    EXPECT_GT(k.ejected_energy, 0.0);
    EXPECT_LT(k.ejected_energy, k.kick_energy);
    EXPECT_EQ(k.final_velocity, engine::Vec3::Zero());
    EXPECT_FALSE((k.final_position.array() > k.escape_low.array()).all() &&
                 (k.final_position.array() < k.escape_high.array()).all());
    const auto& h = k.outcome.history.back();
    const double put_in = h.boundary_work + k.kick_energy;
    const double accounted =
        h.elastic + h.kinetic + h.damping + h.friction + h.fracture + h.compaction;
    EXPECT_NEAR(accounted, put_in, 0.01 * put_in);
}

// Leaving at a tenth of its radius per step or faster is a blow-up, refused as one.
TEST(StiffAndExtreme, ASphereLeavingTheBoxFasterThanAFragmentIsAnInstability) {
    omp_set_num_threads(1);
    try {
        kick_a_corner_sphere(5000);
        FAIL() << "a sphere thrown out at 5000 m/s was parked";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("over a tenth of its radius per step"),
                  std::string::npos)
            << e.what();
    }
}

// The parked fragments are part of a run's state: a run checkpointed after the ejection and
// resumed ends as the straight run does, bit for bit, with the same fragment and energy.
TEST(StiffAndExtreme, AParkedFragmentIsPartOfTheCheckpoint) {
    omp_set_num_threads(1);
    const auto straight = kick_a_corner_sphere(20);
    ASSERT_EQ(straight.ejected, 1u);

    const Scene s = kick_scene();
    const auto path = std::filesystem::temp_directory_path() /
                      ("tomodem-fragment-" + std::to_string(::getpid()) + ".checkpoint");
    const io::CheckpointIdentity identity{"scene", "packing"};
    {
        auto sim = prepare(s, specimen());
        kick_the_corner(sim, 20);
        std::vector<HistoryRecord> history;
        bool written = false;
        loading::RunCallbacks cb;
        cb.history = [&](const HistoryRecord& h) { history.push_back(h); };
        cb.checkpoint = [&](bool) {
            if (!written && sim.engine->ejected_spheres() > 0 && sim.engine->steps() % 7 == 0) {
                io::write_checkpoint(path, "{}", identity, *sim.protocol, history);
                written = true;
            }
        };
        cb.interrupted = [&] { return written; };
        sim.protocol->run(s.output, cb);
        ASSERT_TRUE(written);
    }
    auto sim = prepare(s, specimen());
    sim.engine->prepare();
    auto history = io::read_checkpoint(path, identity, *sim.protocol);
    EXPECT_EQ(sim.engine->ejected_spheres(), 1u);
    loading::RunCallbacks cb;
    cb.history = [&](const HistoryRecord& h) { history.push_back(h); };
    sim.protocol->run(s.output, cb);
    EXPECT_EQ(sim.engine->ejected_spheres(), 1u);
    EXPECT_EQ(sim.engine->ejected_kinetic_energy(), straight.ejected_energy);
    ASSERT_EQ(history.size(), straight.outcome.history.size());
    EXPECT_EQ(history.back().boundary_work, straight.outcome.history.back().boundary_work);
    EXPECT_EQ(history.back().damping, straight.outcome.history.back().damping);
    EXPECT_EQ(history.back().stress_walls, straight.outcome.history.back().stress_walls);
    EXPECT_EQ(history.back().strain_platens, straight.outcome.history.back().strain_platens);
    std::filesystem::remove(path);
}
