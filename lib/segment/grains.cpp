// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/grains.hpp"

#include "core/constants.hpp"
#include "segment/components.hpp"
#include "segment/distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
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

/// A small direct-mapped cache of float bit patterns: a distance map repeats few values over
/// and over, so nearly every voxel's value is found here instead of in a hash map.
class BitsCache {
public:
    static constexpr int slot_bits = 12;
    static constexpr std::size_t slots = std::size_t{1} << slot_bits;

    BitsCache() { keys_.fill(empty); }
    /// The slot of `bits`, and whether it held them already (else it does now).
    std::pair<std::size_t, bool> find_or_take(std::uint32_t bits) {
        const std::size_t slot = (bits * 2654435761u) >> (32 - slot_bits);
        const bool hit = keys_[slot] == bits;
        keys_[slot] = bits;
        return {slot, hit};
    }

private:
    static constexpr std::uint32_t empty = 0xffffffffu; // a NaN's bits: never a distance
    std::array<std::uint32_t, slots> keys_;
};

/// Levels::rank through a BitsCache.
class RankLookup {
public:
    explicit RankLookup(const Levels& levels) : levels_(levels) {}
    std::uint32_t operator()(float v) {
        const auto [slot, hit] = cache_.find_or_take(Levels::bits(v));
        if (!hit)
            rank_[slot] = levels_.rank(v);
        return rank_[slot];
    }

private:
    const Levels& levels_;
    BitsCache cache_;
    std::array<std::uint32_t, BitsCache::slots> rank_{};
};

/// Each mask voxel's value, once: a distance map's values repeat many times over.
std::vector<float> distinct_values(const volume::Volume<float>& values,
                                   const volume::Volume<std::uint8_t>& mask, float shift) {
    std::unordered_map<std::uint32_t, float> seen;
    BitsCache recent;
    const auto note = [&](float v) {
        const auto b = Levels::bits(v);
        if (!recent.find_or_take(b).second)
            seen.emplace(b, v);
    };
    for (std::size_t i = 0; i < values.size(); ++i)
        if (mask.values[i]) {
            note(values.values[i]);
            note(std::max(0.0f, values.values[i] - shift));
        }
    std::vector<float> out;
    out.reserve(seen.size());
    for (const auto& [b, v] : seen)
        out.push_back(v);
    return out;
}

/// Voxels sorted by level (counting sort): those of level r are order[start[r]..start[r + 1]),
/// in scan order.
template <class Index> struct ByLevel {
    std::vector<Index> order;
    std::vector<std::size_t> start;

    ByLevel(const std::vector<std::uint32_t>& level, const volume::Volume<std::uint8_t>& mask,
            std::size_t levels)
        : start(levels + 1, 0) {
        for (std::size_t i = 0; i < level.size(); ++i)
            if (mask.values[i])
                ++start[level[i] + 1];
        for (std::size_t r = 0; r < levels; ++r)
            start[r + 1] += start[r];
        order.resize(start.back());
        std::vector<std::size_t> fill(start.begin(), start.end() - 1);
        for (std::size_t i = 0; i < level.size(); ++i)
            if (mask.values[i])
                order[fill[level[i]]++] = static_cast<Index>(i);
    }
};

