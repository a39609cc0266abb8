// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Euclidean distances on masks: a dilation (the voxels whose centre lies within a distance of a
// set voxel's centre), and the full distance transform.
//
// The squared Euclidean distance is separable (min over q of the sum over axes of (p - q)^2),
// and distances beyond the radius do not matter, so each axis pass is a min-plus over the few
// offsets within the radius: exact, O(radius) per voxel, and streamed over slices (a ring of
// 2 * radius + 1 slices per thread instead of a distance volume).
#include "volume/volume.hpp"

#include <cstdint>

namespace tomodem::segment {

/// 1 where the distance to the nearest voxel with set != 0 is at most `radius`, in units of the
/// x voxel size (other axes weighted by their voxel sizes). Does not depend on the thread count.
volume::Volume<std::uint8_t> within_distance(const volume::Volume<std::uint8_t>& set,
                                             double radius);

/// Distance, m, from each voxel with set != 0 to the centre of the nearest voxel with set == 0
/// (0 on those). Voxels beyond the scan's faces are not taken as unset, so an object cut by a
/// face is not thinned there; a mask without unset voxels gets +inf. Exact up to single
/// precision (Felzenszwalb and Huttenlocher's lower envelope of parabolas, one axis after the
/// other), with anisotropic voxels; does not depend on the thread count.
volume::Volume<float> distance_to_unset(const volume::Volume<std::uint8_t>& set);

} // namespace tomodem::segment
