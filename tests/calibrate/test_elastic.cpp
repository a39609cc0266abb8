// SPDX-License-Identifier: GPL-3.0-or-later
// The elastic step of calibrate (calibrate/elastic.hpp) on a 1500-sphere random packing: the
// material it finds gives, in an independent run (read back from its material file, loaded at
// half the rate, fitted here by least squares), E within 1.5 % and ν within 0.01 of the targets;
// the targets the packing cannot give are refused with the range it gives.
#include "calibrate/elastic.hpp"
#include "core/error.hpp"
#include "dem/io/material_file.hpp"
#include "dem/io/scene_file.hpp"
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

struct Elastic {
    double young = 0, poisson = 0;
};

/// Slopes of σ_a and of −ε_t against ε_a (gauges, compression positive) over the rows past 30 %
/// of the final strain, by least squares.
Elastic fit(const std::vector<loading::HistoryRecord>& h) {
    const double end = -h.back().strain_gauges[2];
    double n = 0, mx = 0, my = 0, mt = 0;
    std::vector<std::array<double, 3>> rows;
    for (const auto& r : h) {
        const double ea = -r.strain_gauges[2];
        if (ea < 0.3 * end)
            continue;
        rows.push_back({ea, -r.stress_walls[2], 0.5 * (r.strain_gauges[0] + r.strain_gauges[1])});
        mx += rows.back()[0];
        my += rows.back()[1];
        mt += rows.back()[2];
        n += 1;
    }
    double sxx = 0, sxy = 0, sxt = 0;
    for (const auto& r : rows) {
        sxx += (r[0] - mx / n) * (r[0] - mx / n);
        sxy += (r[0] - mx / n) * (r[1] - my / n);
        sxt += (r[0] - mx / n) * (r[2] - mt / n);
    }
    return {sxy / sxx, sxt / sxx};
}

/// E and ν of a uniaxial compression of `scene`'s mortar, elastic and unbreakable, over
/// `steps` steps to 2e-4.
Elastic uniaxial_run(Scene s, double steps) {
    s.parameters.pair[model::mortar_mortar].tensile_strength = INFINITY;
    s.parameters.pair[model::mortar_mortar].cohesion = INFINITY;
    for (auto& p : s.parameters.pair)
        p = s.parameters.pair[model::mortar_mortar];
    s.loading.type = loading::LoadingType::uniaxial_compression;
    s.loading.stop_axial_strain = 2e-4;
    s.loading.axial_strain_rate = 2e-4 / (steps * test::first_time_step(s, specimen()));
    s.output.history_interval = 50;
    auto sim = prepare(s, specimen());
    std::vector<loading::HistoryRecord> h;
    loading::RunCallbacks cb;
    cb.history = [&](const loading::HistoryRecord& r) { h.push_back(r); };
    sim.protocol->run(s.output, cb);
    return fit(h);
}

Scene elastic_scene() {
    auto m = test::illustrative_mortar();
    m.compaction_onset_strain = INFINITY;
    m.consolidation_strain = INFINITY;
    return test::uniform_scene(m);
}

} // namespace

TEST(CalibrateElastic, TheMaterialItWritesGivesTheTargetsInAnIndependentSlowerRun) {
    omp_set_num_threads(1); // ctest runs two tests at once on two cores
    const Scene scene = elastic_scene();
    for (const auto& [young, poisson] : {std::pair{30e9, 0.20}, std::pair{12e9, 0.12}}) {
        SCOPED_TRACE("E " + std::to_string(young) + " nu " + std::to_string(poisson));
        calibrate::ElasticTargets t;
        t.young_modulus = young;
        t.poisson_ratio = poisson;
        const auto c = calibrate::calibrate_elastic(scene, specimen(), t);
        std::printf("targets E %.4g GPa nu %.3f: start E_micro %.4g GPa K_S/K_N %.4f; found %.4g "
                    "GPa %.4f in %zu runs, %zu static solves, %.1f s\n",
                    young / 1e9, poisson, c.start.micro_young_modulus / 1e9,
                    c.start.shear_normal_stiffness_ratio, c.result.micro_young_modulus / 1e9,
                    c.result.shear_normal_stiffness_ratio, c.runs, c.static_solves, c.wall_time_s);

        // Through the material file, into a scene, as a pipeline uses it.
        auto m = scene.parameters.pair[model::mortar_mortar];
        m.micro_young_modulus = c.result.micro_young_modulus;
        m.shear_normal_stiffness_ratio = c.result.shear_normal_stiffness_ratio;
        const std::string text =
            "[materials.mortar]\n" + io::material_file_text(m, 2250, "# test\n") +
            "[loading]\ntype = \"uniaxial_compression\"\naxial_strain_rate = 1\n"
            "[stop]\naxial_strain = 2e-4\n";
        Scene read = io::parse_scene(text, "calibrated.toml", ".").scene;
        read.cohesive_radius_factor = scene.cohesive_radius_factor;
        const Elastic e = uniaxial_run(read, 10000);
        std::printf("  independent run at half the rate: E %.4g GPa (%+.2f %%), nu %.4f\n",
                    e.young / 1e9, 100 * (e.young / young - 1), e.poisson);
        EXPECT_NEAR(e.young, young, 0.015 * young);
        EXPECT_NEAR(e.poisson, poisson, 0.01);
    }
}

TEST(CalibrateElastic, APoissonRatioBeyondThePackingsReachIsRefusedWithItsRange) {
    calibrate::ElasticTargets t;
    t.young_modulus = 30e9;
    t.poisson_ratio = 0.39;
    try {
        calibrate::calibrate_elastic(elastic_scene(), specimen(), t);
        FAIL() << "a Poisson's ratio of 0.39 was accepted";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("above what cohesive links give on this packing"), std::string::npos)
            << what;
        EXPECT_NE(what.find("K_S/K_N = 0"), std::string::npos) << what;
    }
}
