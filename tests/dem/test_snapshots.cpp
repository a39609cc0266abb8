// SPDX-License-Identifier: GPL-3.0-or-later
// The snapshot's sphere stresses against the engine's own Love-Weber moment: on a state that does
// not move during the step (a vanishing time step), sum_i V_i sigma_i equals the specimen's
// moment to round-off, the V_i add up to the specimen volume, and the walls are drawn where they
// stand; rolling couples are drawn only when a material has them.
#include "dem/io/snapshots.hpp"
#include "dem/simulation.hpp"
#include "test_materials.hpp"
#include "test_packings.hpp"

#include <algorithm>
#include <gtest/gtest.h>
#include <map>
#include <random>
#include <variant>

using namespace tomodem;
using namespace tomodem::dem;

namespace {

const std::vector<double>& doubles(const vtk::PolyData& d, const std::string& name) {
    for (const auto& a : d.point_data)
        if (a.name == name)
            return std::get<std::vector<double>>(a.values);
    throw std::runtime_error("no point data " + name);
}

} // namespace

TEST(Snapshots, SphereStressesAddUpToTheSpecimensLoveWeberMoment) {
    Scene s = test::uniform_scene(test::illustrative_mortar());
    s.loading.type = loading::LoadingType::hydrostatic;
    s.loading.confining_pressure = 1e6;
    s.loading.pressure_rate = 1e9;
    // Positions move by F dt^2 / m in a step: nothing at all beside round-off.
    s.numerics.forced_time_step = 1e-16;
    const auto pk = test::jittered_fcc(3, 1e-3, 0.2, 0.25, 2);
    auto sim = prepare(s, pk);
    auto& engine = *sim.engine;
    // Loads links in tension and compression (jittered spheres) and every wall (pushed in).
    std::mt19937_64 rng(5);
    std::normal_distribution<double> jitter(0, 2e-5);
    for (auto& x : engine.particles().position)
        for (int a = 0; a < 3; ++a)
            x[a] += jitter(rng);
    for (auto& w : engine.walls())
        w.position -= w.side * 3e-5;
    const auto m = engine.step(true);

    const auto l = sim.protocol->cell().lengths(nullptr);
    const double volume = l[0] * l[1] * l[2];
    const auto d = io::snapshot_polydata(engine, *sim.model, volume);
    const auto& v = doubles(d, "volume");
    const auto& stress = doubles(d, "stress");
    ASSERT_EQ(v.size(), engine.particles().size());
    ASSERT_EQ(stress.size(), 6 * v.size());
    double total = 0;
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < v.size(); ++i) {
        total += v[i];
        const double* t = &stress[6 * i];
        Eigen::Matrix3d si;
        si << t[0], t[3], t[5], t[3], t[1], t[4], t[5], t[4], t[2]; // xx yy zz xy yz xz
        sum += v[i] * si;
    }
    EXPECT_NEAR(total, volume, 1e-12 * volume);
    const Eigen::Matrix3d expected = m.stress_moment;
    const double scale = expected.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 0);
    EXPECT_GT(std::abs(expected(0, 1)), 1e-6 * scale); // shear present, so the order is tested
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            EXPECT_NEAR(sum(a, b), expected(a, b), 1e-9 * scale) << a << b;

    // Walls: six quads, each on its plane.
    std::array<double, 6> at{};
    for (std::size_t w = 0; w < 6; ++w)
        at[w] = engine.walls()[w].position;
    const auto walls = io::walls_polydata(engine.walls(), at);
    ASSERT_EQ(walls.quads.size(), 24u);
    for (std::size_t q = 0; q < 6; ++q) {
        const auto w = std::get<std::vector<std::uint8_t>>(walls.cell_data.at(0).values).at(q);
        for (std::size_t k = 0; k < 4; ++k) {
            const auto p = static_cast<std::size_t>(walls.quads[4 * q + k]);
            EXPECT_EQ(walls.points[3 * p + w / 2], at[w]);
        }
    }
}

