// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Choosing sizes from a wanted number of spheres: the mesh edge for mesh-cube, and the radius
// scale that brings a packing of a given mesh to the wanted count (pack-spheres --spheres).
#include "packer/jerier_packer.hpp"

namespace tomodem::packer {

/// Spheres pack_jerier places in `box` from a mesh of mean edge L with
/// radius_range_from_ratio(L, ratio); an empirical fit (see sizing.cpp).
double expected_sphere_count(const packing::Box& box, double mean_edge_m, double ratio);

/// The mean edge giving `spheres` spheres (the inverse of expected_sphere_count).
double mean_edge_for_count(const packing::Box& box, double spheres, double ratio);

struct CountFit {
    PackResult result;
    int packings = 0;        // packings run
    double radius_scale = 1; // applied to options.radius
};

/// Packs with options.radius scaled (ratio kept) until the count lies within `tolerance`
/// (relative) of `target`; the packing closest to it after at most `max_packings`.
CountFit pack_to_count(const mesh::TetMesh& mesh, const PackerOptions& options, double target,
                       double tolerance = 0.02, int max_packings = 8,
                       const PackProgress& progress = {});

} // namespace tomodem::packer
