// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibrate/measure.hpp"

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

} // namespace
} // namespace tomodem::calibrate
