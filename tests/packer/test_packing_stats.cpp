// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/constants.hpp"
#include "packer/packing_stats.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace tomodem;

namespace {

packing::Packing two_spheres(double gap) {
    packing::Packing p;
    p.box = {{0, 0, 0}, {4, 2, 2}};
    p.add({1, 1, 1}, 0.5);
    p.add({2 + gap, 1, 1}, 0.5);
    return p;
}

} // namespace

TEST(PackingStats, TwoTouchingSpheres) {
    const auto st = packer::measure_packing(two_spheres(0));
    EXPECT_EQ(st.spheres, 2u);
    EXPECT_NEAR(st.solid_fraction, 2 * sphere_volume(0.5) / 16, 1e-15);
    EXPECT_NEAR(st.max_overlap_m, 0, 1e-15);
    EXPECT_NEAR(st.mean_coordination, 1, 1e-15);
    EXPECT_EQ(st.fabric_pairs, 1u);
    // One direction along x: F = diag(1, 0, 0), |dev F| / tr F = sqrt(6) / 3.
    EXPECT_NEAR(st.fabric[0], 1, 1e-15);
    EXPECT_NEAR(st.fabric_anisotropy, std::sqrt(6.0) / 3, 1e-12);
    EXPECT_NEAR(st.cubic_anisotropy, 1, 1e-12);
    EXPECT_NEAR(st.max_face_crossing_m, -0.5, 1e-15);
}

TEST(PackingStats, OverlapsCrossingsAndFabricRange) {
    auto st = packer::measure_packing(two_spheres(-0.01));
    EXPECT_NEAR(st.max_overlap_m, 0.01, 1e-12);
    EXPECT_NEAR(st.max_overlap_over_rmin, 0.02, 1e-12);
    // Beyond 1.5 (ra + rb) a pair leaves the fabric.
    EXPECT_EQ(packer::measure_packing(two_spheres(0.49)).fabric_pairs, 1u);
    EXPECT_EQ(packer::measure_packing(two_spheres(0.51)).fabric_pairs, 0u);
    auto p = two_spheres(0);
    p.position[0][0] = 0.3;
    EXPECT_NEAR(packer::measure_packing(p).max_face_crossing_m, 0.2, 1e-15);
}

TEST(PackingStats, RandomDirectionsAreIsotropic) {
    packing::Packing p;
    p.box = {{0, 0, 0}, {1, 1, 1}};
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 20000; ++i)
        p.add({u(rng), u(rng), u(rng)}, 0.01);
    const auto st = packer::measure_packing(p, 10, 2);
    EXPECT_GT(st.fabric_pairs, 10000u);
    EXPECT_LT(st.fabric_anisotropy, 0.03);
    EXPECT_LT(std::abs(st.cubic_anisotropy), 0.03);
    // The core probe sees the same mean density as the box.
    EXPECT_NEAR(st.solid_fraction_core / st.solid_fraction, 1, 0.05);
    std::size_t in_bins = 0;
    for (auto c : st.radius_bin_counts)
        in_bins += c;
    EXPECT_EQ(in_bins, 20000u);
}
