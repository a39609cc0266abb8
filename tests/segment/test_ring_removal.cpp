// SPDX-License-Identifier: GPL-3.0-or-later
// Ring removal against make-phantom scans made twice from one seed, with and without rings:
// the difference of the two is the rings exactly, so what the removal leaves of them is
// measured voxel by voxel.
#include "core/error.hpp"
#include "phantom/phantom.hpp"
#include "segment/ring_removal.hpp"
#include "volume/roi.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace tomodem;
using Gray = volume::Volume<std::uint16_t>;

namespace {

phantom::PhantomOptions scene(int rings) {
    phantom::PhantomOptions o;
    o.dims = {96, 96, 32};
    o.seed = 7;
    o.touching_aggregates = true;
    o.ring_count = rings;
    o.ring_amplitude = 2500;
    return o;
}

const phantom::Phantom& plain() {
    static const auto ph = phantom::make_phantom(scene(0));
    return ph;
}

const phantom::Phantom& ringed() {
    static const auto ph = phantom::make_phantom(scene(12));
    return ph;
}

/// Root mean square of a − b over the specimen's voxels.
double rms_difference(const Gray& a, const Gray& b, const volume::Volume<std::uint8_t>& labels) {
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (labels.values[i] != volume::Phase::background) {
            const double d = static_cast<double>(a.values[i]) - b.values[i];
            sum += d * d;
            ++n;
        }
    return std::sqrt(sum / static_cast<double>(n));
}

} // namespace

TEST(RingRemoval, TakesOutMostOfTheRingsAndLittleElse) {
    const double before = rms_difference(ringed().gray, plain().gray, plain().labels);
    ASSERT_GT(before, 300.0); // the rings are there to be removed
    const auto corrected = segment::remove_rings(ringed().gray);
    const double after = rms_difference(corrected.gray, plain().gray, plain().labels);
    EXPECT_LT(after, 0.45 * before) << "before " << before << ", after " << after;
    EXPECT_GT(corrected.max_offset, 1000.0);

    // On a scan without rings, what it subtracts is small next to the rings it removes.
    const auto untouched = segment::remove_rings(plain().gray);
    EXPECT_LT(rms_difference(untouched.gray, plain().gray, plain().labels), 0.3 * before);
}

TEST(RingRemoval, WorksAboutTheGivenAxisWhereTheDefaultCentreDoesNot) {
    // A box off the axis: x from 20, so the axis (48, 48) of the scan is at (28, 48) in it.
    const volume::Box box{{20, 0, 0}, {96, 96, 32}};
    const auto cut = volume::crop(ringed().gray, box);
    const auto truth = volume::crop(plain().gray, box);
    const auto labels = volume::crop(plain().labels, box);
    const double before = rms_difference(cut, truth, labels);
    segment::RingRemovalOptions about_axis;
    about_axis.centre_voxels = {{28, 48}};
    const double right = rms_difference(segment::remove_rings(cut, about_axis).gray, truth, labels);
    const double wrong = rms_difference(segment::remove_rings(cut).gray, truth, labels);
    EXPECT_LT(right, 0.45 * before);
    EXPECT_GT(wrong, 0.6 * before);
}

TEST(RingRemoval, KeepsTheScanWithinItsRange) {
    segment::RingRemovalOptions eight_bit;
    eight_bit.max_value = 255;
    // An 8-bit scan whose bright voxels sit at the top of the range, where a dark ring's
    // correction would push them past it.
    Gray small = ringed().gray;
    for (auto& v : small.values)
        v = static_cast<std::uint16_t>(std::min(255, v >> 7));
    const auto corrected = segment::remove_rings(small, eight_bit);
    for (auto v : corrected.gray.values)
        ASSERT_LE(v, 255);
    EXPECT_EQ(corrected.gray.dims, small.dims);
    EXPECT_EQ(corrected.gray.voxel_size_m, small.voxel_size_m);
}

TEST(RingRemoval, RefusesEvenWindowsAndFarCentres) {
    const Gray g({16, 16, 4}, {1e-3, 1e-3, 1e-3}, 100);
    segment::RingRemovalOptions o;
    o.radial_window = 10;
    EXPECT_THROW(segment::remove_rings(g, o), InputError);
    o = {};
    o.slab = 0;
    EXPECT_THROW(segment::remove_rings(g, o), InputError);
    o = {};
    o.centre_voxels = {{100, 8}};
    EXPECT_THROW(segment::remove_rings(g, o), InputError);
    o.centre_voxels = {{-4, 8}}; // outside the slice, as for a box off the axis: fine
    EXPECT_NO_THROW(segment::remove_rings(g, o));
}

TEST(RingRemoval, FlatAndDegenerateScansComeBackUnchanged) {
    for (const volume::Dims d : {volume::Dims{1, 1, 1}, volume::Dims{1, 9, 3},
                                 volume::Dims{40, 40, 1}, volume::Dims{2, 2, 200}}) {
        const Gray flat(d, {1e-3, 1e-3, 1e-3}, 1234);
        const auto r = segment::remove_rings(flat);
        EXPECT_EQ(r.gray.values, flat.values) << d.nx << "x" << d.ny << "x" << d.nz;
        EXPECT_EQ(r.max_offset, 0.0);
    }
}
