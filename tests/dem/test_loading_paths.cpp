// SPDX-License-Identifier: GPL-3.0-or-later
// Loading paths as sequences of stages, on a random packing in a cell of six walls: compaction
// is irreversible at the specimen scale (a hydrostatic unload leaves a residual volumetric
// strain and unloads stiffer than it loaded), an oedometric stage and a triaxial one obey one
// Hooke's law in the gauge strains, a proportional path keeps its stress ratio, triaxial
// extension holds its confinement while the deviator turns negative, and each stage ends at its
// own stop. Strains from the gauges, stresses from the walls, both compression positive here.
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
using loading::Stage;
using loading::StageKind;

namespace {

const packing::Packing& specimen() {
    static const auto pk = test::random_packing(1000, 0.010, 3);
    return pk;
}

/// A sample in compression-positive terms: axial (z) and mean lateral stress and strain.
struct Sample {
    int stage = 0;
    double sigma_a = 0, sigma_l = 0, eps_a = 0, eps_l = 0;
    double p() const { return (sigma_a + 2 * sigma_l) / 3; }
    double q() const { return sigma_a - sigma_l; }
    double eps_v() const { return eps_a + 2 * eps_l; }
};

Sample sample(const HistoryRecord& h) {
    return {h.stage, -h.stress_walls[2], -0.5 * (h.stress_walls[0] + h.stress_walls[1]),
            -h.strain_gauges[2], -0.5 * (h.strain_gauges[0] + h.strain_gauges[1])};
}

struct PathRun {
    std::vector<Sample> samples;
    std::vector<HistoryRecord> history;
    loading::RunSummary summary;
    /// The samples of stage `i`.
    std::vector<Sample> of(int i) const {
        std::vector<Sample> out;
        std::copy_if(samples.begin(), samples.end(), std::back_inserter(out),
                     [&](const Sample& s) { return s.stage == i; });
        return out;
    }
};

Scene path_scene(const model::InteractionMaterial& m) {
    Scene s = test::uniform_scene(m);
    s.loading.type = loading::LoadingType::path;
    s.output.history_interval = 50;
    return s;
}

/// The first time step of a path scene, given a stage to run (any: the step does not depend on
/// it).
double first_time_step(Scene s) {
    s.loading.stages = {loading::Stage{}};
    return test::first_time_step(s, specimen());
}

PathRun run(Scene s, const std::vector<Stage>& stages) {
    omp_set_num_threads(1);
    s.loading.stages = stages;
    auto sim = prepare(s, specimen());
    PathRun out;
    loading::RunCallbacks cb;
    cb.history = [&](const HistoryRecord& h) {
        out.history.push_back(h);
        out.samples.push_back(sample(h));
    };
    out.summary = sim.protocol->run(s.output, cb);
    return out;
}

Stage hydrostatic(double mean_stress, double rate) {
    Stage h;
    h.mean_stress = mean_stress;
    h.stress_rate = rate;
    return h;
}

Stage axial(StageKind kind, double rate) {
    Stage a;
    a.kind = kind;
    a.axial_strain_rate = rate;
    return a;
}

/// The mortar without breakage nor compaction: a linear link network at small strains.
model::InteractionMaterial elastic_mortar() {
    auto m = test::unbreakable_mortar();
    m.compaction_onset_strain = INFINITY;
    m.consolidation_strain = INFINITY;
    return m;
}

} // namespace

TEST(LoadingPath, HydrostaticUnloadShowsIrreversibleCompaction) {
    const auto s = path_scene(test::unbreakable_mortar());
    const double dt = first_time_step(s);
    const double high = 300e6, low = 30e6, rate = high / (12000 * dt);
    const auto r =
        run(s, {hydrostatic(high, rate), hydrostatic(low, rate), hydrostatic(high, rate)});
    ASSERT_EQ(r.summary.stage_ends.size(), 3u);
    for (const auto& end : r.summary.stage_ends)
        EXPECT_EQ(end, "pressure_reached");
    const auto load = r.of(0), unload = r.of(1), reload = r.of(2);
    ASSERT_GT(load.size(), 50u);
    ASSERT_GT(unload.size(), 50u);
    // The volumetric strain on the first loading where p passed `low`, and after the unload.
    const auto at_low =
        std::find_if(load.begin(), load.end(), [&](const Sample& x) { return x.p() >= low; });
    ASSERT_NE(at_low, load.end());
    const double loaded = load.back().eps_v(), unloaded = unload.back().eps_v();
    EXPECT_NEAR(unload.back().p(), low, 0.01 * low);
    // Residual: much of the strain gained from `low` to `high` stays after returning to `low`.
    const double gained = loaded - at_low->eps_v();
    const double recovered = loaded - unloaded;
    EXPECT_GT(unloaded - at_low->eps_v(), 0.3 * gained)
        << "loaded " << loaded << ", unloaded " << unloaded;
    // The unloading (secant over the same stress range) is stiffer than the loading.
    const double k_load = (high - low) / gained, k_unload = (high - low) / recovered;
    EXPECT_GT(k_unload, 1.5 * k_load) << k_load << " " << k_unload;
    // Reloading follows the unloading branch back, then the envelope: no new compaction below
    // the largest stress reached, so it ends near the first loading's strain.
    EXPECT_NEAR(reload.back().eps_v(), loaded, 0.1 * gained);
}

