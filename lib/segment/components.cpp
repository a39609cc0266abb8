// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/components.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace tomodem::segment {

namespace {

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t i) {
    while (parent[i] != i) {
        parent[i] = parent[parent[i]]; // path halving
        i = parent[i];
    }
    return i;
}

/// The smaller index becomes the root, so each root is its component's first run.
void unite(std::vector<std::uint32_t>& parent, std::uint32_t a, std::uint32_t b) {
    a = find_root(parent, a);
    b = find_root(parent, b);
    if (a < b)
        parent[b] = a;
    else if (b < a)
        parent[a] = b;
}

} // namespace

Components::Components(const volume::Volume<std::uint8_t>& mask)
    : dims_(mask.dims), voxel_size_m_(mask.voxel_size_m) {
    const std::int64_t nx = dims_.nx, ny = dims_.ny;
    const auto rows = static_cast<std::int64_t>(ny * dims_.nz);
    row_start_.assign(static_cast<std::size_t>(rows + 1), 0);
    auto row_of = [&](std::int64_t r) { return mask.values.data() + r * nx; };

#pragma omp parallel for schedule(static)
    for (std::int64_t r = 0; r < rows; ++r) {
        const std::uint8_t* m = row_of(r);
        std::uint64_t n = 0;
        for (std::int64_t x = 0; x < nx; ++x)
            n += m[x] && (x == 0 || !m[x - 1]);
        row_start_[static_cast<std::size_t>(r + 1)] = n;
    }
    std::partial_sum(row_start_.begin(), row_start_.end(), row_start_.begin());
    const std::uint64_t total = row_start_.back();
    if (total >= std::numeric_limits<std::uint32_t>::max())
        throw std::length_error("connected components: more than 4e9 runs in the mask");
    runs_.resize(total);
#pragma omp parallel for schedule(static)
    for (std::int64_t r = 0; r < rows; ++r) {
        const std::uint8_t* m = row_of(r);
        Run* out = runs_.data() + row_start_[static_cast<std::size_t>(r)];
        for (std::int64_t x = 0; x < nx;) {
            if (!m[x]) {
                ++x;
                continue;
            }
            const std::int64_t x0 = x;
            while (x < nx && m[x])
                ++x;
            *out++ = {static_cast<std::int32_t>(x0), static_cast<std::int32_t>(x)};
        }
    }

    std::vector<std::uint32_t> parent(total);
    std::iota(parent.begin(), parent.end(), 0u);
    // Runs of two rows are face-connected where their x intervals overlap.
    auto merge_rows = [&](std::int64_t a, std::int64_t b) {
        auto i = row_start_[static_cast<std::size_t>(a)];
        const auto i_end = row_start_[static_cast<std::size_t>(a + 1)];
        auto j = row_start_[static_cast<std::size_t>(b)];
        const auto j_end = row_start_[static_cast<std::size_t>(b + 1)];
        while (i < i_end && j < j_end) {
            const Run &ra = runs_[i], &rb = runs_[j];
            if (ra.x0 < rb.x1 && rb.x0 < ra.x1)
                unite(parent, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
            if (ra.x1 < rb.x1)
                ++i;
            else
                ++j;
        }
    };
    for (std::int64_t r = 0; r < rows; ++r) {
        if (r % ny != 0)
            merge_rows(r, r - 1);
        if (r >= ny)
            merge_rows(r, r - ny);
    }

    label_.resize(total);
    for (std::int64_t r = 0; r < rows; ++r) {
        const std::int64_t y = r % ny, z = r / ny;
        for (auto i = row_start_[static_cast<std::size_t>(r)];
             i < row_start_[static_cast<std::size_t>(r + 1)]; ++i) {
            const auto root = find_root(parent, static_cast<std::uint32_t>(i));
            if (root == i) {
                label_[i] = static_cast<std::uint32_t>(voxels_.size());
                voxels_.push_back(0);
                touches_side_.push_back(0);
                bounds_.push_back({{nx, ny, dims_.nz}, {0, 0, 0}});
            } else {
                label_[i] = label_[root];
            }
            const Run& run = runs_[i];
            voxels_[label_[i]] += static_cast<std::uint64_t>(run.x1 - run.x0);
            Bounds& b = bounds_[label_[i]];
            b.lo = {std::min<std::int64_t>(b.lo[0], run.x0), std::min(b.lo[1], y),
                    std::min(b.lo[2], z)};
            b.hi = {std::max<std::int64_t>(b.hi[0], run.x1), std::max(b.hi[1], y + 1),
                    std::max(b.hi[2], z + 1)};
            if (run.x0 == 0 || run.x1 == nx || y == 0 || y == ny - 1)
                touches_side_[label_[i]] = 1;
        }
    }
}

void Components::paint(volume::Volume<std::uint8_t>& out, const std::vector<bool>& select,
                       std::uint8_t value) const {
    if (out.dims != dims_)
        throw std::invalid_argument("connected components: painted volume differs in size");
    if (select.size() != voxels_.size())
        throw std::invalid_argument("connected components: one flag per component expected");
    const std::int64_t nx = dims_.nx;
    const auto rows = static_cast<std::int64_t>(dims_.ny * dims_.nz);
#pragma omp parallel for schedule(static)
    for (std::int64_t r = 0; r < rows; ++r) {
        std::uint8_t* row = out.values.data() + r * nx;
        for (auto i = row_start_[static_cast<std::size_t>(r)];
             i < row_start_[static_cast<std::size_t>(r + 1)]; ++i)
            if (select[label_[i]])
                std::fill(row + runs_[i].x0, row + runs_[i].x1, value);
    }
}

volume::Volume<std::int32_t> Components::ids() const {
    volume::Volume<std::int32_t> out(dims_, voxel_size_m_, 0);
    const std::int64_t nx = dims_.nx;
    const auto rows = static_cast<std::int64_t>(dims_.ny * dims_.nz);
#pragma omp parallel for schedule(static)
    for (std::int64_t r = 0; r < rows; ++r) {
        std::int32_t* row = out.values.data() + r * nx;
        for (auto i = row_start_[static_cast<std::size_t>(r)];
             i < row_start_[static_cast<std::size_t>(r + 1)]; ++i)
            std::fill(row + runs_[i].x0, row + runs_[i].x1,
                      static_cast<std::int32_t>(label_[i] + 1));
    }
    return out;
}

} // namespace tomodem::segment
