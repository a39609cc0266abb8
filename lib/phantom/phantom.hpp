// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A synthetic CT scan of a cylindrical concrete specimen with its ground truth, built to have
// what the paper's segmentation relies on (its Figures 1-2): air around the cylinder; mortar
// with a fine granular texture (high local variance); large aggregates of varied size and
// elongation, homogeneous and slightly brighter, whose gray levels overlap the mortar's; dark
// entrapped pores; then partial-volume blur, radial cupping, ring artefacts and noise.
#include "volume/volume.hpp"

#include <cstdint>
#include <functional>

namespace tomodem::phantom {

struct PhantomOptions {
    volume::Dims dims{128, 128, 128};
    double voxel_size_m = 0.25e-3;
    double specimen_diameter_fraction = 0.9; // cylinder diameter / smaller lateral extent
    // Volume fractions of the specimen (R30A7 REV, paper Table 1); they must sum to 1.
    double mortar_fraction = 0.595;
    double aggregate_fraction = 0.37;
    double pore_fraction = 0.035;
    double aggregate_min_diameter_m = 2e-3;
    double aggregate_max_diameter_m = 8e-3;
    double aggregate_min_aspect = 0.5; // shortest / longest semi-axis
    // Aggregates stay a voxel apart unless they may touch, the harder case for separating them.
    bool touching_aggregates = false;
    double pore_min_diameter_m = 1e-3;
    double pore_max_diameter_m = 3e-3;
    // Gray levels (16-bit units).
    double air_level = 3000;
    double mortar_level = 27000;
    double mortar_texture_std = 3500;  // granular texture amplitude
    double texture_grain_voxels = 0.7; // sigma of the blur that makes the texture's grains
    double aggregate_level = 30500;
    double aggregate_level_spread = 800; // std of the mean level between aggregates
    double noise_std = 600;              // additive Gaussian noise
    double blur_sigma_voxels = 0.6;      // partial-volume blur
    double cupping = 0.06;               // relative darkening at the axis
    // Ring artefacts (a miscalibrated detector element): rings about the axis of rotation (the
    // scan's centre), at radii drawn uniformly over the field of view, Gaussian across with a
    // sigma of ring_width_voxels, offsets drawn from N(0, ring_amplitude), through every slice.
    int ring_count = 0;
    double ring_amplitude = 2000; // gray levels
    double ring_width_voxels = 0.5;
    std::uint64_t seed = 1;
    bool object_ids = false; // also fill Phantom::aggregate_ids and pore_ids
};

struct PhantomStats {
    std::size_t specimen_voxels = 0;
    double mortar_fraction = 0, aggregate_fraction = 0, pore_fraction = 0; // of the specimen
    std::size_t aggregate_count = 0, pore_count = 0;
    double gray_mean[4] = {0, 0, 0, 0}; // per volume::Phase, after blur and noise
    double gray_std[4] = {0, 0, 0, 0};
};

struct Phantom {
    volume::Volume<std::uint16_t> gray;
    volume::Volume<std::uint8_t> labels; // volume::Phase codes
    // With PhantomOptions::object_ids: each aggregate's voxels hold its id (1..aggregate_count,
    // in the order placed), each pore's its id (1..pore_count); 0 elsewhere. Empty otherwise.
    volume::Volume<std::int32_t> aggregate_ids, pore_ids;
    PhantomStats stats;
};

/// Throws InputError for inconsistent options. Deterministic for a given seed, whatever the
/// number of threads. `progress` receives the fraction done in [0, 1].
Phantom make_phantom(const PhantomOptions& options,
                     const std::function<void(double)>& progress = {});

} // namespace tomodem::phantom
