// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The geometric sphere packer of Jerier et al. 2009 (Granular Matter 11:43-52), as in YADE's
// SpherePadder pad_5() + densify(): spheres at the mesh nodes and edge middles, overlaps
// cancelled, then spheres seeded on the faces, at the tetrahedron centres and near their
// vertices, each moved and sized to touch four neighbours (spheres or box faces), then void
// filling on the Delaunay triangulation of the centres until no sphere fits.
//
// Deviations from SpherePadder, all for the box specimen:
// - the box faces are exact planes (SpherePadder used huge virtual spheres and warns that this
//   is buggy): a sphere may touch them, never cross them; node and edge spheres crossing a face
//   become the largest sphere inside both them and the box (SpherePadder's rule); for void
//   filling, the spheres near a face are mirrored in it so that the Delaunay cells reach it;
// - void filling keeps one triangulation and examines only the cells created since the last
//   pass (a cell whose four spheres are unchanged cannot gain room);
// - overlaps are cancelled in one Jacobi pass (each sphere takes its worst factor), which is
//   order independent;
// - a void-filling sphere whose tangent radius exceeds rmax is kept at rmax instead of dropped;
// - placement runs in blocks of cells coloured so that same-coloured blocks never share a
//   neighbour: the result depends on the seed, not on the number of threads.
#include "mesh/tet_mesh.hpp"
#include "packing/packing.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace tomodem::packer {

struct RadiusRange {
    double min_m = 0, max_m = 0;
};

/// SpherePadder's setRadiusRatio: mean radius = factor x mean edge, rmax / rmin = ratio.
RadiusRange radius_range_from_ratio(double mean_edge_m, double ratio,
                                    double mean_radius_factor = 0.125);

/// Where a sphere was first seeded.
enum class Origin : std::uint8_t { node, edge, face, tet_centre, tet_vertex, void_fill };
inline constexpr int origin_count = 6;
const char* origin_name(Origin o);

struct PackerOptions {
    RadiusRange radius;
    double max_overlap_rate = 1e-4; // allowed overlap, relative to rmin
    int neighbours = 9;             // nearest neighbours considered for 4-contact placement
    int combinations_max = 15;      // of the C(9, 4) = 126 quadruples, tried in order
    int fill_iterations_max = 50;   // void-filling passes (each adds spheres to new voids)
    std::uint64_t seed = 1;         // edge spheres above rmax get a random radius
    int threads = 0;                // 0: OpenMP's default
};

struct StageReport {
    std::string stage;
    std::size_t added = 0;     // spheres added (or re-placed) by the stage
    std::size_t removed = 0;   // spheres removed by the stage
    std::size_t total = 0;     // spheres after the stage
    double solid_fraction = 0; // after the stage
    double seconds = 0;
};

struct PackResult {
    packing::Packing packing;   // ids 0..N-1, untagged
    std::vector<Origin> origin; // per sphere
    std::vector<StageReport> stages;
    int fill_iterations = 0;
};

using PackProgress = std::function<void(const std::string& stage, std::size_t spheres)>;

/// Throws InputError for a bad radius range (min <= 0, min > max) or one that cannot pack the
/// box (rmax larger than half the smallest box extent).
PackResult pack_jerier(const mesh::TetMesh& mesh, const PackerOptions& options,
                       const PackProgress& progress = {});

} // namespace tomodem::packer
