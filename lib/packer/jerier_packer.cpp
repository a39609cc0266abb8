// SPDX-License-Identifier: GPL-3.0-or-later
#include "packer/jerier_packer.hpp"

#include "core/constants.hpp"
#include "core/error.hpp"
#include "packer/delaunay_cells.hpp"
#include "packer/neighbour_grid.hpp"
#include "packer/sphere_geometry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <omp.h>

namespace tomodem::packer {

RadiusRange radius_range_from_ratio(double mean_edge_m, double ratio, double mean_radius_factor) {
    if (!(ratio >= 1) || !std::isfinite(ratio))
        throw InputError(
            fmt::format("the radius ratio rmax/rmin must be at least 1, got {}", ratio));
    if (!(mean_edge_m > 0) || !(mean_radius_factor > 0))
        throw InputError("the mean edge length and mean radius factor must be positive");
    const double mean = mean_radius_factor * mean_edge_m;
    const double rmin = 2 * mean / (ratio + 1);
    return {rmin, 2 * mean - rmin};
}

const char* origin_name(Origin o) {
    switch (o) {
    case Origin::node:
        return "node";
    case Origin::edge:
        return "edge";
    case Origin::face:
        return "face";
    case Origin::tet_centre:
        return "tet_centre";
    case Origin::tet_vertex:
        return "tet_vertex";
    case Origin::void_fill:
        return "void_fill";
    }
    return "unknown";
}

namespace {

// Placement is scheduled on "units", pairs of grid cells (at least 2 rmax wide), grouped in blocks
// of 4^3 units. A placement reads within 3 rmax of its seed and within 2 rmax of the sphere it
// places, which must lie in a unit next to the seed's: reads stay within 2 units of the seed's
// unit and writes within 1, so two blocks one block apart never see each other's writes.
constexpr std::int64_t cells_per_unit = 2;
constexpr std::int64_t block_units = 4;
constexpr std::int64_t block_cells = block_units * cells_per_unit;

struct Neighbour {
    double gap;
    std::int64_t id; // sphere slot, or -1 - f for box face f
    bool operator<(const Neighbour& o) const { return gap != o.gap ? gap < o.gap : id < o.id; }
};

struct Ball {
    Vec3 c;
    double r; // 0 for an empty slot
};

struct Seed {
    Vec3 point;
    std::int64_t slot;
    double radius; // tentative radius (void filling), 0 when unused
};

std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

double uniform01(std::uint64_t seed, std::uint64_t index) {
    return static_cast<double>(splitmix64(seed * 0x2545f4914f6cdd1dULL ^ splitmix64(index)) >> 11) *
           0x1.0p-53;
}

/// The 4-subsets of {0..n-1} in lexicographic order (SpherePadder's combination table).
std::vector<std::array<int, 4>> quadruples(int n) {
    std::vector<std::array<int, 4>> q;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            for (int k = j + 1; k < n; ++k)
                for (int l = k + 1; l < n; ++l)
                    q.push_back({i, j, k, l});
    return q;
}

class Packer {
public:
    Packer(const mesh::TetMesh& mesh, const PackerOptions& o) : mesh_(mesh), o_(o), box_(mesh.box) {
        rmin_ = o.radius.min_m;
        rmax_ = o.radius.max_m;
        rmean_ = 0.5 * (rmin_ + rmax_);
        tol_ = o.max_overlap_rate * rmin_;
        box_eps_ = 1e-9 * rmin_;
        grid_ = NeighbourGrid(box_, rmax_);
        threads_ = o.threads > 0 ? o.threads : omp_get_max_threads();
        // SpherePadder orders each quadruple by position in the sorted list; the first
        // combinations_max of them are tried, so they all contain the two nearest neighbours.
        combos_ = quadruples(o.neighbours);
        if (static_cast<int>(combos_.size()) > o.combinations_max)
            combos_.resize(static_cast<std::size_t>(o.combinations_max));
    }

