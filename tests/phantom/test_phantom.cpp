// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/error.hpp"
#include "phantom/phantom.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace tomodem;
using namespace tomodem::phantom;
using volume::Phase;

namespace {

const Phantom& default_phantom() {
    static const Phantom ph = make_phantom(PhantomOptions{});
    return ph;
}

/// Mean local standard deviation over 3^3 windows centred on voxels whose window is one phase.
double mean_local_std(const Phantom& ph, Phase phase) {
    const auto& d = ph.labels.dims;
    double total = 0;
    std::size_t n = 0;
    for (std::int64_t z = 1; z < d.nz - 1; z += 2)
        for (std::int64_t y = 1; y < d.ny - 1; y += 2)
            for (std::int64_t x = 1; x < d.nx - 1; x += 2) {
                bool uniform = true;
                double s = 0, s2 = 0;
                for (int k = -1; k <= 1 && uniform; ++k)
                    for (int j = -1; j <= 1 && uniform; ++j)
                        for (int i = -1; i <= 1; ++i) {
                            if (ph.labels(x + i, y + j, z + k) != phase) {
                                uniform = false;
                                break;
                            }
                            const double g = ph.gray(x + i, y + j, z + k);
                            s += g;
                            s2 += g * g;
                        }
                if (!uniform)
                    continue;
                total += std::sqrt(std::max(0.0, s2 / 27 - (s / 27) * (s / 27)));
                ++n;
            }
    return n ? total / static_cast<double>(n) : 0;
}

} // namespace

TEST(Phantom, FractionsWithinHalfAPercentOfTheRequestAt128) {
    const auto& s = default_phantom().stats;
    const PhantomOptions o;
    EXPECT_NEAR(s.mortar_fraction, o.mortar_fraction, 0.005);
    EXPECT_NEAR(s.aggregate_fraction, o.aggregate_fraction, 0.005);
    EXPECT_NEAR(s.pore_fraction, o.pore_fraction, 0.005);
    EXPECT_NEAR(s.mortar_fraction + s.aggregate_fraction + s.pore_fraction, 1.0, 1e-12);
    EXPECT_GT(s.aggregate_count, 50u);
    EXPECT_GT(s.pore_count, 20u);
}

TEST(Phantom, OtherFractionsAreReachedToo) {
    PhantomOptions o;
    o.dims = {96, 96, 64};
    o.mortar_fraction = 0.68;
    o.aggregate_fraction = 0.30;
    o.pore_fraction = 0.02;
    o.seed = 5;
    const auto s = make_phantom(o).stats;
    EXPECT_NEAR(s.aggregate_fraction, 0.30, 0.005);
    EXPECT_NEAR(s.pore_fraction, 0.02, 0.005);
}

TEST(Phantom, GrayLevelsHaveTheFeaturesTheSegmentationRelies) {
    const auto& ph = default_phantom();
    const auto& s = ph.stats;
    // Pores and air are dark; aggregates slightly brighter than mortar on average...
    EXPECT_LT(s.gray_mean[Phase::pore], s.gray_mean[Phase::mortar] / 2);
    EXPECT_LT(s.gray_mean[Phase::background], s.gray_mean[Phase::mortar] / 2);
    EXPECT_GT(s.gray_mean[Phase::aggregate], s.gray_mean[Phase::mortar]);
    // ...but the two histograms overlap (a global threshold cannot separate them)...
    EXPECT_LT(s.gray_mean[Phase::aggregate] - s.gray_mean[Phase::mortar],
              s.gray_std[Phase::mortar] + s.gray_std[Phase::aggregate]);
    // ...while aggregates are far more homogeneous locally than the textured mortar.
    EXPECT_GT(mean_local_std(ph, Phase::mortar), 2.0 * mean_local_std(ph, Phase::aggregate));
}

