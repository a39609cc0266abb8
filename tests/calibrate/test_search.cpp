// SPDX-License-Identifier: GPL-3.0-or-later
// The bounded search steps 4 and the ITZ step share (calibrate/search.hpp), on measures given as
// functions: it matches a smooth one, rising or falling, and ends with the reason when it cannot,
// a jump across the target among them, in a few runs rather than at the cap.
#include "calibrate/search.hpp"

#include <cmath>
#include <gtest/gtest.h>

namespace tomodem::calibrate {
namespace {

TEST(StalledSearch, NeedsThreeCloseValuesOnOneSide) {
    EXPECT_FALSE(stalled_on_one_side({90, 90.5}, 100, 0.02));
    EXPECT_TRUE(stalled_on_one_side({70, 90, 90.5, 91}, 100, 0.02));
    EXPECT_TRUE(stalled_on_one_side({110, 110.5, 111}, 100, 0.02));
    // Close but on both sides: the target lies between them, the search goes on.
    EXPECT_FALSE(stalled_on_one_side({99.5, 100.5, 100.2}, 100, 0.02));
    // On one side but still moving: the parameter still acts.
    EXPECT_FALSE(stalled_on_one_side({80, 85, 90}, 100, 0.02));
    // Only the last three count.
    EXPECT_FALSE(stalled_on_one_side({90, 90.5, 91, 95}, 100, 0.02));
}

using Outcome = BracketedMatch::Outcome;

TEST(BracketedMatch, MatchesASmoothMeasureRisingOrFalling) {
    const auto up =
        bracketed_match([](double x) { return 100 * x * x; }, 1, {0.1, 100}, 620, 0.03, 16);
    ASSERT_EQ(up.outcome, Outcome::matched);
    EXPECT_LE(std::abs(100 * up.x * up.x / 620 - 1), 0.03);
    EXPECT_LE(up.runs.size(), 8u);
    // The match is the run that met the target, whichever TOMS 748 ran last.
    const auto down =
        bracketed_match([](double f) { return 30 / f; }, 1, {1, 100, false, 1.5}, 7, 0.02, 16);
    ASSERT_EQ(down.outcome, Outcome::matched);
    EXPECT_LE(std::abs(30 / down.x / 7 - 1), 0.02);
}

TEST(BracketedMatch, ATargetInsideAJumpEndsAsAJumpWithItsTwoSides) {
    // 180 just below x = 2, 220 just above: no x gives 200 within 3 %.
    auto q = [](double x) { return x < 2 ? 90 * x : 110 * x; };
    const auto r = bracketed_match(q, 1, {0.1, 100}, 200, 0.03, 40);
    ASSERT_EQ(r.outcome, Outcome::jump);
    EXPECT_LT(r.below_x, 2);
    EXPECT_GE(r.above_x, 2);
    EXPECT_LT(r.above_x - r.below_x, 0.01);
    EXPECT_NEAR(r.below_measure, 180, 1);
    EXPECT_NEAR(r.above_measure, 220, 1);
    EXPECT_LT(r.runs.size(), 20u); // ended by the narrow bracket, not by the cap of 40
    // Falling: the side below the target is the larger parameter.
    auto s = [](double f) { return f < 4 ? 120 / f : 100 / f; };
    const auto d = bracketed_match(s, 1.5, {1, 100, false, 1.5}, 27.5, 0.02, 40);
    ASSERT_EQ(d.outcome, Outcome::jump);
    EXPECT_NEAR(d.above_measure, 30, 0.2);
    EXPECT_NEAR(d.below_measure, 25, 0.2);
    EXPECT_LT(d.above_x, 4);
    EXPECT_GE(d.below_x, 4);
}

TEST(BracketedMatch, OutOfRangeStalledAndTooManyRunsSaySo) {
    auto linear = [](double x) { return 100 * x; };
    EXPECT_EQ(bracketed_match(linear, 1, {0.1, 100}, 1e6, 0.03, 40).outcome, Outcome::out_of_reach);
    // The measure stops following the parameter below the target.
    auto saturating = [](double x) { return 100 - 1 / x; };
    EXPECT_EQ(bracketed_match(saturating, 1, {0.1, 1e9}, 150, 0.03, 40).outcome,
              Outcome::out_of_reach);
    const auto capped = bracketed_match(linear, 1, {0.1, 100}, 5000, 0.001, 3);
    EXPECT_EQ(capped.outcome, Outcome::too_many_runs);
    EXPECT_EQ(capped.runs.size(), 3u);
}

} // namespace
} // namespace tomodem::calibrate
