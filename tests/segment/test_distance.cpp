// SPDX-License-Identifier: GPL-3.0-or-later
// The Euclidean dilation against brute force.
#include "segment/distance.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace tomodem;

TEST(WithinDistance, MatchesBruteForceWithAnisotropicVoxels) {
    volume::Volume<std::uint8_t> set({19, 14, 9}, {1e-3, 1.5e-3, 2.5e-3}, 0);
    std::mt19937 rng(3);
    for (auto& v : set.values)
        v = rng() % 60 == 0;
    const double wy = 1.5, wz = 2.5;
    const auto& d = set.dims;
    for (double radius : {0.0, 1.0, 2.0 * std::sqrt(2.0), 3.7}) {
        const auto near = segment::within_distance(set, radius);
        for (std::int64_t z = 0; z < d.nz; ++z)
            for (std::int64_t y = 0; y < d.ny; ++y)
                for (std::int64_t x = 0; x < d.nx; ++x) {
                    double best = INFINITY;
                    for (std::int64_t k = 0; k < d.nz; ++k)
                        for (std::int64_t j = 0; j < d.ny; ++j)
                            for (std::int64_t i = 0; i < d.nx; ++i)
                                if (set(i, j, k)) {
                                    const double dx = double(x - i), dy = wy * double(y - j),
                                                 dz = wz * double(z - k);
                                    best = std::min(best, dx * dx + dy * dy + dz * dz);
                                }
                    ASSERT_EQ(near(x, y, z) != 0, best <= radius * radius * (1 + 1e-9))
                        << radius << ": " << x << " " << y << " " << z;
                }
    }
}

TEST(WithinDistance, EmptySetStaysEmptyAndABallComesOut) {
    volume::Volume<std::uint8_t> none({5, 5, 5}, {1, 1, 1}, 0);
    for (auto v : segment::within_distance(none, 10).values)
        EXPECT_EQ(v, 0);
    volume::Volume<std::uint8_t> one({21, 21, 21}, {1, 1, 1}, 0);
    one(10, 10, 10) = 1;
    std::size_t voxels = 0;
    for (auto v : segment::within_distance(one, std::sqrt(8.0)).values)
        voxels += v;
    // Offsets with i^2 + j^2 + k^2 <= 8: 1 + 6 + 12 + 8 + 6 + 24 + 24 + 12 = 93.
    EXPECT_EQ(voxels, 93u);
}
