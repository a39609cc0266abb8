#pragma once
// Euclidean dilation of a mask: the voxels whose centre lies within a distance of a set voxel's
// centre.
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

} // namespace tomodem::segment
