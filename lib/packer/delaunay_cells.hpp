// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// An incremental 3-D Delaunay triangulation of tagged points (CGAL, kept in
// delaunay_cells.cpp) that reports each finite cell once: void filling only needs the cells
// created since its last pass, because a cell whose four spheres are unchanged cannot gain room.
#include "packer/sphere_geometry.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace tomodem::packer {

class DelaunayCells {
public:
    DelaunayCells();
    ~DelaunayCells();
    DelaunayCells(const DelaunayCells&) = delete;
    DelaunayCells& operator=(const DelaunayCells&) = delete;

    void insert(const std::vector<Vec3>& points, const std::vector<std::int64_t>& tags);
    /// Calls f with the tags of every finite cell not visited before, in a deterministic order.
    void visit_new_cells(const std::function<void(const std::array<std::int64_t, 4>&)>& f);
    /// Replaces every vertex tag t by f(t).
    void retag(const std::function<std::int64_t(std::int64_t)>& f);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace tomodem::packer
