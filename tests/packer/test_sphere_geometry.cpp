// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/constants.hpp"
#include "packer/sphere_geometry.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace tomodem;
using namespace tomodem::packer;

TEST(TangentSpheres, FourEqualTouchingSpheresHoldTheTetrahedralHoleSphere) {
    // Spheres of radius 1 on a regular tetrahedron of edge 2: the hole sphere has radius
    // circumradius - 1 = 2 sqrt(6) / 4 - 1.
    const double s = 1 / std::sqrt(2.0);
    const std::array<Constraint, 4> con = {
        Constraint::sphere({s, s, s}, 1), Constraint::sphere({s, -s, -s}, 1),
        Constraint::sphere({-s, s, -s}, 1), Constraint::sphere({-s, -s, s}, 1)};
    std::array<TangentSphere, 2> sol;
    ASSERT_GE(tangent_spheres(con, sol), 1);
    EXPECT_NEAR(sol[0].radius, std::sqrt(6.0) / 2 - 1, 1e-12);
    for (double x : sol[0].centre)
        EXPECT_NEAR(x, 0, 1e-12);
}

TEST(TangentSpheres, RecoversRandomTangentConfigurations) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1), radius(0.2, 2);
    int recovered = 0, trials = 0;
    for (int t = 0; t < 500; ++t) {
        const Vec3 c = {10 * u(rng), 10 * u(rng), 10 * u(rng)}; // far from the origin on purpose
        const double r = radius(rng);
        std::array<Constraint, 4> con;
        for (auto& k : con) {
            Vec3 n = {u(rng), u(rng), u(rng)};
            const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            const double ri = radius(rng);
            k = Constraint::sphere({c[0] + (r + ri) * n[0] / l, c[1] + (r + ri) * n[1] / l,
                                    c[2] + (r + ri) * n[2] / l},
                                   ri);
        }
        std::array<TangentSphere, 2> sol;
        const int n = tangent_spheres(con, sol);
        ++trials;
        for (int i = 0; i < n; ++i) {
            // Every solution is tangent to the four spheres...
            for (const auto& k : con)
                EXPECT_NEAR(distance(sol[i].centre, k.point), sol[i].radius + k.value,
                            1e-8 * (1 + r));
            // ...and one of them is the sphere we started from.
            if (std::abs(sol[i].radius - r) < 1e-8 && distance(sol[i].centre, c) < 1e-8)
                ++recovered;
        }
    }
    EXPECT_GE(recovered, trials * 99 / 100); // near-coplanar draws may be ill-conditioned
}

TEST(TangentSpheres, MixesSpheresAndBoxPlanes) {
    // The corner x, y, z >= 0 and a unit sphere at (3, 3, 3): a sphere of radius r centred at
    // (r, r, r) touches it when sqrt(3) (3 - r) = r + 1.
    const std::array<Constraint, 4> con = {
        Constraint::plane({1, 0, 0}, 0), Constraint::plane({0, 1, 0}, 0),
        Constraint::plane({0, 0, 1}, 0), Constraint::sphere({3, 3, 3}, 1)};
    std::array<TangentSphere, 2> sol;
    ASSERT_GE(tangent_spheres(con, sol), 1);
    const double r = (3 * std::sqrt(3.0) - 1) / (std::sqrt(3.0) + 1);
    EXPECT_NEAR(sol[0].radius, r, 1e-12);
    for (double x : sol[0].centre)
        EXPECT_NEAR(x, r, 1e-12);
    // A plane given as n.x = offset with n pointing inwards: the face x = 5 of a box x <= 5.
    const std::array<Constraint, 4> far = {
        Constraint::plane({-1, 0, 0}, -5), Constraint::sphere({3, 0, 0}, 1),
        Constraint::sphere({3, 2, 0}, 1), Constraint::sphere({3, 1, 2}, 1)};
    ASSERT_GE(tangent_spheres(far, sol), 1);
    for (int i = 0; i < 1; ++i)
        EXPECT_NEAR(5 - sol[i].centre[0], sol[i].radius, 1e-12);
}

TEST(TangentSpheres, DegenerateConstraintsGiveNoSolution) {
    std::array<TangentSphere, 2> sol;
    // Four coplanar centres, and four planes.
    EXPECT_EQ(tangent_spheres({Constraint::sphere({0, 0, 0}, 1), Constraint::sphere({2, 0, 0}, 1),
                               Constraint::sphere({0, 2, 0}, 1), Constraint::sphere({2, 2, 0}, 1)},
                              sol),
              0);
    EXPECT_EQ(tangent_spheres({Constraint::plane({1, 0, 0}, 0), Constraint::plane({0, 1, 0}, 0),
                               Constraint::plane({0, 0, 1}, 0), Constraint::plane({-1, 0, 0}, -1)},
                              sol),
              0);
}

TEST(SolidAngle, OctantAndRegularTetrahedron) {
    EXPECT_NEAR(solid_angle({0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}), pi / 2, 1e-14);
    const double s = std::sqrt(2.0);
    // At a vertex of a regular tetrahedron: arccos(23 / 27) = 0.5513 sr.
    EXPECT_NEAR(solid_angle({s, s, s}, {s, -s, -s}, {-s, s, -s}, {-s, -s, s}),
                std::acos(23.0 / 27.0), 1e-12);
}

TEST(VoidVolume, SubtractsTheSectorsInsideTheTetrahedron) {
    const std::array<Vec3, 4> corner = {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
    EXPECT_NEAR(tetrahedron_void_volume(corner, {0, 0, 0, 0}), 1.0 / 6, 1e-15);
    // A sphere of radius 0.1 at the right-angled corner puts an eighth of itself inside.
    EXPECT_NEAR(tetrahedron_void_volume(corner, {0.1, 0, 0, 0}), 1.0 / 6 - sphere_volume(0.1) / 8,
                1e-15);
}

TEST(LensVolume, AnalyticCases) {
    EXPECT_EQ(lens_volume(1, 1, 2.5), 0.0);
    EXPECT_NEAR(lens_volume(1, 1, 1), 5 * pi / 12, 1e-14); // pi (4r + d)(2r - d)^2 / 12
    EXPECT_NEAR(lens_volume(3, 1, 0.5), sphere_volume(1), 1e-14);
    // Continuous at both limits.
    EXPECT_NEAR(lens_volume(1, 1, 2 - 1e-9), 0, 1e-12);
    EXPECT_NEAR(lens_volume(3, 1, 2 + 1e-9), sphere_volume(1), 1e-6);
}
