// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the segmentation tools share about their scan input.
#include "volume/scan_io.hpp"

#include <vector>

namespace tomodem::segment {

inline constexpr const char* scan_input_help =
    "CT scan: directory of TIFF/PNG slices, multipage TIFF (8/16/32-bit integers or float32), "
    ".mhd, or .vdb (FloatGrid 'gray'); intensities that are not integers in 0..65535 are mapped "
    "linearly onto them";
inline constexpr const char* voxel_size_help =
    "Voxel size in m (1 value, or 3 for x y z), when the scan does not state it";

/// Read options from a --voxel-size argument: none, 1 value (cubic voxels) or 3 (x, y, z), in m;
/// throws InputError for another count or a value that is not positive.
volume::ScanReadOptions scan_read_options(const std::vector<double>& voxel_size_m);

} // namespace tomodem::segment
