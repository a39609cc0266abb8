// SPDX-License-Identifier: GPL-3.0-or-later
#include "tag/laguerre.hpp"

#include "vtk/vtk_xml.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <algorithm>
#include <cmath>
#include <omp.h>

namespace tomodem::tag {

namespace {

double face_area(const Polyhedron& p, const std::vector<int>& f) {
    Vec3 s{0, 0, 0};
    const Vec3& o = p.vertices[f[0]];
    for (std::size_t k = 1; k + 1 < f.size(); ++k) {
        const Vec3 c = cross(sub(p.vertices[f[k]], o), sub(p.vertices[f[k + 1]], o));
        for (int a = 0; a < 3; ++a)
            s[a] += c[a];
    }
    return 0.5 * norm(s);
}

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb =
    CGAL::Triangulation_vertex_base_with_info_3<std::int64_t, K,
                                                CGAL::Regular_triangulation_vertex_base_3<K>>;
using Cb = CGAL::Regular_triangulation_cell_base_3<K>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Regular = CGAL::Regular_triangulation_3<K, Tds>;

/// The voxel centres inside the box that cell i (local coordinates, relative to c[i]) holds:
/// no sphere across one of its faces has a smaller power distance.
void collect_voxels(const Polyhedron& cell, const std::vector<Vec3>& c,
                    const std::vector<double>& r, std::int64_t i, const packing::Box& box,
                    const VoxelLattice& lattice, std::vector<std::int64_t>& out) {
    std::array<std::int64_t, 3> lo, hi;
    for (int a = 0; a < 3; ++a) {
        double vmin = HUGE_VAL, vmax = -HUGE_VAL;
        for (const auto& v : cell.vertices) {
            vmin = std::min(vmin, v[a] + c[i][a]);
            vmax = std::max(vmax, v[a] + c[i][a]);
        }
        const double vs = lattice.voxel_size_m[a];
        lo[a] = std::max(lattice.lo[a], static_cast<std::int64_t>(std::ceil(vmin / vs - 0.5)));
        hi[a] = std::min(lattice.hi[a] - 1, static_cast<std::int64_t>(std::floor(vmax / vs - 0.5)));
    }
    std::vector<std::int64_t> across;
    for (auto j : cell.face_neighbour)
        if (j >= 0)
            across.push_back(j);
    auto power = [&](const Vec3& x, std::int64_t k) {
        const Vec3 d = sub(x, c[k]);
        return dot(d, d) - r[k] * r[k];
    };
    const std::int64_t nx = lattice.hi[0] - lattice.lo[0], ny = lattice.hi[1] - lattice.lo[1];
    for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
        for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
            for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
                const Vec3 p = {(static_cast<double>(x) + 0.5) * lattice.voxel_size_m[0],
                                (static_cast<double>(y) + 0.5) * lattice.voxel_size_m[1],
                                (static_cast<double>(z) + 0.5) * lattice.voxel_size_m[2]};
                bool inside = true;
                for (int a = 0; a < 3 && inside; ++a)
                    inside = p[a] >= box.min[a] && p[a] <= box.max[a];
                const double own = power(p, i);
                for (std::size_t k = 0; k < across.size() && inside; ++k) {
                    const double other = power(p, across[k]);
                    inside = own < other || (own == other && i < across[k]);
                }
                if (inside)
                    out.push_back((x - lattice.lo[0]) +
                                  nx * ((y - lattice.lo[1]) + ny * (z - lattice.lo[2])));
            }
}

} // namespace

double Polyhedron::volume() const {
    if (vertices.empty())
        return 0;
    const Vec3& o = vertices[0];
    double v = 0;
    for (const auto& f : faces)
        for (std::size_t k = 1; k + 1 < f.size(); ++k)
            v += dot(sub(vertices[f[0]], o),
                     cross(sub(vertices[f[k]], o), sub(vertices[f[k + 1]], o)));
    return v / 6.0;
}

Polyhedron box_polyhedron(const packing::Box& b) {
    Polyhedron p;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i)
                p.vertices.push_back(
                    {i ? b.max[0] : b.min[0], j ? b.max[1] : b.min[1], k ? b.max[2] : b.min[2]});
    // Vertex index i + 2 j + 4 k; each face counter-clockwise seen from outside.
    p.faces = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    p.face_neighbour = {-1, -2, -3, -4, -5, -6};
    return p;
}

