// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh/tet_mesh.hpp"

#include "core/constants.hpp"
#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace tomodem::mesh {

double tetrahedron_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    return dot(sub(d, a), cross(sub(b, a), sub(c, a))) / 6.0;
}

std::array<double, 6> dihedral_angles(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const std::array<const Vec3*, 4> p = {&a, &b, &c, &d};
    // Outward normal of the face opposite each vertex.
    std::array<Vec3, 4> n;
    for (int k = 0; k < 4; ++k) {
        const Vec3& q0 = *p[(k + 1) % 4];
        const Vec3& q1 = *p[(k + 2) % 4];
        const Vec3& q2 = *p[(k + 3) % 4];
        Vec3 m = cross(sub(q1, q0), sub(q2, q0));
        if (dot(m, sub(*p[k], q0)) > 0)
            m = {-m[0], -m[1], -m[2]};
        const double l = norm(m);
        n[k] = l > 0 ? Vec3{m[0] / l, m[1] / l, m[2] / l} : Vec3{0, 0, 0};
    }
    std::array<double, 6> angle{};
    int e = 0;
    for (int k = 0; k < 4; ++k)
        for (int l = k + 1; l < 4; ++l)
            angle[e++] = pi - std::acos(std::clamp(dot(n[k], n[l]), -1.0, 1.0));
    return angle;
}

MeshTopology build_topology(const TetMesh& mesh) {
    MeshTopology t;
    const std::size_t nt = mesh.tetrahedra.size();
    t.edges.reserve(6 * nt);
    struct FaceRef {
        std::array<std::int64_t, 3> nodes;
        std::int64_t tet;
    };
    std::vector<FaceRef> faces;
    faces.reserve(4 * nt);
    for (std::size_t i = 0; i < nt; ++i) {
        auto v = mesh.tetrahedra[i];
        std::sort(v.begin(), v.end());
        for (int a = 0; a < 4; ++a)
            for (int b = a + 1; b < 4; ++b)
                t.edges.push_back({v[a], v[b]});
        for (int skip = 0; skip < 4; ++skip) {
            FaceRef f{{0, 0, 0}, static_cast<std::int64_t>(i)};
            int m = 0;
            for (int a = 0; a < 4; ++a)
                if (a != skip)
                    f.nodes[m++] = v[a];
            faces.push_back(f);
        }
    }
    std::sort(t.edges.begin(), t.edges.end());
    t.edges.erase(std::unique(t.edges.begin(), t.edges.end()), t.edges.end());
    std::sort(faces.begin(), faces.end(), [](const FaceRef& x, const FaceRef& y) {
        return x.nodes != y.nodes ? x.nodes < y.nodes : x.tet < y.tet;
    });
    for (std::size_t i = 0; i < faces.size();) {
        std::size_t j = i + 1;
        while (j < faces.size() && faces[j].nodes == faces[i].nodes)
            ++j;
        if (j - i > 2)
            throw InputError(fmt::format("face ({}, {}, {}) is shared by {} tetrahedra (at most 2 "
                                         "in a valid mesh)",
                                         faces[i].nodes[0], faces[i].nodes[1], faces[i].nodes[2],
                                         j - i));
        t.faces.push_back(faces[i].nodes);
        t.face_owners.push_back({faces[i].tet, j - i == 2 ? faces[i + 1].tet : -1});
        i = j;
    }
    return t;
}