/// Reconstruction by dilation of max(dist - h, 0) under dist, in the mask: the h-maxima
/// transform. Each voxel rises to the highest level it reaches from a neighbour, capped by its
/// own distance; the highest levels are settled first (one bucket per level, as the result does
/// not depend on the order within a level). Returns each voxel's level as a rank of `levels`.
template <class Index>
std::vector<std::uint32_t>
h_maxima_transform(const volume::Volume<float>& dist, const volume::Volume<std::uint8_t>& mask,
                   float h, const Levels& levels, const std::vector<std::uint32_t>& dist_rank) {
    std::vector<std::uint32_t> rec(dist.size(), 0);
    RankLookup rank(levels);
    for (std::size_t i = 0; i < rec.size(); ++i)
        if (mask.values[i])
            rec[i] = rank(std::max(0.0f, dist.values[i] - h));
    const ByLevel<Index> start_level(rec, mask, levels.values.size());
    // Voxels raised to a level after the start, queued there.
    std::vector<std::vector<Index>> raised(levels.values.size());
    for (std::size_t r = levels.values.size(); r-- > 0;) {
        const auto settle = [&](std::size_t i) {
            if (rec[i] != r)
                return; // raised since it was queued
            // Outside the mask dist_rank is 0, so no voxel there is ever raised.
            for_face_neighbours(dist.dims, i, [&](std::size_t j) {
                const std::uint32_t up = std::min(static_cast<std::uint32_t>(r), dist_rank[j]);
                if (up > rec[j]) {
                    rec[j] = up;
                    raised[up].push_back(static_cast<Index>(j));
                }
            });
        };
        for (std::size_t k = start_level.start[r]; k < start_level.start[r + 1]; ++k)
            settle(start_level.order[k]);
        auto& here = raised[r];
        for (std::size_t k = 0; k < here.size(); ++k) // grows while it is read
            settle(here[k]);
        here = {};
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

/// Ids 1..n from the markers down the distance map (a priority flood: the queued voxel of
/// largest distance first, then the earliest queued). Each voxel is queued once, when it takes
/// an id, so a bucket per distance level holds at most that level's voxels: the buckets are
/// slices of one array, each read in the order it was filled, with the highest non-empty one
/// on top, which pops exactly that order.
template <class Index>
void flood_from_markers(const volume::Volume<std::uint8_t>& mask,
                        const std::vector<std::uint32_t>& dist_rank, std::size_t levels,
                        volume::Volume<std::int32_t>& ids) {
    ByLevel<Index> capacity(dist_rank, mask, levels);
    std::vector<Index>& queue = capacity.order;
    std::vector<std::size_t> head(capacity.start.begin(), capacity.start.end() - 1);
    std::vector<std::size_t> tail = head;
    std::size_t top = 0;
    // Outside the mask ids are -1 during the flood: one array read tells a voxel to take.
    constexpr std::int32_t outside = -1;
    for (std::size_t i = 0; i < ids.size(); ++i)
        if (!mask.values[i])
            ids.values[i] = outside;
    auto spread = [&](std::size_t i) {
        for_face_neighbours(mask.dims, i, [&](std::size_t j) {
            if (ids.values[j] == 0) {
                ids.values[j] = ids.values[i];
                queue[tail[dist_rank[j]]++] = static_cast<Index>(j);
                top = std::max<std::size_t>(top, dist_rank[j]);
            }
        });
    };
    // The markers are listed first: spreading labels voxels the scan has not reached yet.
    std::vector<Index> markers;
    for (std::size_t i = 0; i < ids.size(); ++i)
        if (ids.values[i] > 0)
            markers.push_back(static_cast<Index>(i));
    for (auto i : markers)
        spread(i);
    for (;;) {
        while (head[top] == tail[top] && top > 0)
            --top;
        if (head[top] == tail[top])
            break;
        spread(queue[head[top]++]);
    }
    for (auto& id : ids.values)
        id = std::max(id, 0);
}

/// The grains of `mask` as ids 1..n in `ids`, numbered in the scan order of their markers'
/// first voxels; returns the index of each marker's first voxel.
template <class Index>
std::vector<std::size_t> split_grains(const volume::Volume<std::uint8_t>& mask, float h,
                                      volume::Volume<std::int32_t>& ids) {
    const volume::Volume<float> dist = distance_to_unset(mask);
    const Levels levels(distinct_values(dist, mask, h));
    std::vector<std::uint32_t> dist_rank(dist.size(), 0);
#pragma omp parallel
    {
        RankLookup rank(levels);
        const auto n = static_cast<std::int64_t>(dist.size());
#pragma omp for schedule(static)
        for (std::int64_t i = 0; i < n; ++i)
            if (mask.values[static_cast<std::size_t>(i)])
                dist_rank[static_cast<std::size_t>(i)] =
                    rank(dist.values[static_cast<std::size_t>(i)]);
    }
    regional_maxima(h_maxima_transform<Index>(dist, mask, h, levels, dist_rank), mask, ids);
    // regional_maxima numbers a marker where the scan first meets it.
    std::vector<std::size_t> first_voxels;
    for (std::size_t i = 0; i < ids.size(); ++i)
        if (ids.values[i] == static_cast<std::int32_t>(first_voxels.size()) + 1)
            first_voxels.push_back(i);
    flood_from_markers<Index>(mask, dist_rank, levels.values.size(), ids);
    return first_voxels;
}

} // namespace

volume::Volume<std::int32_t> separate_grains(const volume::Volume<std::uint8_t>& mask, double h_m,
                                             double min_diameter_m) {
    volume::Volume<std::int32_t> ids(mask.dims, mask.voxel_size_m, 0);
    const Components parts(mask);
    if (parts.count() == 0)
        return ids;
    const volume::Volume<std::int32_t> part = parts.ids();
    const auto h = static_cast<float>(h_m);
    const std::array<std::int64_t, 3> scan{mask.dims.nx, mask.dims.ny, mask.dims.nz};

    // Components share no voxel face, so a path from one to another crosses an unset voxel no
    // farther than its end: each component's distances, markers and flood are its own. Each is
    // split apart in the box of its bounds and a voxel of margin (where the scan goes on), which
    // fits in cache where the whole scan does not, and they are split in parallel.
    std::vector<std::vector<std::size_t>> first_voxels(parts.count());
    const auto split_component = [&](std::size_t c) {
        auto [lo, hi] = parts.bounds(c);
        for (std::size_t a = 0; a < 3; ++a) {
            lo[a] = std::max<std::int64_t>(0, lo[a] - 1);
            hi[a] = std::min(scan[a], hi[a] + 1);
        }
        const volume::Dims box{hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
        volume::Volume<std::uint8_t> own(box, mask.voxel_size_m, 0);
        const auto label = static_cast<std::int32_t>(c + 1);
        for (std::int64_t z = 0; z < box.nz; ++z)
            for (std::int64_t y = 0; y < box.ny; ++y) {
                const std::int32_t* from = &part(lo[0], lo[1] + y, lo[2] + z);
                std::uint8_t* to = &own(0, y, z);
                for (std::int64_t x = 0; x < box.nx; ++x)
                    to[x] = from[x] == label;
            }
        volume::Volume<std::int32_t> grains(box, mask.voxel_size_m, 0);
        // 32-bit voxel indices halve the queues' memory wherever they suffice.
        const auto first = box.count() <= std::numeric_limits<std::uint32_t>::max()
                               ? split_grains<std::uint32_t>(own, h, grains)
                               : split_grains<std::size_t>(own, h, grains);
        for (std::int64_t z = 0; z < box.nz; ++z)
            for (std::int64_t y = 0; y < box.ny; ++y) {
                const std::uint8_t* in = &own(0, y, z);
                const std::int32_t* from = &grains(0, y, z);
                std::int32_t* to = &ids(lo[0], lo[1] + y, lo[2] + z);
                for (std::int64_t x = 0; x < box.nx; ++x)
                    if (in[x])
                        to[x] = from[x];
            }
        for (const std::size_t i : first) {
            const auto x = static_cast<std::int64_t>(i) % box.nx,
                       y = static_cast<std::int64_t>(i) / box.nx % box.ny,
                       z = static_cast<std::int64_t>(i) / (box.nx * box.ny);
            first_voxels[c].push_back(ids.index(lo[0] + x, lo[1] + y, lo[2] + z));
        }
    };
    // A component of more than half the mask (a mask whose aggregates touch throughout) is split
    // alone, with every thread on its distance transform; the others one per thread, largest first.
    std::vector<std::size_t> order(parts.count());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return parts.voxels(a) > parts.voxels(b);
    });
    std::uint64_t mask_voxels = 0;
    for (std::size_t c = 0; c < parts.count(); ++c)
        mask_voxels += parts.voxels(c);
    std::size_t shared_from = 0;
    if (2 * parts.voxels(order[0]) > mask_voxels)
        split_component(order[shared_from++]);
    const auto shared = static_cast<std::int64_t>(order.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (auto k = static_cast<std::int64_t>(shared_from); k < shared; ++k)
        split_component(order[static_cast<std::size_t>(k)]);

    // Component c's grain g becomes the grain numbered by its marker's first voxel in the scan,
    // as in one flood over the whole mask.
    std::vector<std::size_t> offset(parts.count() + 1, 0);
    std::vector<std::pair<std::size_t, std::size_t>> by_scan; // (first voxel, grain slot)
    for (std::size_t c = 0; c < parts.count(); ++c) {
        offset[c + 1] = offset[c] + first_voxels[c].size();
        for (std::size_t g = 0; g < first_voxels[c].size(); ++g)
            by_scan.emplace_back(first_voxels[c][g], offset[c] + g);
    }
    std::sort(by_scan.begin(), by_scan.end());
    std::vector<std::int32_t> renumbered(by_scan.size());
    for (std::size_t k = 0; k < by_scan.size(); ++k)
        renumbered[by_scan[k].second] = static_cast<std::int32_t>(k + 1);
    for (std::size_t i = 0; i < ids.size(); ++i)
        if (ids.values[i] > 0)
            ids.values[i] = renumbered[offset[static_cast<std::size_t>(part.values[i] - 1)] +
                                       static_cast<std::size_t>(ids.values[i] - 1)];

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
