// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// NRRD (teem.sourceforge.net/nrrd/format.html), as 3D Slicer, ITK, ParaView and pynrrd write
// it: a text header, then the voxels in the same file (.nrrd) or in the one its `data file`
// names (.nhdr); raw or gzip encoding; 8/16/32-bit integers or 32-bit floats (internal to
// volume/: read_scan and the write_nrrd functions of scan_io.hpp use it).
#include "volume/raw_volume.hpp"
#include "volume/scan_io.hpp"

#include <filesystem>

namespace tomodem::volume {

/// Reads `header` and its voxels into `raw` (native byte order). The scan it returns has the
/// format, the voxel size (spacings or the lengths of the space directions, in their units,
/// millimetres where none is given, as Slicer and ITK read them), the first voxel's centre
/// (space origin) and the notes, not yet the gray levels. Throws InputError naming the file.
Scan read_nrrd(const std::filesystem::path& header, RawVolume& raw);

} // namespace tomodem::volume
