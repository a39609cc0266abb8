// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Background removal (paper §2.1, Figure 1c): the air around the cylindrical specimen, and any
// air region connected to the scan's sides, is not porosity. What remains is the specimen mask:
// the material and the pores enclosed in it.
#include "volume/volume.hpp"

#include <cstdint>

namespace tomodem::segment {

/// Slice by slice (4-connected air within each slice) or on the volume (6-connected air), as
/// the paper allows. Only the sides (x and y faces) count as border, never the first and last
/// slices: a scan cuts through the specimen there, and a pore cut by them is still a pore.
enum class BackgroundMode { slice, volume };

/// 1 for the specimen, 0 for air (gray <= air_threshold) connected to a side of the scan.
volume::Volume<std::uint8_t> specimen_mask(const volume::Volume<std::uint16_t>& gray,
                                           int air_threshold, BackgroundMode mode);

/// Fraction of the voxels on the scan's sides that belong to the specimen: near 0 for a
/// cylinder inside the field of view, near 1 for a scan cut inside the specimen.
double side_coverage(const volume::Volume<std::uint8_t>& specimen);

} // namespace tomodem::segment
