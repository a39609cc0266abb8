// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <omp.h>
#include <vector>

namespace tomodem::segment {

namespace {

constexpr float far = std::numeric_limits<float>::infinity();

/// Squared distances within one slice: along x from each voxel to the nearest set voxel of its
/// row (two sweeps), then a min-plus over the rows within reach along y.
class SliceDistance {
public:
    SliceDistance(const volume::Volume<std::uint8_t>& set, double radius)
        : set_(set), nx_(set.dims.nx), ny_(set.dims.ny), row_(static_cast<std::size_t>(nx_)),
          along_x_(static_cast<std::size_t>(nx_ * ny_)) {
        const double wy = set.voxel_size_m[1] / set.voxel_size_m[0];
        reach_y_ = static_cast<std::int64_t>(std::floor(radius / wy));
        for (std::int64_t d = 0; d <= reach_y_; ++d)
            offset_y_.push_back(static_cast<float>(wy * wy * static_cast<double>(d * d)));
        reach_x_ = static_cast<std::int64_t>(std::floor(radius));
    }

    /// Squared distances of slice z into out (nx * ny values, far beyond the reach).
    void compute(std::int64_t z, float* out) {
        const std::uint8_t* s = set_.values.data() + static_cast<std::size_t>(z * nx_ * ny_);
        for (std::int64_t y = 0; y < ny_; ++y) {
            const std::uint8_t* m = s + y * nx_;
            float* a = along_x_.data() + y * nx_;
            std::int64_t last = -1 - reach_x_ - 1;
            for (std::int64_t x = 0; x < nx_; ++x) {
                if (m[x])
                    last = x;
                row_[static_cast<std::size_t>(x)] = x - last;
            }
            last = nx_ + reach_x_ + 1;
            for (std::int64_t x = nx_ - 1; x >= 0; --x) {
                if (m[x])
                    last = x;
                const std::int64_t d = std::min(row_[static_cast<std::size_t>(x)], last - x);
                a[x] = d <= reach_x_ ? static_cast<float>(d * d) : far;
            }
        }
        for (std::int64_t y = 0; y < ny_; ++y) {
            float* o = out + y * nx_;
            std::copy(along_x_.data() + y * nx_, along_x_.data() + (y + 1) * nx_, o);
            for (std::int64_t d = 1; d <= reach_y_; ++d) {
                const float add = offset_y_[static_cast<std::size_t>(d)];
                for (std::int64_t y2 : {y - d, y + d}) {
                    if (y2 < 0 || y2 >= ny_)
                        continue;
                    const float* a = along_x_.data() + y2 * nx_;
                    for (std::int64_t x = 0; x < nx_; ++x)
                        o[x] = std::min(o[x], a[x] + add);
                }
            }
        }
    }

private:
    const volume::Volume<std::uint8_t>& set_;
    std::int64_t nx_, ny_, reach_x_ = 0, reach_y_ = 0;
    std::vector<std::int64_t> row_;
    std::vector<float> along_x_, offset_y_;
};

} // namespace

volume::Volume<std::uint8_t> within_distance(const volume::Volume<std::uint8_t>& set,
                                             double radius) {
    const auto& d = set.dims;
    volume::Volume<std::uint8_t> out(d, set.voxel_size_m, 0);
    if (set.size() == 0 || !(radius >= 0))
        return out;
    const double wz = set.voxel_size_m[2] / set.voxel_size_m[0];
    const auto reach_z = static_cast<std::int64_t>(std::floor(radius / wz));
    const auto limit = static_cast<float>(radius * radius * (1 + 1e-9));
    const auto plane = static_cast<std::size_t>(d.nx * d.ny);
    const std::int64_t ring = 2 * reach_z + 1;
    const std::int64_t slabs = std::min<std::int64_t>(omp_get_max_threads(), d.nz);
#pragma omp parallel for schedule(static, 1)
    for (std::int64_t slab = 0; slab < slabs; ++slab) {
        const std::int64_t z0 = d.nz * slab / slabs, z1 = d.nz * (slab + 1) / slabs;
        SliceDistance slice(set, radius);
        // Squared in-slice distances of slices z - reach .. z + reach, slice k in slot k % ring.
        std::vector<float> slots(static_cast<std::size_t>(ring) * plane);
        std::vector<float> best(plane);
        auto slot = [&](std::int64_t k) {
            return slots.data() + static_cast<std::size_t>(k % ring) * plane;
        };
        for (std::int64_t k = std::max<std::int64_t>(0, z0 - reach_z);
             k < std::min(d.nz, z0 + reach_z); ++k)
            slice.compute(k, slot(k));
        for (std::int64_t z = z0; z < z1; ++z) {
            if (z + reach_z < d.nz)
                slice.compute(z + reach_z, slot(z + reach_z));
            std::copy(slot(z), slot(z) + plane, best.begin());
            for (std::int64_t dz = 1; dz <= reach_z; ++dz) {
                const auto add = static_cast<float>(wz * wz * static_cast<double>(dz * dz));
                for (std::int64_t k : {z - dz, z + dz}) {
                    if (k < 0 || k >= d.nz)
                        continue;
                    const float* s = slot(k);
                    for (std::size_t i = 0; i < plane; ++i)
                        best[i] = std::min(best[i], s[i] + add);
                }
            }
            std::uint8_t* o = out.values.data() + static_cast<std::size_t>(z) * plane;
            for (std::size_t i = 0; i < plane; ++i)
                o[i] = best[i] <= limit;
        }
    }
    return out;
}

namespace {

/// In place along one line: f[i] <- min_j f[j] + (w (i - j))^2, over n values (far stays far
/// where every value is far). v and z are the caller's scratch of n and n + 1 values.
void lower_envelope(double* f, std::int64_t n, double w2, std::vector<std::int64_t>& v,
                    std::vector<double>& z, std::vector<double>& out) {
    const double inf = std::numeric_limits<double>::infinity();
    std::int64_t k = -1;
    for (std::int64_t q = 0; q < n; ++q) {
        if (f[q] == inf)
            continue;
        // Intersection of the parabolas rooted at q and at v[k].
        auto meet = [&](std::int64_t p) {
            return ((f[q] + w2 * static_cast<double>(q * q)) -
                    (f[p] + w2 * static_cast<double>(p * p))) /
                   (2 * w2 * static_cast<double>(q - p));
        };
        double s = -inf;
        while (k >= 0 &&
               (s = meet(v[static_cast<std::size_t>(k)])) <= z[static_cast<std::size_t>(k)])
            --k;
        ++k;
        v[static_cast<std::size_t>(k)] = q;
        z[static_cast<std::size_t>(k)] = k == 0 ? -inf : s;
        z[static_cast<std::size_t>(k + 1)] = inf;
    }
    if (k < 0)
        return;
    std::int64_t j = 0;
    for (std::int64_t q = 0; q < n; ++q) {
        while (z[static_cast<std::size_t>(j + 1)] < static_cast<double>(q))
            ++j;
        const auto p = v[static_cast<std::size_t>(j)];
        out[static_cast<std::size_t>(q)] = f[p] + w2 * static_cast<double>((q - p) * (q - p));
    }
    std::copy(out.begin(), out.begin() + n, f);
}

} // namespace

volume::Volume<float> distance_to_unset(const volume::Volume<std::uint8_t>& set) {
    const auto& d = set.dims;
    // Squared distances in x voxel units, in place: single precision between the passes keeps
    // a 1024^3 scan's transform at 4 GiB; each line is worked in double.
    volume::Volume<float> dist(d, set.voxel_size_m, 0.0f);
    if (dist.size() == 0)
        return dist;
    float* sq = dist.values.data();
    const std::int64_t nx = d.nx, ny = d.ny, nz = d.nz;

    // Along x the sources are the row's own unset voxels: two sweeps give the nearest one.
    constexpr std::int64_t none = std::numeric_limits<std::int64_t>::max() / 4;
#pragma omp parallel
    {
        std::vector<std::int64_t> before(static_cast<std::size_t>(nx));
#pragma omp for schedule(static)
        for (std::int64_t r = 0; r < ny * nz; ++r) {
            const std::uint8_t* m = set.values.data() + r * nx;
            std::int64_t last = -none;
            for (std::int64_t x = 0; x < nx; ++x) {
                if (!m[x])
                    last = x;
                before[static_cast<std::size_t>(x)] = x - last;
            }
            float* o = sq + r * nx;
            std::int64_t next = nx + none;
            for (std::int64_t x = nx - 1; x >= 0; --x) {
                if (!m[x])
                    next = x;
                const std::int64_t gap = std::min(before[static_cast<std::size_t>(x)], next - x);
                o[x] = gap >= none ? far : static_cast<float>(gap * gap);
            }
        }
    }

    // Along y and z the lines are strided: a tile of `tile` neighbouring lines (consecutive x)
    // is read row by row into contiguous lines, so each cache line read serves the whole tile.
    constexpr std::int64_t tile = 16;
    const auto along = [&](int axis, std::int64_t len, std::int64_t stride, std::int64_t outer,
                           std::int64_t outer_stride) {
        const double w = set.voxel_size_m[static_cast<std::size_t>(axis)] / set.voxel_size_m[0];
        const std::int64_t tiles_x = (nx + tile - 1) / tile;
#pragma omp parallel
        {
            const auto m = static_cast<std::size_t>(len);
            std::vector<double> lines(m * tile), out(m), z(m + 1);
            std::vector<std::int64_t> v(m);
#pragma omp for schedule(static)
            for (std::int64_t t = 0; t < outer * tiles_x; ++t) {
                const std::int64_t x0 = (t % tiles_x) * tile, width = std::min(tile, nx - x0);
                float* base = sq + (t / tiles_x) * outer_stride + x0;
                for (std::int64_t i = 0; i < len; ++i)
                    for (std::int64_t k = 0; k < width; ++k)
                        lines[static_cast<std::size_t>(k * len + i)] = base[i * stride + k];
                for (std::int64_t k = 0; k < width; ++k)
                    lower_envelope(lines.data() + k * len, len, w * w, v, z, out);
                for (std::int64_t i = 0; i < len; ++i)
                    for (std::int64_t k = 0; k < width; ++k)
                        base[i * stride + k] =
                            static_cast<float>(lines[static_cast<std::size_t>(k * len + i)]);
            }
        }
    };
    along(1, ny, nx, nz, nx * ny);
    along(2, nz, nx * ny, ny, nx);

    const double to_m = set.voxel_size_m[0];
    const auto n = static_cast<std::int64_t>(dist.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i)
        sq[i] = static_cast<float>(std::sqrt(static_cast<double>(sq[i])) * to_m);
    return dist;
}

} // namespace tomodem::segment
