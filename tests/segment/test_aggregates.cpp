// SPDX-License-Identifier: GPL-3.0-or-later
// Aggregates segmentation on small phantoms: accuracy, the valley, the override, small objects.
#include "core/error.hpp"
#include "phantom/phantom.hpp"
#include "segment/aggregates.hpp"
#include "segment/phases.hpp"
#include "segment/pores.hpp"
#include "segment/scoring.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace tomodem;
using Mask = volume::Volume<std::uint8_t>;

namespace {

struct Case {
    phantom::Phantom ph;
    segment::PoreSegmentation pores;
    Mask material;
};

Case phantom_case(std::int64_t size, std::uint64_t seed, double noise = 600) {
    phantom::PhantomOptions o;
    o.dims = {size, size, size};
    o.seed = seed;
    o.noise_std = noise;
    Case c{phantom::make_phantom(o), {}, {}};
    c.pores = segment::segment_pores(c.ph.gray, {});
    c.material = c.pores.specimen;
    for (std::size_t i = 0; i < c.material.size(); ++i)
        c.material.values[i] = c.material.values[i] && !c.pores.pores.values[i];
    return c;
}

segment::Score score(const Case& c, const segment::AggregateSegmentation& a) {
    return segment::score_segmentation(
        c.ph.labels, segment::combine_phases(c.pores.specimen, c.pores.pores, a.aggregates));
}

} // namespace

// The 256^3 accuracy targets (fractions within 1 %) are checked by tests/tools/segment-aggregates
// and `make segmentation-report`; on a 112^3 phantom, where aggregates up to 32 voxels across
// are often cut by the scan's faces, the fractions come within 2 %.
TEST(Aggregates, RestoredBoundaryMeetsTheAccuracyTargetsOnASmallPhantom) {
    const auto c = phantom_case(112, 31);
    const auto a = segment::segment_aggregates(c.ph.gray, c.material, {});
    const auto s = score(c, a);
    EXPECT_TRUE(a.peaks.found);
    EXPECT_LT(a.low_peak_std, a.threshold_std);
    EXPECT_LT(a.threshold_std, a.high_peak_std);
    EXPECT_LE(a.core_threshold_std, a.threshold_std);
    EXPECT_GE(s.dice[volume::Phase::aggregate], 0.90);
    EXPECT_GE(s.dice[volume::Phase::pore], 0.90);
    for (int p = 1; p < 4; ++p)
        EXPECT_LT(std::abs(s.fraction_error(p)), 0.02) << volume::phase_name(p);
}

TEST(Aggregates, PlainWindowThresholdErodesTheAggregates) {
    const auto c = phantom_case(96, 32);
    segment::AggregateOptions o;
    o.boundary = segment::AggregateBoundary::window;
    const auto plain = score(c, segment::segment_aggregates(c.ph.gray, c.material, o));
    const auto restored = score(c, segment::segment_aggregates(c.ph.gray, c.material, {}));
    // The window reads mortar across the boundary: the aggregates come out eroded.
    EXPECT_LT(plain.segmented_fraction[volume::Phase::aggregate],
              plain.truth_fraction[volume::Phase::aggregate] - 0.1);
    EXPECT_GT(restored.dice[volume::Phase::aggregate], plain.dice[volume::Phase::aggregate] + 0.15);
}

TEST(Aggregates, GivenThresholdOverridesTheValley) {
    const auto c = phantom_case(64, 33);
    segment::AggregateOptions o;
    o.boundary = segment::AggregateBoundary::window;
    o.min_diameter_m = 0;
    o.threshold_std = 700;
    const auto a = segment::segment_aggregates(c.ph.gray, c.material, o);
    EXPECT_DOUBLE_EQ(a.threshold_std, 700);
    const auto filtered = segment::local_std(c.ph.gray, o.window, &c.material);
    std::uint64_t below = 0;
    for (std::size_t i = 0; i < filtered.size(); ++i)
        below += c.material.values[i] && filtered.values[i] <= 700.0f;
    EXPECT_EQ(a.aggregate_voxels, below);
}

