// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Quality tetrahedral mesh of a box with CGAL Mesh_3: the box surface is a polyhedral domain
// whose 12 edges are protected (so the sharp edges stay sharp), refined to a radius-edge ratio
// bound and a size bound, then Lloyd-smoothed, perturbed and exuded against slivers. CGAL stays
// inside box_mesher.cpp.
#include "mesh/tet_mesh.hpp"

#include <functional>

namespace tomodem::mesh {

struct BoxMeshOptions {
    Box box;
    double target_edge_m = 0;          // wanted mean edge length
    double facet_angle_deg = 25;       // lower bound on surface triangle angles
    double cell_radius_edge_ratio = 2; // CGAL's termination guarantee needs >= 2
    bool smooth = true;                // Lloyd smoothing (more regular, isotropic edges)
    int max_sizing_passes = 3;         // re-mesh with a corrected size until the mean edge fits
    double sizing_tolerance = 0.03;    // relative tolerance on the mean edge
};

struct BoxMeshResult {
    TetMesh mesh;
    int passes = 0;         // meshing passes run to hit the mean edge
    double cell_size_m = 0; // CGAL cell_size (circumradius bound) of the last pass
};

/// Throws InputError for a bad box or edge length (or one giving more than ~50 M tetrahedra).
/// Deterministic: CGAL's sequential mesher with its fixed seed.
BoxMeshResult mesh_box(const BoxMeshOptions& options,
                       const std::function<void(int pass, double mean_edge_m)>& on_pass = {});

} // namespace tomodem::mesh
