// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh/box_mesher.hpp"

#include "core/error.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/make_mesh_3.h>
#include <cmath>
#include <fmt/format.h>
#include <unordered_map>

namespace tomodem::mesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<K::Point_3>;
using Domain = CGAL::Polyhedral_mesh_domain_with_features_3<K, SurfaceMesh>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr, Domain::Corner_index, Domain::Curve_index>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

/// The box surface as 12 outward-oriented triangles.
SurfaceMesh box_surface(const Box& b) {
    SurfaceMesh s;
    SurfaceMesh::Vertex_index v[2][2][2];
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
            for (int k = 0; k < 2; ++k)
                v[i][j][k] = s.add_vertex(K::Point_3(
                    i ? b.max[0] : b.min[0], j ? b.max[1] : b.min[1], k ? b.max[2] : b.min[2]));
    const K::Point_3 centre((b.min[0] + b.max[0]) / 2, (b.min[1] + b.max[1]) / 2,
                            (b.min[2] + b.max[2]) / 2);
    auto add = [&](SurfaceMesh::Vertex_index p, SurfaceMesh::Vertex_index q,
                   SurfaceMesh::Vertex_index r) {
        const auto n = CGAL::cross_product(s.point(q) - s.point(p), s.point(r) - s.point(p));
        if (n * (s.point(p) - centre) < 0)
            std::swap(q, r);
        s.add_face(p, q, r);
    };
    for (int side = 0; side < 2; ++side) {
        add(v[side][0][0], v[side][1][0], v[side][1][1]);
        add(v[side][0][0], v[side][1][1], v[side][0][1]);
        add(v[0][side][0], v[1][side][0], v[1][side][1]);
        add(v[0][side][0], v[1][side][1], v[0][side][1]);
        add(v[0][0][side], v[1][0][side], v[1][1][side]);
        add(v[0][0][side], v[1][1][side], v[0][1][side]);
    }
    return s;
}

TetMesh extract(const C3t3& c3t3, const Box& box) {
    TetMesh m;
    m.box = box;
    std::unordered_map<Tr::Vertex_handle, std::int64_t> index;
    const double tol = 1e-9 * std::sqrt((box.max[0] - box.min[0]) * (box.max[0] - box.min[0]) +
                                        (box.max[1] - box.min[1]) * (box.max[1] - box.min[1]) +
                                        (box.max[2] - box.min[2]) * (box.max[2] - box.min[2]));
    auto node = [&](Tr::Vertex_handle v) {
        auto [it, fresh] = index.emplace(v, static_cast<std::int64_t>(m.nodes.size()));
        if (fresh) {
            const auto& p = v->point().point();
            Vec3 x = {p.x(), p.y(), p.z()};
            // The domain puts surface vertices on the faces up to rounding: make it exact, so
            // the packer sees them on the box.
            for (int a = 0; a < 3; ++a) {
                if (std::abs(x[a] - box.min[a]) < tol)
                    x[a] = box.min[a];
                if (std::abs(x[a] - box.max[a]) < tol)
                    x[a] = box.max[a];
            }
            m.nodes.push_back(x);
        }
        return it->second;
    };
    for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
        m.tetrahedra.push_back(
            {node(c->vertex(0)), node(c->vertex(1)), node(c->vertex(2)), node(c->vertex(3))});
    reorient(m);
    return m;
}

} // namespace

BoxMeshResult mesh_box(const BoxMeshOptions& o, const std::function<void(int, double)>& on_pass) {
    const Box& b = o.box;
    double extent_min = HUGE_VAL;
    for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(b.min[a]) || !std::isfinite(b.max[a]) || !(b.max[a] > b.min[a]))
            throw InputError("the box must have a positive, finite extent on every axis");
        extent_min = std::min(extent_min, b.max[a] - b.min[a]);
    }
    if (!(o.target_edge_m > 0) || !std::isfinite(o.target_edge_m))
        throw InputError("the target edge length must be a positive length in metres");
    if (o.target_edge_m > extent_min)
        throw InputError(fmt::format("the target edge length {:.4g} m exceeds the smallest box "
                                     "extent {:.4g} m",
                                     o.target_edge_m, extent_min));
    // A regular tetrahedron of edge l has volume l^3 / (6 sqrt 2); a Delaunay mesh holds about
    // 1.6 times as many tetrahedra as that count suggests.
    const double expected_tets =
        1.6 * b.volume() * 6 * std::sqrt(2.0) / std::pow(o.target_edge_m, 3);
    if (expected_tets > 5e7)
        throw InputError(fmt::format("a mean edge of {:.4g} m would need about {:.3g} "
                                     "tetrahedra (limit 5e7): choose a longer edge",
                                     o.target_edge_m, expected_tets));

    const SurfaceMesh surface = box_surface(b);
    Domain domain(surface);
    domain.detect_features(); // the 12 box edges: dihedral angle 90 degrees < 180 - 60

    BoxMeshResult r;
    // cell_size bounds the circumradius; the mean edge comes out about 1.38 times cell_size.
    double scale = 0.725;
    for (int pass = 1; pass <= std::max(1, o.max_sizing_passes); ++pass) {
        using namespace CGAL::parameters;
        const double h = scale * o.target_edge_m;
        Criteria criteria(edge_size = h / 0.725, facet_angle = o.facet_angle_deg, facet_size = h,
                          facet_distance = o.target_edge_m,
                          cell_radius_edge_ratio = o.cell_radius_edge_ratio, cell_size = h);
        // Without a time limit of their own, perturbation and exudation stop after as long as
        // the refinement took: the mesh would depend on the machine's load. Zero: no limit.
        C3t3 c3t3 = o.smooth
                        ? CGAL::make_mesh_3<C3t3>(domain, criteria, lloyd(),
                                                  perturb(time_limit = 0), exude(time_limit = 0))
                        : CGAL::make_mesh_3<C3t3>(domain, criteria, no_lloyd(),
                                                  perturb(time_limit = 0), exude(time_limit = 0));
        r.mesh = extract(c3t3, b);
        r.passes = pass;
        r.cell_size_m = h;
        const double mean = measure_quality(r.mesh).edge_mean_m;
        if (on_pass)
            on_pass(pass, mean);
        if (std::abs(mean / o.target_edge_m - 1) <= o.sizing_tolerance)
            break;
        scale *= o.target_edge_m / mean;
    }
    return r;
}

} // namespace tomodem::mesh
