// The exact Euclidean distance transform against brute force.
#include "segment/distance.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace tomodem;

TEST(Distance, MatchesBruteForceWithAnisotropicVoxels) {
    volume::Volume<std::uint8_t> set({19, 14, 9}, {1e-3, 1.5e-3, 2.5e-3}, 0);
    std::mt19937 rng(3);
    for (auto& v : set.values)
        v = rng() % 60 == 0;
    const double cap = 6;
    const auto d2 = segment::squared_distance_to(set, cap);
    const double wy = 1.5, wz = 2.5;
    const auto& d = set.dims;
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
                const float got = d2(x, y, z);
                if (best <= cap * cap)
                    EXPECT_NEAR(got, best, 1e-4 * (1 + best)) << x << " " << y << " " << z;
                else
                    EXPECT_TRUE(std::isinf(got)) << x << " " << y << " " << z;
            }
}

TEST(Distance, EmptySetIsInfinitelyFar) {
    volume::Volume<std::uint8_t> none({5, 5, 5}, {1, 1, 1}, 0);
    for (float v : segment::squared_distance_to(none, 100).values)
        EXPECT_TRUE(std::isinf(v));
}
