// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/local_std.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace tomodem::segment {

namespace {

using Gray = volume::Volume<std::uint16_t>;
using Mask = volume::Volume<std::uint8_t>;
__extension__ typedef __int128 int128;

// Every partial sum is an integer. While the numerator n*S2 - S1^2 (up to n^2 * 65535^2) stays
// below 2^53, that is for windows of at most 1448 voxels (11^3), sums and numerator are held
// exactly in doubles, which vectorize; larger windows accumulate in int64 and form the
// numerator in 128 bits.
constexpr std::int64_t max_voxels_for_double = 1448;

/// Voxels of a window of half-width r centred on i in [0, n), clipped at both ends.
inline std::int64_t clipped_count(std::int64_t i, std::int64_t r, std::int64_t n) {
    return std::min(i + r, n - 1) - std::max<std::int64_t>(i - r, 0) + 1;
}

/// sqrt(n*S2 - S1^2) / n for a row: the population standard deviation of n values with sums S1
/// and S2. n*S2 >= S1^2 exactly (Cauchy-Schwarz), and n = 0 gives 0.
template <class Acc>
void std_row(const Acc* n, const Acc* s1, const Acc* s2, float* out, std::int64_t count) {
    if constexpr (std::is_same_v<Acc, double>) {
        for (std::int64_t x = 0; x < count; ++x) {
            const double denominator = n[x] < 1 ? 1.0 : n[x]; // written so that it vectorizes
            out[x] = static_cast<float>(std::sqrt(n[x] * s2[x] - s1[x] * s1[x]) / denominator);
        }
    } else {
        for (std::int64_t x = 0; x < count; ++x) {
            const double numerator =
                static_cast<double>(int128{n[x]} * s2[x] - int128{s1[x]} * s1[x]);
            out[x] = static_cast<float>(std::sqrt(numerator) /
                                        static_cast<double>(std::max<std::int64_t>(n[x], 1)));
        }
    }
}

/// Filters output slices [z0, z1) in three separable passes of running sums: along z over the
/// raw values (one slice of sums per (x, y), updated with the slice entering and the slice
/// leaving the window), along y over those (one row), along x over that row.
template <bool Masked, class Acc>
void filter_slab(const Gray& gray, const Mask* support, const BoxWindow& w, std::int64_t z0,
                 std::int64_t z1, volume::Volume<float>& out) {
    const std::int64_t nx = gray.dims.nx, ny = gray.dims.ny, nz = gray.dims.nz;
    const auto plane = static_cast<std::size_t>(nx * ny);
    const auto row = static_cast<std::size_t>(nx);
    const std::uint16_t* g = gray.values.data();
    const std::uint8_t* m = Masked ? support->values.data() : nullptr;

    // z-window sums per (x, y); y-window sums of a row; x-window sums of a row.
    std::vector<Acc> z1s(plane, 0), z2s(plane, 0), zns(Masked ? plane : 0, 0);
    std::vector<Acc> y1(row), y2(row), yn(Masked ? row : 0);
    std::vector<Acc> b1(row), b2(row), bn(row);
    std::vector<Acc> count_x(row);
    for (std::int64_t x = 0; x < nx; ++x)
        count_x[static_cast<std::size_t>(x)] = static_cast<Acc>(clipped_count(x, w.rx, nx));

    // Adds (sign +1) or removes (-1) row y of slice k to the z-window sums.
    auto z_update = [&](std::int64_t k, std::int64_t y, Acc sign) {
        const std::size_t at = static_cast<std::size_t>(y * nx);
        const std::uint16_t* v = g + static_cast<std::size_t>(k) * plane + at;
        Acc *t1 = z1s.data() + at, *t2 = z2s.data() + at;
        if constexpr (Masked) {
            const std::uint8_t* s = m + static_cast<std::size_t>(k) * plane + at;
            Acc* tn = zns.data() + at;
            for (std::int64_t x = 0; x < nx; ++x) {
                const Acc in = s[x] != 0 ? sign : Acc{0};
                const Acc a = static_cast<Acc>(v[x]);
                t1[x] += in * a;
                t2[x] += in * a * a;
                tn[x] += in;
            }
        } else {
            for (std::int64_t x = 0; x < nx; ++x) {
                const Acc a = static_cast<Acc>(v[x]);
                t1[x] += sign * a;
                t2[x] += sign * a * a;
            }
        }
    };
    auto y_update = [&](std::int64_t y, Acc sign) {
        const std::size_t at = static_cast<std::size_t>(y * nx);
        for (std::int64_t x = 0; x < nx; ++x) {
            y1[static_cast<std::size_t>(x)] += sign * z1s[at + static_cast<std::size_t>(x)];
            y2[static_cast<std::size_t>(x)] += sign * z2s[at + static_cast<std::size_t>(x)];
        }
        if constexpr (Masked)
            for (std::int64_t x = 0; x < nx; ++x)
                yn[static_cast<std::size_t>(x)] += sign * zns[at + static_cast<std::size_t>(x)];
    };
    // x-window running sums of a row: the window grows at the head, slides, shrinks at the tail.
    auto x_box = [&] {
        const std::int64_t r = std::min<std::int64_t>(w.rx, nx - 1);
        Acc s1 = 0, s2 = 0, sn = 0;
        auto add = [&](std::int64_t x) {
            const auto u = static_cast<std::size_t>(x);
            s1 += y1[u];
            s2 += y2[u];
            if constexpr (Masked)
                sn += yn[u];
        };
        auto remove = [&](std::int64_t x) {
            const auto u = static_cast<std::size_t>(x);
            s1 -= y1[u];
            s2 -= y2[u];
            if constexpr (Masked)
                sn -= yn[u];
        };
        auto store = [&](std::int64_t x) {
            const auto u = static_cast<std::size_t>(x);
            b1[u] = s1;
            b2[u] = s2;
            if constexpr (Masked)
                bn[u] = sn;
        };
        for (std::int64_t x = 0; x < r; ++x)
            add(x);
        std::int64_t x = 0;
        for (; x + r < nx && x - r - 1 < 0; ++x) { // head
            add(x + r);
            store(x);
        }
        for (; x + r < nx; ++x) { // body
            add(x + r);
            remove(x - r - 1);
            store(x);
        }
        for (; x < nx; ++x) { // tail
            if (x - r - 1 >= 0)
                remove(x - r - 1);
            store(x);
        }
    };

    // z-window sums for slice z0, but for its last slice, which the loop adds as it enters.
    const std::int64_t first = std::max<std::int64_t>(z0 - w.rz, 0);
    for (std::int64_t k = first; k < std::min(z0 + w.rz, nz); ++k)
        for (std::int64_t y = 0; y < ny; ++y)
            z_update(k, y, Acc{1});

    for (std::int64_t z = z0; z < z1; ++z) {
        const std::int64_t in = z + w.rz, gone = z - w.rz - 1;
        const bool has_in = in < nz, has_gone = gone >= first;
        // Each row of the z sums is brought to slice z just before the y window reaches it.
        auto z_row = [&](std::int64_t y) {
            if (has_in)
                z_update(in, y, Acc{1});
            if (has_gone)
                z_update(gone, y, Acc{-1});
        };
        std::fill(y1.begin(), y1.end(), Acc{0});
        std::fill(y2.begin(), y2.end(), Acc{0});
        std::fill(yn.begin(), yn.end(), Acc{0});
        for (std::int64_t y = 0; y <= std::min<std::int64_t>(w.ry, ny - 1); ++y) {
            z_row(y);
            y_update(y, Acc{1});
        }
        const auto count_z = static_cast<Acc>(clipped_count(z, w.rz, nz));
        float* o = out.values.data() + static_cast<std::size_t>(z) * plane;
        for (std::int64_t y = 0; y < ny; ++y) {
            if (y > 0) {
                if (y + w.ry < ny) {
                    z_row(y + w.ry);
                    y_update(y + w.ry, Acc{1});
                }
                if (y - w.ry - 1 >= 0)
                    y_update(y - w.ry - 1, Acc{-1});
            }
            x_box();
            if constexpr (!Masked) {
                const Acc count_yz = static_cast<Acc>(clipped_count(y, w.ry, ny)) * count_z;
                for (std::size_t x = 0; x < row; ++x)
                    bn[x] = count_x[x] * count_yz;
            }
            std_row(bn.data(), b1.data(), b2.data(), o + static_cast<std::size_t>(y * nx), nx);
        }
    }
}

void check_arguments(const Gray& gray, const BoxWindow& w, const Mask* support) {
    if (w.rx < 0 || w.ry < 0 || w.rz < 0)
        throw std::invalid_argument("local_std: window radii must be non-negative");
    if (support && support->dims != gray.dims)
        throw std::invalid_argument("local_std: the support mask and the scan differ in size");
}

std::int64_t max_window_voxels(const volume::Dims& d, const BoxWindow& w) {
    return std::min<std::int64_t>(w.side_x(), d.nx) * std::min<std::int64_t>(w.side_y(), d.ny) *
           std::min<std::int64_t>(w.side_z(), d.nz);
}

} // namespace