TEST(LoadingPath, RateControlShortensAHydrostaticCycleAndKeepsItsStrains) {
    // The cycle above at its quasi-static rate, and with the ramps' rate free to rise up to
    // eight times while the walls follow it: the same strain at the end of each ramp, since
    // the rate falls back before the goal (an overshoot would compact the specimen for good),
    // and each hold settles as at the constant rate.
    auto s = path_scene(test::unbreakable_mortar());
    const double dt = first_time_step(s);
    const double high = 300e6, low = 30e6, rate = high / (12000 * dt);
    const std::vector<Stage> cycle = {hydrostatic(high, rate), hydrostatic(low, rate),
                                      hydrostatic(high, rate)};
    const auto reference = run(s, cycle);
    s.loading.max_rate_factor = 8;
    const auto controlled = run(s, cycle);
    ASSERT_EQ(controlled.summary.stage_ends, reference.summary.stage_ends);
    EXPECT_LT(3 * controlled.summary.steps, 2 * reference.summary.steps)
        << reference.summary.steps << " steps at the constant rate";
    for (int i = 0; i < 3; ++i) {
        const auto a = reference.of(i).back(), b = controlled.of(i).back();
        EXPECT_NEAR(b.p(), a.p(), 1e-3 * high) << "stage " << i;
        EXPECT_NEAR(b.eps_v(), a.eps_v(), 0.005 * reference.of(0).back().eps_v()) << "stage " << i;
    }
    EXPECT_LT(controlled.summary.guards.unbalanced_force_ratio,
              loading::unbalanced_force_ratio_bound);
    EXPECT_LT(controlled.summary.guards.confinement_error, loading::confinement_error_bound);
}

TEST(LoadingPath, OedometricAndTriaxialStagesObeyOneHookesLaw) {
    const auto s = path_scene(elastic_mortar());
    const double dt = first_time_step(s);
    const double strain = 4e-4, rate = strain / (6000 * dt);
    auto oedometric = axial(StageKind::oedometric, rate);
    oedometric.stop_axial_strain = strain;
    auto triaxial = axial(StageKind::triaxial_compression, rate);
    triaxial.stop_axial_strain = strain;
    const auto r = run(s, {oedometric, triaxial});
    ASSERT_EQ(r.summary.stage_ends.size(), 2u);
    const auto oed = r.of(0), tx = r.of(1);
    ASSERT_GT(oed.size(), 20u);
    ASSERT_GT(tx.size(), 20u);
    // The lateral walls stay put in the oedometric stage.
    for (int w = 0; w < 4; ++w)
        for (const auto& h : r.history) {
            if (h.stage == 0) {
                EXPECT_EQ(h.wall_position[static_cast<std::size_t>(w)],
                          r.history.front().wall_position[static_cast<std::size_t>(w)]);
            }
        }
    // E and ν of the triaxial stage's increments (its lateral stress held)...
    const Sample &t0 = tx.front(), &t1 = tx.back();
    const double young = (t1.sigma_a - t0.sigma_a) / (t1.eps_a - t0.eps_a);
    const double poisson = -(t1.eps_l - t0.eps_l) / (t1.eps_a - t0.eps_a);
    ASSERT_GT(poisson, 0.05);
    EXPECT_NEAR(t1.sigma_l, t0.sigma_l, 0.002 * t0.sigma_l);
    // ... predict the oedometric stresses from its gauge strains.
    const double lambda = young * poisson / ((1 + poisson) * (1 - 2 * poisson));
    const double mu = young / (2 * (1 + poisson));
    const Sample& o = oed.back();
    const double sigma_l = lambda * o.eps_v() + 2 * mu * o.eps_l;
    const double sigma_a = lambda * o.eps_v() + 2 * mu * o.eps_a;
    EXPECT_NEAR(o.sigma_l, sigma_l, 0.02 * o.sigma_a) << "E " << young << ", ν " << poisson;
    EXPECT_NEAR(o.sigma_a, sigma_a, 0.05 * sigma_a);
    // The ratio of a stiff ring: K0 near ν / (1 − ν), lowered by the walls' compliance.
    const double k0 = o.sigma_l / o.sigma_a;
    EXPECT_GT(k0, 0.5 * poisson / (1 - poisson));
    EXPECT_LT(k0, 1.05 * poisson / (1 - poisson));
}

