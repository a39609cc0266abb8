// SPDX-License-Identifier: GPL-3.0-or-later
// The exact static response of the link network (model/linear_network.hpp) as an oracle: first
// checked itself on a lattice whose answer is known in closed form, then used to check what
// dem-run measures: the quasi-static Young's modulus and Poisson's ratio of a random packing,
// from the platen force and the gauge strains, within 1 % of the static solution of the same
// network for K_S/K_N = 0, 0.2, 0.5 and 1 (and ν falls as K_S/K_N grows); and the gauges' E, ν
// and K against the walls' stiffness and the clamp rule.
#include "dem/model/linear_network.hpp"
#include "dem/simulation.hpp"
#include "test_materials.hpp"
#include "test_packings.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>

using namespace tomodem;
using namespace tomodem::dem;

namespace {

model::InteractionMaterial elastic(double shear_ratio) {
    auto m = test::unbreakable_mortar();
    m.shear_normal_stiffness_ratio = shear_ratio;
    m.compaction_onset_strain = INFINITY;
    m.consolidation_strain = INFINITY;
    return m;
}

Scene clamped_compression_scene(double shear_ratio) {
    Scene s = test::uniform_scene(elastic(shear_ratio));
    s.loading.type = loading::LoadingType::uniaxial_compression;
    s.loading.platens = loading::Platens::clamped;
    s.loading.stop_axial_strain = 2e-4;
    s.output.history_interval = 50;
    return s;
}

struct Elastic {
    double young = 0, poisson = 0;
};

/// Slopes of σ_a and of −ε_t against the gauge ε_a, by least squares over the rows past
/// `from` of the final axial strain (the start of a ramp carries its inertial transient).
Elastic fit(const std::vector<loading::HistoryRecord>& h, double from) {
    double sxx = 0, sxy = 0, sxt = 0, n = 0, mx = 0, my = 0, mt = 0;
    const double end = -h.back().strain_gauges[2];
    std::vector<std::array<double, 3>> rows;
    for (const auto& r : h) {
        const double ea = -r.strain_gauges[2];
        if (ea < from * end)
            continue;
        rows.push_back({ea, -r.stress_walls[2], 0.5 * (r.strain_gauges[0] + r.strain_gauges[1])});
        mx += ea;
        my += rows.back()[1];
        mt += rows.back()[2];
        n += 1;
    }
    mx /= n;
    my /= n;
    mt /= n;
    for (const auto& r : rows) {
        sxx += (r[0] - mx) * (r[0] - mx);
        sxy += (r[0] - mx) * (r[1] - my);
        sxt += (r[0] - mx) * (r[2] - mt);
    }
    return {sxy / sxx, sxt / sxx};
}

const packing::Packing& specimen() {
    static const auto pk = test::random_packing(1500, 0.010, 3);
    return pk;
}

} // namespace

TEST(LinearNetwork, ASimpleCubicLatticeHasTheStiffnessOfItsColumnsAndNoPoissonEffect) {
    // n × n columns of m spheres, normal springs only: each column is m − 1 springs in series.
    const int n = 4, m = 6;
    const double r = 1e-3, kn = 1e7;
    const auto pk = test::simple_cubic(n, n, m, r);
    model::LinearNetwork net;
    std::vector<std::uint8_t> clamp(pk.size(), engine::free_motion);
    for (std::size_t i = 0; i < pk.size(); ++i) {
        net.position.emplace_back(pk.position[i][0], pk.position[i][1], pk.position[i][2]);
        net.radius.push_back(r);
        if (pk.position[i][2] < 2 * r)
            clamp[i] = engine::clamped_low;
        if (pk.position[i][2] > 2 * r * (m - 1))
            clamp[i] = engine::clamped_high;
    }
    for (std::size_t a = 0; a < pk.size(); ++a)
        for (std::size_t b = a + 1; b < pk.size(); ++b)
            if ((net.position[b] - net.position[a]).norm() < 2.01 * r) {
                net.pairs.emplace_back(static_cast<std::int32_t>(a), static_cast<std::int32_t>(b));
                net.kn.push_back(kn);
                net.ks.push_back(0);
            }
    const double shortening = 1e-7;
    const auto s = model::clamped_compression(net, clamp, 2, shortening);
    EXPECT_NEAR(s.axial_force, n * n * kn * shortening / (m - 1), 1e-9 * s.axial_force);
    for (std::size_t i = 0; i < pk.size(); ++i) {
        EXPECT_NEAR(s.displacement[i].x(), 0, 1e-6 * shortening);
        EXPECT_NEAR(s.displacement[i].y(), 0, 1e-6 * shortening);
    }
    // With shear springs the lattice is stiffer in shear but still has no Poisson effect.
    for (auto& k : net.ks)
        k = 0.5 * kn;
    const auto t = model::clamped_compression(net, clamp, 2, shortening);
    EXPECT_NEAR(t.axial_force, s.axial_force, 1e-6 * s.axial_force);
}