void clip(Polyhedron& p, const Vec3& n, double offset, std::int64_t neighbour) {
    const std::size_t nv = p.vertices.size();
    if (nv == 0)
        return;
    std::vector<double> side(nv);
    double scale = std::abs(offset);
    bool any_in = false, any_out = false;
    for (std::size_t i = 0; i < nv; ++i) {
        const double s = dot(n, p.vertices[i]);
        side[i] = s - offset;
        scale = std::max(scale, std::abs(s));
    }
    const double eps = 1e-12 * scale;
    std::vector<char> in(nv);
    for (std::size_t i = 0; i < nv; ++i) {
        in[i] = side[i] <= eps;
        any_in = any_in || in[i];
        any_out = any_out || !in[i];
    }
    if (!any_out)
        return;
    if (!any_in) {
        p = Polyhedron{};
        return;
    }
    // One new vertex per cut edge, shared by the two faces of that edge.
    std::vector<std::pair<std::uint64_t, int>> cut;
    auto cut_vertex = [&](int a, int b) {
        const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) |
                                  static_cast<std::uint64_t>(std::max(a, b));
        for (const auto& [k, v] : cut)
            if (k == key)
                return v;
        const double t = side[a] / (side[a] - side[b]);
        const Vec3& va = p.vertices[a];
        const Vec3& vb = p.vertices[b];
        p.vertices.push_back({va[0] + t * (vb[0] - va[0]), va[1] + t * (vb[1] - va[1]),
                              va[2] + t * (vb[2] - va[2])});
        const int v = static_cast<int>(p.vertices.size()) - 1;
        cut.emplace_back(key, v);
        return v;
    };
    std::vector<std::vector<int>> faces;
    std::vector<std::int64_t> tags;
    for (std::size_t f = 0; f < p.faces.size(); ++f) {
        const auto& face = p.faces[f];
        std::vector<int> out;
        for (std::size_t k = 0; k < face.size(); ++k) {
            const int a = face[k], b = face[(k + 1) % face.size()];
            if (in[a])
                out.push_back(a);
            if (in[a] != in[b])
                out.push_back(in[a] ? cut_vertex(a, b) : cut_vertex(b, a));
        }
        if (out.size() >= 3) {
            faces.push_back(std::move(out));
            tags.push_back(p.face_neighbour[f]);
        }
    }
    // The cap: the cut vertices ordered counter-clockwise about the outward normal n.
    if (cut.size() >= 3) {
        Vec3 centre{0, 0, 0};
        for (const auto& [k, v] : cut)
            for (int a = 0; a < 3; ++a)
                centre[a] += p.vertices[v][a] / static_cast<double>(cut.size());
        const Vec3 helper = std::abs(n[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
        Vec3 u = cross(n, helper);
        const double lu = norm(u);
        u = {u[0] / lu, u[1] / lu, u[2] / lu};
        const Vec3 w = cross(n, u);
        std::vector<std::pair<double, int>> ring;
        for (const auto& [k, v] : cut) {
            const Vec3 d = sub(p.vertices[v], centre);
            ring.emplace_back(std::atan2(dot(d, w), dot(d, u)), v);
        }
        std::sort(ring.begin(), ring.end());
        std::vector<int> cap;
        for (const auto& [angle, v] : ring)
            cap.push_back(v);
        faces.push_back(std::move(cap));
        tags.push_back(neighbour);
    }
    // Drop the vertices cut away.
    std::vector<int> remap(p.vertices.size(), -1);
    std::vector<Vec3> kept;
    for (auto& f : faces)
        for (int& v : f) {
            if (remap[v] < 0) {
                remap[v] = static_cast<int>(kept.size());
                kept.push_back(p.vertices[v]);
            }
            v = remap[v];
        }
    p.vertices = std::move(kept);
    p.faces = std::move(faces);
    p.face_neighbour = std::move(tags);
}

LaguerreDiagram laguerre_diagram(const std::vector<Vec3>& c, const std::vector<double>& r,
                                 const packing::Box& box, bool keep_cells, int threads,
                                 const VoxelLattice* voxels) {
    const std::size_t n = c.size();
    LaguerreDiagram d;
    d.volume_m3.assign(n, 0.0);
    if (keep_cells)
        d.cells.resize(n);
    if (voxels)
        d.voxels.resize(n);
    if (n == 0)
        return d;

    std::vector<std::pair<Regular::Weighted_point, std::int64_t>> points;
    points.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
        points.emplace_back(
            Regular::Weighted_point(K::Point_3(c[i][0], c[i][1], c[i][2]), r[i] * r[i]),
            static_cast<std::int64_t>(i));
    Regular rt(points.begin(), points.end());
    std::vector<char> present(n, 0);
    for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
        present[static_cast<std::size_t>(v->info())] = 1;
    std::vector<std::vector<std::int64_t>> nb(n);
    for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
        const auto i = e->first->vertex(e->second)->info();
        const auto j = e->first->vertex(e->third)->info();
        nb[static_cast<std::size_t>(i)].push_back(j);
        nb[static_cast<std::size_t>(j)].push_back(i);
    }

    std::vector<std::vector<std::int64_t>> across(n);
    const auto nn = static_cast<std::int64_t>(n);
    const int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for num_threads(nt) schedule(dynamic, 256)
    for (std::int64_t i = 0; i < nn; ++i) {
        if (!present[i])
            continue;
        // Work relative to the centre: the power planes stay accurate anywhere in the scan.
        packing::Box local = box;
        for (int a = 0; a < 3; ++a) {
            local.min[a] -= c[i][a];
            local.max[a] -= c[i][a];
        }
        Polyhedron cell = box_polyhedron(local);
        auto& near = nb[i];
        std::sort(near.begin(), near.end(), [&](std::int64_t a, std::int64_t b) {
            const Vec3 da = sub(c[a], c[i]), db = sub(c[b], c[i]);
            const double pa = dot(da, da) - r[a] * r[a], pb = dot(db, db) - r[b] * r[b];
            return pa != pb ? pa < pb : a < b;
        });
        for (const std::int64_t j : near) {
            const Vec3 dj = sub(c[j], c[i]);
            const double l = norm(dj);
            if (!(l > 0))
                continue;
            // |y|^2 - ri^2 <= |y - dj|^2 - rj^2  <=>  (dj / l) . y <= (l^2 - rj^2 + ri^2) / (2 l)
            clip(cell, {dj[0] / l, dj[1] / l, dj[2] / l},
                 (l * l - r[j] * r[j] + r[i] * r[i]) / (2 * l), j);
            if (cell.vertices.empty())
                break;
        }
        d.volume_m3[i] = cell.volume();
        if (voxels && !cell.vertices.empty())
            collect_voxels(cell, c, r, i, box, *voxels, d.voxels[i]);
        for (std::size_t f = 0; f < cell.faces.size(); ++f)
            if (cell.face_neighbour[f] > i && face_area(cell, cell.faces[f]) > 0)
                across[i].push_back(cell.face_neighbour[f]);
        if (keep_cells) {
            for (auto& v : cell.vertices)
                for (int a = 0; a < 3; ++a)
                    v[a] += c[i][a];
            d.cells[i] = std::move(cell);
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        std::sort(across[i].begin(), across[i].end());
        for (const auto j : across[i])
            d.adjacency.push_back({static_cast<std::int64_t>(i), j});
    }
    return d;
}

void write_laguerre_vtu(const std::filesystem::path& path, const LaguerreDiagram& d,
                        const std::vector<CellArray>& arrays, const std::string& provenance_json) {
    vtk::UnstructuredGrid g;
    std::vector<vtk::DataArray> cell_data;
    std::vector<std::vector<std::int32_t>> values(arrays.size());
    std::vector<double> volume;
    for (std::size_t i = 0; i < d.cells.size(); ++i) {
        const Polyhedron& cell = d.cells[i];
        if (cell.faces.empty())
            continue;
        const auto base = static_cast<std::int64_t>(g.points.size() / 3);
        for (std::size_t k = 0; k < cell.vertices.size(); ++k) {
            g.points.insert(g.points.end(), cell.vertices[k].begin(), cell.vertices[k].end());
            g.connectivity.push_back(base + static_cast<std::int64_t>(k));
        }
        g.offsets.push_back(static_cast<std::int64_t>(g.connectivity.size()));
        g.types.push_back(vtk::polyhedron);
        g.faces.push_back(static_cast<std::int64_t>(cell.faces.size()));
        for (const auto& f : cell.faces) {
            g.faces.push_back(static_cast<std::int64_t>(f.size()));
            for (int v : f)
                g.faces.push_back(base + v);
        }
        g.face_offsets.push_back(static_cast<std::int64_t>(g.faces.size()));
        for (std::size_t a = 0; a < arrays.size(); ++a)
            values[a].push_back(arrays[a].values[i]);
        volume.push_back(d.volume_m3[i]);
    }
    for (std::size_t a = 0; a < arrays.size(); ++a)
        g.cell_data.push_back({arrays[a].name, 1, std::move(values[a])});
    g.cell_data.push_back({"volume_m3", 1, std::move(volume)});
    vtk::write_vtu(path, g, provenance_json);
}

} // namespace tomodem::tag
