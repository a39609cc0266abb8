// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/background.hpp"

#include "segment/components.hpp"

#include <opencv2/imgproc.hpp>
#include <vector>

namespace tomodem::segment {

using Mask = volume::Volume<std::uint8_t>;

namespace {

Mask air_mask(const volume::Volume<std::uint16_t>& gray, int air_threshold) {
    Mask air(gray.dims, gray.voxel_size_m, 0);
    const auto n = static_cast<std::int64_t>(gray.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i)
        air.values[static_cast<std::size_t>(i)] =
            gray.values[static_cast<std::size_t>(i)] <= air_threshold;
    return air;
}

/// Per slice: 4-connected air components (OpenCV) that reach the slice's border.
void remove_side_air_per_slice(const Mask& air, Mask& specimen) {
    const auto& d = air.dims;
    const int nx = static_cast<int>(d.nx), ny = static_cast<int>(d.ny);
#pragma omp parallel for schedule(dynamic)
    for (std::int64_t z = 0; z < d.nz; ++z) {
        const auto offset = static_cast<std::size_t>(z) * air.slice_size();
        const cv::Mat in(ny, nx, CV_8U, const_cast<std::uint8_t*>(air.values.data() + offset));
        cv::Mat labels;
        const int n = cv::connectedComponents(in, labels, 4, CV_32S);
        std::vector<char> side(static_cast<std::size_t>(n), 0);
        for (int x = 0; x < nx; ++x) {
            side[static_cast<std::size_t>(labels.at<int>(0, x))] = 1;
            side[static_cast<std::size_t>(labels.at<int>(ny - 1, x))] = 1;
        }
        for (int y = 0; y < ny; ++y) {
            side[static_cast<std::size_t>(labels.at<int>(y, 0))] = 1;
            side[static_cast<std::size_t>(labels.at<int>(y, nx - 1))] = 1;
        }
        side[0] = 0; // label 0 is the material
        std::uint8_t* out = specimen.values.data() + offset;
        for (int y = 0; y < ny; ++y) {
            const int* row = labels.ptr<int>(y);
            for (int x = 0; x < nx; ++x)
                if (side[static_cast<std::size_t>(row[x])])
                    out[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) +
                        static_cast<std::size_t>(x)] = 0;
        }
    }
}

void remove_side_air_in_volume(const Mask& air, Mask& specimen) {
    const Components parts(air);
    std::vector<bool> side(parts.count());
    for (std::size_t c = 0; c < parts.count(); ++c)
        side[c] = parts.touches_side(c);
    parts.paint(specimen, side, 0);
}

} // namespace

Mask specimen_mask(const volume::Volume<std::uint16_t>& gray, int air_threshold,
                   BackgroundMode mode) {
    const Mask air = air_mask(gray, air_threshold);
    Mask specimen(gray.dims, gray.voxel_size_m, 1);
    if (mode == BackgroundMode::slice)
        remove_side_air_per_slice(air, specimen);
    else
        remove_side_air_in_volume(air, specimen);
    return specimen;
}

double side_coverage(const Mask& specimen) {
    const auto& d = specimen.dims;
    std::uint64_t on_side = 0, inside = 0;
    auto visit = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
        ++on_side;
        inside += specimen(x, y, z) != 0;
    };
    for (std::int64_t z = 0; z < d.nz; ++z)
        for (std::int64_t y = 0; y < d.ny; ++y) {
            if (y == 0 || y == d.ny - 1) {
                for (std::int64_t x = 0; x < d.nx; ++x)
                    visit(x, y, z);
            } else {
                visit(0, y, z);
                if (d.nx > 1)
                    visit(d.nx - 1, y, z);
            }
        }
    return on_side ? static_cast<double>(inside) / static_cast<double>(on_side) : 0.0;
}

} // namespace tomodem::segment