TEST(Phantom, DeterministicForASeedAndDifferentAcrossSeeds) {
    PhantomOptions o;
    o.dims = {48, 48, 32};
    const auto a = make_phantom(o);
    const auto b = make_phantom(o);
    EXPECT_EQ(a.gray.values, b.gray.values);
    EXPECT_EQ(a.labels.values, b.labels.values);
    o.seed = 99;
    EXPECT_NE(make_phantom(o).labels.values, a.labels.values);
}

TEST(Phantom, BackgroundIsOutsideTheCylinderOnly) {
    const auto& ph = default_phantom();
    const auto& d = ph.labels.dims;
    const double r = 0.9 * static_cast<double>(d.nx) / 2;
    for (std::int64_t z = 0; z < d.nz; z += 17)
        for (std::int64_t y = 0; y < d.ny; ++y)
            for (std::int64_t x = 0; x < d.nx; ++x) {
                const double dx = x + 0.5 - d.nx / 2.0, dy = y + 0.5 - d.ny / 2.0;
                const bool inside = dx * dx + dy * dy <= r * r;
                EXPECT_EQ(ph.labels(x, y, z) != Phase::background, inside);
            }
}

TEST(Phantom, InconsistentOptionsAreInputErrors) {
    PhantomOptions o;
    o.pore_fraction = 0.1;
    EXPECT_THROW(make_phantom(o), InputError);
    o = PhantomOptions{};
    o.aggregate_min_diameter_m = 1e-2;
    EXPECT_THROW(make_phantom(o), InputError);
    o = PhantomOptions{};
    o.dims = {4, 4, 4};
    EXPECT_THROW(make_phantom(o), InputError);
}

namespace {

/// Face-neighbour voxel pairs whose ids are two different objects.
std::size_t touching_pairs(const volume::Volume<std::int32_t>& ids) {
    const auto& d = ids.dims;
    std::size_t n = 0;
    for (std::int64_t z = 0; z < d.nz; ++z)
        for (std::int64_t y = 0; y < d.ny; ++y)
            for (std::int64_t x = 0; x < d.nx; ++x) {
                const auto a = ids(x, y, z);
                if (a == 0)
                    continue;
                for (const auto b :
                     {x + 1 < d.nx ? ids(x + 1, y, z) : 0, y + 1 < d.ny ? ids(x, y + 1, z) : 0,
                      z + 1 < d.nz ? ids(x, y, z + 1) : 0})
                    n += b != 0 && b != a;
            }
    return n;
}

} // namespace

TEST(Phantom, ObjectIdsNumberEachAggregateAndPoreOfTheLabels) {
    PhantomOptions o;
    o.dims = {64, 64, 48};
    o.object_ids = true;
    const auto ph = make_phantom(o);
    const auto plain = make_phantom([&] {
        auto p = o;
        p.object_ids = false;
        return p;
    }());
    // Keeping ids changes nothing else, and costs nothing without them.
    EXPECT_EQ(ph.gray.values, plain.gray.values);
    EXPECT_EQ(ph.labels.values, plain.labels.values);
    EXPECT_TRUE(plain.aggregate_ids.values.empty());
    const auto& s = ph.stats;
    std::vector<std::size_t> aggregate_voxels(s.aggregate_count + 1), pore_voxels(s.pore_count + 1);
    for (std::size_t i = 0; i < ph.labels.size(); ++i) {
        const auto a = ph.aggregate_ids.values[i], p = ph.pore_ids.values[i];
        ASSERT_EQ(a != 0, ph.labels.values[i] == Phase::aggregate) << i;
        ASSERT_EQ(p != 0, ph.labels.values[i] == Phase::pore) << i;
        ASSERT_LE(a, static_cast<std::int32_t>(s.aggregate_count));
        ASSERT_LE(p, static_cast<std::int32_t>(s.pore_count));
        ++aggregate_voxels[static_cast<std::size_t>(a)];
        ++pore_voxels[static_cast<std::size_t>(p)];
    }
    for (std::size_t k = 1; k < aggregate_voxels.size(); ++k)
        EXPECT_GT(aggregate_voxels[k], 0u) << "aggregate " << k;
    for (std::size_t k = 1; k < pore_voxels.size(); ++k)
        EXPECT_GT(pore_voxels[k], 0u) << "pore " << k;
    // The one-voxel gap, which the inflated ellipsoid only approximates: hardly a shared face
    // (2 here, against 352 when aggregates may touch, below).
    EXPECT_LT(touching_pairs(ph.aggregate_ids), 20u);
}

