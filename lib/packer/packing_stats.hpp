// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The figures by which a packing is judged (Jerier et al. 2009, section 4): solid fraction,
// overlaps, radius distribution, coordination and isotropy of the pair directions.
#include "packing/packing.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace tomodem::packer {

struct PackingStats {
    std::size_t spheres = 0;
    double radius_min_m = 0, radius_mean_m = 0, radius_max_m = 0, radius_std_m = 0;
    std::vector<double> radius_bin_edges_m; // histogram of radii, bins between min and max
    std::vector<std::size_t> radius_bin_counts;

    double solid_fraction = 0; // sphere volume / box volume (all spheres lie inside the box)
    // Solid fraction inside a probe sphere at the box centre that keeps 4 mean radii from the
    // faces, free of the wall effect (SpherePadder's getMeanSolidFraction); 0 if none fits.
    double solid_fraction_core = 0;
    double core_probe_radius_m = 0;

    double max_overlap_m = 0;         // largest ra + rb - d over all pairs (<= 0 if none)
    double max_overlap_over_rmin = 0; // the same over the smallest radius
    double max_face_crossing_m = 0;   // largest r - (distance to a box face); <= 0 inside
    double contact_gap_m = 0;         // pairs closer than this are contacts
    double mean_coordination = 0;     // contacts per sphere

    // Fabric of the unit vectors n of all pairs with d < 1.5 (ra + rb): F = <n (x) n>,
    // (xx, yy, zz, xy, yz, zx); anisotropy = |F - tr(F)/3 I| / tr(F) (Frobenius norm).
    std::size_t fabric_pairs = 0;
    std::array<double, 6> fabric{0, 0, 0, 0, 0, 0};
    double fabric_anisotropy = 0;
    // A cubic lattice hides from the second-order fabric; the fourth-order index
    // (<nx^4 + ny^4 + nz^4> - 3/5) / (2/5) is 0 for isotropic directions, 1 along the axes.
    double cubic_anisotropy = 0;
};

/// `bins` radius classes; `threads` 0 for OpenMP's default.
PackingStats measure_packing(const packing::Packing& packing, int bins = 10, int threads = 0);

} // namespace tomodem::packer
