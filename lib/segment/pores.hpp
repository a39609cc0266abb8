// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Entrapped porosity segmentation (paper §2.1, Figure 1): a gray-level threshold identified so
// that the pore fraction of the specimen matches a target porosity measured experimentally (or
// given explicitly), then background removal, then removal of pores below a minimum size.
#include "segment/background.hpp"
#include "volume/volume.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tomodem::segment {

struct PoreOptions {
    double porosity = 0.035;           // target pore fraction of the specimen volume
    std::optional<int> threshold_gray; // explicit threshold instead: pores are gray <= it
    bool remove_background = true;     // false: the whole scan is specimen (a cube cut inside it)
    BackgroundMode mode = BackgroundMode::slice;
    std::optional<int> air_threshold_gray; // air is gray <= it; default from Otsu's split
    // Face-connected pores with fewer voxels are dropped, inside the porosity match. Noise
    // below the matched threshold makes speckles of 1-2 voxels that took part of the porosity
    // budget (160^3 make-phantom scans: 1278 pores found for 587 at noise 2500, 1999 for 629 at
    // noise 900 and blur 0.8; with 8, 580 and 602); 8 voxels, a 2-voxel cube, stays well below
    // any pore a DEM model resolves.
    std::uint64_t min_pore_voxels = 8;
};

struct PoreSegmentation {
    volume::Volume<std::uint8_t> specimen; // 1 = material or pore
    volume::Volume<std::uint8_t> pores;    // 1 = pore (always inside the specimen)
    std::optional<int> air_threshold_gray; // absent when the background is kept
    double air_split_effectiveness = 0;    // Otsu's eta of the air/material split
    std::optional<int> threshold_gray;     // absent when no voxel is a pore (target 0)
    std::uint64_t specimen_voxels = 0, pore_voxels = 0;
    double porosity = 0;                // pore_voxels / specimen_voxels
    std::size_t pore_count = 0;         // pores kept
    std::size_t removed_pore_count = 0; // pores below min_pore_voxels
    std::uint64_t removed_pore_voxels = 0;
    double side_coverage = 0; // see segment::side_coverage
    std::vector<std::string> warnings;
};

/// Below this Otsu effectiveness the scan is taken to show no air/material contrast.
inline constexpr double min_air_split_effectiveness = 0.8;

/// With a porosity target, the threshold is the gray level at which the pores kept (after the
/// size filter) come closest to the target: the kept pore volume grows monotonically with the
/// threshold, so a bisection over gray levels finds it. Throws InputError for a uniform scan,
/// a scan without air/material contrast (unless the background is kept or the air threshold
/// given) and a scan in which no specimen remains.
PoreSegmentation segment_pores(const volume::Volume<std::uint16_t>& gray,
                               const PoreOptions& options);

} // namespace tomodem::segment
