// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/grains.hpp"

#include "core/constants.hpp"
#include "segment/distance.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

namespace tomodem::segment {

namespace {

/// Calls f(j) for each face neighbour j of voxel i inside the scan.
template <class F> void for_face_neighbours(const volume::Dims& d, std::size_t i, F f) {
    const auto nx = static_cast<std::size_t>(d.nx), ny = static_cast<std::size_t>(d.ny),
               nz = static_cast<std::size_t>(d.nz);
    const std::size_t x = i % nx, y = (i / nx) % ny, z = i / (nx * ny), plane = nx * ny;
    if (x > 0)
        f(i - 1);
    if (x + 1 < nx)
        f(i + 1);
    if (y > 0)
        f(i - nx);
    if (y + 1 < ny)
        f(i + nx);
    if (z > 0)
        f(i - plane);
    if (z + 1 < nz)
        f(i + plane);
}

/// The distinct values a flood over the mask can take, ascending, and each voxel's rank among
/// them: the floods below keep one bucket per value instead of a heap (linear, not n log n),
/// and the ranks compare as the values do. Distance maps take few values (squared distances are
/// sums of squared voxel steps), so the buckets are few.
struct Levels {
    std::vector<float> values;
    std::unordered_map<std::uint32_t, std::uint32_t> rank_of_bits;

