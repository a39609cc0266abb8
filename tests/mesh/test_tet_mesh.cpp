// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/constants.hpp"
#include "core/error.hpp"
#include "mesh/tet_mesh.hpp"
#include "mesh_fixtures.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace tomodem;

namespace {

constexpr double deg = 180.0 / pi;

const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0.5, std::sqrt(3.0) / 2, 0},
    d{0.5, std::sqrt(3.0) / 6, std::sqrt(2.0 / 3.0)}; // regular, edge 1

} // namespace

TEST(TetGeometry, RegularTetrahedronVolumeAndAngles) {
    EXPECT_NEAR(mesh::tetrahedron_volume(a, b, c, d), 1 / (6 * std::sqrt(2.0)), 1e-14);
    EXPECT_NEAR(mesh::tetrahedron_volume(a, c, b, d), -1 / (6 * std::sqrt(2.0)), 1e-14);
    for (double th : mesh::dihedral_angles(a, b, c, d))
        EXPECT_NEAR(th * deg, std::acos(1.0 / 3.0) * deg, 1e-9); // 70.53 degrees
}

TEST(TetGeometry, CornerTetrahedronHasThreeRightAngles) {
    const auto angles = mesh::dihedral_angles({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
    int right = 0, sixty = 0;
    for (double th : angles) {
        right += std::abs(th * deg - 90) < 1e-9;
        sixty += std::abs(th * deg - std::acos(1 / std::sqrt(3.0)) * deg) < 1e-9; // 54.7 deg
    }
    EXPECT_EQ(right, 3);
    EXPECT_EQ(sixty, 3);
}

TEST(TetTopology, KuhnCubeHasTheEulerCountsOfACube) {
    const auto m = test::kuhn_cube();
    const auto t = mesh::build_topology(m);
    // 12 cube edges + 6 face diagonals + 1 main diagonal; 12 boundary + 6 interior faces.
    EXPECT_EQ(t.edges.size(), 19u);
    EXPECT_EQ(t.faces.size(), 18u);
    std::size_t boundary = 0;
    for (const auto& o : t.face_owners)
        boundary += o[1] < 0;
    EXPECT_EQ(boundary, 12u);
    // Euler characteristic of a ball: V - E + F - T = 1.
    EXPECT_EQ(8 - 19 + 18 - 6, 1);
}

TEST(TetQuality, KuhnCubeFigures) {
    const auto q = mesh::measure_quality(test::kuhn_cube(2.0), 10);
    EXPECT_EQ(q.nodes, 8u);
    EXPECT_EQ(q.tetrahedra, 6u);
    EXPECT_NEAR(q.volume_m3, 8.0, 1e-12);
    EXPECT_NEAR(q.edge_min_m, 2.0, 1e-12);
    EXPECT_NEAR(q.edge_max_m, 2 * std::sqrt(3.0), 1e-12);
    EXPECT_NEAR(q.dihedral_min_deg, 45.0, 1e-9); // Kuhn tetrahedra: 45, 60 and 90 degrees
    EXPECT_NEAR(q.dihedral_max_deg, 90.0, 1e-9);
    EXPECT_EQ(q.slivers, 0u);
    EXPECT_EQ(mesh::measure_quality(test::kuhn_cube(), 50).slivers, 6u);
}

TEST(TetValidate, AcceptsAValidMeshAndReorientsInvertedTetrahedra) {
    auto m = test::kuhn_cube();
    std::swap(m.tetrahedra[2][0], m.tetrahedra[2][1]);
    EXPECT_NO_THROW(mesh::validate(m, "m"));
    mesh::reorient(m);
    for (const auto& t : m.tetrahedra)
        EXPECT_GT(
            mesh::tetrahedron_volume(m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]], m.nodes[t[3]]),
            0);
}

namespace {

std::string validation_error(const mesh::TetMesh& m) {
    try {
        mesh::validate(m, "bad.h5");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(TetValidate, RejectsZeroVolumeTetrahedra) {
    auto m = test::kuhn_cube();
    m.nodes.push_back({0.5, 0.5, 0}); // four coplanar nodes on the bottom face
    m.tetrahedra.push_back({0, 1, 2, 8});
    const auto e = validation_error(m);
    EXPECT_NE(e.find("tetrahedron 6"), std::string::npos) << e;
    EXPECT_NE(e.find("zero volume"), std::string::npos) << e;
}

TEST(TetValidate, RejectsBadIndicesNodesOutsideAndHoles) {
    auto m = test::kuhn_cube();
    m.tetrahedra[0][3] = 8;
    EXPECT_NE(validation_error(m).find("refers to node 8"), std::string::npos);
    m = test::kuhn_cube();
    m.nodes[7] = {1, 1, 1.5};
    EXPECT_NE(validation_error(m).find("outside the box"), std::string::npos);
    m = test::kuhn_cube();
    m.tetrahedra.pop_back();
    EXPECT_NE(validation_error(m).find("fill its box"), std::string::npos);
    m = test::kuhn_cube();
    m.box.max[0] = 0;
    EXPECT_NE(validation_error(m).find("/box/min must be below"), std::string::npos);
}
