// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_packings.hpp"

#include "mesh/box_mesher.hpp"
#include "mesh/tet_mesh.hpp"
#include "packer/jerier_packer.hpp"
#include "packer/sizing.hpp"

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

packing::Packing bidisperse(int cells, double r, double ratio, std::uint64_t seed) {
    const auto small = jittered_fcc(cells, r, 0.1, 0.2, seed);
    std::array<double, 3> centre;
    for (int a = 0; a < 3; ++a)
        centre[a] = 0.5 * (small.box.min[a] + small.box.max[a]);
    const double big = ratio * r;
    packing::Packing p;
    p.add(centre, big);
    for (std::size_t i = 0; i < small.size(); ++i) {
        double d2 = 0;
        for (int a = 0; a < 3; ++a)
            d2 += (small.position[i][a] - centre[a]) * (small.position[i][a] - centre[a]);
        if (std::sqrt(d2) >= big + small.radius[i])
            p.add(small.position[i], small.radius[i]);
    }
    p.box = small.box;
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

packing::Packing random_packing(double spheres, double edge, double ratio) {
    mesh::BoxMeshOptions mo;
    mo.box.max = {edge, edge, edge};
    mo.target_edge_m =
        packer::mean_edge_for_count(packing::Box{{0, 0, 0}, {edge, edge, edge}}, spheres, ratio);
    const auto m = mesh::mesh_box(mo);
    packer::PackerOptions po;
    po.radius = packer::radius_range_from_ratio(mesh::measure_quality(m.mesh).edge_mean_m, ratio);
    return packer::pack_to_count(m.mesh, po, spheres).result.packing;
}

} // namespace tomodem::dem::test