TEST(Aggregates, NoTwoPeaksIsAnErrorThatSuggestsTheThreshold) {
    // White noise everywhere: one peak of the filtered histogram.
    volume::Volume<std::uint16_t> g({40, 40, 40}, {2.5e-4, 2.5e-4, 2.5e-4});
    std::mt19937 rng(5);
    std::normal_distribution<double> n(27000, 2000);
    for (auto& v : g.values)
        v = static_cast<std::uint16_t>(n(rng));
    const Mask all(g.dims, g.voxel_size_m, 1);
    try {
        segment::segment_aggregates(g, all, {});
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("--threshold"), std::string::npos) << e.what();
    }
    segment::AggregateOptions o;
    o.threshold_std = 1000;
    EXPECT_NO_THROW(segment::segment_aggregates(g, all, o));
    const Mask none(g.dims, g.voxel_size_m, 0);
    EXPECT_THROW(segment::segment_aggregates(g, none, o), InputError);
}

TEST(Aggregates, SmallAggregatesAreRemovedByEquivalentDiameter) {
    const auto c = phantom_case(64, 34);
    segment::AggregateOptions o;
    o.min_diameter_m = 0;
    o.grain_h_m = 0; // the size filter removes components, not grains
    const auto all = segment::segment_aggregates(c.ph.gray, c.material, o);
    ASSERT_FALSE(all.diameters_m.empty());
    const double largest = *std::max_element(all.diameters_m.begin(), all.diameters_m.end());
    o.min_diameter_m = largest * 1.01;
    const auto none = segment::segment_aggregates(c.ph.gray, c.material, o);
    EXPECT_EQ(none.aggregate_voxels, 0u);
    EXPECT_EQ(none.removed_count, all.diameters_m.size());
    EXPECT_EQ(none.removed_voxels, all.aggregate_voxels);
}

TEST(Aggregates, WindowIsCubicInMillimetresAndDiametersAreEquivalentSpheres) {
    const auto w = segment::cubic_window_mm(5, {0.25e-3, 0.25e-3, 0.5e-3});
    EXPECT_EQ(w.side_x(), 5);
    EXPECT_EQ(w.side_y(), 5);
    EXPECT_EQ(w.side_z(), 3); // 2.5 voxels of 0.5 mm, rounded to the nearest odd count
    EXPECT_THROW(segment::cubic_window_mm(4, {1, 1, 1}), std::invalid_argument);
    // 4189 voxels of 1 mm^3 are a sphere of radius 10 mm.
    EXPECT_NEAR(segment::equivalent_diameter_m(4189, {1e-3, 1e-3, 1e-3}), 20e-3, 1e-5);
}

TEST(Phases, CombinationAndSizeDistribution) {
    Mask specimen({4, 1, 1}, {1, 1, 1}), pores = specimen, aggregates = specimen;
    specimen.values = {0, 1, 1, 1};
    pores.values = {0, 1, 0, 0};
    aggregates.values = {1, 1, 1, 0}; // outside the specimen or in a pore, it does not count
    const auto labels = segment::combine_phases(specimen, pores, aggregates);
    EXPECT_EQ(labels.values, (std::vector<std::uint8_t>{0, 3, 2, 1}));
    const auto f = segment::specimen_fractions(segment::phase_counts(labels));
    EXPECT_DOUBLE_EQ(f[1] + f[2] + f[3], 1.0);
    const auto d = segment::size_distribution({1e-3, 1.2e-3, 3.1e-3}, 1e-3);
    EXPECT_EQ(d.count, (std::vector<std::uint64_t>{0, 2, 0, 1}));
    EXPECT_NEAR(d.volume_fraction[3], 3.1 * 3.1 * 3.1 / (1 + 1.2 * 1.2 * 1.2 + 3.1 * 3.1 * 3.1),
                1e-12);
}