volume::Volume<float> local_std(const Gray& gray, const BoxWindow& w, const Mask* support) {
    volume::Volume<float> out;
    local_std(gray, w, support, out);
    return out;
}

void local_std(const Gray& gray, const BoxWindow& w, const Mask* support,
               volume::Volume<float>& out) {
    check_arguments(gray, w, support);
    out.dims = gray.dims;
    out.voxel_size_m = gray.voxel_size_m;
    out.values.resize(gray.size());
    if (gray.size() == 0)
        return;
    const bool exact_in_double = max_window_voxels(gray.dims, w) <= max_voxels_for_double;
    const std::int64_t nz = gray.dims.nz;
    // One contiguous slab of slices per thread; each slab pays rz extra slice updates to start.
    const std::int64_t slabs = std::min<std::int64_t>(omp_get_max_threads(), nz);
#pragma omp parallel for schedule(static, 1)
    for (std::int64_t s = 0; s < slabs; ++s) {
        const std::int64_t z0 = nz * s / slabs, z1 = nz * (s + 1) / slabs;
        if (support)
            exact_in_double ? filter_slab<true, double>(gray, support, w, z0, z1, out)
                            : filter_slab<true, std::int64_t>(gray, support, w, z0, z1, out);
        else
            exact_in_double ? filter_slab<false, double>(gray, support, w, z0, z1, out)
                            : filter_slab<false, std::int64_t>(gray, support, w, z0, z1, out);
    }
}