TEST(Snapshots, SpheresKeepTheirPackingIdsWhateverTheEngineOrder) {
    // The engine renumbers spheres in a spatial order; a snapshot must still give each sphere its
    // packing id, so the packing is shuffled (and its ids spread out) until that order is not the
    // packing's.
    auto pk = test::jittered_fcc(4, 1e-3, 0.2, 0.25, 3);
    const std::size_t n = pk.size();
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i)
        order[i] = i;
    std::shuffle(order.begin(), order.end(), std::mt19937_64(11));
    packing::Packing shuffled = pk;
    for (std::size_t i = 0; i < n; ++i) {
        shuffled.position[i] = pk.position[order[i]];
        shuffled.radius[i] = pk.radius[order[i]];
        shuffled.id[i] = 1000 + 7 * static_cast<std::int64_t>(order[i]);
        shuffled.phase[i] = static_cast<std::uint8_t>(1 + order[i] % 2);
    }
    Scene s = test::uniform_scene(test::illustrative_mortar());
    s.loading.type = loading::LoadingType::uniaxial_compression;
    s.loading.axial_strain_rate = 20;
    auto sim = prepare(s, shuffled);
    auto& engine = *sim.engine;
    for (int i = 0; i < 200; ++i)
        engine.step(false);

    const auto d = io::snapshot_polydata(engine, *sim.model, 1.0);
    const auto& ids = std::get<std::vector<std::int64_t>>(d.point_data.at(1).values);
    const auto& phases = std::get<std::vector<std::uint8_t>>(d.point_data.at(2).values);
    const auto& radius = doubles(d, "radius");
    const auto& displacement = doubles(d, "displacement");
    ASSERT_EQ(d.point_data.at(1).name, "id");
    ASSERT_EQ(ids.size(), n);
    std::map<std::int64_t, std::size_t> input;
    for (std::size_t i = 0; i < n; ++i)
        input[shuffled.id[i]] = i;
    std::size_t moved_in_order = 0, displaced = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const auto found = input.find(ids[i]);
        ASSERT_NE(found, input.end()) << ids[i];
        const std::size_t j = found->second;
        moved_in_order += j != i;
        EXPECT_EQ(radius[i], shuffled.radius[j]) << ids[i];
        EXPECT_EQ(phases[i], shuffled.phase[j]) << ids[i];
        for (int a = 0; a < 3; ++a) {
            const double start = d.points[3 * i + static_cast<std::size_t>(a)] -
                                 displacement[3 * i + static_cast<std::size_t>(a)];
            EXPECT_NEAR(start, shuffled.position[j][static_cast<std::size_t>(a)], 1e-15) << ids[i];
            displaced += displacement[3 * i + static_cast<std::size_t>(a)] != 0;
        }
    }
    EXPECT_GT(moved_in_order, n / 2); // the engine's order is not the packing's
    EXPECT_GT(displaced, 0u);         // and the spheres moved
}

TEST(Snapshots, RollingCouplesAreDrawnOnlyWhenAMaterialHasThem) {
    const auto pk = test::jittered_fcc(4, 1e-3, 0.2, 0.25, 3);
    for (const bool rolling : {false, true}) {
        auto m = test::illustrative_mortar();
        m.tensile_strength = 0.3e6; // links break within the 1 % below
        m.cohesion = 0.6e6;
        if (rolling) {
            m.rolling_stiffness_ratio = 1;
            m.rolling_friction = 0.2;
        }
        Scene s = test::uniform_scene(m);
        s.loading.type = loading::LoadingType::uniaxial_compression;
        s.loading.stop_axial_strain = 0.01;
        s.loading.axial_strain_rate = 0.01 / (5000 * test::first_time_step(s, pk));
        auto sim = prepare(s, pk);
        sim.protocol->run(s.output, {});
        const auto d = io::snapshot_polydata(*sim.engine, *sim.model, 1.0);
        const auto field = std::find_if(d.cell_data.begin(), d.cell_data.end(),
                                        [](const auto& a) { return a.name == "rolling_couple"; });
        ASSERT_EQ(field != d.cell_data.end(), rolling);
        if (!rolling)
            continue;
        const auto& values = std::get<std::vector<double>>(field->values);
        ASSERT_EQ(values.size(), d.lines.size() / 2);
        EXPECT_GT(*std::max_element(values.begin(), values.end()), 0.0);
    }
}
