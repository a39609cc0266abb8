// SPDX-License-Identifier: GPL-3.0-or-later
// The O(1) standard-deviation filter against the window loop, analytic values and exactness.
#include "segment/local_std.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>
#include <random>

using namespace tomodem;
using segment::BoxWindow;

namespace {

volume::Volume<std::uint16_t> random_volume(volume::Dims d, std::uint32_t seed, int max = 65535) {
    volume::Volume<std::uint16_t> v(d, {1, 1, 1});
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> level(0, max);
    for (auto& x : v.values)
        x = static_cast<std::uint16_t>(level(rng));
    return v;
}

volume::Volume<std::uint8_t> random_support(volume::Dims d, std::uint32_t seed) {
    volume::Volume<std::uint8_t> m(d, {1, 1, 1});
    std::mt19937 rng(seed);
    for (auto& x : m.values)
        x = rng() % 4 != 0;
    return m;
}

void expect_identical(const volume::Volume<float>& a, const volume::Volume<float>& b) {
    ASSERT_EQ(a.dims, b.dims);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        differ += a.values[i] != b.values[i];
    EXPECT_EQ(differ, 0u);
}

} // namespace

// Both sums are exact integers, so the fast filter and the loop agree to the last bit, in the
// double regime (windows up to 11^3), the int64 regime, clipped and anisotropic windows.
TEST(LocalStd, MatchesTheWindowLoopBitForBit) {
    const volume::Dims d{23, 17, 11};
    const auto gray = random_volume(d, 1);
    const auto support = random_support(d, 2);
    for (const BoxWindow& w : {BoxWindow{0, 0, 0}, BoxWindow{1, 1, 1}, BoxWindow{2, 1, 3},
                               BoxWindow{6, 6, 6}, BoxWindow{30, 2, 1}}) {
        SCOPED_TRACE(testing::Message() << w.rx << "," << w.ry << "," << w.rz);
        expect_identical(segment::local_std(gray, w), segment::local_std_naive(gray, w));
        expect_identical(segment::local_std(gray, w, &support),
                         segment::local_std_naive(gray, w, &support));
    }
}

TEST(LocalStd, TwoLevelWindowHasTheAnalyticValue) {
    // Along x: 0, 65535, 0, 65535, ...; a 5-voxel window holds 2 or 3 of the high level, so its
    // std is 65535 sqrt(k (5 - k)) / 5 with k = 2 or 3: 65535 sqrt(6) / 5 either way.
    volume::Volume<std::uint16_t> v({40, 3, 3}, {1, 1, 1});
    for (std::int64_t z = 0; z < 3; ++z)
        for (std::int64_t y = 0; y < 3; ++y)
            for (std::int64_t x = 0; x < 40; ++x)
                v(x, y, z) = x % 2 ? 65535 : 0;
    const auto s = segment::local_std(v, {2, 0, 0});
    const double expected = 65535 * std::sqrt(6.0) / 5;
    for (std::int64_t x = 2; x < 38; ++x)
        EXPECT_NEAR(s(x, 1, 1), expected, expected * 1e-7) << x;
}

TEST(LocalStd, SmallVariationOnAHighLevelIsExact) {
    // 65534 and 65535 alternate: the std of 5 voxels with 2 or 3 of either is sqrt(6)/5. A float
    // or summed-area-table formulation loses this to cancellation; exact sums do not.
    volume::Volume<std::uint16_t> v({64, 64, 64}, {1, 1, 1});
    for (std::size_t i = 0; i < v.size(); ++i)
        v.values[i] = static_cast<std::uint16_t>(65534 + (i % 2));
    const auto s = segment::local_std(v, {2, 0, 0});
    for (std::int64_t x = 2; x < 62; ++x)
        EXPECT_FLOAT_EQ(s(x, 30, 30), static_cast<float>(std::sqrt(6.0) / 5));
}

TEST(LocalStd, ConstantVolumeAndEmptySupportGiveZero) {
    volume::Volume<std::uint16_t> v({9, 8, 7}, {1, 1, 1}, 40000);
    for (float x : segment::local_std(v, BoxWindow::cubic(2)).values)
        EXPECT_EQ(x, 0.0f);
    volume::Volume<std::uint8_t> none(v.dims, {1, 1, 1}, 0);
    for (float x : segment::local_std(random_volume(v.dims, 3), BoxWindow::cubic(1), &none).values)
        EXPECT_EQ(x, 0.0f);
}

TEST(LocalStd, SupportExcludesOutliers) {
    // A uniform region with one dark voxel: masked out, it leaves the std at 0.
    volume::Volume<std::uint16_t> v({15, 15, 15}, {1, 1, 1}, 30000);
    v(7, 7, 7) = 100;
    volume::Volume<std::uint8_t> support(v.dims, {1, 1, 1}, 1);
    support(7, 7, 7) = 0;
    const auto masked = segment::local_std(v, BoxWindow::cubic(2), &support);
    const auto plain = segment::local_std(v, BoxWindow::cubic(2));
    EXPECT_EQ(masked(8, 7, 7), 0.0f);
    EXPECT_GT(plain(8, 7, 7), 1000.0f);
}

TEST(LocalStd, WindowLargerThanTheVolumeIsTheGlobalStd) {
    const auto v = random_volume({6, 5, 4}, 4);
    double s1 = 0, s2 = 0;
    for (auto x : v.values) {
        s1 += x;
        s2 += static_cast<double>(x) * x;
    }
    const double n = static_cast<double>(v.size());
    const double global = std::sqrt(s2 / n - (s1 / n) * (s1 / n));
    for (float x : segment::local_std(v, BoxWindow::cubic(50)).values)
        EXPECT_NEAR(x, global, 1e-3);
}

TEST(LocalStd, ResultDoesNotDependOnTheThreadCount) {
    const auto v = random_volume({31, 29, 37}, 5);
    const int before = omp_get_max_threads();
    omp_set_num_threads(1);
    const auto one = segment::local_std(v, BoxWindow::cubic(3));
    omp_set_num_threads(std::max(2, before));
    const auto many = segment::local_std(v, BoxWindow::cubic(3));
    omp_set_num_threads(before);
    expect_identical(one, many);
}

TEST(LocalStd, RejectsBadArguments) {
    const auto v = random_volume({4, 4, 4}, 6);
    EXPECT_THROW(segment::local_std(v, {-1, 0, 0}), std::invalid_argument);
    volume::Volume<std::uint8_t> wrong({3, 4, 4}, {1, 1, 1}, 1);
    EXPECT_THROW(segment::local_std(v, {1, 1, 1}, &wrong), std::invalid_argument);
}
