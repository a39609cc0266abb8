// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Laguerre (power) cells of a sphere assembly clipped to its box: the cell of sphere i is the
// set of points x with |x - c_i|^2 - r_i^2 <= |x - c_j|^2 - r_j^2 for all j. They tile the box,
// so cell volumes weight the phases of the assembly (paper Table 1 and Figure 4b). The
// neighbours come from CGAL's regular triangulation (kept in laguerre.cpp); each cell is the
// box clipped by the power planes of its neighbours.
#include "core/vec3.hpp"
#include "packing/packing.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tomodem::tag {

/// A convex polyhedron: faces list vertex indices counter-clockwise seen from outside.
struct Polyhedron {
    std::vector<Vec3> vertices;
    std::vector<std::vector<int>> faces;
    std::vector<std::int64_t>
        face_neighbour; // the sphere across each face, or -1 - k for box face k
    double volume() const;
};

struct LaguerreDiagram {
    std::vector<double> volume_m3;                      // per sphere; 0 for a hidden sphere
    std::vector<std::array<std::int64_t, 2>> adjacency; // spheres whose cells share a face, i < j
    std::vector<Polyhedron> cells;                      // per sphere, if geometry was kept
    // Per sphere, the voxels of the lattice (if one was given) whose centres its cell holds,
    // as indices into the lattice range (x fastest).
    std::vector<std::vector<std::int64_t>> voxels;
};

/// Voxel centres at (i + 1/2) voxel size, i in [lo, hi) on each axis.
struct VoxelLattice {
    Vec3 voxel_size_m{1, 1, 1};
    std::array<std::int64_t, 3> lo{0, 0, 0}, hi{0, 0, 0};
};

/// `keep_cells` keeps the polyhedra (for write_laguerre_vtu); otherwise only volumes and
/// adjacency are returned. With `voxels`, each voxel centre inside the box goes to the cell of
/// smallest power distance |x - c_i|^2 - r_i^2 (ties to the lower index). `threads` 0 for
/// OpenMP's default.
LaguerreDiagram laguerre_diagram(const std::vector<Vec3>& centres, const std::vector<double>& radii,
                                 const packing::Box& box, bool keep_cells, int threads = 0,
                                 const VoxelLattice* voxels = nullptr);

/// Clips a convex polyhedron to the half-space n.x <= offset (exposed for tests).
void clip(Polyhedron& cell, const Vec3& normal, double offset, std::int64_t neighbour);

/// The polyhedron of a box, its faces tagged -1 - k (k = 2 axis + side).
Polyhedron box_polyhedron(const packing::Box& box);

struct CellArray {
    std::string name;
    std::vector<std::int32_t> values; // per cell
};

/// The cells as VTK polyhedra with integer cell arrays (phase, ids, ...) and the volume.
void write_laguerre_vtu(const std::filesystem::path& path, const LaguerreDiagram& diagram,
                        const std::vector<CellArray>& arrays, const std::string& provenance_json);

} // namespace tomodem::tag
