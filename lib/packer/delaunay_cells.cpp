// SPDX-License-Identifier: GPL-3.0-or-later
#include "packer/delaunay_cells.hpp"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

namespace tomodem::packer {

namespace {

struct CellInfo {
    bool visited = false; // new cells are constructed with false
};

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::int64_t, K>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<CellInfo, K>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Delaunay = CGAL::Delaunay_triangulation_3<K, Tds>;

} // namespace

struct DelaunayCells::Impl {
    Delaunay dt;
};

DelaunayCells::DelaunayCells() : impl_(std::make_unique<Impl>()) {}
DelaunayCells::~DelaunayCells() = default;

void DelaunayCells::insert(const std::vector<Vec3>& points, const std::vector<std::int64_t>& tags) {
    std::vector<std::pair<K::Point_3, std::int64_t>> tagged;
    tagged.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
        tagged.emplace_back(K::Point_3(points[i][0], points[i][1], points[i][2]), tags[i]);
    // The range insertion sorts the points along a Hilbert curve first (fast, deterministic).
    impl_->dt.insert(tagged.begin(), tagged.end());
}

void DelaunayCells::visit_new_cells(
    const std::function<void(const std::array<std::int64_t, 4>&)>& f) {
    for (auto c = impl_->dt.finite_cells_begin(); c != impl_->dt.finite_cells_end(); ++c) {
        if (c->info().visited)
            continue;
        c->info().visited = true;
        f({c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()});
    }
}

void DelaunayCells::retag(const std::function<std::int64_t(std::int64_t)>& f) {
    for (auto v = impl_->dt.finite_vertices_begin(); v != impl_->dt.finite_vertices_end(); ++v)
        v->info() = f(v->info());
}

} // namespace tomodem::packer
