// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "mesh/box_mesher.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <map>

using namespace tomodem;

namespace {

mesh::BoxMeshOptions box_options(double x, double y, double z, double edge) {
    mesh::BoxMeshOptions o;
    o.box = {{0.001, -0.002, 0.003}, {0.001 + x, -0.002 + y, 0.003 + z}};
    o.target_edge_m = edge;
    return o;
}

const mesh::BoxMeshResult& small_box() {
    static const auto r = mesh::mesh_box(box_options(0.01, 0.01, 0.015, 0.0025));
    return r;
}

} // namespace

TEST(BoxMesher, FillsTheBoxWithValidTetrahedraOfTheWantedSize) {
    const auto& r = small_box();
    EXPECT_NO_THROW(mesh::validate(r.mesh, "mesh_box"));
    const auto q = mesh::measure_quality(r.mesh);
    EXPECT_NEAR(q.volume_m3 / r.mesh.box.volume(), 1.0, 1e-9);
    EXPECT_NEAR(q.edge_mean_m / 0.0025, 1.0, 0.05) << "after " << r.passes << " passes";
    // Mesh_3 with a radius-edge bound of 2, perturbation and exudation: no sliver.
    EXPECT_GT(q.dihedral_min_deg, 8.0);
    EXPECT_NEAR(q.dihedral_mean_deg, 70.5, 3.0);
}

TEST(BoxMesher, KeepsTheCornersAndTheTwelveEdgesSharp) {
    const auto& m = small_box().mesh;
    const auto& b = m.box;
    // Every corner is a node.
    for (int k = 0; k < 8; ++k) {
        const Vec3 corner = {k & 1 ? b.max[0] : b.min[0], k & 2 ? b.max[1] : b.min[1],
                             k & 4 ? b.max[2] : b.min[2]};
        EXPECT_NE(std::find(m.nodes.begin(), m.nodes.end(), corner), m.nodes.end()) << k;
    }
    // Along each of the 12 box edges, the mesh edges lying on it cover its whole length.
    std::map<std::pair<int, int>, double> covered; // (axis, which of the 4 parallel edges)
    const auto topo = mesh::build_topology(m);
    auto on = [&](const Vec3& p, int a, double v) { return p[a] == (v > 0 ? b.max[a] : b.min[a]); };
    for (const auto& e : topo.edges) {
        const auto& p = m.nodes[e[0]];
        const auto& q = m.nodes[e[1]];
        for (int axis = 0; axis < 3; ++axis) {
            const int u = (axis + 1) % 3, w = (axis + 2) % 3;
            for (int k = 0; k < 4; ++k) {
                const double su = k & 1 ? 1 : -1, sw = k & 2 ? 1 : -1;
                if (on(p, u, su) && on(q, u, su) && on(p, w, sw) && on(q, w, sw))
                    covered[{axis, k}] += std::abs(q[axis] - p[axis]);
            }
        }
    }
    ASSERT_EQ(covered.size(), 12u);
    for (const auto& [key, length] : covered)
        EXPECT_NEAR(length, b.max[key.first] - b.min[key.first], 1e-12)
            << key.first << " " << key.second;
}

TEST(BoxMesher, BoundaryFacesLieExactlyOnTheBoxFaces) {
    const auto& m = small_box().mesh;
    const auto topo = mesh::build_topology(m);
    std::size_t boundary = 0;
    double area = 0;
    for (std::size_t f = 0; f < topo.faces.size(); ++f) {
        if (topo.face_owners[f][1] >= 0)
            continue;
        ++boundary;
        const auto& v = topo.faces[f];
        bool on_face = false;
        for (int a = 0; a < 3; ++a)
            for (double plane : {m.box.min[a], m.box.max[a]})
                on_face = on_face || (m.nodes[v[0]][a] == plane && m.nodes[v[1]][a] == plane &&
                                      m.nodes[v[2]][a] == plane);
        EXPECT_TRUE(on_face) << "boundary face " << f;
        const auto& p = m.nodes[v[0]];
        const auto& q = m.nodes[v[1]];
        const auto& r = m.nodes[v[2]];
        const double ux = q[0] - p[0], uy = q[1] - p[1], uz = q[2] - p[2];
        const double wx = r[0] - p[0], wy = r[1] - p[1], wz = r[2] - p[2];
        area += 0.5 * std::sqrt(std::pow(uy * wz - uz * wy, 2) + std::pow(uz * wx - ux * wz, 2) +
                                std::pow(ux * wy - uy * wx, 2));
    }
    EXPECT_GT(boundary, 0u);
    EXPECT_NEAR(area, 2 * (0.01 * 0.01 + 0.01 * 0.015 + 0.015 * 0.01), 1e-12);
}

TEST(BoxMesher, IsDeterministic) {
    const auto again = mesh::mesh_box(box_options(0.01, 0.01, 0.015, 0.0025));
    EXPECT_EQ(again.mesh.nodes, small_box().mesh.nodes);
    EXPECT_EQ(again.mesh.tetrahedra, small_box().mesh.tetrahedra);
}

TEST(BoxMesher, RejectsImpossibleRequests) {
    EXPECT_THROW(mesh::mesh_box(box_options(0.01, 0.01, 0.01, 0.02)), InputError);
    EXPECT_THROW(mesh::mesh_box(box_options(0.01, 0.01, 0.01, 0)), InputError);
    EXPECT_THROW(mesh::mesh_box(box_options(0.01, 0.01, 0.01, 1e-6)), InputError); // ~1e10 tets
    EXPECT_THROW(mesh::mesh_box(box_options(0.01, -0.01, 0.01, 0.002)), InputError);
}
