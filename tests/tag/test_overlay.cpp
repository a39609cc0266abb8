// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "tag/overlay.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace tomodem;
using volume::Phase;

namespace {

constexpr double vs = 1e-3; // 1 mm voxels

/// 20^3 voxels: mortar, two aggregate blocks (x in [2,8) and x in [12,18), y, z in [2,18)),
/// one pore block (x, y in [9,11), z in [9,11)) and a background shell at z >= 19.
tag::Labels labels() {
    tag::Labels l({20, 20, 20}, {vs, vs, vs}, Phase::mortar);
    for (std::int64_t z = 0; z < 20; ++z)
        for (std::int64_t y = 0; y < 20; ++y)
            for (std::int64_t x = 0; x < 20; ++x) {
                if (y >= 2 && y < 18 && z >= 2 && z < 18 &&
                    ((x >= 2 && x < 8) || (x >= 12 && x < 18)))
                    l(x, y, z) = Phase::aggregate;
                if (x >= 9 && x < 11 && y >= 9 && y < 11 && z >= 9 && z < 11)
                    l(x, y, z) = Phase::pore;
                if (z >= 19)
                    l(x, y, z) = Phase::background;
            }
    return l;
}

/// A packing in its own frame [0, 16 mm]^3 with spheres at chosen points.
packing::Packing probe_packing(const std::vector<std::array<double, 3>>& points,
                               double r = 0.4e-3) {
    packing::Packing p;
    p.box = {{0, 0, 0}, {0.016, 0.016, 0.016}};
    for (const auto& x : points)
        p.add(x, r);
    return p;
}

std::string error_of(const packing::Packing& p, const tag::Labels& l, const tag::TagOptions& o) {
    try {
        tag::tag_packing(p, l, o);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(Overlay, CentreRuleTagsRemovesPoresAndNumbersAggregates) {
    const auto l = labels();
    tag::TagOptions o;
    o.centre_m = Vec3{0.010, 0.010, 0.010}; // box [2, 18] mm: offset 2 mm
    // In the packing frame (offset 2 mm): aggregate A, mortar, pore, aggregate B, A again.
    const auto p = probe_packing({{0.002, 0.008, 0.008},
                                  {0.0085, 0.003, 0.008},
                                  {0.0080, 0.0080, 0.0080},
                                  {0.012, 0.008, 0.008},
                                  {0.0035, 0.015, 0.015}});
    const auto t = tag::tag_packing(p, l, o);
    EXPECT_EQ(t.offset_m, (Vec3{0.002, 0.002, 0.002}));
    EXPECT_EQ(t.phase, (std::vector<std::uint8_t>{Phase::aggregate, Phase::mortar, Phase::pore,
                                                  Phase::aggregate, Phase::aggregate}));
    ASSERT_EQ(t.tagged.size(), 4u);
    EXPECT_EQ(t.tagged.id, (std::vector<std::int64_t>{0, 1, 3, 4}));
    EXPECT_EQ(t.tagged.aggregate_id, (std::vector<std::int32_t>{0, -1, 1, 0}));
    EXPECT_EQ(t.aggregates, 2);
    EXPECT_EQ(t.pores.count, 1);
    EXPECT_EQ(t.pore_id[2], 0);
    EXPECT_NEAR(t.tagged.position[0][0], 0.004, 1e-15); // moved into the scan frame
    EXPECT_NEAR(t.tagged.box.min[2], 0.002, 1e-15);
}

TEST(Overlay, VolumeRuleTakesTheMajorityOfTheCoveredVoxels) {
    // One mortar voxel (10, 10, 10) inside aggregate: a 2 mm sphere centred on it is mortar by
    // its centre and aggregate by its volume; a sphere covering no voxel centre falls back on
    // the centre rule.
    tag::Labels l({20, 20, 20}, {vs, vs, vs}, Phase::aggregate);
    l(10, 10, 10) = Phase::mortar;
    tag::TagOptions o;
    o.centre_m = Vec3{0.010, 0.010, 0.010}; // offset 2 mm
    auto p = probe_packing({{0.0085, 0.0085, 0.0085}, {0.0089, 0.0089, 0.0089}});
    p.radius = {2e-3, 0.2e-3};
    const auto centre = tag::tag_packing(p, l, o);
    o.rule = tag::Rule::volume;
    const auto volume = tag::tag_packing(p, l, o);
    EXPECT_EQ(centre.phase[0], Phase::mortar);
    EXPECT_EQ(volume.phase[0], Phase::aggregate);
    EXPECT_EQ(volume.tagged.aggregate_id[0], 0);
    EXPECT_EQ(centre.phase[1], Phase::mortar);
    EXPECT_EQ(volume.phase[1], Phase::mortar);
}

TEST(Overlay, DefaultPlacementIsTheSpecimenCentroid) {
    tag::Labels l({20, 20, 20}, {vs, vs, vs}, Phase::background);
    for (std::int64_t z = 4; z < 16; ++z)
        for (std::int64_t y = 2; y < 12; ++y)
            for (std::int64_t x = 6; x < 18; ++x)
                l(x, y, z) = Phase::mortar;
    const auto c = tag::specimen_centroid(l);
    EXPECT_NEAR(c[0], 0.012, 1e-15);
    EXPECT_NEAR(c[1], 0.007, 1e-15);
    EXPECT_NEAR(c[2], 0.010, 1e-15);
    packing::Packing p;
    p.box = {{0, 0, 0}, {0.008, 0.008, 0.008}};
    p.add({0.004, 0.004, 0.004}, 0.001);
    const auto t = tag::tag_packing(p, l, {});
    EXPECT_NEAR(t.tagged.box.min[0], 0.008, 1e-15);
    EXPECT_NEAR(t.tagged.box.max[1], 0.011, 1e-15);
}

TEST(Overlay, ACubeOutsideTheSpecimenIsAnError) {
    const auto l = labels();
    const auto p = probe_packing({{0.008, 0.008, 0.008}});
    tag::TagOptions o;
    o.centre_m = Vec3{0.010, 0.010, 0.0115}; // top face at 19.5 mm: background voxels
    EXPECT_NE(error_of(p, l, o).find("background voxels"), std::string::npos) << error_of(p, l, o);
    o.centre_m = Vec3{0.010, 0.005, 0.010}; // y from -3 mm
    EXPECT_NE(error_of(p, l, o).find("beyond the scan"), std::string::npos);
    auto big = p;
    big.box.max = {0.025, 0.016, 0.016}; // larger than the 20 mm scan
    EXPECT_NE(error_of(big, l, {}).find("larger than the scan"), std::string::npos);
}

TEST(Overlay, APackingInTheWrongUnitsIsAnError) {
    const auto l = labels();
    auto in_mm = probe_packing({{8, 8, 8}}, 0.4); // millimetres written as metres
    in_mm.box = {{0, 0, 0}, {16, 16, 16}};
    EXPECT_NE(error_of(in_mm, l, {}).find("are both in metres"), std::string::npos);
    auto in_km = probe_packing({{8e-6, 8e-6, 8e-6}}, 4e-7);
    in_km.box = {{0, 0, 0}, {1.6e-5, 1.6e-5, 1.6e-5}};
    EXPECT_NE(error_of(in_km, l, {}).find("less than two voxels"), std::string::npos);
}

TEST(Overlay, AnEmptyPackingIsAnError) {
    packing::Packing p;
    p.box = {{0, 0, 0}, {0.016, 0.016, 0.016}};
    EXPECT_NE(error_of(p, labels(), {}).find("no sphere"), std::string::npos);
}

TEST(Overlay, LabelsAreChecked) {
    tag::Labels empty({8, 8, 8}, {vs, vs, vs}, Phase::background);
    EXPECT_THROW(tag::validate_labels(empty, "empty.vdb"), InputError);
    auto bad = labels();
    bad(3, 3, 3) = 7;
    try {
        tag::validate_labels(bad, "bad.vdb");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("label 7"), std::string::npos);
    }
    EXPECT_NO_THROW(tag::validate_labels(labels(), "ok.vdb"));
}

TEST(Overlay, NoAggregatesGivesNoAggregateIds) {
    tag::Labels l({20, 20, 20}, {vs, vs, vs}, Phase::mortar);
    const auto t =
        tag::tag_packing(probe_packing({{0.004, 0.004, 0.004}, {0.01, 0.01, 0.01}}), l, {});
    EXPECT_EQ(t.aggregates, 0);
    EXPECT_EQ(t.tagged.aggregate_id, (std::vector<std::int32_t>{-1, -1}));
    EXPECT_EQ(t.pores.count, 0);
}

TEST(VoxelFractions, WeighsPartialVoxelsByOverlap) {
    tag::Labels l({4, 1, 1}, {vs, vs, vs}, Phase::mortar);
    l(1, 0, 0) = Phase::aggregate;
    l(2, 0, 0) = Phase::pore;
    // [0.5, 2.5] mm along x: half of voxel 0, all of 1, half of 2.
    const auto f = tag::voxel_fractions(l, {{0.5e-3, 0, 0}, {2.5e-3, 1e-3, 1e-3}});
    EXPECT_NEAR(f.mortar, 0.25, 1e-12);
    EXPECT_NEAR(f.aggregate, 0.5, 1e-12);
    EXPECT_NEAR(f.pore, 0.25, 1e-12);
}

TEST(ConnectedComponents, FaceNeighboursOnly) {
    tag::Labels l({5, 5, 1}, {vs, vs, vs}, Phase::mortar);
    l(0, 0, 0) = l(1, 0, 0) = Phase::pore; // one pore of two voxels
    l(2, 1, 0) = Phase::pore;              // touches it by an edge only: another pore
    l(4, 4, 0) = Phase::pore;
    const auto c = tag::connected_components(l, Phase::pore, {{0, 0, 0}, {5, 5, 1}});
    EXPECT_EQ(c.count, 3);
    EXPECT_EQ(c.at(0, 0, 0), c.at(1, 0, 0));
    EXPECT_NE(c.at(2, 1, 0), c.at(1, 0, 0));
    EXPECT_EQ(c.at(3, 3, 0), -1);
    EXPECT_EQ(c.at(9, 9, 9), -1);
}

TEST(Overlay, BalancedRuleMatchesTheCubeFractionsByChangingInterfaceSpheresOnly) {
    // Ball-shaped aggregates and pores in mortar, and random non-overlapping spheres.
    tag::Labels l({40, 40, 40}, {0.5e-3, 0.5e-3, 0.5e-3}, Phase::mortar);
    const std::vector<std::array<double, 4>> balls = {{6e-3, 7e-3, 8e-3, 3e-3},
                                                      {13e-3, 12e-3, 11e-3, 3.5e-3},
                                                      {7e-3, 14e-3, 14e-3, 2.5e-3},
                                                      {14e-3, 6e-3, 6e-3, 1e-3}};
    for (std::int64_t z = 0; z < 40; ++z)
        for (std::int64_t y = 0; y < 40; ++y)
            for (std::int64_t x = 0; x < 40; ++x)
                for (std::size_t b = 0; b < balls.size(); ++b) {
                    const double dx = (x + 0.5) * 0.5e-3 - balls[b][0],
                                 dy = (y + 0.5) * 0.5e-3 - balls[b][1],
                                 dz = (z + 0.5) * 0.5e-3 - balls[b][2];
                    if (dx * dx + dy * dy + dz * dz < balls[b][3] * balls[b][3])
                        l(x, y, z) = b == 3 ? Phase::pore : Phase::aggregate;
                }
    packing::Packing p;
    p.box = {{0, 0, 0}, {0.018, 0.018, 0.018}};
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.0005, 0.0175), ur(2e-4, 5e-4);
    for (int tries = 0; tries < 40000 && p.size() < 2500; ++tries) {
        const std::array<double, 3> c = {u(rng), u(rng), u(rng)};
        const double r = ur(rng);
        bool free = true;
        for (std::size_t j = 0; j < p.size() && free; ++j) {
            const double dx = c[0] - p.position[j][0], dy = c[1] - p.position[j][1],
                         dz = c[2] - p.position[j][2];
            free = std::sqrt(dx * dx + dy * dy + dz * dz) > r + p.radius[j];
        }
        if (free)
            p.add(c, r);
    }
    auto fractions = [&](const tag::TagResult& t) {
        std::array<double, 4> f{0, 0, 0, 0};
        double total = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            f[t.phase[i]] += t.cells.volume_m3[i];
            total += t.cells.volume_m3[i];
        }
        for (auto& x : f)
            x /= total;
        return f;
    };
    tag::TagOptions o;
    const auto centre = tag::tag_packing(p, l, o);
    o.rule = tag::Rule::balanced;
    const auto balanced = tag::tag_packing(p, l, o);
    const auto cube = tag::voxel_fractions(l, balanced.tagged.box);
    const double want[4] = {0, cube.mortar, cube.aggregate, cube.pore};
    const auto fc = fractions(centre), fb = fractions(balanced);
    double largest_cell = 0;
    for (double v : balanced.cells.volume_m3)
        largest_cell = std::max(largest_cell, v / balanced.tagged.box.volume());
    double centre_error = 0;
    for (int ph = 1; ph <= 3; ++ph) {
        EXPECT_LE(std::abs(fb[ph] - want[ph]), largest_cell) << ph;
        centre_error += std::abs(fc[ph] - want[ph]);
    }
    EXPECT_GT(centre_error, 2 * largest_cell); // there was something to balance
    // Only spheres whose cells straddle an interface change, and few of them.
    EXPECT_GT(balanced.switched, 0u);
    EXPECT_LT(balanced.switched, p.size() / 10);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        differ += centre.phase[i] != balanced.phase[i];
    EXPECT_EQ(differ, balanced.switched);
    // Aggregate ids stay consistent with the phases.
    for (std::size_t k = 0; k < balanced.tagged.size(); ++k)
        EXPECT_EQ(balanced.tagged.aggregate_id[k] >= 0,
                  balanced.tagged.phase[k] == Phase::aggregate);
}

