// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A dense voxel volume, x varying fastest, with its voxel size in metres.
// Voxel (i, j, k) covers [i, i+1) x [j, j+1) x [k, k+1) voxel sizes, so its centre is at
// ((i + 1/2) sx, (j + 1/2) sy, (k + 1/2) sz) in the scan frame (metres).
#include "core/phase.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tomodem::volume {

struct Dims {
    std::int64_t nx = 0, ny = 0, nz = 0;
    std::size_t count() const { return static_cast<std::size_t>(nx * ny * nz); }
    bool operator==(const Dims& o) const { return nx == o.nx && ny == o.ny && nz == o.nz; }
    bool operator!=(const Dims& o) const { return !(*this == o); }
};

template <class T> struct Volume {
    Dims dims;
    std::array<double, 3> voxel_size_m{1.0, 1.0, 1.0};
    std::vector<T> values;

    Volume() = default;
    Volume(Dims d, std::array<double, 3> voxel_size, T fill = T{})
        : dims(d), voxel_size_m(voxel_size), values(d.count(), fill) {}

    std::size_t index(std::int64_t x, std::int64_t y, std::int64_t z) const {
        return static_cast<std::size_t>(x + dims.nx * (y + dims.ny * z));
    }
    T& operator()(std::int64_t x, std::int64_t y, std::int64_t z) { return values[index(x, y, z)]; }
    const T& operator()(std::int64_t x, std::int64_t y, std::int64_t z) const {
        return values[index(x, y, z)];
    }
    std::size_t size() const { return values.size(); }
    std::size_t slice_size() const { return static_cast<std::size_t>(dims.nx * dims.ny); }
    double voxel_volume_m3() const { return voxel_size_m[0] * voxel_size_m[1] * voxel_size_m[2]; }
};

/// Voxel sizes equal to a part in a million (sizes round-trip through mm and text).
inline bool same_voxel_size(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    for (std::size_t i = 0; i < 3; ++i)
        if (!(std::fabs(a[i] - b[i]) <= 1e-6 * std::fmax(a[i], b[i])))
            return false;
    return true;
}

using tomodem::Phase;
using tomodem::phase_name;

} // namespace tomodem::volume
