// SPDX-License-Identifier: GPL-3.0-or-later
// Background removal: air connected to the sides, slice by slice or on the volume.
#include "segment/background.hpp"

#include <gtest/gtest.h>

using namespace tomodem;

namespace {

constexpr int air = 3000, material = 27000, threshold = 15000;

/// A 40x40x10 scan: a disk of material (radius 15) in air, with dark regions carved into it.
volume::Volume<std::uint16_t> disk_scan() {
    volume::Volume<std::uint16_t> g({40, 40, 10}, {1e-3, 1e-3, 1e-3}, air);
    for (std::int64_t z = 0; z < 10; ++z)
        for (std::int64_t y = 0; y < 40; ++y)
            for (std::int64_t x = 0; x < 40; ++x)
                if ((x - 19.5) * (x - 19.5) + (y - 19.5) * (y - 19.5) <= 15 * 15)
                    g(x, y, z) = material;
    // A pore in slices 0..2, cut by the first slice.
    for (std::int64_t z = 0; z < 3; ++z)
        for (std::int64_t y = 18; y < 22; ++y)
            for (std::int64_t x = 18; x < 22; ++x)
                g(x, y, z) = air;
    // A cavity in slices 6..7 that opens to the outside through a channel in slice 7 only.
    for (std::int64_t z = 6; z < 8; ++z)
        for (std::int64_t y = 10; y < 14; ++y)
            for (std::int64_t x = 10; x < 14; ++x)
                g(x, y, z) = air;
    for (std::int64_t x = 0; x < 12; ++x)
        g(x, 12, 7) = air;
    return g;
}

} // namespace

TEST(Background, SideConnectedAirIsRemovedSliceBySlice) {
    const auto g = disk_scan();
    const auto s = segment::specimen_mask(g, threshold, segment::BackgroundMode::slice);
    EXPECT_EQ(s(0, 0, 0), 0);   // air in a corner
    EXPECT_EQ(s(19, 19, 5), 1); // material
    EXPECT_EQ(s(19, 19, 0), 1); // the pore cut by the first slice stays in the specimen
    EXPECT_EQ(s(11, 11, 6), 1); // enclosed within slice 6
    EXPECT_EQ(s(11, 11, 7), 0); // open to the side within slice 7
    EXPECT_NEAR(segment::side_coverage(s), 0.0, 1e-12);
}

TEST(Background, OnTheVolumeAirConnectedThroughAnySliceIsRemoved) {
    const auto g = disk_scan();
    const auto s = segment::specimen_mask(g, threshold, segment::BackgroundMode::volume);
    EXPECT_EQ(s(19, 19, 0), 1); // the pore cut by the first slice: slices are not sides
    EXPECT_EQ(s(11, 11, 6), 0); // reaches the side through slice 7
    EXPECT_EQ(s(11, 11, 7), 0);
}

TEST(Background, SpecimenCoveringTheSides) {
    volume::Volume<std::uint16_t> g({20, 20, 4}, {1, 1, 1}, material);
    const auto s = segment::specimen_mask(g, threshold, segment::BackgroundMode::volume);
    EXPECT_DOUBLE_EQ(segment::side_coverage(s), 1.0);
}
