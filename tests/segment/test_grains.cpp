// SPDX-License-Identifier: GPL-3.0-or-later
// Touching grains split by the watershed of the distance map, and object measures.
#include "core/constants.hpp"
#include "segment/components.hpp"
#include "segment/distance.hpp"
#include "segment/grains.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>
#include <random>
#include <set>

using namespace tomodem;
using Mask = volume::Volume<std::uint8_t>;

namespace {

/// Sets the voxels whose centre lies in the ellipsoid of semi-axes (a, b, c) voxels at centre.
void add_ellipsoid(Mask& m, double cx, double cy, double cz, double a, double b, double c) {
    const auto& d = m.dims;
    for (std::int64_t z = 0; z < d.nz; ++z)
        for (std::int64_t y = 0; y < d.ny; ++y)
            for (std::int64_t x = 0; x < d.nx; ++x) {
                const double u = (x - cx) / a, v = (y - cy) / b, w = (z - cz) / c;
                if (u * u + v * v + w * w <= 1)
                    m(x, y, z) = 1;
            }
}

/// Two balls of radius 8 voxels (2 mm at 0.25 mm), centres 14 voxels apart: one connected
/// component with a neck of radius sqrt(8^2 - 7^2) ~ 3.9 voxels, so the smaller hill rises
/// about 4 voxels (1 mm) above the saddle.
Mask two_touching_balls() {
    Mask m({40, 24, 24}, {0.25e-3, 0.25e-3, 0.25e-3}, 0);
    add_ellipsoid(m, 12, 12, 12, 8, 8, 8);
    add_ellipsoid(m, 26, 12, 12, 8, 8, 8);
    return m;
}

} // namespace

TEST(DistanceToUnset, MatchesBruteForceWithAnisotropicVoxels) {
    Mask set({17, 12, 8}, {1e-3, 1.5e-3, 2.5e-3}, 1);
    std::mt19937 rng(5);
    for (auto& v : set.values)
        v = rng() % 25 != 0;
    const auto& d = set.dims;
    const auto dist = segment::distance_to_unset(set);
    for (std::int64_t z = 0; z < d.nz; ++z)
        for (std::int64_t y = 0; y < d.ny; ++y)
            for (std::int64_t x = 0; x < d.nx; ++x) {
                double best = INFINITY;
                for (std::int64_t k = 0; k < d.nz; ++k)
                    for (std::int64_t j = 0; j < d.ny; ++j)
                        for (std::int64_t i = 0; i < d.nx; ++i)
                            if (!set(i, j, k)) {
                                const double dx = 1e-3 * double(x - i), dy = 1.5e-3 * double(y - j),
                                             dz = 2.5e-3 * double(z - k);
                                best = std::min(best, dx * dx + dy * dy + dz * dz);
                            }
                ASSERT_NEAR(dist(x, y, z), std::sqrt(best), 1e-6 * std::sqrt(best))
                    << x << " " << y << " " << z;
            }
    // Nothing unset: no distance is finite.
    const Mask full({4, 4, 4}, {1, 1, 1}, 1);
    for (float v : segment::distance_to_unset(full).values)
        EXPECT_TRUE(std::isinf(v));
}

TEST(Grains, TwoTouchingBallsAreTwoGrainsUnlessHExceedsTheirDynamic) {
    const Mask m = two_touching_balls();
    ASSERT_EQ(segment::Components(m).count(), 1u);
    const auto ids = segment::separate_grains(m, 0.5e-3);
    std::set<std::int32_t> seen;
    for (std::size_t i = 0; i < m.size(); ++i) {
        ASSERT_EQ(ids.values[i] != 0, m.values[i] != 0) << i; // every mask voxel, nothing else
        if (ids.values[i])
            seen.insert(ids.values[i]);
    }
    EXPECT_EQ(seen, (std::set<std::int32_t>{1, 2}));
    // Each ball's centre in its own grain, and the split at the neck (x = 19 between 12 and 26).
    EXPECT_EQ(ids(12, 12, 12), 1);
    EXPECT_EQ(ids(26, 12, 12), 2);
    for (std::int64_t x = 4; x <= 18; ++x)
        EXPECT_EQ(ids(x, 12, 12), 1) << x;
    for (std::int64_t x = 20; x <= 34; ++x)
        EXPECT_EQ(ids(x, 12, 12), 2) << x;
    // A dynamic of ~1 mm does not seed a grain when 1.5 mm is asked.
    for (auto id : segment::separate_grains(m, 1.5e-3).values)
        EXPECT_LE(id, 1);
}

TEST(Grains, AnElongatedRoughGrainStaysOne) {
    // Aspect 3 ellipsoid with a voxel of roughness: many small maxima along its ridge.
    Mask m({48, 24, 24}, {0.25e-3, 0.25e-3, 0.25e-3}, 0);
    add_ellipsoid(m, 24, 12, 12, 18, 6, 6);
    std::mt19937 rng(7);
    const Mask smooth = m;
    for (std::int64_t z = 1; z < 23; ++z)
        for (std::int64_t y = 1; y < 23; ++y)
            for (std::int64_t x = 1; x < 47; ++x)
                if (smooth(x, y, z) &&
                    (!smooth(x - 1, y, z) || !smooth(x, y - 1, z) || !smooth(x, y, z + 1)) &&
                    rng() % 3 == 0)
                    m(x, y, z) = 0;
    ASSERT_EQ(segment::Components(m).count(), 1u);
    for (auto id : segment::separate_grains(m, 0.5e-3).values)
        EXPECT_LE(id, 1);
}

