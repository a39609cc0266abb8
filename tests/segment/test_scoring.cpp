// SPDX-License-Identifier: GPL-3.0-or-later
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

namespace {

using Ids = volume::Volume<std::int32_t>;

/// Sets the box [x0, x1) x [0, ny) x [0, nz) to id.
void fill_x(Ids& v, std::int64_t x0, std::int64_t x1, std::int32_t id) {
    for (std::int64_t z = 0; z < v.dims.nz; ++z)
        for (std::int64_t y = 0; y < v.dims.ny; ++y)
            for (std::int64_t x = x0; x < x1; ++x)
                v(x, y, z) = id;
}

} // namespace

TEST(ObjectScoring, MergedAndMissedObjectsByHand) {
    // 1 mm voxels, 4x4 cross-section: truth objects of 4, 4 and 1 slabs (64, 64, 16 voxels).
    const std::array<double, 3> mm{1e-3, 1e-3, 1e-3};
    Ids truth({12, 4, 4}, mm, 0), seg({12, 4, 4}, mm, 0);
    fill_x(truth, 0, 4, 1);
    fill_x(truth, 5, 9, 2);
    fill_x(truth, 10, 11, 3);
    // The segmentation merges 1 and 2 over [0, 9) (144 voxels) and misses 3.
    fill_x(seg, 0, 9, 4);
    const auto s = segment::score_objects(truth, seg, 2e-3);
    EXPECT_EQ(s.truth_count, 3u);
    EXPECT_EQ(s.segmented_count, 1u);
    ASSERT_EQ(s.matches.size(), 3u);
    EXPECT_EQ(s.matches[0].segmented_id, 4);
    EXPECT_DOUBLE_EQ(s.matches[0].dice, 2.0 * 64 / (64 + 144));
    EXPECT_DOUBLE_EQ(s.matches[1].dice, 2.0 * 64 / (64 + 144));
    EXPECT_EQ(s.matches[2].segmented_id, 0);
    EXPECT_DOUBLE_EQ(s.matches[2].dice, 0.0);
    EXPECT_DOUBLE_EQ(s.matched_dice_mean, 2 * (2.0 * 64 / 208) / 3);
    // Equivalent diameters: 64 mm^3 -> 4.96 mm, 16 mm^3 -> 3.13 mm, 144 mm^3 -> 6.50 mm; in
    // 2 mm classes the truth has 16/144 of its volume in [2, 4), 128/144 in [4, 6), the
    // segmentation all of it in [6, 8).
    ASSERT_EQ(s.truth_grading.volume_fraction.size(), 4u);
    ASSERT_EQ(s.segmented_grading.volume_fraction.size(), 4u);
    EXPECT_NEAR(s.truth_grading.volume_fraction[1], 16.0 / 144, 1e-12);
    EXPECT_NEAR(s.truth_grading.volume_fraction[2], 128.0 / 144, 1e-12);
    EXPECT_NEAR(s.segmented_grading.volume_fraction[3], 1.0, 1e-12);
    EXPECT_NEAR(s.grading_max_error, 1.0, 1e-12);
    // Objects below 4 mm are left out on both sides: object 3 is no miss any more.
    const auto big = segment::score_objects(truth, seg, 2e-3, 4e-3);
    EXPECT_EQ(big.truth_count, 2u);
    EXPECT_EQ(big.matches.size(), 2u);
    // Against itself: everything matches.
    const auto same = segment::score_objects(truth, truth, 2e-3);
    EXPECT_EQ(same.segmented_count, 3u);
    EXPECT_DOUBLE_EQ(same.matched_dice_mean, 1.0);
    EXPECT_DOUBLE_EQ(same.grading_max_error, 0.0);
    EXPECT_THROW(segment::score_objects(truth, Ids({11, 4, 4}, mm, 0), 2e-3), InputError);
}
