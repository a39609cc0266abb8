// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/engine/neighbour_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace tomodem::dem::engine {

namespace {

struct Grid {
    Vec3 origin;
    double cell = 1;
    std::array<std::int64_t, 3> dims{1, 1, 1};
    std::vector<std::int32_t> start; // per cell, into `items` (CSR)
    std::vector<std::int32_t> items;

    std::array<std::int64_t, 3> cell_of(const Vec3& x) const {
        std::array<std::int64_t, 3> c;
        for (int a = 0; a < 3; ++a)
            c[a] = std::clamp<std::int64_t>(
                static_cast<std::int64_t>(std::floor((x[a] - origin[a]) / cell)), 0, dims[a] - 1);
        return c;
    }
    std::int64_t index(const std::array<std::int64_t, 3>& c) const {
        return (c[2] * dims[1] + c[1]) * dims[0] + c[0];
    }
};

/// Whether `left_out` (empty, or one flag per sphere) keeps sphere i out of the search.
bool is_left_out(const std::vector<std::uint8_t>& left_out, std::size_t i) {
    return !left_out.empty() && left_out[i] != 0;
}

Grid build_grid(const std::vector<Vec3>& x, double cell,
                const std::vector<std::uint8_t>& left_out) {
    Grid g;
    const std::size_t n = x.size();
    const auto in = [&](std::size_t i) { return !is_left_out(left_out, i); };
    Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
    for (std::size_t i = 0; i < n; ++i)
        if (in(i)) {
            lo = lo.cwiseMin(x[i]);
            hi = hi.cwiseMax(x[i]);
        }
    // Never more cells than about 8 per sphere, whatever the cell size asked for.
    const double volume = std::max((hi - lo).prod(), 1e-300);
    g.cell = std::max(cell, std::cbrt(volume / (8.0 * static_cast<double>(n))));
    g.origin = lo;
    for (int a = 0; a < 3; ++a)
        g.dims[a] =
            std::max<std::int64_t>(1, static_cast<std::int64_t>((hi[a] - lo[a]) / g.cell) + 1);
    const std::size_t cells = static_cast<std::size_t>(g.dims[0] * g.dims[1] * g.dims[2]);
    std::vector<std::int64_t> cell_of(n);
    g.start.assign(cells + 1, 0);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i)
        if (in(i)) {
            cell_of[i] = g.index(g.cell_of(x[i]));
            ++g.start[static_cast<std::size_t>(cell_of[i]) + 1];
            ++kept;
        }
    for (std::size_t c = 0; c < cells; ++c)
        g.start[c + 1] += g.start[c];
    g.items.resize(kept);
    std::vector<std::int32_t> fill(g.start.begin(), g.start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
        if (in(i))
            g.items[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] =
                static_cast<std::int32_t>(i);
    return g;
}

} // namespace

std::vector<PairWithRatio> find_close_pairs(const std::vector<Vec3>& x,
                                            const std::vector<double>& r, double factor,
                                            double margin,
                                            const std::vector<std::uint8_t>& left_out) {
    const std::size_t n = x.size();
    if (n < 2 ||
        (!left_out.empty() && std::count(left_out.begin(), left_out.end(), std::uint8_t{0}) < 2))
        return {};
    std::vector<double> sorted_r(r);
    const std::size_t q = (n * 9) / 10;
    std::nth_element(sorted_r.begin(), sorted_r.begin() + static_cast<std::ptrdiff_t>(q),
                     sorted_r.end());
    const double typical = sorted_r[q];
    const double r_max = *std::max_element(r.begin(), r.end());
    const Grid g = build_grid(x, 2 * factor * typical + margin, left_out);

    auto consider = [&](std::int32_t a, std::int32_t b, std::vector<PairWithRatio>& dst) {
        const double sum = r[static_cast<std::size_t>(a)] + r[static_cast<std::size_t>(b)];
        const double d = (x[static_cast<std::size_t>(b)] - x[static_cast<std::size_t>(a)]).norm();
        if (d <= factor * sum + margin)
            dst.push_back({{std::min(a, b), std::max(a, b)}, d / sum});
    };
    std::vector<PairWithRatio> out;
#pragma omp parallel if (n >= min_parallel_items)
    {
        std::vector<PairWithRatio> mine;
        // Typical spheres scan the 27 neighbour cells for typical partners with a larger index;
        // large spheres scan every cell their range reaches, for all partners.
#pragma omp for schedule(dynamic, 256) nowait
        for (std::size_t ia = 0; ia < n; ++ia) {
            if (is_left_out(left_out, ia))
                continue;
            const auto a = static_cast<std::int32_t>(ia);
            const bool large = r[ia] > typical;
            const double reach = large ? factor * (r[ia] + r_max) + margin : g.cell;
            const Vec3 span = Vec3::Constant(reach);
            const auto lo = g.cell_of(x[ia] - span), hi = g.cell_of(x[ia] + span);
            for (std::int64_t cz = lo[2]; cz <= hi[2]; ++cz)
                for (std::int64_t cy = lo[1]; cy <= hi[1]; ++cy)
                    for (std::int64_t cx = lo[0]; cx <= hi[0]; ++cx) {
                        const auto c = static_cast<std::size_t>(g.index({cx, cy, cz}));
                        for (auto k = g.start[c]; k < g.start[c + 1]; ++k) {
                            const std::int32_t b = g.items[static_cast<std::size_t>(k)];
                            const bool b_large = r[static_cast<std::size_t>(b)] > typical;
                            // Each pair once: by the large sphere (the lower index if both
                            // are), or by the lower index among typical ones.
                            if (b == a || (!large && b_large) || (large == b_large && b < a))
                                continue;
                            consider(a, b, mine);
                        }
                    }
        }
#pragma omp critical(tomodem_dem_pairs)
        out.insert(out.end(), mine.begin(), mine.end());
    }
    std::sort(out.begin(), out.end(),
              [](const PairWithRatio& p, const PairWithRatio& q2) { return p.pair < q2.pair; });
    return out;
}

} // namespace tomodem::dem::engine