TEST(Overlay, AggregateIdsKeepTouchingAggregatesApart) {
    // Block A split in two grains at y = 10 by the segmentation's ids; block B one grain.
    const auto l = labels();
    volume::Volume<std::int32_t> ids(l.dims, l.voxel_size_m, 0);
    for (std::int64_t z = 0; z < 20; ++z)
        for (std::int64_t y = 0; y < 20; ++y)
            for (std::int64_t x = 0; x < 20; ++x)
                if (l(x, y, z) == Phase::aggregate)
                    ids(x, y, z) = x >= 12 ? 7 : y < 10 ? 3 : 5;
    tag::TagOptions o;
    o.centre_m = Vec3{0.010, 0.010, 0.010};
    // Packing frame (offset 2 mm): A below y = 10, A above, B.
    const auto p =
        probe_packing({{0.003, 0.004, 0.008}, {0.003, 0.012, 0.008}, {0.012, 0.008, 0.008}});
    EXPECT_EQ(tag::tag_packing(p, l, o).aggregates, 2); // connected components: A is one
    o.aggregate_ids = &ids;
    o.aggregate_ids_source = "ids.vdb";
    const auto t = tag::tag_packing(p, l, o);
    EXPECT_EQ(t.aggregates, 3);
    EXPECT_EQ(t.tagged.aggregate_id, (std::vector<std::int32_t>{0, 1, 2}));
    // An aggregate voxel without an id is an inconsistent input.
    ids(3, 12, 8) = 0;
    const auto message = error_of(p, l, o);
    EXPECT_NE(message.find("'ids.vdb': voxel (3, 12, 8) is of phase 2 but has no id"),
              std::string::npos)
        << message;
}
