// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/scan_input.hpp"

#include "core/error.hpp"

#include <cmath>

namespace tomodem::segment {

volume::ScanReadOptions scan_read_options(const std::vector<double>& v) {
    volume::ScanReadOptions read;
    if (v.empty())
        return read;
    if (v.size() != 1 && v.size() != 3)
        throw InputError("--voxel-size takes 1 value (cubic voxels) or 3 (x y z)");
    for (double x : v)
        if (!(x > 0) || !std::isfinite(x))
            throw InputError("--voxel-size must be positive");
    read.voxel_size_m = v.size() == 1 ? std::array<double, 3>{v[0], v[0], v[0]}
                                      : std::array<double, 3>{v[0], v[1], v[2]};
    return read;
}

} // namespace tomodem::segment