    PackResult run(const PackProgress& progress);

private:
    // --- geometry helpers -------------------------------------------------------------------
    double face_distance(const Vec3& p, int f) const {
        const int a = f / 2;
        return f % 2 == 0 ? p[a] - box_.min[a] : box_.max[a] - p[a];
    }
    Constraint face_constraint(int f) const {
        const int a = f / 2;
        Vec3 n{0, 0, 0};
        n[a] = f % 2 == 0 ? 1.0 : -1.0;
        return Constraint::plane(n, f % 2 == 0 ? box_.min[a] : -box_.max[a]);
    }
    CellCoord unit_of(const Vec3& p) const {
        const CellCoord c = grid_.coords(p);
        return {c[0] / cells_per_unit, c[1] / cells_per_unit, c[2] / cells_per_unit};
    }
    static bool within_one(const CellCoord& a, const CellCoord& b) {
        return std::abs(a[0] - b[0]) <= 1 && std::abs(a[1] - b[1]) <= 1 &&
               std::abs(a[2] - b[2]) <= 1;
    }
    /// A sphere (p, r) fits if it stays in the box, overlaps no sphere by more than the
    /// tolerance, and its unit neighbours the seed's (the condition blocks rely on).
    bool fits(const Vec3& p, double r, const CellCoord& seed_unit, std::int64_t exclude) const {
        for (int f = 0; f < 6; ++f)
            if (face_distance(p, f) < r - box_eps_)
                return false;
        if (!within_one(unit_of(p), seed_unit))
            return false;
        return !grid_.any_within(p, r + rmax_, [&](std::int64_t s) {
            return s != exclude && distance(p, s_[s].c) - r - s_[s].r < -tol_;
        });
    }
    /// Neighbours of a sphere (p, r) by gap: the spheres within 3 rmax and the box faces
    /// within 4 rmax.
    void sorted_neighbours(const Vec3& p, double r, std::vector<Neighbour>& out) const {
        out.clear();
        grid_.for_each_within(p, 3 * rmax_, [&](std::int64_t s) {
            out.push_back({distance(p, s_[s].c) - r - s_[s].r, s});
        });
        for (int f = 0; f < 6; ++f) {
            const double d = face_distance(p, f);
            if (d < 4 * rmax_)
                out.push_back({d - r, -1 - f});
        }
    }
    Constraint constraint_of(std::int64_t id) const {
        return id >= 0 ? Constraint::sphere(s_[id].c, s_[id].r)
                       : face_constraint(static_cast<int>(-1 - id));
    }

    /// SpherePadder's place_sphere_4contacts: a sphere seeded at p, tangent to four of its
    /// nearest neighbours.
    bool place_4contacts(const Seed& seed, std::vector<Neighbour>& nb) {
        const CellCoord unit = unit_of(seed.point);
        sorted_neighbours(seed.point, rmin_, nb);
        const std::size_t keep =
            std::min<std::size_t>(nb.size(), static_cast<std::size_t>(o_.neighbours));
        std::partial_sort(nb.begin(), nb.begin() + static_cast<std::ptrdiff_t>(keep), nb.end());
        std::array<TangentSphere, 2> sol;
        for (const auto& q : combos_) {
            if (static_cast<std::size_t>(q[3]) >= keep)
                continue;
            const std::array<Constraint, 4> con = {
                constraint_of(nb[q[0]].id), constraint_of(nb[q[1]].id), constraint_of(nb[q[2]].id),
                constraint_of(nb[q[3]].id)};
            const int n = tangent_spheres(con, sol);
            for (int i = 0; i < n; ++i) {
                const auto& s = sol[i];
                if (s.radius < rmin_ || s.radius > rmax_ ||
                    !fits(s.centre, s.radius, unit, seed.slot))
                    continue;
                commit(seed.slot, s.centre, s.radius);
                return true;
            }
        }
        return false;
    }