TEST(Phantom, TouchingAggregatesShareFacesButKeepTheirFraction) {
    PhantomOptions o;
    o.dims = {64, 64, 48};
    o.object_ids = true;
    o.touching_aggregates = true;
    const auto ph = make_phantom(o);
    EXPECT_GT(touching_pairs(ph.aggregate_ids), 100u);
    EXPECT_NEAR(ph.stats.aggregate_fraction, o.aggregate_fraction, 0.01);
}

TEST(Phantom, RingsAreOffsetsThatDependOnTheRadiusAlone) {
    PhantomOptions o;
    o.dims = {48, 48, 6};
    o.seed = 3;
    const auto plain = make_phantom(o);
    o.ring_count = 5;
    o.ring_amplitude = 3000;
    const auto ringed = make_phantom(o);
    ASSERT_EQ(plain.labels.values, ringed.labels.values); // the truth does not see the rings
    const auto& d = o.dims;
    auto offset = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
        return static_cast<int>(ringed.gray(x, y, z)) - static_cast<int>(plain.gray(x, y, z));
    };
    int largest = 0;
    for (std::int64_t z = 0; z < d.nz; ++z)
        for (std::int64_t y = 0; y < d.ny; ++y)
            for (std::int64_t x = 0; x < d.nx; ++x) {
                const int here = offset(x, y, z);
                largest = std::max(largest, std::abs(here));
                // The same offset in every slice, and at the mirrored voxels (same radius),
                // within the rounding to whole gray levels.
                EXPECT_LE(std::abs(here - offset(x, y, 0)), 1) << x << " " << y << " " << z;
                EXPECT_LE(std::abs(here - offset(d.nx - 1 - x, d.ny - 1 - y, z)), 1);
                EXPECT_LE(std::abs(here - offset(y, x, z)), 1);
            }
    EXPECT_GT(largest, 1000);
}

TEST(Phantom, LevelsTextureAndGrainFollowTheirOptions) {
    PhantomOptions o;
    o.dims = {64, 64, 24};
    o.noise_std = 0;
    o.blur_sigma_voxels = 0;
    o.cupping = 0;
    o.mortar_level = 20000;
    o.aggregate_level = 26000;
    o.aggregate_level_spread = 0;
    o.mortar_texture_std = 1500;
    const auto fine = make_phantom(o);
    EXPECT_NEAR(fine.stats.gray_mean[Phase::mortar], 20000, 100);
    EXPECT_NEAR(fine.stats.gray_mean[Phase::aggregate], 26000, 1);
    EXPECT_NEAR(fine.stats.gray_std[Phase::mortar], 1500, 150);
    // Coarser grains at the same std: windows of three voxels see less of the variation.
    o.texture_grain_voxels = 2.0;
    const auto coarse = make_phantom(o);
    EXPECT_NEAR(coarse.stats.gray_std[Phase::mortar], 1500, 300);
    EXPECT_LT(mean_local_std(coarse, Phase::mortar), 0.6 * mean_local_std(fine, Phase::mortar));
}

TEST(Phantom, RefusesLevelsOutsideTheGrayRangeAndBadRings) {
    PhantomOptions o;
    o.aggregate_level = 70000;
    EXPECT_THROW(make_phantom(o), InputError);
    o = {};
    o.ring_count = -1;
    EXPECT_THROW(make_phantom(o), InputError);
    o = {};
    o.texture_grain_voxels = 0;
    EXPECT_THROW(make_phantom(o), InputError);
}