// The components are split one by one, but the ids follow the markers in the scan, as one
// flood over the whole mask numbers them: ball A starts first in the scan (z = 1), ball B's
// marker (its centre, z = 6) comes before A's (z = 9).
TEST(Grains, AreNumberedByTheirMarkersInTheScanWhicheverComponentStartsFirst) {
    Mask m({40, 24, 20}, {0.25e-3, 0.25e-3, 0.25e-3}, 0);
    add_ellipsoid(m, 10, 12, 9, 8, 8, 8); // A
    add_ellipsoid(m, 30, 12, 6, 3, 3, 3); // B
    const auto ids = segment::separate_grains(m, 0.5e-3);
    EXPECT_EQ(ids(30, 12, 6), 1);
    EXPECT_EQ(ids(10, 12, 9), 2);
}

TEST(Grains, SameIdsWhateverTheThreadCount) {
    Mask m({40, 40, 30}, {0.25e-3, 0.25e-3, 0.3e-3}, 0);
    std::mt19937 rng(11);
    for (int k = 0; k < 14; ++k)
        add_ellipsoid(m, rng() % 40, rng() % 40, rng() % 30, 3 + rng() % 6, 3 + rng() % 6,
                      3 + rng() % 5);
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const auto one = segment::separate_grains(m, 0.5e-3);
    omp_set_num_threads(4);
    const auto four = segment::separate_grains(m, 0.5e-3);
    omp_set_num_threads(threads);
    EXPECT_EQ(one.values, four.values);
}

TEST(ObjectMeasures, VolumeDiameterAndSphericityOfABallAndAnEllipsoid) {
    volume::Volume<std::int32_t> ids({64, 40, 40}, {0.25e-3, 0.25e-3, 0.25e-3}, 0);
    Mask ball(ids.dims, ids.voxel_size_m, 0), rod(ids.dims, ids.voxel_size_m, 0);
    add_ellipsoid(ball, 20, 20, 20, 12, 12, 12);
    add_ellipsoid(rod, 48, 20, 20, 12, 4, 4); // aspect 3: Wadell's sphericity 0.846
    for (std::size_t i = 0; i < ids.size(); ++i)
        ids.values[i] = ball.values[i] ? 1 : rod.values[i] ? 3 : 0;
    const auto m = segment::measure_objects(ids);
    ASSERT_EQ(m.size(), 3u);
    EXPECT_EQ(m[1].voxels, 0u); // id 2 is absent
    const double r = 12 * 0.25e-3;
    EXPECT_NEAR(m[0].volume_m3, 4.0 / 3.0 * pi * r * r * r, 0.02 * 4.0 / 3.0 * pi * r * r * r);
    EXPECT_NEAR(m[0].equivalent_diameter_m, 2 * r, 0.01 * 2 * r);
    EXPECT_NEAR(m[0].sphericity, 1.0, 0.05);
    // Its faces are mostly normal to y and z, so the isotropic 2/3 underestimates its surface:
    // 0.91 for 0.846, still well below the ball.
    EXPECT_NEAR(m[2].sphericity, 0.846, 0.08);
    EXPECT_LT(m[2].sphericity, m[0].sphericity - 0.05);
}

TEST(Grains, SplintersBelowTheMinimumSizeJoinTheirLargestNeighbour) {
    // A ball of radius 9 voxels with a knob of radius 4 (2 mm across) on its side.
    Mask m({40, 24, 24}, {0.25e-3, 0.25e-3, 0.25e-3}, 0);
    add_ellipsoid(m, 14, 12, 12, 9, 9, 9);
    add_ellipsoid(m, 26, 12, 12, 4, 4, 4);
    const auto split = segment::separate_grains(m, 0.25e-3);
    EXPECT_EQ(split(14, 12, 12), 1);
    EXPECT_EQ(split(26, 12, 12), 2);
    const auto merged = segment::separate_grains(m, 0.25e-3, 2.5e-3);
    for (std::size_t i = 0; i < m.size(); ++i)
        ASSERT_EQ(merged.values[i], m.values[i] ? 1 : 0) << i;
}

TEST(Grains, AnEmptyMaskHasNoGrains) {
    const volume::Volume<std::uint8_t> none({12, 10, 8}, {1e-3, 1e-3, 1e-3}, 0);
    const auto ids = segment::separate_grains(none, 0.25e-3, 1e-3);
    EXPECT_EQ(ids.dims, none.dims);
    EXPECT_TRUE(std::all_of(ids.values.begin(), ids.values.end(), [](auto id) { return id == 0; }));
}
