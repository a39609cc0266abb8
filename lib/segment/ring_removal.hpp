// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Ring artefacts removal. A miscalibrated detector element adds to the reconstruction an offset
// that depends only on the distance to the axis of rotation and changes over a voxel or two,
// while the material's own gray levels, once taken around a whole circle, change slowly with
// the radius. So, as in the polar-median methods (Sijbers and Postnov, Phys. Med. Biol. 49,
// 2004): the median gray level of each thin radial bin about the axis is taken per slice,
// then the median of those over a slab of slices; that profile minus its running median over
// `radial_window` bins is the rings, subtracted from every voxel (linear in the radius between
// bin centres). Rings wider than about half the window, and radial trends such as cupping, stay.
#include "volume/volume.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace tomodem::segment {

struct RingRemovalOptions {
    /// Axis of rotation in the slice's voxel coordinates (voxel (i, j) spans [i, i + 1) x
    /// [j, j + 1)), which may lie outside it; the slice's centre by default.
    std::optional<std::array<double, 2>> centre_voxels;
    int radial_window = 11; // voxels of radius, odd, >= 3
    // Width of the radial bins, voxels: a ring is about a voxel wide, so a profile of one-voxel
    // bins would blur it; the bins far from the axis still hold many pixels.
    double bin_voxels = 0.25;
    int slab = 65; // slices whose profiles' median is a slice's profile; odd, clipped at
                   // the scan's ends
    std::uint16_t max_value = 65535; // corrected values are clamped to [0, max_value]
};

struct RingRemoval {
    volume::Volume<std::uint16_t> gray;
    std::array<double, 2> centre_voxels{0, 0};
    double max_offset = 0; // largest |ring offset| subtracted, gray levels
    double rms_offset = 0; // over the bins of every slice
};

/// Throws InputError for a window or slab that is not odd and positive, or a centre more than
/// a slice's width away from the slice.
RingRemoval remove_rings(const volume::Volume<std::uint16_t>& gray,
                         const RingRemovalOptions& options = {});

} // namespace tomodem::segment
