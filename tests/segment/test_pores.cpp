// SPDX-License-Identifier: GPL-3.0-or-later
// Porosity-matched thresholding, background removal, small-pore removal and bad scans.
#include "core/error.hpp"
#include "segment/components.hpp"
#include "segment/pores.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace tomodem;

namespace {

struct Synthetic {
    volume::Volume<std::uint16_t> gray;
    volume::Volume<std::uint8_t> pores; // truth
    std::uint64_t specimen = 0, pore_voxels = 0;
};

/// A cylinder (radius 26 voxels) of noisy material in air, with 12 dark spherical pores of
/// radius 3 and, optionally, isolated dark voxels (noise that is not porosity).
Synthetic pores_in_cylinder(bool speckle, bool cube = false) {
    Synthetic s;
    const volume::Dims d{60, 60, 30};
    s.gray = volume::Volume<std::uint16_t>(d, {2.5e-4, 2.5e-4, 2.5e-4}, 3000);
    s.pores = volume::Volume<std::uint8_t>(d, s.gray.voxel_size_m, 0);
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> level(22000, 30000);
    for (std::int64_t z = 0; z < d.nz; ++z)
        for (std::int64_t y = 0; y < d.ny; ++y)
            for (std::int64_t x = 0; x < d.nx; ++x)
                if (cube || (x - 29.5) * (x - 29.5) + (y - 29.5) * (y - 29.5) <= 26 * 26) {
                    s.gray(x, y, z) = static_cast<std::uint16_t>(level(rng));
                    ++s.specimen;
                }
    for (int p = 0; p < 12; ++p) {
        const double cx = 17 + 8 * (p % 4), cy = 21 + 9 * ((p / 4) % 3), cz = 8 + 14 * (p % 2);
        for (std::int64_t z = 0; z < d.nz; ++z)
            for (std::int64_t y = 0; y < d.ny; ++y)
                for (std::int64_t x = 0; x < d.nx; ++x)
                    if ((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz) <= 9) {
                        s.gray(x, y, z) = static_cast<std::uint16_t>(4000 + rng() % 2000);
                        s.pores(x, y, z) = 1;
                    }
    }
    if (speckle)
        for (int k = 0; k < 200; ++k) {
            const auto x = 12 + rng() % 36, y = 12 + rng() % 36, z = rng() % 30;
            if (!s.pores(x, y, z))
                s.gray(x, y, z) = 5000;
        }
    for (auto v : s.pores.values)
        s.pore_voxels += v;
    return s;
}

double dice(const volume::Volume<std::uint8_t>& a, const volume::Volume<std::uint8_t>& b) {
    double both = 0, na = 0, nb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        both += a.values[i] && b.values[i];
        na += a.values[i] != 0;
        nb += b.values[i] != 0;
    }
    return 2 * both / (na + nb);
}

} // namespace

TEST(Pores, ThresholdMatchesTheTargetPorosity) {
    const auto s = pores_in_cylinder(false);
    segment::PoreOptions o;
    o.porosity = static_cast<double>(s.pore_voxels) / static_cast<double>(s.specimen);
    const auto r = segment::segment_pores(s.gray, o);
    EXPECT_EQ(r.specimen_voxels, s.specimen);
    EXPECT_NEAR(r.porosity, o.porosity, 1.0 / static_cast<double>(s.specimen));
    EXPECT_GT(dice(r.pores, s.pores), 0.999);
    EXPECT_EQ(r.pore_count, 12u);
    ASSERT_TRUE(r.threshold_gray);
    EXPECT_GE(*r.threshold_gray, 5999); // the darkest pores are 4000..5999
    EXPECT_LT(*r.threshold_gray, 22000);
}

TEST(Pores, SmallPoresAreRemovedAndThePorosityStillMatched) {
    const auto s = pores_in_cylinder(true);
    segment::PoreOptions o;
    o.porosity = static_cast<double>(s.pore_voxels) / static_cast<double>(s.specimen);
    o.min_pore_voxels = 1;
    const auto plain = segment::segment_pores(s.gray, o);
    EXPECT_GT(plain.pore_count, 100u); // the speckle counts as pores
    o.min_pore_voxels = 8;
    const auto r = segment::segment_pores(s.gray, o);
    EXPECT_EQ(r.pore_count, 12u);
    EXPECT_GT(r.removed_pore_count, 100u);
    EXPECT_NEAR(r.porosity, o.porosity, 1e-3);
    EXPECT_GT(dice(r.pores, s.pores), 0.99);
}

