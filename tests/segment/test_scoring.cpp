// Dice, fractions and the confusion matrix on volumes small enough to count by hand.
#include "core/error.hpp"
#include "segment/scoring.hpp"

#include <gtest/gtest.h>

using namespace tomodem;

TEST(Scoring, HandCountedCase) {
    volume::Volume<std::uint8_t> truth({10, 1, 1}, {1, 1, 1}), seg = truth;
    truth.values = {0, 1, 1, 1, 1, 2, 2, 2, 3, 3};
    seg.values = {0, 1, 1, 1, 2, 2, 2, 1, 3, 0};
    const auto s = segment::score_segmentation(truth, seg);
    EXPECT_EQ(s.confusion[1][1], 3u);
    EXPECT_EQ(s.confusion[1][2], 1u);
    EXPECT_EQ(s.confusion[2][1], 1u);
    EXPECT_EQ(s.confusion[3][0], 1u);
    EXPECT_DOUBLE_EQ(s.dice[1], 2.0 * 3 / (4 + 4));
    EXPECT_DOUBLE_EQ(s.dice[2], 2.0 * 2 / (3 + 3));
    EXPECT_DOUBLE_EQ(s.dice[3], 2.0 * 1 / (2 + 1));
    EXPECT_DOUBLE_EQ(s.truth_fraction[3], 2.0 / 9);
    EXPECT_DOUBLE_EQ(s.segmented_fraction[3], 1.0 / 8);
    EXPECT_DOUBLE_EQ(s.fraction_error(1), 4.0 / 8 - 4.0 / 9);
}

TEST(Scoring, IdenticalVolumesScorePerfectly) {
    volume::Volume<std::uint8_t> v({3, 3, 3}, {1, 1, 1});
    for (std::size_t i = 0; i < v.size(); ++i)
        v.values[i] = static_cast<std::uint8_t>(i % 4);
    const auto s = segment::score_segmentation(v, v);
    for (int p = 0; p < 4; ++p)
        EXPECT_DOUBLE_EQ(s.dice[static_cast<std::size_t>(p)], 1.0);
    for (int p = 1; p < 4; ++p)
        EXPECT_DOUBLE_EQ(s.fraction_error(p), 0.0);
}

TEST(Scoring, MismatchedOrInvalidVolumesAreInputErrors) {
    volume::Volume<std::uint8_t> a({3, 3, 3}, {1, 1, 1}, 1), b({3, 3, 2}, {1, 1, 1}, 1);
    EXPECT_THROW(segment::score_segmentation(a, b), InputError);
    auto c = a;
    c.values[4] = 7;
    EXPECT_THROW(segment::score_segmentation(a, c), InputError);
}

TEST(Scoring, TheSameVoxelCountsAtOtherVoxelSizesAreRefused) {
    volume::Volume<std::uint8_t> a({3, 3, 3}, {1e-4, 1e-4, 1e-4}, 1);
    for (const std::array<double, 3> other :
         {std::array<double, 3>{2e-4, 1e-4, 1e-4}, {1e-4, 1e-4, 1.01e-4}, {1e-4, 0.99e-4, 1e-4}}) {
        auto b = a;
        b.voxel_size_m = other;
        EXPECT_THROW(segment::score_segmentation(a, b), InputError);
        EXPECT_THROW(segment::score_segmentation(b, a), InputError);
    }
    auto c = a; // a part in ten million: the same size written through another unit
    c.voxel_size_m[2] *= 1 + 1e-7;
    EXPECT_NO_THROW(segment::score_segmentation(a, c));
}
