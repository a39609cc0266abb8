// SPDX-License-Identifier: GPL-3.0-or-later
#include "packer/packing_stats.hpp"

#include "core/constants.hpp"
#include "packer/neighbour_grid.hpp"
#include "packer/sphere_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>

namespace tomodem::packer {

PackingStats measure_packing(const packing::Packing& p, int bins, int threads) {
    PackingStats st;
    const std::size_t n = p.size();
    st.spheres = n;
    if (n == 0)
        return st;
    const int nt = threads > 0 ? threads : omp_get_max_threads();

    double sum = 0, sum2 = 0, volume = 0;
    st.radius_min_m = HUGE_VAL;
    for (double r : p.radius) {
        st.radius_min_m = std::min(st.radius_min_m, r);
        st.radius_max_m = std::max(st.radius_max_m, r);
        sum += r;
        sum2 += r * r;
        volume += sphere_volume(r);
    }
    st.radius_mean_m = sum / static_cast<double>(n);
    st.radius_std_m = std::sqrt(
        std::max(0.0, sum2 / static_cast<double>(n) - st.radius_mean_m * st.radius_mean_m));
    st.solid_fraction = volume / p.box.volume();
    bins = std::max(1, bins);
    const double width = (st.radius_max_m - st.radius_min_m) / bins;
    for (int b = 0; b <= bins; ++b)
        st.radius_bin_edges_m.push_back(st.radius_min_m + b * width);
    st.radius_bin_counts.assign(static_cast<std::size_t>(bins), 0);
    for (double r : p.radius) {
        const int b =
            width > 0 ? std::min(bins - 1, static_cast<int>((r - st.radius_min_m) / width)) : 0;
        ++st.radius_bin_counts[static_cast<std::size_t>(b)];
    }

    st.max_face_crossing_m = -HUGE_VAL;
    for (std::size_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a)
            st.max_face_crossing_m =
                std::max({st.max_face_crossing_m, p.radius[i] - (p.position[i][a] - p.box.min[a]),
                          p.radius[i] - (p.box.max[a] - p.position[i][a])});

    // Probe sphere for the core solid fraction.
    Vec3 centre;
    double half_min = HUGE_VAL;
    for (int a = 0; a < 3; ++a) {
        centre[a] = 0.5 * (p.box.min[a] + p.box.max[a]);
        half_min = std::min(half_min, 0.5 * (p.box.max[a] - p.box.min[a]));
    }
    st.core_probe_radius_m = std::max(0.0, half_min - 4 * st.radius_mean_m);

    // Pairs within 1.5 (ra + rb) <= 3 rmax lie in neighbouring cells of edge 3 rmax. The
    // spheres are copied in cell order (cache friendly) and each cell meets the 13 cells of
    // its upper half-shell once.
    const NeighbourGrid grid(p.box, 3 * st.radius_max_m);
    const auto& dims = grid.dims();
    const std::size_t ncell = grid.cell_count();
    std::vector<std::size_t> start(ncell + 1, 0);
    std::vector<std::size_t> cell_of(n);
    for (std::size_t i = 0; i < n; ++i) {
        cell_of[i] = static_cast<std::size_t>(grid.cell(grid.coords(p.position[i])));
        ++start[cell_of[i] + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c)
        start[c + 1] += start[c];
    std::vector<Vec3> pos(n);
    std::vector<double> rad(n);
    {
        std::vector<std::size_t> fill(start.begin(), start.end() - 1);
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t k = fill[cell_of[i]]++;
            pos[k] = p.position[i];
            rad[k] = p.radius[i];
        }
    }
    st.contact_gap_m = 1e-4 * st.radius_min_m;
    double overlap = -HUGE_VAL, probe_solid = 0, m4 = 0;
    std::size_t pairs = 0, contacts = 0;
    std::array<double, 6> f{0, 0, 0, 0, 0, 0};
    const double rp = st.core_probe_radius_m;
    const auto ncells = static_cast<std::int64_t>(ncell);
#pragma omp parallel num_threads(nt)
    {
        double ov = -HUGE_VAL, ps = 0, q4 = 0;
        std::size_t np = 0, nc = 0;
        std::array<double, 6> fl{0, 0, 0, 0, 0, 0};
        auto pair = [&](std::size_t i, std::size_t j) {
            const double dx = pos[j][0] - pos[i][0], dy = pos[j][1] - pos[i][1],
                         dz = pos[j][2] - pos[i][2];
            const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
            const double rs = rad[i] + rad[j];
            ov = std::max(ov, rs - d);
            if (d - rs <= st.contact_gap_m)
                ++nc;
            if (d < 1.5 * rs && d > 0) {
                const double x = dx / d, y = dy / d, z = dz / d;
                fl[0] += x * x;
                fl[1] += y * y;
                fl[2] += z * z;
                fl[3] += x * y;
                fl[4] += y * z;
                fl[5] += z * x;
                q4 += x * x * x * x + y * y * y * y + z * z * z * z;
                ++np;
            }
        };
#pragma omp for schedule(dynamic, 64)
        for (std::int64_t c = 0; c < ncells; ++c) {
            const std::int64_t cx = c % dims[0], cy = (c / dims[0]) % dims[1],
                               cz = c / (dims[0] * dims[1]);
            const auto c0 = static_cast<std::size_t>(c);
            for (std::size_t i = start[c0]; i < start[c0 + 1]; ++i) {
                if (rp > 0) {
                    const double dx = pos[i][0] - centre[0], dy = pos[i][1] - centre[1],
                                 dz = pos[i][2] - centre[2];
                    ps += lens_volume(rp, rad[i], std::sqrt(dx * dx + dy * dy + dz * dz));
                }
                for (std::size_t j = i + 1; j < start[c0 + 1]; ++j)
                    pair(i, j);
            }
            // The 13 neighbours that come after c in (z, y, x) order.
            for (int dz = 0; dz <= 1; ++dz)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        if (dz == 0 && (dy < 0 || (dy == 0 && dx <= 0)))
                            continue;
                        const std::int64_t x = cx + dx, y = cy + dy, z = cz + dz;
                        if (x < 0 || y < 0 || x >= dims[0] || y >= dims[1] || z >= dims[2])
                            continue;
                        const auto c1 = static_cast<std::size_t>(grid.cell({x, y, z}));
                        for (std::size_t i = start[c0]; i < start[c0 + 1]; ++i)
                            for (std::size_t j = start[c1]; j < start[c1 + 1]; ++j)
                                pair(i, j);
                    }
        }
#pragma omp critical
        {
            overlap = std::max(overlap, ov);
            probe_solid += ps;
            m4 += q4;
            pairs += np;
            contacts += nc;
            for (int k = 0; k < 6; ++k)
                f[k] += fl[k];
        }
    }
    st.max_overlap_m = overlap;
    st.max_overlap_over_rmin = overlap / st.radius_min_m;
    st.mean_coordination = 2.0 * static_cast<double>(contacts) / static_cast<double>(n);
    st.solid_fraction_core = rp > 0 ? probe_solid / sphere_volume(rp) : 0;
    st.fabric_pairs = pairs;
    if (pairs > 0) {
        for (int k = 0; k < 6; ++k)
            st.fabric[k] = f[k] / static_cast<double>(pairs);
        const double tr = st.fabric[0] + st.fabric[1] + st.fabric[2];
        const double d0 = st.fabric[0] - tr / 3, d1 = st.fabric[1] - tr / 3,
                     d2 = st.fabric[2] - tr / 3;
        st.fabric_anisotropy =
            std::sqrt(d0 * d0 + d1 * d1 + d2 * d2 +
                      2 * (st.fabric[3] * st.fabric[3] + st.fabric[4] * st.fabric[4] +
                           st.fabric[5] * st.fabric[5])) /
            tr;
        st.cubic_anisotropy = (m4 / static_cast<double>(pairs) - 0.6) / 0.4;
    }
    return st;
}

} // namespace tomodem::packer
