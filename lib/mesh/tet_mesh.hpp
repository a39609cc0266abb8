// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A tetrahedral mesh of a box (the input of the Jerier packer) with its topology and quality
// measures. Lengths in metres.
#include "core/vec3.hpp"
#include "packing/packing.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tomodem::mesh {

using Box = packing::Box;

struct TetMesh {
    std::vector<Vec3> nodes;                             // m
    std::vector<std::array<std::int64_t, 4>> tetrahedra; // node indices, positive volume
    Box box;                                             // the box the mesh fills, m
};

/// Unique edges and faces of a mesh. Faces list their tetrahedra: a face with one owner lies on
/// the boundary.
struct MeshTopology {
    std::vector<std::array<std::int64_t, 2>> edges;       // node pairs, first < second
    std::vector<std::array<std::int64_t, 3>> faces;       // sorted node triples
    std::vector<std::array<std::int64_t, 2>> face_owners; // tetrahedra, -1 for none
};

MeshTopology build_topology(const TetMesh& mesh);

/// Signed volume of a tetrahedron (positive when d sees a, b, c counter-clockwise).
double tetrahedron_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// The six interior dihedral angles of a tetrahedron, radians.
std::array<double, 6> dihedral_angles(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

struct MeshQuality {
    std::size_t nodes = 0, tetrahedra = 0, edges = 0, boundary_faces = 0;
    double edge_min_m = 0, edge_mean_m = 0, edge_max_m = 0, edge_std_m = 0;
    double dihedral_min_deg = 0, dihedral_mean_deg = 0, dihedral_max_deg = 0;
    double sliver_angle_deg = 0; // a tetrahedron with a dihedral angle below this is a sliver
    std::size_t slivers = 0;
    double radius_edge_ratio_max = 0; // circumradius / shortest edge; 0.61 for a regular tet
    double volume_m3 = 0;             // sum of the tetrahedra, equals the box volume
};

MeshQuality measure_quality(const TetMesh& mesh, double sliver_angle_deg = 10.0);

/// Throws InputError naming `source` and the first problem: an index out of range, a node
/// outside the box, a tetrahedron of (numerically) zero volume, a mesh that does not fill its
/// box. Tetrahedra of negative orientation are accepted (reorient() fixes them).
void validate(const TetMesh& mesh, const std::string& source);

/// Swaps two nodes of every negatively oriented tetrahedron.
void reorient(TetMesh& mesh);

} // namespace tomodem::mesh
