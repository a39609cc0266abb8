// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// 3-D connected components of a binary mask, face-connected (6-neighbourhood, skimage's
// connectivity=1), for small-object removal and border tests.
//
// The mask is stored as runs of consecutive set voxels along x; runs are merged with a
// union-find against the overlapping runs of the row below (y - 1) and the slice below (z - 1).
// Memory is a few bytes per run, not per voxel, so a 1024^3 mask labels in well under a GiB.
#include "volume/volume.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace tomodem::segment {

class Components {
public:
    /// Labels the voxels where mask != 0. Labels are numbered in the order of each
    /// component's first voxel (z, then y, then x), so they do not depend on the thread count.
    explicit Components(const volume::Volume<std::uint8_t>& mask);

    std::size_t count() const { return voxels_.size(); }
    /// Voxels of component c.
    std::uint64_t voxels(std::size_t c) const { return voxels_[c]; }
    /// True if component c reaches a side of the scan (x = 0, x = nx-1, y = 0 or y = ny-1).
    bool touches_side(std::size_t c) const { return touches_side_[c] != 0; }

    /// The voxels [lo, hi) along x, y and z that hold component c.
    struct Bounds {
        std::array<std::int64_t, 3> lo, hi;
    };
    const Bounds& bounds(std::size_t c) const { return bounds_[c]; }

    /// Sets to `value` every voxel of `out` that belongs to a component c with select[c] true.
    void paint(volume::Volume<std::uint8_t>& out, const std::vector<bool>& select,
               std::uint8_t value) const;
    /// Component c + 1 at each of its voxels, 0 elsewhere.
    volume::Volume<std::int32_t> ids() const;

private:
    struct Run {
        std::int32_t x0, x1; // [x0, x1)
    };
    volume::Dims dims_;
    std::array<double, 3> voxel_size_m_;
    std::vector<std::uint64_t>
        row_start_; // runs of row (y, z) are [row_start_[r], row_start_[r+1])
    std::vector<Run> runs_;
    std::vector<std::uint32_t> label_; // per run
    std::vector<std::uint64_t> voxels_;
    std::vector<std::uint8_t> touches_side_;
    std::vector<Bounds> bounds_;
};

} // namespace tomodem::segment