MeshQuality measure_quality(const TetMesh& mesh, double sliver_angle_deg) {
    MeshQuality q;
    const auto topo = build_topology(mesh);
    q.nodes = mesh.nodes.size();
    q.tetrahedra = mesh.tetrahedra.size();
    q.edges = topo.edges.size();
    q.sliver_angle_deg = sliver_angle_deg;
    for (const auto& o : topo.face_owners)
        q.boundary_faces += o[1] < 0;

    double sum = 0, sum2 = 0;
    q.edge_min_m = HUGE_VAL;
    for (const auto& e : topo.edges) {
        const double l = norm(sub(mesh.nodes[e[1]], mesh.nodes[e[0]]));
        q.edge_min_m = std::min(q.edge_min_m, l);
        q.edge_max_m = std::max(q.edge_max_m, l);
        sum += l;
        sum2 += l * l;
    }
    if (!topo.edges.empty()) {
        const double n = static_cast<double>(topo.edges.size());
        q.edge_mean_m = sum / n;
        q.edge_std_m = std::sqrt(std::max(0.0, sum2 / n - q.edge_mean_m * q.edge_mean_m));
    } else {
        q.edge_min_m = 0;
    }

    double angle_sum = 0;
    q.dihedral_min_deg = mesh.tetrahedra.empty() ? 0 : 180;
    for (const auto& t : mesh.tetrahedra) {
        const Vec3& a = mesh.nodes[t[0]];
        const Vec3& b = mesh.nodes[t[1]];
        const Vec3& c = mesh.nodes[t[2]];
        const Vec3& d = mesh.nodes[t[3]];
        q.volume_m3 += std::abs(tetrahedron_volume(a, b, c, d));
        double tet_min = 180;
        for (double th : dihedral_angles(a, b, c, d)) {
            const double deg = radians_to_degrees(th);
            tet_min = std::min(tet_min, deg);
            q.dihedral_max_deg = std::max(q.dihedral_max_deg, deg);
            angle_sum += deg;
        }
        q.dihedral_min_deg = std::min(q.dihedral_min_deg, tet_min);
        q.slivers += tet_min < sliver_angle_deg;

        const Vec3 u = sub(b, a), v = sub(c, a), w = sub(d, a);
        const double det = 2 * dot(u, cross(v, w));
        if (det != 0) {
            const Vec3 vw = cross(v, w), wu = cross(w, u), uv = cross(u, v);
            const double uu = dot(u, u), vv = dot(v, v), ww = dot(w, w);
            const Vec3 centre = {(uu * vw[0] + vv * wu[0] + ww * uv[0]) / det,
                                 (uu * vw[1] + vv * wu[1] + ww * uv[1]) / det,
                                 (uu * vw[2] + vv * wu[2] + ww * uv[2]) / det};
            const double shortest =
                std::sqrt(std::min({uu, vv, ww, dot(sub(c, b), sub(c, b)),
                                    dot(sub(d, b), sub(d, b)), dot(sub(d, c), sub(d, c))}));
            q.radius_edge_ratio_max = std::max(q.radius_edge_ratio_max, norm(centre) / shortest);
        }
    }
    if (!mesh.tetrahedra.empty())
        q.dihedral_mean_deg = angle_sum / (6.0 * static_cast<double>(mesh.tetrahedra.size()));
    return q;
}

void validate(const TetMesh& mesh, const std::string& source) {
    auto bad = [&](const std::string& what) { throw InputError("'" + source + "': " + what); };
    const Box& box = mesh.box;
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(box.min[a]) || !std::isfinite(box.max[a]) || !(box.max[a] > box.min[a]))
            bad("/box/min must be below /box/max on every axis");
    if (mesh.nodes.empty() || mesh.tetrahedra.empty())
        bad("the mesh has no nodes or no tetrahedra");
    const double diag = norm(sub(box.max, box.min));
    const double tol = 1e-9 * diag;
    for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
        for (int a = 0; a < 3; ++a) {
            const double x = mesh.nodes[i][a];
            if (!std::isfinite(x) || x < box.min[a] - tol || x > box.max[a] + tol)
                bad(fmt::format("node {} ({}, {}, {}) m lies outside the box", i, mesh.nodes[i][0],
                                mesh.nodes[i][1], mesh.nodes[i][2]));
        }
    const auto n = static_cast<std::int64_t>(mesh.nodes.size());
    double volume = 0;
    for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
        const auto& v = mesh.tetrahedra[t];
        for (auto k : v)
            if (k < 0 || k >= n)
                bad(fmt::format("tetrahedron {} refers to node {}, outside [0, {})", t, k, n));
        const Vec3& a = mesh.nodes[v[0]];
        const Vec3& b = mesh.nodes[v[1]];
        const Vec3& c = mesh.nodes[v[2]];
        const Vec3& d = mesh.nodes[v[3]];
        double longest = 0;
        for (const auto& [p, q] :
             {std::pair{&a, &b}, {&a, &c}, {&a, &d}, {&b, &c}, {&b, &d}, {&c, &d}})
            longest = std::max(longest, norm(sub(*p, *q)));
        const double vol = tetrahedron_volume(a, b, c, d);
        // A regular tetrahedron has 6 V = l^3 / sqrt(2); 1e-9 of that is numerically flat.
        if (!(std::abs(6 * vol) > 1e-9 * longest * longest * longest))
            bad(fmt::format("tetrahedron {} (nodes {} {} {} {}) has zero volume", t, v[0], v[1],
                            v[2], v[3]));
        volume += std::abs(vol);
    }
    if (std::abs(volume - box.volume()) > 1e-6 * box.volume())
        bad(fmt::format("the tetrahedra fill {:.9g} m^3 but the box holds {:.9g} m^3: the mesh "
                        "must fill its box exactly once",
                        volume, box.volume()));
}

void reorient(TetMesh& mesh) {
    for (auto& t : mesh.tetrahedra)
        if (tetrahedron_volume(mesh.nodes[t[0]], mesh.nodes[t[1]], mesh.nodes[t[2]],
                               mesh.nodes[t[3]]) < 0)
            std::swap(t[2], t[3]);
}

} // namespace tomodem::mesh
