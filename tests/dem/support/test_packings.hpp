// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Packings the dem tests and benchmarks build for themselves: regular lattices and small random
// ones, so dem-run is tested without the packing stage.
#include "packing/packing.hpp"

#include <cstdint>

namespace tomodem::dem::test {

/// n_x × n_y × n_z equal spheres of radius r on a simple cubic lattice of spacing 2r, touching;
/// the box is the lattice's bounding box.
packing::Packing simple_cubic(int nx, int ny, int nz, double r);

/// A face-centred cubic arrangement of `cells`³ unit cells (4 spheres each) with nearest-neighbour
/// distance 2r, radii drawn uniformly in r (1 ± radius_spread) and centres moved by up to
/// `jitter` · r on each axis: disordered, dense, about 12 neighbours per sphere.
packing::Packing jittered_fcc(int cells, double r, double radius_spread, double jitter,
                              std::uint64_t seed);

/// One large sphere of radius ratio · r at the centre of a jittered_fcc of small spheres of
/// radius r (those it would overlap removed): a radius ratio of `ratio` in one packing.
packing::Packing bidisperse(int cells, double r, double ratio, std::uint64_t seed);

/// A random dense packing of about `spheres` spheres in a cube of edge `edge` (m), radius ratio
/// `ratio`, made as pack-spheres makes it (CGAL mesh, Jerier packer): the specimens the pipelines
/// give dem-run. Deterministic.
packing::Packing random_packing(double spheres, double edge, double ratio);

/// Marks spheres inside `count` balls of radius `ball_radius` (random centres) as aggregate,
/// one aggregate id per ball, the rest mortar.
void tag_aggregates(packing::Packing& p, int count, double ball_radius, std::uint64_t seed);

} // namespace tomodem::dem::test