TEST(LoadingPath, AProportionalPathKeepsItsStressRatioAndStopsAtItsAxialStress) {
    const auto s = path_scene(elastic_mortar());
    const double dt = first_time_step(s);
    auto p = axial(StageKind::proportional, 1e-3 / (8000 * dt));
    p.stress_ratio = 0.5;
    p.stop_axial_stress = 40e6;
    const auto r = run(s, {p});
    ASSERT_EQ(r.summary.stage_ends, std::vector<std::string>{"axial_stress"});
    const auto samples = r.of(0);
    ASSERT_GT(samples.size(), 20u);
    for (const auto& x : samples) {
        if (x.sigma_a > 0.2 * *p.stop_axial_stress) {
            EXPECT_NEAR(x.sigma_l, p.stress_ratio * x.sigma_a, 0.01 * x.sigma_a);
        }
    }
    EXPECT_GE(samples.back().sigma_a, *p.stop_axial_stress);
    EXPECT_LT(samples.back().sigma_a, 1.02 * *p.stop_axial_stress);
}

TEST(LoadingPath, TriaxialExtensionHoldsItsConfinementAndUnloadReloadCycles) {
    const auto s = path_scene(test::illustrative_mortar());
    const double dt = first_time_step(s);
    const double pressure = 100e6, rate = 2e-3 / (5000 * dt);
    auto load = axial(StageKind::triaxial_compression, rate);
    load.stop_deviator = 40e6;
    auto unload = load;
    unload.unload = true;
    unload.stop_deviator = 5e6;
    auto reload = load;
    reload.stop_deviator = 60e6;
    auto extension = axial(StageKind::triaxial_extension, rate);
    extension.stop_deviator = -30e6;
    const auto r = run(s, {hydrostatic(pressure, pressure / (8000 * dt)), load, unload, reload,
                           hydrostatic(pressure, pressure / (8000 * dt)), extension});
    ASSERT_EQ(r.summary.stage_ends.size(), 6u);
    EXPECT_EQ(r.summary.stage_ends[1], "deviator");
    EXPECT_EQ(r.summary.stage_ends[2], "deviator");
    EXPECT_EQ(r.summary.stage_ends[3], "deviator");
    EXPECT_EQ(r.summary.stage_ends[5], "deviator");
    for (int stage = 0; stage < 6; ++stage)
        ASSERT_GT(r.of(stage).size(), 5u) << "stage " << stage;
    // Each stage ends just past its target, from the side it started on.
    EXPECT_GE(r.of(1).back().q(), 40e6);
    EXPECT_LE(r.of(2).back().q(), 5e6);
    EXPECT_GE(r.of(3).back().q(), 60e6);
    EXPECT_LE(r.of(5).back().q(), -30e6);
    // The axial strain runs backwards while unloading and in extension.
    EXPECT_LT(r.of(2).back().eps_a, r.of(2).front().eps_a);
    EXPECT_LT(r.of(5).back().eps_a, r.of(5).front().eps_a);
    // The confinement holds through every axial stage (link breaks jolt it at this pressure, so
    // within 0.5 %, not the 0.2 % of a consolidated specimen).
    for (int stage : {1, 2, 3, 5}) {
        for (const auto& x : r.of(stage)) {
            EXPECT_NEAR(x.sigma_l, pressure, 0.005 * pressure) << "stage " << stage;
        }
    }
    // Unloading is stiffer than the loading's secant (damage and friction on the way up).
    const auto up = r.of(1), down = r.of(2);
    const double e_load = (up.back().q() - up.front().q()) / (up.back().eps_a - up.front().eps_a);
    const double e_unload =
        (down.front().q() - down.back().q()) / (down.front().eps_a - down.back().eps_a);
    EXPECT_GT(e_unload, e_load);
    EXPECT_LT(r.summary.guards.confinement_error, loading::confinement_error_bound);
}
