// SPDX-License-Identifier: GPL-3.0-or-later
// Histograms, the two-peak valley, Otsu's split and quantiles.
#include "core/constants.hpp"
#include "segment/histogram.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace tomodem;
using segment::Histogram;

namespace {

/// Bins 0..n-1 holding sum of w_k N exp(-(x-m_k)^2 / 2 s_k^2) / s_k.
Histogram mixture(std::size_t n, const std::vector<std::array<double, 3>>& parts) {
    Histogram h;
    h.counts.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        double v = 0;
        for (const auto& [w, m, s] : parts)
            v += w * 1e6 * std::exp(-0.5 * (i - m) * (i - m) / (s * s)) / s;
        h.counts[i] = static_cast<std::uint64_t>(std::lround(v));
    }
    return h;
}

} // namespace

TEST(TwoPeaks, ValleyLiesBetweenTwoGaussiansAtTheirMinimum) {
    // Equal widths and weights: the density minimum is midway, at 150.
    const auto h = mixture(256, {{1, 100, 12}, {1, 200, 12}});
    const auto p = segment::find_two_peaks(h);
    ASSERT_TRUE(p.found) << p.failure;
    EXPECT_NEAR(h.bin_centre(p.low_peak), 100.5, 2);
    EXPECT_NEAR(h.bin_centre(p.high_peak), 200.5, 2);
    EXPECT_NEAR(h.bin_centre(p.valley), 150.5, 2);
}

TEST(TwoPeaks, UnequalPeaksMoveTheValleyTowardTheSmallerOne) {
    const auto h = mixture(256, {{0.3, 60, 8}, {1, 160, 30}});
    const auto p = segment::find_two_peaks(h);
    ASSERT_TRUE(p.found) << p.failure;
    EXPECT_LT(h.bin_centre(p.valley), 110);
    EXPECT_GT(h.bin_centre(p.valley), 70);
}

TEST(TwoPeaks, NoiseIsSmoothedAway) {
    auto h = mixture(256, {{1, 70, 10}, {1, 180, 15}});
    for (std::size_t i = 0; i < h.bins(); i += 2)
        h.counts[i] += 3000; // jagged: many spurious maxima
    const auto p = segment::find_two_peaks(h);
    ASSERT_TRUE(p.found) << p.failure;
    EXPECT_GT(p.smoothing_passes, 1);
    EXPECT_NEAR(h.bin_centre(p.valley), 125, 15);
}

TEST(TwoPeaks, OnePeakIsAFailureNotAGuess) {
    const auto p = segment::find_two_peaks(mixture(256, {{1, 128, 20}}));
    EXPECT_FALSE(p.found);
    EXPECT_NE(p.failure.find("single peak"), std::string::npos) << p.failure;
    Histogram empty;
    empty.counts.assign(10, 0);
    EXPECT_FALSE(segment::find_two_peaks(empty).found);
}

TEST(TwoPeaks, ATailBumpIsNotASecondPeak) {
    const auto p = segment::find_two_peaks(mixture(256, {{1, 80, 15}, {0.002, 220, 3}}));
    EXPECT_FALSE(p.found);
    EXPECT_NE(p.failure.find("less than 1 %"), std::string::npos) << p.failure;
}

TEST(Otsu, SplitsTwoClassesAndMeasuresHowWell) {
    const auto two = segment::otsu_split(mixture(256, {{1, 50, 8}, {1, 200, 8}}));
    EXPECT_GT(two.last_low_bin, 70u);
    EXPECT_LT(two.last_low_bin, 180u);
    EXPECT_GT(two.effectiveness, 0.95);
    // One Gaussian: eta = 2/pi whatever its width.
    const auto one = segment::otsu_split(mixture(512, {{1, 256, 30}}));
    EXPECT_NEAR(one.effectiveness, 2 / pi, 0.01);
    Histogram single;
    single.counts = {0, 5, 0};
    EXPECT_THROW(segment::otsu_split(single), std::invalid_argument);
}

TEST(HistogramOf, GrayLevelsInsideAMask) {
    volume::Volume<std::uint16_t> g({4, 1, 1}, {1, 1, 1});
    g.values = {7, 7, 65535, 9};
    volume::Volume<std::uint8_t> m({4, 1, 1}, {1, 1, 1});
    m.values = {1, 0, 1, 1};
    const auto h = segment::gray_histogram(g, &m);
    EXPECT_EQ(h.counts.size(), 65536u);
    EXPECT_EQ(h.counts[7], 1u);
    EXPECT_EQ(h.counts[9], 1u);
    EXPECT_EQ(h.counts[65535], 1u);
    EXPECT_EQ(h.total(), 3u);
    EXPECT_DOUBLE_EQ(segment::quantile(h, 0.5), 10.0); // the upper edge of the bin of 9
}

TEST(HistogramOf, ValuesOutsideTheRangeAreCountedApart) {
    volume::Volume<float> v({5, 1, 1}, {1, 1, 1});
    v.values = {-1, 0, 0.5f, 0.99f, 3};
    const auto h = segment::value_histogram(v, nullptr, 0, 1, 2);
    EXPECT_EQ(h.below, 1u);
    EXPECT_EQ(h.above, 1u);
    EXPECT_EQ(h.counts[0], 1u);
    EXPECT_EQ(h.counts[1], 2u);
    EXPECT_THROW(segment::value_histogram(v, nullptr, 1, 1, 2), std::invalid_argument);
}