    /// A void-filling sphere at its tentative centre: kept if it overlaps nothing at its
    /// tentative radius, then grown until it touches its nearest neighbour (at most rmax).
    bool place_in_void(const Seed& seed, std::vector<Neighbour>&) {
        const Vec3& p = seed.point;
        double gap = HUGE_VAL; // smallest gap of the tentative sphere
        for (int f = 0; f < 6; ++f)
            gap = std::min(gap, face_distance(p, f) - seed.radius);
        if (gap < -box_eps_)
            return false;
        // Most candidates overlap a sphere placed from a neighbouring cell of the same void:
        // look for an overlap first, stopping at the first one, then for the nearest sphere
        // within reach of growth up to rmax.
        if (grid_.any_within(p, seed.radius + rmax_, [&](std::int64_t s) {
                return distance(p, s_[s].c) - seed.radius - s_[s].r < -tol_;
            }))
            return false;
        grid_.for_each_within(p, 2 * rmax_, [&](std::int64_t s) {
            gap = std::min(gap, distance(p, s_[s].c) - seed.radius - s_[s].r);
        });
        const double r = std::min(rmax_, seed.radius + gap);
        if (r < rmin_)
            return false;
        commit(seed.slot, p, r);
        return true;
    }

    void commit(std::int64_t slot, const Vec3& p, double r) {
        s_[slot].c = p;
        s_[slot].r = r;
        grid_.insert(slot, p);
    }

    std::int64_t new_slots(std::size_t n, Origin origin) {
        const auto base = static_cast<std::int64_t>(s_.size());
        s_.resize(s_.size() + n, Ball{{0, 0, 0}, 0});
        origin_.resize(origin_.size() + n, origin);
        grid_.reserve_slots(s_.size());
        return base;
    }

    void rebuild_grid() {
        grid_.clear();
        grid_.reserve_slots(s_.size());
        for (std::size_t s = 0; s < s_.size(); ++s)
            if (s_[s].r > 0)
                grid_.insert(static_cast<std::int64_t>(s), s_[s].c);
    }

    static std::int64_t block_of(const CellCoord& cell, const CellCoord& nblocks) {
        return cell[0] / block_cells +
               nblocks[0] * (cell[1] / block_cells + nblocks[1] * (cell[2] / block_cells));
    }
    /// Block first, then the cell within the block.
    static std::int64_t block_key(const CellCoord& c, const CellCoord& nblocks) {
        return block_of(c, nblocks) * block_cells * block_cells * block_cells + c[0] % block_cells +
               block_cells * (c[1] % block_cells + block_cells * (c[2] % block_cells));
    }
    CellCoord block_counts() const {
        CellCoord n;
        for (int a = 0; a < 3; ++a)
            n[a] = (grid_.dims()[a] + block_cells - 1) / block_cells;
        return n;
    }
    /// Drops the empty slots and renumbers the spheres block by block and cell by cell, so that
    /// neighbours lie close in memory; the triangulation's tags and `in_dt` follow.
    void compact_in_cell_order(DelaunayCells* dt, std::vector<std::uint8_t>* in_dt);

    /// Runs `place` on every seed, block by block: the blocks of one colour in parallel, each
    /// in seed order. Returns the number of seeds placed.
    template <class Place> std::size_t run_in_blocks(const std::vector<Seed>& seeds, Place place);

    // --- stages -----------------------------------------------------------------------------
    void place_at_nodes_and_edges();
    std::size_t respect_box_faces();
    std::size_t cancel_overlaps();
    std::size_t place_seeded(const std::vector<Seed>& seeds) {
        return run_in_blocks(seeds, [this](const Seed& s, std::vector<Neighbour>& nb) {
            return place_4contacts(s, nb);
        });
    }
    std::size_t fill_voids_once(DelaunayCells& dt, std::vector<std::uint8_t>& in_dt);

    std::size_t live() const {
        return static_cast<std::size_t>(
            std::count_if(s_.begin(), s_.end(), [](const Ball& b) { return b.r > 0; }));
    }

