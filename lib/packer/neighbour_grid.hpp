// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A uniform cell grid over the box for neighbour queries while spheres are being placed: one
// singly linked list per cell (head per cell, next per sphere slot), so inserting a sphere
// allocates nothing. A query visits the cells that meet a cube around a point: a sphere of
// radius r can only touch spheres whose centres lie within r + rmax.
#include "packer/sphere_geometry.hpp"
#include "packing/packing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace tomodem::packer {

using CellCoord = std::array<std::int64_t, 3>;

class NeighbourGrid {
public:
    NeighbourGrid() = default;
    NeighbourGrid(const packing::Box& box, double cell_size) : origin_(box.min) {
        for (int a = 0; a < 3; ++a) {
            const double extent = box.max[a] - box.min[a];
            dims_[a] = std::max<std::int64_t>(1, static_cast<std::int64_t>(extent / cell_size));
            inv_cell_[a] = static_cast<double>(dims_[a]) / extent;
        }
        head_.assign(static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]), -1);
    }

    const CellCoord& dims() const { return dims_; }
    std::size_t cell_count() const { return head_.size(); }

    CellCoord coords(const Vec3& p) const {
        CellCoord c;
        for (int a = 0; a < 3; ++a)
            c[a] = std::clamp(
                static_cast<std::int64_t>(std::floor((p[a] - origin_[a]) * inv_cell_[a])),
                std::int64_t{0}, dims_[a] - 1);
        return c;
    }
    std::int64_t cell(const CellCoord& c) const {
        return c[0] + dims_[0] * (c[1] + dims_[1] * c[2]);
    }

    /// Slots may reach `capacity` - 1; call before inserting them (never while inserting).
    void reserve_slots(std::size_t capacity) {
        if (next_.size() < capacity)
            next_.resize(capacity, -1);
    }
    void insert(std::int64_t slot, const Vec3& p) {
        const auto k = static_cast<std::size_t>(cell(coords(p)));
        next_[static_cast<std::size_t>(slot)] = head_[k];
        head_[k] = slot;
    }
    void clear() { std::fill(head_.begin(), head_.end(), -1); }

    /// True if pred(slot) holds for some sphere whose centre lies in a cell meeting the cube
    /// of half-width `range` around p (stops at the first).
    template <class Pred> bool any_within(const Vec3& p, double range, Pred&& pred) const {
        const CellCoord lo = coords({p[0] - range, p[1] - range, p[2] - range});
        const CellCoord hi = coords({p[0] + range, p[1] + range, p[2] + range});
        for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
            for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
                for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
                    for (std::int64_t s = head_[static_cast<std::size_t>(cell({x, y, z}))]; s >= 0;
                         s = next_[static_cast<std::size_t>(s)])
                        if (pred(s))
                            return true;
        return false;
    }

    /// Calls f(slot) for every sphere any_within would visit.
    template <class F> void for_each_within(const Vec3& p, double range, F&& f) const {
        any_within(p, range, [&](std::int64_t s) {
            f(s);
            return false;
        });
    }

private:
    Vec3 origin_{0, 0, 0};
    Vec3 inv_cell_{1, 1, 1};
    CellCoord dims_{1, 1, 1};
    std::vector<std::int64_t> head_;
    std::vector<std::int64_t> next_;
};

} // namespace tomodem::packer
