#pragma once
// Exact Euclidean distance transform (Felzenszwalb & Huttenlocher 2012, "Distance transforms of
// sampled functions"): three separable passes of the lower envelope of parabolas, O(1) per voxel.
#include "volume/volume.hpp"

#include <cstdint>

namespace tomodem::segment {

/// Squared distance from each voxel centre to the nearest voxel where `set` != 0, in units of
/// the x voxel size squared (so for cubic voxels the values are integers: 0, 1, 2, 3, 4, 5, ...).
/// Anisotropic voxels are weighted by their sizes. Distances beyond `max_distance` (same unit)
/// are reported as infinity; a bound keeps the work and the values small. The result does not
/// depend on the number of threads.
volume::Volume<float> squared_distance_to(const volume::Volume<std::uint8_t>& set,
                                          double max_distance);

} // namespace tomodem::segment
