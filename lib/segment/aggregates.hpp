// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Aggregates segmentation (paper §2.1, Figures 2-3): the aggregates are the homogeneous regions
// of the scan, so a cubic standard-deviation filter turns them into the low peak of a two-peak
// histogram; the threshold is the valley between the peaks; pores are removed and only the
// large aggregates are kept.
//
// A window straddling an aggregate's boundary mixes in mortar and reads high, so the filtered
// volume thresholded at the valley is the aggregates eroded by about the window's half-width
// (Dice ~0.6 and an aggregate fraction 20 % too low on make-phantom scans: the `window`
// boundary rule). The default `restore` rule puts the boundary back: its "cores" are the window
// centres whose window is homogeneous (std at most t_core, between the aggregate peak and the
// std of a window with one face layer of aggregate-bright mortar), and the aggregates are the
// material voxels within sqrt(2) r of a core, r being the window's half-width: about the mean
// depth at which a homogeneous cubic window leaves a convex aggregate (r face-on, sqrt(3) r
// corner-on). t_core's two constants were calibrated on four 256^3 phantoms (noise std 600, 900
// and 1200) and checked on seeds never used for it; `make segmentation-report` measures the
// result for several windows, both rules and twice the noise.
#include "segment/grains.hpp"
#include "segment/histogram.hpp"
#include "segment/local_std.hpp"
#include "volume/volume.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace tomodem::segment {

enum class AggregateBoundary {
    restore, // cores of homogeneous windows grown back by the window's erosion depth (default)
    window,  // the paper's plain threshold of the filtered volume, for comparison
};

struct AggregateOptions {
    BoxWindow window = BoxWindow::cubic(2);
    std::optional<double> threshold_std; // overrides the valley, gray levels
    AggregateBoundary boundary = AggregateBoundary::restore;
    double min_diameter_m = 1.5e-3; // smaller aggregates (equivalent diameter) dropped
    // Dynamic of the distance map that seeds a grain (segment::separate_grains); 0 keeps each
    // connected component as one aggregate. 0.25 mm was tuned on 160^3 make-phantom scans of
    // 0.25 mm voxels (seeds 1 and 2, and 3 with touching aggregates; held-out checks in
    // segment-aggregates' docs): 0.1 mm split grains at the distance map's one-voxel
    // staircase (counts 7-11 % high), 0.5 mm and more merged touching grains (12-24 % low).
    // Below a voxel it seeds at that staircase, so coarser scans want about one voxel.
    double grain_h_m = 0.25e-3;
    std::size_t histogram_bins = 256;
    double histogram_quantile = 0.995; // upper end of the histogram range
};

struct AggregateSegmentation {
    volume::Volume<std::uint8_t> aggregates; // 1 = aggregate
    Histogram std_histogram;                 // of the filtered volume in the material
    TwoPeaks peaks;                          // found (or, with a threshold given, the modes)
    double threshold_std = 0;                // valley (or given), gray levels
    double low_peak_std = 0, high_peak_std = 0;
    double core_threshold_std = 0; // t_core
    double restore_radius_m = 0;   // 0 with AggregateBoundary::window
    std::uint64_t material_voxels = 0, aggregate_voxels = 0;
    std::size_t removed_count = 0; // aggregates below min_diameter_m
    std::uint64_t removed_voxels = 0;
    volume::Volume<std::int32_t> aggregate_ids; // 1..n per aggregate, 0 elsewhere
    std::vector<ObjectMeasures> grains;         // of aggregate id k + 1 at k
    std::vector<double> diameters_m;            // equivalent diameters of the aggregates
};

/// `material` is the specimen without its pores (volume::Phase mortar-or-aggregate voxels).
/// Throws InputError when the histogram has no two peaks and no threshold is given (the
/// message suggests --threshold), or when the material is empty.
AggregateSegmentation segment_aggregates(const volume::Volume<std::uint16_t>& gray,
                                         const volume::Volume<std::uint8_t>& material,
                                         const AggregateOptions& options);

/// The window of `side_voxels` along x whose extent along y and z is the closest odd number of
/// voxels to the same length, so the window is cubic in millimetres for non-cubic voxels.
BoxWindow cubic_window_mm(int side_voxels, const std::array<double, 3>& voxel_size_m);

/// Equivalent diameter (of the sphere of the same volume), m.
double equivalent_diameter_m(std::uint64_t voxels, const std::array<double, 3>& voxel_size_m);

} // namespace tomodem::segment
