// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Overlay of a sphere packing on a segmented (phase-label) volume, paper section 2.3: the
// packing's box is placed in the scan frame, each sphere takes a phase, spheres in pores are
// removed, and each aggregate sphere records its aggregate: the segmentation's aggregate id
// (segment-aggregates splits touching aggregates), or else its connected component.
#include "packing/packing.hpp"
#include "tag/laguerre.hpp"
#include "volume/volume.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tomodem::tag {

using Labels = volume::Volume<std::uint8_t>;

enum class Rule {
    centre,  // the phase of the voxel holding the sphere centre (the paper)
    volume,  // the majority phase of the voxels whose centres lie in the sphere
    balanced // centre, then the interface cells that best hold another phase switch to it
             // until the cell-weighted fractions match the segmented cube's
};

/// Voxel index range [lo, hi) on each axis.
struct VoxelRange {
    std::array<std::int64_t, 3> lo{0, 0, 0}, hi{0, 0, 0};
    std::size_t count() const {
        return static_cast<std::size_t>((hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]));
    }
};

/// Throws InputError naming `source` if a label is not a phase code (0..3) or the volume
/// holds no specimen voxel.
void validate_labels(const Labels& labels, const std::string& source);

/// Centroid of the non-background voxels, m in the scan frame.
Vec3 specimen_centroid(const Labels& labels);

/// The voxels a box (scan frame, m) overlaps.
VoxelRange voxels_overlapping(const Labels& labels, const packing::Box& box);

/// Throws InputError unless `box` lies in the scan and covers no background voxel.
void check_inside_specimen(const Labels& labels, const packing::Box& box);

/// 6-connected components of the voxels of `phase` in `range`: a label per voxel of the range
/// (x fastest, -1 for other phases), numbered in scan order.
struct Components {
    VoxelRange range;
    std::vector<std::int32_t> label;
    std::int32_t count = 0;
    std::int32_t at(std::int64_t x, std::int64_t y, std::int64_t z) const;
};
Components connected_components(const Labels& labels, std::uint8_t phase, const VoxelRange& range);
/// The same from object ids (1..n, 0 for none) of the voxels of `phase`: label id - 1, count the
/// largest id. Throws InputError naming `source` if the ids differ in size from the labels or
/// a voxel of `phase` has no id.
Components components_from_ids(const Labels& labels, const volume::Volume<std::int32_t>& ids,
                               std::uint8_t phase, const VoxelRange& range,
                               const std::string& source);

struct PhaseFractions {
    double mortar = 0, aggregate = 0, pore = 0;
};

/// Phase fractions of the box, each voxel weighted by its overlap with the box.
PhaseFractions voxel_fractions(const Labels& labels, const packing::Box& box);

struct TagOptions {
    Rule rule = Rule::centre;
    std::optional<Vec3> centre_m; // where the box centre goes; default the specimen centroid
    bool keep_cells = false;      // keep the Laguerre polyhedra (for write_laguerre_vtu)
    int threads = 0;              // 0 for OpenMP's default
    // Aggregate ids of the labels' voxels (segment-aggregates' aggregate_ids), so that touching
    // aggregates stay apart; without them, an aggregate is a connected component.
    const volume::Volume<std::int32_t>* aggregate_ids = nullptr;
    std::string aggregate_ids_source; // named in errors
};

struct TagResult {
    packing::Packing tagged;           // scan frame, pores removed, phase and aggregate_id
    Vec3 offset_m{0, 0, 0};            // scan position = packing position + offset
    std::vector<std::uint8_t> phase;   // per input sphere, volume::Phase codes (3 = pore)
    std::vector<std::int32_t> pore_id; // per input sphere: pore component it lies in, or -1
    std::vector<std::int64_t> kept;    // per tagged sphere, its index in the input
    std::int32_t aggregates = 0;       // distinct aggregate ids among the tagged spheres
    Components pores;                  // pore components of the voxels the box overlaps
    LaguerreDiagram cells;             // of all input spheres, in the scan frame
    std::size_t switched = 0;          // spheres the balanced rule gave another phase
};

/// Throws InputError for a box outside the specimen or a packing whose size cannot be in the
/// scan's units (larger than the scan, or under two voxels wide).
TagResult tag_packing(const packing::Packing& packing, const Labels& labels,
                      const TagOptions& options);

} // namespace tomodem::tag