    const mesh::TetMesh& mesh_;
    PackerOptions o_;
    packing::Box box_;
    double rmin_ = 0, rmax_ = 0, rmean_ = 0, tol_ = 0, box_eps_ = 0;
    int threads_ = 1;
    std::vector<std::array<int, 4>> combos_;
    mesh::MeshTopology topo_;
    // Centre and radius side by side: the neighbour loops read both of a sphere at once, and
    // from random slots, so one cache line per sphere beats two arrays.
    std::vector<Ball> s_;
    std::vector<Origin> origin_;
    NeighbourGrid grid_;
};

template <class Place>
std::size_t Packer::run_in_blocks(const std::vector<Seed>& seeds, Place place) {
    const CellCoord nblocks = block_counts();
    const std::size_t block_count = static_cast<std::size_t>(nblocks[0] * nblocks[1] * nblocks[2]);
    // Counting sort of the seeds by block, keeping their order within a block.
    std::vector<std::size_t> block(seeds.size());
    std::vector<std::size_t> start(block_count + 1, 0);
    for (std::size_t i = 0; i < seeds.size(); ++i) {
        block[i] = static_cast<std::size_t>(block_of(grid_.coords(seeds[i].point), nblocks));
        ++start[block[i] + 1];
    }
    for (std::size_t b = 0; b < block_count; ++b)
        start[b + 1] += start[b];
    std::vector<std::size_t> order(seeds.size());
    {
        std::vector<std::size_t> fill(start.begin(), start.end() - 1);
        for (std::size_t i = 0; i < seeds.size(); ++i)
            order[fill[block[i]]++] = i;
    }
    std::size_t placed = 0;
    for (int colour = 0; colour < 8; ++colour) {
        std::vector<std::size_t> blocks;
        for (std::int64_t bz = (colour >> 2) & 1; bz < nblocks[2]; bz += 2)
            for (std::int64_t by = (colour >> 1) & 1; by < nblocks[1]; by += 2)
                for (std::int64_t bx = colour & 1; bx < nblocks[0]; bx += 2) {
                    const auto b =
                        static_cast<std::size_t>(bx + nblocks[0] * (by + nblocks[1] * bz));
                    if (start[b + 1] > start[b])
                        blocks.push_back(b);
                }
        const auto nb = static_cast<std::int64_t>(blocks.size());
#pragma omp parallel num_threads(threads_) reduction(+ : placed)
        {
            std::vector<Neighbour> scratch;
            scratch.reserve(256);
#pragma omp for schedule(dynamic, 1)
            for (std::int64_t k = 0; k < nb; ++k) {
                const std::size_t b = blocks[static_cast<std::size_t>(k)];
                for (std::size_t i = start[b]; i < start[b + 1]; ++i)
                    placed += place(seeds[order[i]], scratch) ? 1 : 0;
            }
        }
    }
    return placed;
}

void Packer::compact_in_cell_order(DelaunayCells* dt, std::vector<std::uint8_t>* in_dt) {
    const CellCoord nblocks = block_counts();
    const auto keys = static_cast<std::size_t>(nblocks[0] * nblocks[1] * nblocks[2] * block_cells *
                                               block_cells * block_cells);
    std::vector<std::size_t> start(keys + 1, 0);
    std::vector<std::int64_t> key(s_.size(), -1);
    for (std::size_t s = 0; s < s_.size(); ++s)
        if (s_[s].r > 0) {
            key[s] = block_key(grid_.coords(s_[s].c), nblocks);
            ++start[static_cast<std::size_t>(key[s]) + 1];
        }
    for (std::size_t k = 0; k < keys; ++k)
        start[k + 1] += start[k];
    std::vector<std::int64_t> renumber(s_.size(), -1);
    std::vector<Ball> balls(start[keys]);
    std::vector<Origin> origins(start[keys]);
    std::vector<std::uint8_t> inserted(in_dt ? start[keys] : 0);
    for (std::size_t s = 0; s < s_.size(); ++s)
        if (key[s] >= 0) {
            const std::size_t t = start[static_cast<std::size_t>(key[s])]++;
            renumber[s] = static_cast<std::int64_t>(t);
            balls[t] = s_[s];
            origins[t] = origin_[s];
            if (in_dt)
                inserted[t] = s < in_dt->size() ? (*in_dt)[s] : 0;
        }
    s_ = std::move(balls);
    origin_ = std::move(origins);
    if (in_dt)
        *in_dt = std::move(inserted);
    if (dt)
        dt->retag([&](std::int64_t tag) {
            if (tag >= 0)
                return renumber[static_cast<std::size_t>(tag)];
            const std::int64_t code = -1 - tag;
            return -1 - (renumber[static_cast<std::size_t>(code / 6)] * 6 + code % 6);
        });
    rebuild_grid();
}

void Packer::place_at_nodes_and_edges() {
    const auto& nodes = mesh_.nodes;
    const std::size_t nn = nodes.size(), ne = topo_.edges.size();
    std::vector<double> shortest(nn, HUGE_VAL);
    for (const auto& e : topo_.edges) {
        const double l = distance(nodes[e[0]], nodes[e[1]]);
        shortest[e[0]] = std::min(shortest[e[0]], l);
        shortest[e[1]] = std::min(shortest[e[1]], l);
    }
    new_slots(nn, Origin::node);
    new_slots(ne, Origin::edge);
    const auto n_nodes = static_cast<std::int64_t>(nn);
#pragma omp parallel for num_threads(threads_)
    for (std::int64_t i = 0; i < n_nodes; ++i) {
        s_[i].c = nodes[i];
        s_[i].r = std::clamp(0.25 * shortest[i], rmin_, rmax_);
    }
    const auto n_edges = static_cast<std::int64_t>(ne);
#pragma omp parallel for num_threads(threads_)
    for (std::int64_t i = 0; i < n_edges; ++i) {
        const auto& e = topo_.edges[i];
        const Vec3 &a = nodes[e[0]], &b = nodes[e[1]];
        double r = 0.125 * distance(a, b);
        if (r < rmin_)
            r = rmin_;
        if (r > rmax_)
            r = rmean_ + (rmax_ - rmean_) * uniform01(o_.seed, static_cast<std::uint64_t>(i));
        s_[n_nodes + i].c = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
        s_[n_nodes + i].r = r;
    }
}

std::size_t Packer::respect_box_faces() {
    // SpherePadder's boundary rule: a sphere crossing a face is replaced by the largest
    // sphere inside both it and the box that touches the face: radius (r + h) / 2, h the
    // distance of its centre to the face.
    std::size_t removed = 0;
    const auto n = static_cast<std::int64_t>(s_.size());
#pragma omp parallel for num_threads(threads_) reduction(+ : removed)
    for (std::int64_t s = 0; s < n; ++s) {
        if (s_[s].r <= 0)
            continue;
        for (int f = 0; f < 6; ++f) {
            const double h = face_distance(s_[s].c, f);
            if (h >= s_[s].r)
                continue;
            const double r = 0.5 * (s_[s].r + h);
            const int a = f / 2;
            s_[s].c[a] = f % 2 == 0 ? box_.min[a] + r : box_.max[a] - r;
            s_[s].r = r;
        }
        if (s_[s].r < rmin_) {
            s_[s].r = 0;
            ++removed;
        }
    }
    return removed;
}

std::size_t Packer::cancel_overlaps() {
    rebuild_grid();
    const auto n = static_cast<std::int64_t>(s_.size());
    std::vector<double> factor(s_.size(), 1.0);
#pragma omp parallel for num_threads(threads_) schedule(static, 4096)
    for (std::int64_t s = 0; s < n; ++s) {
        if (s_[s].r <= 0)
            continue;
        double f = 1;
        grid_.for_each_within(s_[s].c, s_[s].r + rmax_, [&](std::int64_t t) {
            if (t == s)
                return;
            const double d = distance(s_[s].c, s_[t].c);
            if (d - s_[s].r - s_[t].r < -tol_)
                f = std::min(f, d / (s_[s].r + s_[t].r));
        });
        factor[s] = f;
    }
    std::size_t removed = 0;
    for (std::int64_t s = 0; s < n; ++s) {
        if (s_[s].r <= 0)
            continue;
        s_[s].r *= factor[s];
        if (s_[s].r < rmin_) {
            s_[s].r = 0;
            ++removed;
        }
    }
    rebuild_grid();
    return removed;
}

std::size_t Packer::fill_voids_once(DelaunayCells& dt, std::vector<std::uint8_t>& in_dt) {
    // Insert the spheres placed since the last pass, with their mirror images in the faces
    // they are near: cells between a sphere and its mirror describe the void along the face.
    std::vector<Vec3> points;
    std::vector<std::int64_t> tags;
    in_dt.resize(s_.size(), 0);
    for (std::size_t s = 0; s < s_.size(); ++s) {
        if (s_[s].r <= 0 || in_dt[s])
            continue;
        in_dt[s] = 1;
        points.push_back(s_[s].c);
        tags.push_back(static_cast<std::int64_t>(s));
        for (int f = 0; f < 6; ++f) {
            const double h = face_distance(s_[s].c, f);
            if (h - s_[s].r < 2 * rmax_) {
                Vec3 m = s_[s].c;
                const int a = f / 2;
                m[a] += (f % 2 == 0 ? -2 : 2) * h;
                points.push_back(m);
                tags.push_back(-1 - (static_cast<std::int64_t>(s) * 6 + f));
            }
        }
    }
    dt.insert(points, tags);

    struct Candidate {
        double void_volume;
        Vec3 centre;
        double radius;
    };
    const double void_min = 0.05 * sphere_volume(rmin_);
    std::vector<Candidate> candidates;
    std::vector<std::array<std::int64_t, 4>> batch;
    constexpr std::size_t batch_size = 1 << 18;
    batch.reserve(batch_size);
    std::vector<Candidate> found;
    std::vector<std::uint8_t> ok;
    auto evaluate = [&]() {
        found.resize(batch.size());
        ok.assign(batch.size(), 0);
        const auto n = static_cast<std::int64_t>(batch.size());
#pragma omp parallel for num_threads(threads_) schedule(static, 1024)
        for (std::int64_t i = 0; i < n; ++i) {
            const auto& tag = batch[i];
            std::array<Vec3, 4> p;
            std::array<double, 4> r;
            std::array<Constraint, 4> con;
            int ncon = 0, nreal = 0;
            int faces_seen = 0;
            for (int k = 0; k < 4; ++k) {
                if (tag[k] >= 0) {
                    p[k] = s_[tag[k]].c;
                    r[k] = s_[tag[k]].r;
                    con[ncon++] = Constraint::sphere(p[k], r[k]);
                    ++nreal;
                } else {
                    const std::int64_t code = -1 - tag[k];
                    const std::int64_t s = code / 6;
                    const int f = static_cast<int>(code % 6);
                    p[k] = s_[s].c;
                    const int a = f / 2;
                    p[k][a] += (f % 2 == 0 ? -2 : 2) * face_distance(s_[s].c, f);
                    r[k] = s_[s].r;
                    if (!(faces_seen & (1 << f))) {
                        faces_seen |= 1 << f;
                        con[ncon++] = face_constraint(f);
                    }
                }
            }
            if (nreal == 0)
                continue;
            const double v = tetrahedron_void_volume(p, r);
            if (!(v > void_min))
                continue;
            Candidate c;
            c.void_volume = v;
            bool solved = false;
            if (ncon == 4) {
                std::array<TangentSphere, 2> sol;
                const int ns = tangent_spheres(con, sol);
                for (int k = 0; k < ns && !solved; ++k)
                    if (sol[k].radius >= rmin_) {
                        c.centre = sol[k].centre;
                        c.radius = std::min(sol[k].radius, rmax_);
                        solved = true;
                    }
            }
            if (!solved) {
                // SpherePadder's fallback: a smallest sphere in the cell, grown later.
                for (int a = 0; a < 3; ++a)
                    c.centre[a] = std::clamp(0.25 * (p[0][a] + p[1][a] + p[2][a] + p[3][a]),
                                             box_.min[a] + rmin_, box_.max[a] - rmin_);
                c.radius = rmin_;
            }
            bool inside = true;
            for (int a = 0; a < 3; ++a)
                inside = inside && c.centre[a] >= box_.min[a] && c.centre[a] <= box_.max[a];
            if (!inside)
                continue;
            found[i] = c;
            ok[i] = 1;
        }
        for (std::size_t i = 0; i < batch.size(); ++i)
            if (ok[i])
                candidates.push_back(found[i]);
        batch.clear();
    };
    dt.visit_new_cells([&](const std::array<std::int64_t, 4>& tag) {
        batch.push_back(tag);
        if (batch.size() == batch_size)
            evaluate();
    });
    evaluate();
    // Largest voids first (SpherePadder); ties keep the (deterministic) order of the cells.
    std::stable_sort(
        candidates.begin(), candidates.end(),
        [](const Candidate& a, const Candidate& b) { return a.void_volume > b.void_volume; });
    const std::int64_t base = new_slots(candidates.size(), Origin::void_fill);
    std::vector<Seed> seeds(candidates.size());
    for (std::size_t i = 0; i < candidates.size(); ++i)
        seeds[i] = {candidates[i].centre, base + static_cast<std::int64_t>(i),
                    candidates[i].radius};
    candidates = {};
    const std::size_t added = run_in_blocks(
        seeds, [this](const Seed& s, std::vector<Neighbour>& nb) { return place_in_void(s, nb); });
    compact_in_cell_order(&dt, &in_dt);
    return added;
}

PackResult Packer::run(const PackProgress& progress) {
    using clock = std::chrono::steady_clock;
    PackResult result;
    auto t0 = clock::now();
    auto stage = [&](const std::string& name, std::size_t added, std::size_t removed) {
        const auto t1 = clock::now();
        double solid = 0;
        for (const auto& b : s_)
            solid += sphere_volume(b.r);
        result.stages.push_back({name, added, removed, live(), solid / box_.volume(),
                                 std::chrono::duration<double>(t1 - t0).count()});
        t0 = clock::now();
        if (progress)
            progress(name, result.stages.back().total);
    };

    topo_ = mesh::build_topology(mesh_);
    place_at_nodes_and_edges();
    stage("nodes_and_edges", live(), 0);
    stage("box_faces", 0, respect_box_faces());
    stage("cancel_overlaps", 0, cancel_overlaps());

    const auto& nodes = mesh_.nodes;
    // Faces: seeded at the barycentre of their three edge-middle spheres.
    {
        const std::int64_t edge_base = static_cast<std::int64_t>(nodes.size());
        auto edge_slot = [&](std::int64_t a, std::int64_t b) {
            const std::array<std::int64_t, 2> e = {std::min(a, b), std::max(a, b)};
            return edge_base + (std::lower_bound(topo_.edges.begin(), topo_.edges.end(), e) -
                                topo_.edges.begin());
        };
        const std::int64_t base = new_slots(topo_.faces.size(), Origin::face);
        std::vector<Seed> seeds(topo_.faces.size());
        for (std::size_t f = 0; f < topo_.faces.size(); ++f) {
            const auto& v = topo_.faces[f];
            const Vec3& a = s_[edge_slot(v[0], v[1])].c;
            const Vec3& b = s_[edge_slot(v[1], v[2])].c;
            const Vec3& c = s_[edge_slot(v[0], v[2])].c;
            seeds[f] = {
                {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3},
                base + static_cast<std::int64_t>(f),
                0};
        }
        stage("faces", place_seeded(seeds), 0);
    }
    // Tetrahedron centres, then four seeds a third of the way to each vertex.
    {
        const std::size_t nt = mesh_.tetrahedra.size();
        std::vector<Vec3> centre(nt);
        for (std::size_t t = 0; t < nt; ++t)
            for (int a = 0; a < 3; ++a) {
                const auto& v = mesh_.tetrahedra[t];
                centre[t][a] =
                    0.25 * (nodes[v[0]][a] + nodes[v[1]][a] + nodes[v[2]][a] + nodes[v[3]][a]);
            }
        std::int64_t base = new_slots(nt, Origin::tet_centre);
        std::vector<Seed> seeds(nt);
        for (std::size_t t = 0; t < nt; ++t)
            seeds[t] = {centre[t], base + static_cast<std::int64_t>(t), 0};
        stage("tet_centres", place_seeded(seeds), 0);

        base = new_slots(4 * nt, Origin::tet_vertex);
        seeds.resize(4 * nt);
        for (std::size_t t = 0; t < nt; ++t)
            for (int k = 0; k < 4; ++k) {
                const Vec3& v = nodes[mesh_.tetrahedra[t][k]];
                Vec3 p;
                for (int a = 0; a < 3; ++a)
                    p[a] = centre[t][a] + (v[a] - centre[t][a]) / 3.0;
                seeds[4 * t + k] = {p, base + static_cast<std::int64_t>(4 * t + k), 0};
            }
        stage("tet_vertices", place_seeded(seeds), 0);
    }
    // Node and edge spheres removed so far get a second chance from where they were.
    {
        std::vector<Seed> seeds;
        const std::size_t first_face_slot = nodes.size() + topo_.edges.size();
        for (std::size_t s = 0; s < first_face_slot; ++s)
            if (s_[s].r <= 0)
                seeds.push_back({s_[s].c, static_cast<std::int64_t>(s), 0});
        stage("repack_removed", place_seeded(seeds), 0);
    }
    // Void filling until a pass adds nothing.
    {
        DelaunayCells dt;
        std::vector<std::uint8_t> in_dt;
        compact_in_cell_order(nullptr, nullptr);
        for (int it = 1; it <= o_.fill_iterations_max; ++it) {
            const std::size_t added = fill_voids_once(dt, in_dt);
            result.fill_iterations = it;
            stage(fmt::format("void_fill_{}", it), added, 0);
            if (added == 0)
                break;
        }
    }
    // Tangent solutions may touch a face up to rounding; make "inside" exact.
    for (std::size_t s = 0; s < s_.size(); ++s)
        for (int f = 0; f < 6; ++f)
            s_[s].r = std::min(s_[s].r, face_distance(s_[s].c, f));

    auto& p = result.packing;
    p.box = box_;
    p.position.reserve(s_.size());
    p.radius.reserve(s_.size());
    for (std::size_t s = 0; s < s_.size(); ++s)
        p.add(s_[s].c, s_[s].r);
    result.origin = origin_;
    return result;
}

} // namespace

PackResult pack_jerier(const mesh::TetMesh& mesh, const PackerOptions& o,
                       const PackProgress& progress) {
    const double rmin = o.radius.min_m, rmax = o.radius.max_m;
    if (!(rmin > 0) || !std::isfinite(rmin) || !std::isfinite(rmax))
        throw InputError(
            fmt::format("the minimum radius must be a positive length, got {} m", rmin));
    if (rmin > rmax)
        throw InputError(fmt::format("the radius range is empty: rmin = {:.6g} m > rmax = {:.6g} m",
                                     rmin, rmax));
    if (mesh.nodes.empty() || mesh.tetrahedra.empty())
        throw InputError("the mesh has no tetrahedra");
    double extent_min = HUGE_VAL;
    for (int a = 0; a < 3; ++a)
        extent_min = std::min(extent_min, mesh.box.max[a] - mesh.box.min[a]);
    if (2 * rmax > extent_min)
        throw InputError(
            fmt::format("rmax = {:.6g} m is more than half the smallest box extent {:.6g} m", rmax,
                        extent_min));
    const double estimate = 0.7 * mesh.box.volume() / sphere_volume(rmin);
    if (estimate > 2e8)
        throw InputError(
            fmt::format("rmin = {:.6g} m would allow about {:.3g} spheres in the box (limit 2e8)",
                        rmin, estimate));
    if (o.neighbours < 4 || o.combinations_max < 1)
        throw InputError("the 4-contact placement needs at least 4 neighbours and 1 combination");
    Packer packer(mesh, o);
    return packer.run(progress);
}

} // namespace tomodem::packer
