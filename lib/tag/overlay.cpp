// SPDX-License-Identifier: GPL-3.0-or-later
#include "tag/overlay.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>

namespace tomodem::tag {

using volume::Phase;

void validate_labels(const Labels& labels, const std::string& source) {
    std::size_t specimen = 0;
    for (std::size_t i = 0; i < labels.values.size(); ++i) {
        const int v = labels.values[i];
        if (v > Phase::pore)
            throw InputError(fmt::format("'{}': label {} at voxel {} is not a phase code (0 "
                                         "background, 1 mortar, 2 aggregate, 3 pore)",
                                         source, v, i));
        specimen += v != Phase::background;
    }
    if (specimen == 0)
        throw InputError("'" + source +
                         "': the phase volume holds no specimen voxel (all background)");
}

Vec3 specimen_centroid(const Labels& l) {
    double sx = 0, sy = 0, sz = 0;
    std::size_t n = 0;
    for (std::int64_t z = 0; z < l.dims.nz; ++z)
        for (std::int64_t y = 0; y < l.dims.ny; ++y)
            for (std::int64_t x = 0; x < l.dims.nx; ++x)
                if (l(x, y, z) != Phase::background) {
                    sx += static_cast<double>(x);
                    sy += static_cast<double>(y);
                    sz += static_cast<double>(z);
                    ++n;
                }
    if (n == 0)
        throw InputError("the phase volume holds no specimen voxel");
    const double k = 1.0 / static_cast<double>(n);
    return {(sx * k + 0.5) * l.voxel_size_m[0], (sy * k + 0.5) * l.voxel_size_m[1],
            (sz * k + 0.5) * l.voxel_size_m[2]};
}

VoxelRange voxels_overlapping(const Labels& l, const packing::Box& b) {
    const std::array<std::int64_t, 3> n = {l.dims.nx, l.dims.ny, l.dims.nz};
    VoxelRange r;
    for (int a = 0; a < 3; ++a) {
        const double vs = l.voxel_size_m[a];
        r.lo[a] =
            std::clamp(static_cast<std::int64_t>(std::floor(b.min[a] / vs)), std::int64_t{0}, n[a]);
        r.hi[a] = std::clamp(static_cast<std::int64_t>(std::ceil(b.max[a] / vs)), r.lo[a], n[a]);
    }
    return r;
}

namespace {

std::string mm(const Vec3& v) {
    return fmt::format("({:.3f}, {:.3f}, {:.3f}) mm", 1e3 * v[0], 1e3 * v[1], 1e3 * v[2]);
}

} // namespace

void check_inside_specimen(const Labels& l, const packing::Box& b) {
    const Vec3 extent = {static_cast<double>(l.dims.nx) * l.voxel_size_m[0],
                         static_cast<double>(l.dims.ny) * l.voxel_size_m[1],
                         static_cast<double>(l.dims.nz) * l.voxel_size_m[2]};
    for (int a = 0; a < 3; ++a)
        if (b.min[a] < 0 || b.max[a] > extent[a])
            throw InputError(fmt::format("the specimen cube {} - {} extends beyond the scan volume "
                                         "(0 - {}): move it (--centre) or use a smaller cube",
                                         mm(b.min), mm(b.max), mm(extent)));
    const VoxelRange r = voxels_overlapping(l, b);
    std::size_t outside = 0;
    std::array<std::int64_t, 3> first{-1, -1, -1};
    for (std::int64_t z = r.lo[2]; z < r.hi[2]; ++z)
        for (std::int64_t y = r.lo[1]; y < r.hi[1]; ++y)
            for (std::int64_t x = r.lo[0]; x < r.hi[0]; ++x)
                if (l(x, y, z) == Phase::background) {
                    if (outside++ == 0)
                        first = {x, y, z};
                }
    if (outside > 0)
        throw InputError(fmt::format("the specimen cube {} - {} covers {} background voxels "
                                     "(outside the specimen), the first at voxel ({}, {}, {}): "
                                     "move it (--centre) or use a smaller cube",
                                     mm(b.min), mm(b.max), outside, first[0], first[1], first[2]));
}

std::int32_t Components::at(std::int64_t x, std::int64_t y, std::int64_t z) const {
    if (x < range.lo[0] || y < range.lo[1] || z < range.lo[2] || x >= range.hi[0] ||
        y >= range.hi[1] || z >= range.hi[2])
        return -1;
    const std::int64_t nx = range.hi[0] - range.lo[0], ny = range.hi[1] - range.lo[1];
    return label[static_cast<std::size_t>((x - range.lo[0]) +
                                          nx * ((y - range.lo[1]) + ny * (z - range.lo[2])))];
}

Components components_from_ids(const Labels& l, const volume::Volume<std::int32_t>& ids,
                               std::uint8_t phase, const VoxelRange& range,
                               const std::string& source) {
    if (ids.dims != l.dims)
        throw InputError(fmt::format("'{}': the ids are {}x{}x{} voxels but the labels {}x{}x{}",
                                     source, ids.dims.nx, ids.dims.ny, ids.dims.nz, l.dims.nx,
                                     l.dims.ny, l.dims.nz));
    Components c;
    c.range = range;
    c.label.assign(range.count(), -1);
    std::size_t k = 0;
    for (std::int64_t z = range.lo[2]; z < range.hi[2]; ++z)
        for (std::int64_t y = range.lo[1]; y < range.hi[1]; ++y)
            for (std::int64_t x = range.lo[0]; x < range.hi[0]; ++x, ++k) {
                if (l(x, y, z) != phase)
                    continue;
                const std::int32_t id = ids(x, y, z);
                if (id <= 0)
                    throw InputError(fmt::format("'{}': voxel ({}, {}, {}) is of phase {} but has "
                                                 "no id",
                                                 source, x, y, z, int{phase}));
                c.label[k] = id - 1;
                c.count = std::max(c.count, id);
            }
    return c;
}

Components connected_components(const Labels& l, std::uint8_t phase, const VoxelRange& range) {
    Components c;
    c.range = range;
    const std::int64_t nx = range.hi[0] - range.lo[0], ny = range.hi[1] - range.lo[1],
                       nz = range.hi[2] - range.lo[2];
    c.label.assign(range.count(), -1);
    auto index = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
        return static_cast<std::size_t>(x + nx * (y + ny * z));
    };
    std::vector<std::array<std::int64_t, 3>> stack;
    for (std::int64_t z = 0; z < nz; ++z)
        for (std::int64_t y = 0; y < ny; ++y)
            for (std::int64_t x = 0; x < nx; ++x) {
                if (c.label[index(x, y, z)] >= 0 ||
                    l(x + range.lo[0], y + range.lo[1], z + range.lo[2]) != phase)
                    continue;
                const std::int32_t id = c.count++;
                c.label[index(x, y, z)] = id;
                stack.push_back({x, y, z});
                while (!stack.empty()) {
                    const auto p = stack.back();
                    stack.pop_back();
                    static constexpr int step[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                                       {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
                    for (const auto& s : step) {
                        const std::int64_t qx = p[0] + s[0], qy = p[1] + s[1], qz = p[2] + s[2];
                        if (qx < 0 || qy < 0 || qz < 0 || qx >= nx || qy >= ny || qz >= nz)
                            continue;
                        auto& q = c.label[index(qx, qy, qz)];
                        if (q >= 0 ||
                            l(qx + range.lo[0], qy + range.lo[1], qz + range.lo[2]) != phase)
                            continue;
                        q = id;
                        stack.push_back({qx, qy, qz});
                    }
                }
            }
    return c;
}

PhaseFractions voxel_fractions(const Labels& l, const packing::Box& b) {
    const VoxelRange r = voxels_overlapping(l, b);
    std::array<std::vector<double>, 3> w;
    for (int a = 0; a < 3; ++a)
        for (std::int64_t i = r.lo[a]; i < r.hi[a]; ++i) {
            const double vs = l.voxel_size_m[a];
            w[a].push_back(std::max(0.0, std::min((static_cast<double>(i) + 1) * vs, b.max[a]) -
                                             std::max(static_cast<double>(i) * vs, b.min[a])));
        }
    double by_phase[4] = {0, 0, 0, 0};
    for (std::int64_t z = r.lo[2]; z < r.hi[2]; ++z)
        for (std::int64_t y = r.lo[1]; y < r.hi[1]; ++y) {
            const double wyz = w[1][y - r.lo[1]] * w[2][z - r.lo[2]];
            for (std::int64_t x = r.lo[0]; x < r.hi[0]; ++x)
                by_phase[l(x, y, z)] += w[0][x - r.lo[0]] * wyz;
        }
    const double total = by_phase[0] + by_phase[1] + by_phase[2] + by_phase[3];
    PhaseFractions f;
    if (total > 0) {
        f.mortar = by_phase[Phase::mortar] / total;
        f.aggregate = by_phase[Phase::aggregate] / total;
        f.pore = by_phase[Phase::pore] / total;
    }
    return f;
}

namespace {

/// What a Laguerre cell holds: voxel volume per phase (each voxel weighted by its overlap with
/// the box, as voxel_fractions does) and per aggregate and pore component.
struct CellContent {
    std::array<double, 4> volume{0, 0, 0, 0};
    std::vector<std::pair<std::int32_t, double>> aggregates, pores;
};

void add_to(std::vector<std::pair<std::int32_t, double>>& parts, std::int32_t id, double w) {
    for (auto& [k, v] : parts)
        if (k == id) {
            v += w;
            return;
        }
    parts.emplace_back(id, w);
}

std::int32_t largest(const std::vector<std::pair<std::int32_t, double>>& parts) {
    std::int32_t id = -1;
    double most = 0;
    for (const auto& [k, v] : parts)
        if (v > most) {
            most = v;
            id = k;
        }
    return id;
}

/// The balanced rule: starting from the centre rule, moves cell volume from the phases the
/// assembly holds too much of to those it lacks, switching first the cells that hold the
/// largest share of the lacking phase, as long as each switch brings the fractions closer to
/// the segmented cube's. Convex aggregates and pores lose interface cells under the centre rule
/// (a cell centred on a curved interface lies mostly outside it); this gives them back.
std::size_t balance_phases(const Labels& l, const packing::Box& box, const VoxelRange& range,
                           const Components& aggregates, TagResult& t,
                           std::vector<std::int32_t>& component) {
    const std::size_t n = t.phase.size();
    std::vector<CellContent> content(n);
    const std::int64_t nx = range.hi[0] - range.lo[0], ny = range.hi[1] - range.lo[1];
    auto voxel = [&](std::size_t k) {
        const auto ki = static_cast<std::int64_t>(k);
        return std::array<std::int64_t, 3>{range.lo[0] + ki % nx, range.lo[1] + (ki / nx) % ny,
                                           range.lo[2] + ki / (nx * ny)};
    };
    auto overlap = [&](std::int64_t i, int a) {
        const double vs = l.voxel_size_m[a];
        return std::max(0.0, std::min((static_cast<double>(i) + 1) * vs, box.max[a]) -
                                 std::max(static_cast<double>(i) * vs, box.min[a]));
    };
    for (std::size_t i = 0; i < n; ++i)
        for (const std::int64_t k : t.cells.voxels[i]) {
            const auto v = voxel(static_cast<std::size_t>(k));
            const double w = overlap(v[0], 0) * overlap(v[1], 1) * overlap(v[2], 2);
            const std::uint8_t ph = l(v[0], v[1], v[2]);
            auto& c = content[i];
            c.volume[ph] += w;
            if (ph == Phase::aggregate)
                add_to(c.aggregates, aggregates.at(v[0], v[1], v[2]), w);
            if (ph == Phase::pore)
                add_to(c.pores, t.pores.at(v[0], v[1], v[2]), w);
        }

    const auto cube = voxel_fractions(l, box);
    const double cube_fraction[4] = {0, cube.mortar, cube.aggregate, cube.pore};
    double total = 0, held[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < n; ++i) {
        total += t.cells.volume_m3[i];
        held[t.phase[i]] += t.cells.volume_m3[i];
    }
    std::size_t switched = 0;
    for (bool changed = true; changed;) {
        changed = false;
        for (std::uint8_t a = Phase::mortar; a <= Phase::pore; ++a)
            for (std::uint8_t b = Phase::mortar; b <= Phase::pore; ++b) {
                if (a == b || held[a] <= cube_fraction[a] * total ||
                    held[b] >= cube_fraction[b] * total)
                    continue;
                std::vector<std::pair<double, std::size_t>> candidates;
                for (std::size_t i = 0; i < n; ++i)
                    if (t.phase[i] == a && content[i].volume[b] > 0 && t.cells.volume_m3[i] > 0)
                        candidates.emplace_back(-content[i].volume[b] / t.cells.volume_m3[i], i);
                std::sort(candidates.begin(), candidates.end());
                for (const auto& [share, i] : candidates) {
                    const double excess = held[a] - cube_fraction[a] * total;
                    const double lack = cube_fraction[b] * total - held[b];
                    const double v = t.cells.volume_m3[i];
                    if (excess <= 0 || lack <= 0)
                        break;
                    if (std::abs(excess - v) + std::abs(lack - v) >= excess + lack)
                        continue; // this cell would overshoot
                    held[a] -= v;
                    held[b] += v;
                    t.phase[i] = b;
                    component[i] = b == Phase::aggregate ? largest(content[i].aggregates) : -1;
                    t.pore_id[i] = b == Phase::pore ? largest(content[i].pores) : -1;
                    ++switched;
                    changed = true;
                }
            }
    }
    return switched;
}

} // namespace

TagResult tag_packing(const packing::Packing& p, const Labels& l, const TagOptions& o) {
    if (p.size() == 0)
        throw InputError("the packing holds no sphere");
    const Vec3 extent = {static_cast<double>(l.dims.nx) * l.voxel_size_m[0],
                         static_cast<double>(l.dims.ny) * l.voxel_size_m[1],
                         static_cast<double>(l.dims.nz) * l.voxel_size_m[2]};
    const Vec3 size = {p.box.max[0] - p.box.min[0], p.box.max[1] - p.box.min[1],
                       p.box.max[2] - p.box.min[2]};
    for (int a = 0; a < 3; ++a) {
        if (size[a] > extent[a])
            throw InputError(fmt::format("the packing box ({:.4g} x {:.4g} x {:.4g} m) is larger "
                                         "than the scan ({:.4g} x {:.4g} x {:.4g} m): are both in "
                                         "metres?",
                                         size[0], size[1], size[2], extent[0], extent[1],
                                         extent[2]));
        if (size[a] < 2 * l.voxel_size_m[a])
            throw InputError(fmt::format("the packing box ({:.4g} x {:.4g} x {:.4g} m) spans less "
                                         "than two voxels of the scan ({:.4g} m): are both in "
                                         "metres?",
                                         size[0], size[1], size[2], l.voxel_size_m[a]));
    }
    TagResult t;
    const Vec3 centre = o.centre_m ? *o.centre_m : specimen_centroid(l);
    packing::Box placed;
    for (int a = 0; a < 3; ++a) {
        t.offset_m[a] = centre[a] - 0.5 * (p.box.min[a] + p.box.max[a]);
        placed.min[a] = p.box.min[a] + t.offset_m[a];
        placed.max[a] = p.box.max[a] + t.offset_m[a];
    }
    check_inside_specimen(l, placed);

    const VoxelRange range = voxels_overlapping(l, placed);
    const Components aggregates = o.aggregate_ids
                                      ? components_from_ids(l, *o.aggregate_ids, Phase::aggregate,
                                                            range, o.aggregate_ids_source)
                                      : connected_components(l, Phase::aggregate, range);
    t.pores = connected_components(l, Phase::pore, range);

    const std::size_t n = p.size();
    t.phase.assign(n, Phase::background);
    t.pore_id.assign(n, -1);
    std::vector<std::int32_t> component(n, -1); // aggregate component per sphere
    const std::array<std::int64_t, 3> dims = {l.dims.nx, l.dims.ny, l.dims.nz};
    auto voxel_of = [&](const Vec3& x) {
        std::array<std::int64_t, 3> v;
        for (int a = 0; a < 3; ++a)
            v[a] = std::clamp(static_cast<std::int64_t>(std::floor(x[a] / l.voxel_size_m[a])),
                              std::int64_t{0}, dims[a] - 1);
        return v;
    };
    for (std::size_t i = 0; i < n; ++i) {
        Vec3 x;
        for (int a = 0; a < 3; ++a)
            x[a] = p.position[i][a] + t.offset_m[a];
        const auto v = voxel_of(x);
        std::uint8_t phase = l(v[0], v[1], v[2]);
        std::int32_t agg = aggregates.at(v[0], v[1], v[2]);
        std::int32_t pore = t.pores.at(v[0], v[1], v[2]);
        if (o.rule == Rule::volume) {
            std::array<std::size_t, 4> count{0, 0, 0, 0};
            std::map<std::int32_t, std::size_t> agg_count, pore_count;
            const double r = p.radius[i];
            std::array<std::int64_t, 3> lo, hi;
            for (int a = 0; a < 3; ++a) {
                const double vs = l.voxel_size_m[a];
                lo[a] = std::max<std::int64_t>(
                    0, static_cast<std::int64_t>(std::ceil((x[a] - r) / vs - 0.5)));
                hi[a] = std::min<std::int64_t>(
                    dims[a] - 1, static_cast<std::int64_t>(std::floor((x[a] + r) / vs - 0.5)));
            }
            for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
                for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
                    for (std::int64_t vx = lo[0]; vx <= hi[0]; ++vx) {
                        const double dx =
                            (static_cast<double>(vx) + 0.5) * l.voxel_size_m[0] - x[0];
                        const double dy = (static_cast<double>(y) + 0.5) * l.voxel_size_m[1] - x[1];
                        const double dz = (static_cast<double>(z) + 0.5) * l.voxel_size_m[2] - x[2];
                        if (dx * dx + dy * dy + dz * dz > r * r)
                            continue;
                        const std::uint8_t ph = l(vx, y, z);
                        ++count[ph];
                        if (ph == Phase::aggregate)
                            ++agg_count[aggregates.at(vx, y, z)];
                        if (ph == Phase::pore)
                            ++pore_count[t.pores.at(vx, y, z)];
                    }
            // The majority; a tie keeps the centre's phase if it is among the tied.
            const std::size_t best = *std::max_element(count.begin() + 1, count.end());
            if (best > 0 && count[phase] != best)
                for (std::uint8_t ph = Phase::mortar; ph <= Phase::pore; ++ph)
                    if (count[ph] == best) {
                        phase = ph;
                        break;
                    }
            auto majority = [](const std::map<std::int32_t, std::size_t>& m,
                               std::int32_t fallback) {
                std::int32_t id = fallback;
                std::size_t most = 0;
                for (const auto& [k, c] : m)
                    if (c > most) {
                        most = c;
                        id = k;
                    }
                return id;
            };
            agg = majority(agg_count, agg);
            pore = majority(pore_count, pore);
        }
        t.phase[i] = phase;
        component[i] = phase == Phase::aggregate ? agg : -1;
        t.pore_id[i] = phase == Phase::pore ? pore : -1;
    }

    std::vector<Vec3> centres(n);
    for (std::size_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a)
            centres[i][a] = p.position[i][a] + t.offset_m[a];
    const VoxelLattice lattice{l.voxel_size_m, range.lo, range.hi};
    t.cells = laguerre_diagram(centres, p.radius, placed, o.keep_cells, o.threads,
                               o.rule == Rule::balanced ? &lattice : nullptr);
    if (o.rule == Rule::balanced)
        t.switched = balance_phases(l, placed, range, aggregates, t, component);

    // Aggregate ids numbered 0..K-1 in the order of the components (scan order).
    std::vector<std::int32_t> compact(static_cast<std::size_t>(aggregates.count), -1);
    for (std::size_t i = 0; i < n; ++i)
        if (component[i] >= 0)
            compact[static_cast<std::size_t>(component[i])] = 0;
    for (auto& c : compact)
        if (c == 0)
            c = t.aggregates++;

    auto& out = t.tagged;
    out.box = placed;
    out.aggregate_id.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (t.phase[i] == Phase::pore)
            continue;
        out.position.push_back({p.position[i][0] + t.offset_m[0], p.position[i][1] + t.offset_m[1],
                                p.position[i][2] + t.offset_m[2]});
        out.radius.push_back(p.radius[i]);
        out.id.push_back(p.id[i]);
        out.phase.push_back(t.phase[i]);
        out.aggregate_id.push_back(
            component[i] >= 0 ? compact[static_cast<std::size_t>(component[i])] : -1);
        t.kept.push_back(static_cast<std::int64_t>(i));
    }
    return t;
}

} // namespace tomodem::tag