// The search labels the candidates at a few guessed levels; the level it returns must be the
// one a scan of every level gives: the first whose kept volume reaches the target, or the one
// below it if that is closer (the lower on a tie).
TEST(Pores, TheMatchedThresholdIsTheOneEveryLevelScannedGives) {
    const volume::Dims d{20, 18, 16};
    volume::Volume<std::uint16_t> gray(d, {1e-4, 1e-4, 1e-4}, 0);
    std::mt19937 rng(8);
    // Smooth dark blobs under fine speckle: the size filter takes a share that changes with t.
    for (std::int64_t z = 0; z < d.nz; ++z)
        for (std::int64_t y = 0; y < d.ny; ++y)
            for (std::int64_t x = 0; x < d.nx; ++x)
                gray(x, y, z) = static_cast<std::uint16_t>(
                    400 + 150 * std::sin(0.7 * double(x)) * std::cos(0.5 * double(y + z)) +
                    double(rng() % 200));
    const auto kept_at = [&](int t, std::uint64_t min_voxels) {
        volume::Volume<std::uint8_t> m(d, gray.voxel_size_m, 0);
        for (std::size_t i = 0; i < m.size(); ++i)
            m.values[i] = gray.values[i] <= t;
        const segment::Components parts(m);
        std::uint64_t kept = 0;
        for (std::size_t c = 0; c < parts.count(); ++c)
            if (parts.voxels(c) >= min_voxels)
                kept += parts.voxels(c);
        return kept;
    };
    for (const std::uint64_t min_voxels : {2u, 8u, 40u})
        for (const double porosity : {0.01, 0.05, 0.2, 0.5}) {
            segment::PoreOptions o;
            o.remove_background = false;
            o.porosity = porosity;
            o.min_pore_voxels = min_voxels;
            const auto target =
                static_cast<std::uint64_t>(std::llround(porosity * double(gray.size())));
            int first = 0;
            while (kept_at(first, min_voxels) < target)
                ++first;
            const auto gap = [&](int t) {
                const auto v = kept_at(t, min_voxels);
                return v > target ? v - target : target - v;
            };
            const int expected = first > 0 && gap(first - 1) <= gap(first) ? first - 1 : first;
            const auto r = segment::segment_pores(gray, o);
            ASSERT_TRUE(r.threshold_gray);
            EXPECT_EQ(*r.threshold_gray, expected) << min_voxels << " voxels, " << porosity;
        }
}

TEST(Pores, ExplicitThresholdAndZeroPorosity) {
    const auto s = pores_in_cylinder(false);
    segment::PoreOptions o;
    o.threshold_gray = 10000;
    const auto r = segment::segment_pores(s.gray, o);
    EXPECT_EQ(r.pore_voxels, s.pore_voxels);
    segment::PoreOptions zero;
    zero.porosity = 0;
    const auto none = segment::segment_pores(s.gray, zero);
    EXPECT_EQ(none.pore_voxels, 0u);
    EXPECT_FALSE(none.threshold_gray);
    EXPECT_EQ(none.porosity, 0.0);
}

TEST(Pores, BadTargetsAndScansAreClearErrors) {
    const auto s = pores_in_cylinder(false);
    for (double p : {1.0, 1.5, -0.1}) {
        segment::PoreOptions o;
        o.porosity = p;
        EXPECT_THROW(segment::segment_pores(s.gray, o), InputError) << p;
    }
    volume::Volume<std::uint16_t> uniform({20, 20, 20}, {1, 1, 1}, 12345);
    try {
        segment::segment_pores(uniform, {});
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("uniform"), std::string::npos) << e.what();
    }
    // Air only: Gaussian noise has no air/material split.
    volume::Volume<std::uint16_t> air({40, 40, 20}, {1, 1, 1});
    std::mt19937 rng(2);
    std::normal_distribution<double> noise(3000, 600);
    for (auto& v : air.values)
        v = static_cast<std::uint16_t>(std::max(0.0, noise(rng)));
    try {
        segment::segment_pores(air, {});
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("Otsu effectiveness"), std::string::npos) << e.what();
    }
}

TEST(Pores, ScanCutInsideTheSpecimenNeedsTheBackgroundKept) {
    const auto s = pores_in_cylinder(false, true);
    EXPECT_THROW(segment::segment_pores(s.gray, {}), InputError);
    segment::PoreOptions o;
    o.remove_background = false;
    o.porosity = static_cast<double>(s.pore_voxels) / static_cast<double>(s.gray.size());
    const auto r = segment::segment_pores(s.gray, o);
    EXPECT_EQ(r.specimen_voxels, s.gray.size());
    EXPECT_GT(dice(r.pores, s.pores), 0.999);
}

TEST(Pores, EightBitScan) {
    auto s = pores_in_cylinder(false);
    for (auto& v : s.gray.values)
        v = static_cast<std::uint16_t>(v >> 8);
    segment::PoreOptions o;
    o.porosity = static_cast<double>(s.pore_voxels) / static_cast<double>(s.specimen);
    const auto r = segment::segment_pores(s.gray, o);
    EXPECT_GT(dice(r.pores, s.pores), 0.99);
    EXPECT_LT(*r.threshold_gray, 256);
}
