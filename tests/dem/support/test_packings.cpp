#include "test_packings.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace tomodem::dem::test {

namespace {

void fit_box(packing::Packing& p) {
    for (int a = 0; a < 3; ++a) {
        p.box.min[a] = INFINITY;
        p.box.max[a] = -INFINITY;
    }
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int a = 0; a < 3; ++a) {
            p.box.min[a] = std::min(p.box.min[a], p.position[i][a] - p.radius[i]);
            p.box.max[a] = std::max(p.box.max[a], p.position[i][a] + p.radius[i]);
        }
}

} // namespace

packing::Packing simple_cubic(int nx, int ny, int nz, double r) {
    packing::Packing p;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                p.add({r * (2 * i + 1), r * (2 * j + 1), r * (2 * k + 1)}, r);
    p.box.min = {0, 0, 0};
    p.box.max = {2 * r * nx, 2 * r * ny, 2 * r * nz};
    return p;
}

packing::Packing jittered_fcc(int cells, double r, double radius_spread, double jitter,
                              std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double a = 2 * r * std::sqrt(2.0); // cube edge for nearest-neighbour distance 2r
    const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    packing::Packing p;
    for (int k = 0; k < cells; ++k)
        for (int j = 0; j < cells; ++j)
            for (int i = 0; i < cells; ++i)
                for (const auto& b : basis) {
                    std::array<double, 3> x{(i + b[0] + 0.25) * a, (j + b[1] + 0.25) * a,
                                            (k + b[2] + 0.25) * a};
                    for (double& c : x)
                        c += jitter * r * u(rng);
                    p.add(x, r * (1 + radius_spread * u(rng)));
                }
    // Flat faces, as a packing against box walls has: the outer layer touches the box.
    const double lo = 0.25 * a, hi = (cells - 0.25) * a;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            if (p.position[i][c] < lo + r)
                p.position[i][c] = lo - r + p.radius[i];
            if (p.position[i][c] > hi - r)
                p.position[i][c] = hi + r - p.radius[i];
        }
    fit_box(p);
    return p;
}

packing::Packing bidisperse(int n, double r_large, double ratio) {
    packing::Packing p;
    const double spacing = 2.6 * r_large;
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                p.add({spacing * (i + 0.5), spacing * (j + 0.5), spacing * (k + 0.5)}, r_large);
    const std::size_t large = p.size();
    const double rs = r_large / ratio;
    const int fine = static_cast<int>(std::floor(n * spacing / (2 * rs)));
    for (int k = 0; k < fine; ++k)
        for (int j = 0; j < fine; ++j)
            for (int i = 0; i < fine; ++i) {
                const std::array<double, 3> x{rs * (2 * i + 1), rs * (2 * j + 1), rs * (2 * k + 1)};
                bool free = true;
                for (std::size_t s = 0; s < large && free; ++s) {
                    double d2 = 0;
                    for (int c = 0; c < 3; ++c)
                        d2 += (x[c] - p.position[s][c]) * (x[c] - p.position[s][c]);
                    free = d2 >= (r_large + rs) * (r_large + rs) * (1 - 1e-9);
                }
                if (free)
                    p.add(x, rs);
            }
    fit_box(p);
    return p;
}

void tag_aggregates(packing::Packing& p, int count, double ball_radius, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<std::array<double, 3>> centres;
    for (int c = 0; c < count; ++c) {
        std::array<double, 3> x;
        for (int a = 0; a < 3; ++a)
            x[a] = std::uniform_real_distribution<double>(p.box.min[a], p.box.max[a])(rng);
        centres.push_back(x);
    }
    p.aggregate_id.assign(p.size(), -1);
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.phase[i] = 1;
        for (std::size_t c = 0; c < centres.size(); ++c) {
            double d2 = 0;
            for (int a = 0; a < 3; ++a)
                d2 += (p.position[i][a] - centres[c][a]) * (p.position[i][a] - centres[c][a]);
            if (d2 < ball_radius * ball_radius) {
                p.phase[i] = 2;
                p.aggregate_id[i] = static_cast<std::int32_t>(c);
                break;
            }
        }
    }
}

} // namespace tomodem::dem::test
