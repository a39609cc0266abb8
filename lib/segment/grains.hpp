// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Touching aggregates separated into grains, and the measures of labelled objects.
//
// Blur and the restore rule join aggregates a voxel apart, and aggregates may touch, so one
// connected component of the aggregate mask can hold several grains. The split is the classic
// one for touching convex particles: a marker-based watershed of the Euclidean distance map of
// the mask. Each grain's interior is a hill of the map, and two grains meet at a neck lower than
// both hills. Markers are the regional maxima of the h-maxima transform of the map (its
// reconstruction by dilation from map - h), so a hill that rises less than h above the saddle
// joining it to a higher one (a bump of a rough boundary, a lobe along an elongated grain) is
// no grain of its own. The flood runs down the map from the markers, restricted to the mask and
// 6-connected (the connectivity of segment::Components and of tag-phases): every mask voxel
// gets one grain's id and none is lost to watershed lines, so phase fractions do not change.
#include "volume/volume.hpp"

#include <cstdint>
#include <vector>

namespace tomodem::segment {

/// Grain ids 1..n at the voxels of `mask`, 0 elsewhere, numbered in the order of each marker's
/// first voxel (z, then y, then x). h_m, in metres, is the dynamic a hill of the distance map
/// needs to seed a grain. A grain of equivalent diameter below min_diameter_m is a splinter of
/// the split, not an aggregate: it joins the grain of at least that size it shares most voxel
/// faces with (kept if it touches none). Deterministic: the connected components of the mask
/// are split in parallel, each on its own (they cannot exchange voxels), and the flood breaks
/// ties of equal distance in the order voxels were queued.
volume::Volume<std::int32_t> separate_grains(const volume::Volume<std::uint8_t>& mask, double h_m,
                                             double min_diameter_m = 0);

/// An object's size and shape. The surface is estimated from the voxel faces between the object
/// and anything else (another object, no object, outside the scan): their area overestimates a
/// smooth surface by 3/2 on average over orientations (the mean of |n_x| + |n_y| + |n_z| on the
/// unit sphere), so surface_m2 is 2/3 of it. Sphericity is Wadell's, the surface of the sphere
/// of the same volume over the object's, pi^(1/3) (6 V)^(2/3) / A: about 1 for a ball, less for
/// elongated or rough objects. The 3/2 holds on average over orientations: one object aligned
/// with the axes reads high (a rod of aspect 3 along x: 0.91 for 0.85), and small ones may
/// exceed 1 slightly.
struct ObjectMeasures {
    std::uint64_t voxels = 0;
    double volume_m3 = 0, equivalent_diameter_m = 0, surface_m2 = 0, sphericity = 0;
};

/// Measures of objects 1..max id of `ids`, at index id - 1 (zero voxels for an absent id).
std::vector<ObjectMeasures> measure_objects(const volume::Volume<std::int32_t>& ids);

} // namespace tomodem::segment
