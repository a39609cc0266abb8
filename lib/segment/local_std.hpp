// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The paper's cubic "standard deviation" filter (§2.1, aggregates segmentation): the standard
// deviation of the gray levels in a box window centred on each voxel.
//
// Computed in O(1) per voxel whatever the window: the window sums of I and I^2 come from
// separable running sums, first along z over the raw values, then along y,
// then along x, streamed slice by slice so the working memory is one slice of sums per thread.
// Every sum is an integer and is computed exactly: in doubles (exact below 2^53, and they
// vectorize) for windows of up to 11^3 voxels, in int64 with a 128-bit numerator beyond. A
// 16-bit scan therefore loses nothing to cancellation, unlike float or summed-area-table
// formulations; only the final sqrt is rounded.
#include "volume/volume.hpp"

namespace tomodem::segment {

/// Half-widths of a box window in voxels along x, y, z: the window spans 2r+1 voxels per axis.
struct BoxWindow {
    int rx = 0, ry = 0, rz = 0;

    static BoxWindow cubic(int radius) { return {radius, radius, radius}; }
    int side_x() const { return 2 * rx + 1; }
    int side_y() const { return 2 * ry + 1; }
    int side_z() const { return 2 * rz + 1; }
};

/// Local standard deviation (population form, sqrt(E[I^2] - E[I]^2)) of `gray` over `window`,
/// clipped at the volume faces (a window near a face holds fewer voxels).
///
/// With `support`, only voxels where support != 0 enter the statistics (a normalized filter):
/// the window of a mortar voxel next to a pore or the air then measures the mortar's texture,
/// not the pore's edge. Voxels whose window holds no support voxel get 0.
///
/// Results do not depend on the number of OpenMP threads. Throws std::invalid_argument for a
/// negative radius or a support volume of other dimensions.
volume::Volume<float> local_std(const volume::Volume<std::uint16_t>& gray, const BoxWindow& window,
                                const volume::Volume<std::uint8_t>* support = nullptr);

/// The same into `out`, whose storage is reused when it already has the scan's size (allocating
/// and first touching a new volume costs about as much as filtering it).
void local_std(const volume::Volume<std::uint16_t>& gray, const BoxWindow& window,
               const volume::Volume<std::uint8_t>* support, volume::Volume<float>& out);

/// The same filter by the textbook loop over every window voxel, O(window volume) per voxel.
/// A reference for tests and the baseline of the benchmarks; never used by the tools.
volume::Volume<float> local_std_naive(const volume::Volume<std::uint16_t>& gray,
                                      const BoxWindow& window,
                                      const volume::Volume<std::uint8_t>* support = nullptr);

} // namespace tomodem::segment
