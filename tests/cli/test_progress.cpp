// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli/progress.hpp"

#include <gtest/gtest.h>

using namespace tomodem::cli;

TEST(Progress, DurationsReadNaturally) {
    EXPECT_EQ(format_duration(12.34), "12.3 s");
    EXPECT_EQ(format_duration(185), "3 min 05 s");
    EXPECT_EQ(format_duration(3720), "1 h 02 min");
}