TEST(LinearNetwork, DemRunMeasuresTheStaticModulusAndPoissonRatioWithinOnePercent) {
    omp_set_num_threads(1);
    double previous_poisson = INFINITY;
    for (double shear_ratio : {0.0, 0.2, 0.5, 1.0}) {
        SCOPED_TRACE("K_S/K_N = " + std::to_string(shear_ratio));
        Scene s = clamped_compression_scene(shear_ratio);
        auto sim = prepare(s, specimen());
        sim.engine->prepare();
        // About 400 wave transits to the final strain: quasi-static within a few 0.1 %.
        const double steps = 5000;
        s.loading.axial_strain_rate =
            s.loading.stop_axial_strain / (steps * sim.engine->time_step());
        sim = prepare(s, specimen());
        std::vector<loading::HistoryRecord> h;
        loading::RunCallbacks cb;
        cb.history = [&](const loading::HistoryRecord& r) { h.push_back(r); };
        sim.protocol->run(s.output, cb);
        const Elastic dem = fit(h, 0.3);

        // The oracle: the same links, springs, gauges and clamps, solved statically.
        const auto& p = sim.engine->particles();
        auto net = model::linear_network(p, *sim.model);
        net.position = p.initial_position;
        const auto c = static_uniaxial_response(sim, net);
        const Elastic exact{c.young_modulus, c.poisson_ratio};

        EXPECT_NEAR(dem.young, exact.young, 0.01 * exact.young);
        EXPECT_NEAR(dem.poisson, exact.poisson, 0.01 * std::abs(exact.poisson) + 1e-4);
        EXPECT_LT(exact.poisson, previous_poisson);
        previous_poisson = exact.poisson;
        std::printf("K_S/K_N %.1f: E %.4g GPa (static %.4g), nu %.4f (static %.4f)\n", shear_ratio,
                    dem.young / 1e9, exact.young / 1e9, dem.poisson, exact.poisson);
    }
}

namespace {

/// E and ν from the gauges of an elastic uniaxial compression held by `platens`, with walls of
/// stiffness factor `wall_factor`.
Elastic uniaxial(loading::Platens platens, double wall_factor) {
    Scene s = clamped_compression_scene(0.2);
    s.loading.platens = platens;
    s.specimen.wall_stiffness_factor = wall_factor;
    s.loading.axial_strain_rate =
        s.loading.stop_axial_strain / (5000 * test::first_time_step(s, specimen()));
    auto sim = prepare(s, specimen());
    std::vector<loading::HistoryRecord> h;
    loading::RunCallbacks cb;
    cb.history = [&](const loading::HistoryRecord& r) { h.push_back(r); };
    sim.protocol->run(s.output, cb);
    return fit(h, 0.3);
}

/// K = Δp/Δε_v from the gauges over the upper half of a hydrostatic ramp to 20 MPa.
double bulk_modulus(double wall_factor) {
    Scene s = clamped_compression_scene(0.2);
    s.loading.type = loading::LoadingType::hydrostatic;
    s.loading.confining_pressure = 20e6;
    s.specimen.wall_stiffness_factor = wall_factor;
    s.loading.pressure_rate =
        s.loading.confining_pressure / (8000 * test::first_time_step(s, specimen()));
    auto sim = prepare(s, specimen());
    std::vector<std::array<double, 2>> rows; // (ε_v, p), compression positive
    loading::RunCallbacks cb;
    cb.history = [&](const loading::HistoryRecord& r) {
        const double p = -(r.stress_walls[0] + r.stress_walls[1] + r.stress_walls[2]) / 3;
        const double ev = -(r.strain_gauges[0] + r.strain_gauges[1] + r.strain_gauges[2]);
        if (p > 0.5 * s.loading.confining_pressure && p < 0.95 * s.loading.confining_pressure)
            rows.push_back({ev, p});
    };
    sim.protocol->run(s.output, cb);
    EXPECT_GT(rows.size(), 10u);
    double mx = 0, my = 0;
    for (const auto& r : rows) {
        mx += r[0] / static_cast<double>(rows.size());
        my += r[1] / static_cast<double>(rows.size());
    }
    double sxx = 0, sxy = 0;
    for (const auto& r : rows) {
        sxx += (r[0] - mx) * (r[0] - mx);
        sxy += (r[0] - mx) * (r[1] - my);
    }
    return sxy / sxx;
}

} // namespace

// The gauges make E, ν and K independent of the walls' stiffness (the platen strains moved E by
// 31 % from factor 1 to 40). What remains is the window's own scatter: on this 1500-sphere
// specimen E, ν and K of the gauges move by 0.6, 0.7 and 1.0 % from factor 1 to 40 (0.0, 0.1 and
// 0.3 % with a gauge margin of 1 diameter, 0.1, 0.4 and 0.5 % with 3), and ν differs by 2.0 %
// between walls and clamped layers (1.1-1.4 % on 4000 spheres): end conditions that hold the
// sides free (walls) or the ends plane (layers) bracket the effective response of a specimen
// this small, as static and kinematic boundary conditions do in homogenisation.
TEST(Gauges, ElasticConstantsDoNotDependOnTheWallStiffnessNorOnTheClampRule) {
    omp_set_num_threads(1);
    const Elastic soft = uniaxial(loading::Platens::walls, 1);
    for (double factor : {4.0, 40.0}) {
        SCOPED_TRACE("wall_stiffness_factor " + std::to_string(factor));
        const Elastic stiff = uniaxial(loading::Platens::walls, factor);
        EXPECT_NEAR(stiff.young, soft.young, 0.01 * soft.young);
        EXPECT_NEAR(stiff.poisson, soft.poisson, 0.01 * soft.poisson);
    }
    const double bulk_soft = bulk_modulus(1), bulk_stiff = bulk_modulus(40);
    EXPECT_NEAR(bulk_soft, bulk_stiff, 0.015 * bulk_stiff);
    const Elastic clamped = uniaxial(loading::Platens::clamped, 1);
    EXPECT_NEAR(clamped.young, soft.young, 0.01 * soft.young);
    EXPECT_NEAR(clamped.poisson, soft.poisson, 0.025 * soft.poisson);
}
