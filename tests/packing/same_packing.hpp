// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The round-trip check of the packing tests: every field of two packings equal, to the bit.
#include "packing/packing.hpp"

#include <gtest/gtest.h>
#include <string>

namespace tomodem::test {

inline void expect_same_packing(const packing::Packing& q, const packing::Packing& p,
                                const std::string& what) {
    EXPECT_EQ(q.position, p.position) << what;
    EXPECT_EQ(q.radius, p.radius) << what;
    EXPECT_EQ(q.id, p.id) << what;
    EXPECT_EQ(q.phase, p.phase) << what;
    EXPECT_EQ(q.aggregate_id, p.aggregate_id) << what;
    EXPECT_EQ(q.box.min, p.box.min) << what;
    EXPECT_EQ(q.box.max, p.box.max) << what;
}

} // namespace tomodem::test
