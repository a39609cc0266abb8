// SPDX-License-Identifier: GPL-3.0-or-later
// Face-connected components against a flood fill, and their bookkeeping.
#include "segment/components.hpp"

#include <algorithm>
#include <deque>
#include <gtest/gtest.h>
#include <random>

using namespace tomodem;
using Mask = volume::Volume<std::uint8_t>;

namespace {

/// Component sizes by breadth-first flood fill, in order of first voxel.
std::vector<std::uint64_t> flood_sizes(const Mask& m) {
    std::vector<int> seen(m.size(), 0);
    std::vector<std::uint64_t> sizes;
    const auto& d = m.dims;
    for (std::size_t start = 0; start < m.size(); ++start) {
        if (!m.values[start] || seen[start])
            continue;
        std::deque<std::size_t> q{start};
        seen[start] = 1;
        std::uint64_t n = 0;
        while (!q.empty()) {
            const auto i = q.front();
            q.pop_front();
            ++n;
            const auto x = static_cast<std::int64_t>(i) % d.nx,
                       y = static_cast<std::int64_t>(i) / d.nx % d.ny,
                       z = static_cast<std::int64_t>(i) / (d.nx * d.ny);
            const std::int64_t nb[6][3] = {{x - 1, y, z}, {x + 1, y, z}, {x, y - 1, z},
                                           {x, y + 1, z}, {x, y, z - 1}, {x, y, z + 1}};
            for (const auto& p : nb) {
                if (p[0] < 0 || p[1] < 0 || p[2] < 0 || p[0] >= d.nx || p[1] >= d.ny ||
                    p[2] >= d.nz)
                    continue;
                const auto j = m.index(p[0], p[1], p[2]);
                if (m.values[j] && !seen[j]) {
                    seen[j] = 1;
                    q.push_back(j);
                }
            }
        }
        sizes.push_back(n);
    }
    return sizes;
}

} // namespace

TEST(Components, AgreeWithAFloodFillOnRandomMasks) {
    for (int density : {20, 35, 60}) {
        Mask m({17, 13, 11}, {1, 1, 1});
        std::mt19937 rng(static_cast<std::uint32_t>(density));
        for (auto& v : m.values)
            v = static_cast<int>(rng() % 100) < density;
        const segment::Components c(m);
        const auto expected = flood_sizes(m);
        ASSERT_EQ(c.count(), expected.size()) << density;
        for (std::size_t i = 0; i < c.count(); ++i)
            EXPECT_EQ(c.voxels(i), expected[i]) << density << " component " << i;
        // Each component's bounds are those of its voxels.
        const auto ids = c.ids();
        std::vector<segment::Components::Bounds> boxes(
            c.count(), {{m.dims.nx, m.dims.ny, m.dims.nz}, {0, 0, 0}});
        for (std::int64_t z = 0; z < m.dims.nz; ++z)
            for (std::int64_t y = 0; y < m.dims.ny; ++y)
                for (std::int64_t x = 0; x < m.dims.nx; ++x)
                    if (const auto id = ids(x, y, z); id > 0) {
                        auto& b = boxes[static_cast<std::size_t>(id - 1)];
                        const std::array<std::int64_t, 3> p{x, y, z};
                        for (std::size_t a = 0; a < 3; ++a) {
                            b.lo[a] = std::min(b.lo[a], p[a]);
                            b.hi[a] = std::max(b.hi[a], p[a] + 1);
                        }
                    }
        for (std::size_t i = 0; i < c.count(); ++i) {
            EXPECT_EQ(c.bounds(i).lo, boxes[i].lo) << density << " component " << i;
            EXPECT_EQ(c.bounds(i).hi, boxes[i].hi) << density << " component " << i;
        }
    }
}

TEST(Components, EdgeContactDoesNotConnect) {
    Mask m({4, 4, 4}, {1, 1, 1}, 0);
    m(1, 1, 1) = 1;
    m(2, 2, 1) = 1; // shares an edge only
    m(2, 2, 2) = 1; // face-connected to the previous one, through z
    const segment::Components c(m);
    ASSERT_EQ(c.count(), 2u);
    EXPECT_EQ(c.voxels(0), 1u);
    EXPECT_EQ(c.voxels(1), 2u);
    EXPECT_FALSE(c.touches_side(0));
}

TEST(Components, SideContactAndPainting) {
    Mask m({6, 6, 3}, {1, 1, 1}, 0);
    m(0, 3, 1) = m(1, 3, 1) = 1; // touches x = 0
    m(3, 3, 0) = 1;              // touches only the first slice: not a side
    const segment::Components c(m);
    ASSERT_EQ(c.count(), 2u);
    // Numbered by first voxel in (z, y, x) order: the slice-0 voxel comes first.
    EXPECT_FALSE(c.touches_side(0));
    EXPECT_TRUE(c.touches_side(1));
    c.paint(m, {false, true}, 0);
    EXPECT_EQ(std::count(m.values.begin(), m.values.end(), 1), 1);
    EXPECT_EQ(m(3, 3, 0), 1);
    EXPECT_THROW(c.paint(m, {true}, 0), std::invalid_argument);
}