volume::Volume<float> local_std_naive(const Gray& gray, const BoxWindow& w, const Mask* support) {
    check_arguments(gray, w, support);
    volume::Volume<float> out;
    out.dims = gray.dims;
    out.voxel_size_m = gray.voxel_size_m;
    out.values.resize(gray.size());
    const auto& d = gray.dims;
#pragma omp parallel for schedule(static)
    for (std::int64_t z = 0; z < d.nz; ++z)
        for (std::int64_t y = 0; y < d.ny; ++y)
            for (std::int64_t x = 0; x < d.nx; ++x) {
                std::int64_t n = 0, s1 = 0, s2 = 0;
                for (std::int64_t k = std::max<std::int64_t>(z - w.rz, 0);
                     k <= std::min(z + w.rz, d.nz - 1); ++k)
                    for (std::int64_t j = std::max<std::int64_t>(y - w.ry, 0);
                         j <= std::min(y + w.ry, d.ny - 1); ++j)
                        for (std::int64_t i = std::max<std::int64_t>(x - w.rx, 0);
                             i <= std::min(x + w.rx, d.nx - 1); ++i) {
                            const auto idx = gray.index(i, j, k);
                            if (support && support->values[idx] == 0)
                                continue;
                            const std::int64_t v = gray.values[idx];
                            ++n;
                            s1 += v;
                            s2 += v * v;
                        }
                std_row(&n, &s1, &s2, &out(x, y, z), 1);
            }
    return out;
}

} // namespace tomodem::segment
