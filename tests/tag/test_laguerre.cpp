// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/constants.hpp"
#include "tag/laguerre.hpp"
#include "test_support.hpp"

#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <random>
#include <sstream>

using namespace tomodem;

TEST(ConvexClip, HalvesAndCornersOfAUnitCube) {
    const packing::Box unit{{0, 0, 0}, {1, 1, 1}};
    auto p = tag::box_polyhedron(unit);
    EXPECT_NEAR(p.volume(), 1, 1e-15);
    tag::clip(p, {1, 0, 0}, 0.25, 7);
    EXPECT_NEAR(p.volume(), 0.25, 1e-15);
    EXPECT_EQ(p.faces.size(), 6u);
    EXPECT_EQ(std::count(p.face_neighbour.begin(), p.face_neighbour.end(), 7), 1);

    const double s = 1 / std::sqrt(3.0);
    p = tag::box_polyhedron(unit);
    tag::clip(p, {s, s, s}, 1.5 * s, 1); // x + y + z <= 1.5: half the cube, a hexagonal cap
    EXPECT_NEAR(p.volume(), 0.5, 1e-14);
    EXPECT_EQ(p.faces.size(), 7u);
    p = tag::box_polyhedron(unit);
    tag::clip(p, {-s, -s, -s}, -2.5 * s, 1); // x + y + z >= 2.5: the corner tetrahedron
    EXPECT_NEAR(p.volume(), 0.5 * 0.5 * 0.5 / 6, 1e-14);
    EXPECT_EQ(p.vertices.size(), 4u);
    tag::clip(p, {1, 0, 0}, 0.1, 2); // nothing left
    EXPECT_TRUE(p.vertices.empty());
    EXPECT_EQ(p.volume(), 0);
}

TEST(Laguerre, TwoSpheresSplitTheBoxAtTheirPowerPlane) {
    const packing::Box box{{0, 0, 0}, {4, 1, 1}};
    // |x - 1|^2 - 1 = |x - 3|^2 - 0.25  <=>  x = (9 - 0.25 - 1 + 1) / 4
    const auto d = tag::laguerre_diagram({{1, 0.5, 0.5}, {3, 0.5, 0.5}}, {1.0, 0.5}, box, true);
    const double plane = (9 - 0.25 - 1 + 1) / 4.0;
    EXPECT_NEAR(d.volume_m3[0], plane, 1e-13);
    EXPECT_NEAR(d.volume_m3[1], 4 - plane, 1e-13);
    ASSERT_EQ(d.adjacency.size(), 1u);
    EXPECT_EQ(d.adjacency[0], (std::array<std::int64_t, 2>{0, 1}));
    // Voxels of 0.1: centres at x = 0.05 ... 2.15 fall on the first side of x = 2.1875.
    const tag::VoxelLattice lattice{{0.1, 0.1, 0.1}, {0, 0, 0}, {40, 10, 10}};
    const auto v =
        tag::laguerre_diagram({{1, 0.5, 0.5}, {3, 0.5, 0.5}}, {1.0, 0.5}, box, false, 1, &lattice);
    ASSERT_EQ(v.voxels.size(), 2u);
    EXPECT_EQ(v.voxels[0].size(), 2200u);
    EXPECT_EQ(v.voxels[1].size(), 1800u);
    EXPECT_EQ(v.voxels[1].front(), 22); // lattice index of voxel (22, 0, 0)
}

TEST(Laguerre, CellsTileTheBoxAndHoldTheirSpheres) {
    // Non-overlapping random spheres: each lies in its own power cell.
    const packing::Box box{{0.01, 0.02, 0.03}, {0.02, 0.03, 0.05}};
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> ux(0.01, 0.02), uy(0.02, 0.03), uz(0.03, 0.05),
        ur(2e-4, 8e-4);
    std::vector<Vec3> c;
    std::vector<double> r;
    while (c.size() < 2000) {
        const Vec3 p = {ux(rng), uy(rng), uz(rng)};
        const double rad = ur(rng);
        bool free = true;
        for (std::size_t j = 0; j < c.size() && free; ++j) {
            const double dx = p[0] - c[j][0], dy = p[1] - c[j][1], dz = p[2] - c[j][2];
            free = std::sqrt(dx * dx + dy * dy + dz * dz) > rad + r[j];
        }
        if (free) {
            c.push_back(p);
            r.push_back(rad);
        }
    }
    const auto d = tag::laguerre_diagram(c, r, box, false, 2);
    double total = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        total += d.volume_m3[i];
        bool inside = true;
        for (int a = 0; a < 3; ++a)
            inside = inside && c[i][a] - r[i] > box.min[a] && c[i][a] + r[i] < box.max[a];
        if (inside) {
            EXPECT_GE(d.volume_m3[i], sphere_volume(r[i])) << i;
        }
    }
    EXPECT_NEAR(total / box.volume(), 1, 1e-12);
    // Adjacency is symmetric by construction (i < j, no repeats) and every cell has a neighbour.
    std::vector<int> degree(c.size(), 0);
    for (const auto& [i, j] : d.adjacency) {
        EXPECT_LT(i, j);
        ++degree[i];
        ++degree[j];
    }
    EXPECT_EQ(std::count(degree.begin(), degree.end(), 0), 0);
    EXPECT_NEAR(static_cast<double>(2 * d.adjacency.size()) / c.size(), 14, 3); // ~14 faces
}

TEST(Laguerre, VtuHoldsOnePolyhedronPerCell) {
    const auto dir = test::scratch_dir();
    const packing::Box box{{0, 0, 0}, {4, 1, 1}};
    const auto d = tag::laguerre_diagram({{1, 0.5, 0.5}, {3, 0.5, 0.5}}, {1.0, 0.5}, box, true);
    tag::write_laguerre_vtu(dir / "c.vtu", d, {{"phase", {1, 3}}}, "{\"tool\":\"test\"}");
    std::ifstream in(dir / "c.vtu");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    EXPECT_NE(text.find("NumberOfCells=\"2\""), std::string::npos);
    for (const char* name : {"\"faces\"", "\"faceoffsets\"", "\"phase\"", "\"volume_m3\""})
        EXPECT_NE(text.find(name), std::string::npos) << name;
}