    explicit Levels(std::vector<float> candidates) {
        std::sort(candidates.begin(), candidates.end());
        candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
        values = std::move(candidates);
        rank_of_bits.reserve(values.size());
        for (std::size_t r = 0; r < values.size(); ++r)
            rank_of_bits.emplace(bits(values[r]), static_cast<std::uint32_t>(r));
    }
    std::uint32_t rank(float v) const { return rank_of_bits.at(bits(v)); }
    static std::uint32_t bits(float v) {
        std::uint32_t b;
        std::memcpy(&b, &v, sizeof b);
        return b;
    }
};

/// Each mask voxel's value, once: a distance map's values repeat many times over.
std::vector<float> distinct_values(const volume::Volume<float>& values,
                                   const volume::Volume<std::uint8_t>& mask, float shift) {
    std::unordered_map<std::uint32_t, float> seen;
    for (std::size_t i = 0; i < values.size(); ++i)
        if (mask.values[i]) {
            seen.emplace(Levels::bits(values.values[i]), values.values[i]);
            const float shifted = std::max(0.0f, values.values[i] - shift);
            seen.emplace(Levels::bits(shifted), shifted);
        }
    std::vector<float> out;
    out.reserve(seen.size());
    for (const auto& [b, v] : seen)
        out.push_back(v);
    return out;
}

/// Reconstruction by dilation of max(dist - h, 0) under dist, in the mask: the h-maxima
/// transform. Each voxel rises to the highest level it reaches from a neighbour, capped by its
/// own distance; the highest levels are settled first (one bucket per level, as the result does
/// not depend on the order within a level). Returns each voxel's level as a rank of `levels`.
std::vector<std::uint32_t> h_maxima_transform(const volume::Volume<float>& dist,
                                              const volume::Volume<std::uint8_t>& mask, float h,
                                              const Levels& levels,
                                              const std::vector<std::uint32_t>& dist_rank) {
    std::vector<std::uint32_t> rec(dist.size(), 0);
    std::vector<std::vector<std::size_t>> bucket(levels.values.size());
    for (std::size_t i = 0; i < rec.size(); ++i)
        if (mask.values[i]) {
            rec[i] = levels.rank(std::max(0.0f, dist.values[i] - h));
            bucket[rec[i]].push_back(i);
        }
    for (std::size_t r = bucket.size(); r-- > 0;) {
        auto& here = bucket[r];
        while (!here.empty()) {
            const std::size_t i = here.back();
            here.pop_back();
            if (rec[i] != r)
                continue; // raised again since it was queued
            for_face_neighbours(dist.dims, i, [&](std::size_t j) {
                if (!mask.values[j])
                    return;
                const std::uint32_t up = std::min(static_cast<std::uint32_t>(r), dist_rank[j]);
                if (up > rec[j]) {
                    rec[j] = up;
                    bucket[up].push_back(j);
                }
            });
        }
        here.shrink_to_fit();
    }
    return rec;
}

/// Regional maxima of `level` in the mask (face-connected plateaus without a higher neighbour)
/// as ids 1..n in `ids`, 0 elsewhere; returns n.
std::int32_t regional_maxima(const std::vector<std::uint32_t>& level,
                             const volume::Volume<std::uint8_t>& mask,
                             volume::Volume<std::int32_t>& ids) {
    constexpr std::int32_t not_maximum = -1;
    std::int32_t count = 0;
    std::vector<std::size_t> plateau, stack;
    for (std::size_t i = 0; i < level.size(); ++i) {
        if (!mask.values[i] || ids.values[i] != 0)
            continue;
        const auto v = level[i];
        bool higher = false;
        plateau.clear();
        stack.assign(1, i);
        ids.values[i] = not_maximum; // visited
        while (!stack.empty()) {
            const std::size_t p = stack.back();
            stack.pop_back();
            plateau.push_back(p);
            for_face_neighbours(mask.dims, p, [&](std::size_t j) {
                if (!mask.values[j])
                    return;
                if (level[j] > v)
                    higher = true;
                else if (level[j] == v && ids.values[j] == 0) {
                    ids.values[j] = not_maximum;
                    stack.push_back(j);
                }
            });
        }
        const std::int32_t id = higher ? not_maximum : ++count;
        for (auto p : plateau)
            ids.values[p] = id;
    }
    for (auto& id : ids.values)
        id = std::max(id, 0);
    return count;
}

/// Grains below min_voxels join their neighbour of most shared faces among those at least
/// that large (the smaller id on a tie); ids are then renumbered 1..n in order.
void merge_small_grains(volume::Volume<std::int32_t>& ids, std::uint64_t min_voxels) {
    std::vector<std::uint64_t> voxels;
    for (auto id : ids.values)
        if (id > 0) {
            if (static_cast<std::size_t>(id) > voxels.size())
                voxels.resize(static_cast<std::size_t>(id), 0);
            ++voxels[static_cast<std::size_t>(id - 1)];
        }
    auto small = [&](std::int32_t id) {
        return voxels[static_cast<std::size_t>(id - 1)] < min_voxels;
    };
    std::unordered_map<std::uint64_t, std::uint64_t> shared; // (small, large) -> faces
    for (std::size_t i = 0; i < ids.size(); ++i) {
        const auto a = ids.values[i];
        if (a <= 0 || !small(a))
            continue;
        for_face_neighbours(ids.dims, i, [&](std::size_t j) {
            const auto b = ids.values[j];
            if (b > 0 && b != a && !small(b))
                ++shared[static_cast<std::uint64_t>(a) << 32 | static_cast<std::uint32_t>(b)];
        });
    }
    std::vector<std::int32_t> into(voxels.size() + 1);
    std::vector<std::uint64_t> best(voxels.size() + 1, 0);
    for (std::size_t id = 0; id < into.size(); ++id)
        into[id] = static_cast<std::int32_t>(id);
    for (const auto& [key, faces] : shared) {
        const auto a = static_cast<std::size_t>(key >> 32);
        const auto b = static_cast<std::int32_t>(key & 0xffffffffu);
        if (faces > best[a] || (faces == best[a] && b < into[a])) {
            best[a] = faces;
            into[a] = b;
        }
    }
    std::vector<std::int32_t> renumbered(into.size(), 0);
    std::int32_t next = 0;
    for (std::size_t id = 1; id < into.size(); ++id)
        if (into[id] == static_cast<std::int32_t>(id) && voxels[id - 1] > 0)
            renumbered[id] = ++next;
    for (auto& id : ids.values)
        if (id > 0)
            id = renumbered[static_cast<std::size_t>(into[static_cast<std::size_t>(id)])];
}

} // namespace

volume::Volume<std::int32_t> separate_grains(const volume::Volume<std::uint8_t>& mask, double h_m,
                                             double min_diameter_m) {
    volume::Volume<std::int32_t> ids(mask.dims, mask.voxel_size_m, 0);
    if (std::none_of(mask.values.begin(), mask.values.end(), [](std::uint8_t v) { return v; }))
        return ids;
    const volume::Volume<float> dist = distance_to_unset(mask);
    const auto h = static_cast<float>(h_m);
    const Levels levels(distinct_values(dist, mask, h));
    std::vector<std::uint32_t> dist_rank(dist.size(), 0);
    for (std::size_t i = 0; i < dist.size(); ++i)
        if (mask.values[i])
            dist_rank[i] = levels.rank(dist.values[i]);
    regional_maxima(h_maxima_transform(dist, mask, h, levels, dist_rank), mask, ids);

    // Priority flood: the queued voxel of largest distance first, then the earliest queued. A
    // bucket per distance, read in the order it was filled, with the highest non-empty one on
    // top, pops exactly that order.
    std::vector<std::vector<std::size_t>> bucket(levels.values.size());
    std::vector<std::size_t> head(levels.values.size(), 0);
    std::size_t top = 0;
    auto spread = [&](std::size_t i) {
        for_face_neighbours(mask.dims, i, [&](std::size_t j) {
            if (mask.values[j] && ids.values[j] == 0) {
                ids.values[j] = ids.values[i];
                bucket[dist_rank[j]].push_back(j);
                top = std::max<std::size_t>(top, dist_rank[j]);
            }
        });
    };
    // The markers are listed first: spreading labels voxels the scan has not reached yet.
    std::vector<std::size_t> markers;
    for (std::size_t i = 0; i < ids.size(); ++i)
        if (ids.values[i] > 0)
            markers.push_back(i);
    for (auto i : markers)
        spread(i);
    for (;;) {
        while (head[top] == bucket[top].size() && top > 0)
            --top;
        if (head[top] == bucket[top].size())
            break;
        spread(bucket[top][head[top]++]);
    }
    const auto& vs = mask.voxel_size_m;
    const double min_volume = pi / 6 * min_diameter_m * min_diameter_m * min_diameter_m;
    merge_small_grains(
        ids, static_cast<std::uint64_t>(std::ceil(min_volume / (vs[0] * vs[1] * vs[2]) - 1e-9)));
    return ids;
}

std::vector<ObjectMeasures> measure_objects(const volume::Volume<std::int32_t>& ids) {
    std::int32_t top = 0;
    for (auto id : ids.values)
        top = std::max(top, id);
    std::vector<ObjectMeasures> m(static_cast<std::size_t>(top));
    const auto& vs = ids.voxel_size_m;
    // Face area normal to each axis.
    const double face[3] = {vs[1] * vs[2], vs[0] * vs[2], vs[0] * vs[1]};
    const auto& d = ids.dims;
    std::vector<double> faces(m.size(), 0.0);
    for (std::int64_t z = 0; z < d.nz; ++z)
        for (std::int64_t y = 0; y < d.ny; ++y)
            for (std::int64_t x = 0; x < d.nx; ++x) {
                const auto id = ids(x, y, z);
                if (id <= 0)
                    continue;
                const auto k = static_cast<std::size_t>(id - 1);
                ++m[k].voxels;
                const auto other = [&](std::int64_t a, std::int64_t b, std::int64_t c) {
                    return a < 0 || b < 0 || c < 0 || a >= d.nx || b >= d.ny || c >= d.nz ||
                           ids(a, b, c) != id;
                };
                faces[k] += face[0] * (other(x - 1, y, z) + other(x + 1, y, z)) +
                            face[1] * (other(x, y - 1, z) + other(x, y + 1, z)) +
                            face[2] * (other(x, y, z - 1) + other(x, y, z + 1));
            }
    const double voxel_m3 = vs[0] * vs[1] * vs[2];
    for (std::size_t k = 0; k < m.size(); ++k) {
        auto& o = m[k];
        if (o.voxels == 0)
            continue;
        o.volume_m3 = static_cast<double>(o.voxels) * voxel_m3;
        o.equivalent_diameter_m = std::cbrt(6 * o.volume_m3 / pi);
        o.surface_m2 = 2.0 / 3.0 * faces[k];
        o.sphericity = std::cbrt(pi) * std::pow(6 * o.volume_m3, 2.0 / 3.0) / o.surface_m2;
    }
    return m;
}

} // namespace tomodem::segment
