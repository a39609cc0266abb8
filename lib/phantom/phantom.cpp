// SPDX-License-Identifier: GPL-3.0-or-later
#include "phantom/phantom.hpp"

#include "core/constants.hpp"
#include "core/error.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <random>

namespace tomodem::phantom {

using volume::Phase;
using Vol8 = volume::Volume<std::uint8_t>;
using VolF = volume::Volume<float>;

namespace {

void check_options(const PhantomOptions& o) {
    auto bad = [](const std::string& m) { throw InputError(m); };
    if (o.dims.nx < 8 || o.dims.ny < 8 || o.dims.nz < 1)
        bad("the phantom needs at least 8x8x1 voxels");
    if (!(o.voxel_size_m > 0))
        bad("the voxel size must be positive");
    for (double f : {o.mortar_fraction, o.aggregate_fraction, o.pore_fraction})
        if (!(f >= 0 && f <= 1))
            bad("volume fractions must lie in [0, 1]");
    const double sum = o.mortar_fraction + o.aggregate_fraction + o.pore_fraction;
    if (std::abs(sum - 1) > 1e-3)
        bad(fmt::format("mortar, aggregate and pore fractions sum to {:.4f}, not 1", sum));
    if (o.aggregate_fraction > 0.5)
        bad("aggregate fractions above 0.5 cannot be placed without overlap");
    if (o.pore_fraction > 0.2)
        bad("pore fractions above 0.2 are not supported");
    if (!(o.aggregate_min_diameter_m > 0) ||
        o.aggregate_min_diameter_m > o.aggregate_max_diameter_m)
        bad("aggregate diameters need 0 < min <= max");
    if (!(o.pore_min_diameter_m > 0) || o.pore_min_diameter_m > o.pore_max_diameter_m)
        bad("pore diameters need 0 < min <= max");
    if (!(o.aggregate_min_aspect > 0 && o.aggregate_min_aspect <= 1))
        bad("the aggregate aspect ratio must lie in (0, 1]");
    if (!(o.specimen_diameter_fraction > 0 && o.specimen_diameter_fraction <= 1))
        bad("the specimen diameter fraction must lie in (0, 1]");
    if (o.noise_std < 0 || o.blur_sigma_voxels < 0 || o.cupping < 0 || o.cupping >= 1)
        bad("noise, blur and cupping must be non-negative (cupping < 1)");
    for (double level : {o.air_level, o.mortar_level, o.aggregate_level})
        if (!(level >= 0 && level <= 65535))
            bad("gray levels must lie in [0, 65535]");
    if (!(o.mortar_texture_std >= 0) ||
        !(o.texture_grain_voxels > 0 && o.texture_grain_voxels <= 8))
        bad("the texture needs a non-negative std and a grain size in (0, 8] voxels");
    if (o.ring_count < 0 || o.ring_count > 10000 || !(o.ring_amplitude >= 0) ||
        !(o.ring_width_voxels > 0 && o.ring_width_voxels <= 8))
        bad("rings need a count in [0, 10000], a non-negative amplitude and a width in (0, 8] "
            "voxels");
}

/// An ellipsoid in voxel units: inside iff |S^-1 R^T (p - c)| <= 1.
struct Ellipsoid {
    Eigen::Vector3d centre;
    Eigen::Matrix3d rotation;
    Eigen::Vector3d semi_axes;

    double bounding_radius() const { return semi_axes.maxCoeff(); }
    bool contains(const Eigen::Vector3d& p, double inflate) const {
        const Eigen::Vector3d q = rotation.transpose() * (p - centre);
        const Eigen::Vector3d s = semi_axes.array() + inflate;
        return (q.array() / s.array()).square().sum() <= 1.0;
    }
};

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
    // Shoemake's uniform unit quaternion, from our own generator so results follow the seed.
    std::uniform_real_distribution<double> u(0, 1);
    const double u1 = u(rng), u2 = u(rng), u3 = u(rng);
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    Eigen::Quaterniond q(a * std::sin(2 * pi * u2), a * std::cos(2 * pi * u2),
                         b * std::sin(2 * pi * u3), b * std::cos(2 * pi * u3));
    return q.normalized().toRotationMatrix();
}

/// Diameter from a truncated power law p(d) ~ d^-exponent on [lo, hi] (inverse CDF).
double sample_diameter(std::mt19937_64& rng, double lo, double hi, double exponent) {
    std::uniform_real_distribution<double> u(0, 1);
    if (hi <= lo)
        return lo;
    const double k = 1 - exponent;
    const double a = std::pow(lo, k), b = std::pow(hi, k);
    return std::pow(a + u(rng) * (b - a), 1 / k);
}

struct Cylinder {
    double cx, cy, radius; // voxel units
    double r2(double x, double y) const { return (x - cx) * (x - cx) + (y - cy) * (y - cy); }
};

/// Places inclusions of one phase by random sequential addition, largest first, until the
/// voxel count reaches the target. Inclusions stay apart by a gap (about one voxel, so each one
/// is a separate connected object but for a rare shared face: the ellipsoid inflated by a voxel
/// only approximates its parallel surface; zero lets them touch but not overlap), and may only
/// replace `host` voxels.
class Placer {
public:
    Placer(Vol8& labels, const Cylinder& cyl, std::mt19937_64& rng)
        : labels_(labels), cyl_(cyl), rng_(rng) {}

    struct Result {
        std::size_t voxels = 0, count = 0;
    };

    template <class OnVoxel>
    Result fill(std::size_t target_voxels, double d_min, double d_max, double exponent,
                double min_aspect, double gap, Phase phase, Phase host, OnVoxel on_placed) {
        gap_ = gap;
        Result res;
        const double min_volume = pi / 6 * d_min * d_min * d_min;
        auto place = [&](double d) {
            for (int shrink = 0; shrink < 8; ++shrink, d = std::max(d_min, d * 0.85)) {
                for (int attempt = 0; attempt < 3000; ++attempt) {
                    std::size_t n = 0;
                    if (try_place(random_ellipsoid(d, min_aspect), phase, host, n, on_placed)) {
                        res.voxels += n;
                        ++res.count;
                        return true;
                    }
                }
                if (d == d_min)
                    break;
            }
            return false;
        };
        // Largest first: random sequential addition packs far denser in that order.
        std::vector<double> sizes;
        for (double volume = 0; volume < 0.97 * static_cast<double>(target_voxels);) {
            sizes.push_back(sample_diameter(rng_, d_min, d_max, exponent));
            volume += pi / 6 * std::pow(sizes.back(), 3);
        }
        std::sort(sizes.rbegin(), sizes.rend());
        for (double d : sizes) {
            if (res.voxels + min_volume / 2 >= target_voxels)
                break;
            place(d);
        }
        // Close the gap with inclusions no larger than what is missing, so the count never
        // overshoots by more than half the smallest inclusion.
        int failures = 0;
        while (res.voxels + min_volume / 2 < target_voxels && failures < 20) {
            const double remaining = static_cast<double>(target_voxels - res.voxels);
            const double hi = std::max(d_min, std::min(d_max, std::cbrt(6 * remaining / pi)));
            failures = place(sample_diameter(rng_, d_min, hi, exponent)) ? 0 : failures + 1;
        }
        return res;
    }

private:
    Ellipsoid random_ellipsoid(double d, double min_aspect) {
        std::uniform_real_distribution<double> u(0, 1);
        Eigen::Vector3d axes(1.0, min_aspect + (1 - min_aspect) * u(rng_),
                             min_aspect + (1 - min_aspect) * u(rng_));
        // Same volume as the sphere of diameter d.
        axes *= (d / 2) / std::cbrt(axes.prod());
        Ellipsoid e;
        e.semi_axes = axes;
        e.rotation = random_rotation(rng_);
        const double rmax = cyl_.radius - axes.maxCoeff() - 1;
        const double r = std::max(0.0, rmax) * std::sqrt(u(rng_));
        const double t = 2 * pi * u(rng_);
        const double nz = static_cast<double>(labels_.dims.nz);
        // Inclusions may be cut by the first and last slices, as in a scan of a longer specimen.
        e.centre = {cyl_.cx + r * std::cos(t), cyl_.cy + r * std::sin(t),
                    -axes.maxCoeff() / 2 + (nz + axes.maxCoeff()) * u(rng_)};
        return e;
    }

    template <class OnVoxel>
    bool try_place(const Ellipsoid& e, Phase phase, Phase host, std::size_t& count,
                   OnVoxel on_placed) {
        const auto& d = labels_.dims;
        {
            // Most late attempts land inside an earlier inclusion: reject them in O(1).
            const auto cx = static_cast<std::int64_t>(e.centre.x());
            const auto cy = static_cast<std::int64_t>(e.centre.y());
            const auto cz =
                std::clamp<std::int64_t>(static_cast<std::int64_t>(e.centre.z()), 0, d.nz - 1);
            if (cx < 0 || cy < 0 || cx >= d.nx || cy >= d.ny || labels_(cx, cy, cz) != host)
                return false;
        }
        const double reach = e.bounding_radius() + 1.5;
        const auto lo = [&](double c) { return static_cast<std::int64_t>(std::floor(c - reach)); };
        const auto hi = [&](double c) { return static_cast<std::int64_t>(std::ceil(c + reach)); };
        const std::int64_t x0 = std::max<std::int64_t>(0, lo(e.centre.x())),
                           x1 = std::min<std::int64_t>(d.nx - 1, hi(e.centre.x()));
        const std::int64_t y0 = std::max<std::int64_t>(0, lo(e.centre.y())),
                           y1 = std::min<std::int64_t>(d.ny - 1, hi(e.centre.y()));
        const std::int64_t z0 = std::max<std::int64_t>(0, lo(e.centre.z())),
                           z1 = std::min<std::int64_t>(d.nz - 1, hi(e.centre.z()));
        // A voxel that touches another inclusion of this phase, or lies inside and off the host.
        auto rejects = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
            const Eigen::Vector3d p(x + 0.5, y + 0.5, z + 0.5);
            if (!e.contains(p, gap_))
                return false;
            const auto label = labels_(x, y, z);
            return label == phase || (label != host && e.contains(p, 0.0));
        };
        // Most late attempts overlap earlier inclusions: the same test on every third voxel
        // finds that far sooner than the full scan below, with the same outcome.
        for (std::int64_t z = z0; z <= z1; z += 3)
            for (std::int64_t y = y0; y <= y1; y += 3)
                for (std::int64_t x = x0; x <= x1; x += 3)
                    if (rejects(x, y, z))
                        return false;
        cells_.clear();
        for (std::int64_t z = z0; z <= z1; ++z)
            for (std::int64_t y = y0; y <= y1; ++y)
                for (std::int64_t x = x0; x <= x1; ++x) {
                    if (rejects(x, y, z))
                        return false;
                    if (e.contains(Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5), 0.0))
                        cells_.push_back(labels_.index(x, y, z));
                }
        if (cells_.empty())
            return false;
        for (auto i : cells_)
            labels_.values[i] = phase;
        on_placed(cells_);
        count = cells_.size();
        return true;
    }

    Vol8& labels_;
    Cylinder cyl_;
    std::mt19937_64& rng_;
    double gap_ = 1;
    std::vector<std::size_t> cells_;
};

std::vector<float> gaussian_kernel(double sigma) {
    const int radius = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
    std::vector<float> k(static_cast<std::size_t>(2 * radius + 1));
    double sum = 0;
    for (int i = -radius; i <= radius; ++i) {
        const double w = std::exp(-0.5 * i * i / (sigma * sigma));
        k[static_cast<std::size_t>(i + radius)] = static_cast<float>(w);
        sum += w;
    }
    for (auto& w : k)
        w = static_cast<float>(w / sum);
    return k;
}

/// Separable convolution along each axis, clamping at the borders.
void blur(VolF& v, double sigma) {
    if (sigma <= 0)
        return;
    const auto k = gaussian_kernel(sigma);
    const int r = static_cast<int>(k.size() / 2);
    const auto& d = v.dims;
    const std::int64_t n[3] = {d.nx, d.ny, d.nz};
    const std::int64_t stride[3] = {1, d.nx, d.nx * d.ny};
    for (int axis = 0; axis < 3; ++axis) {
        const std::int64_t len = n[axis];
        const std::int64_t lines = static_cast<std::int64_t>(v.size()) / len;
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
#pragma omp parallel
        {
            std::vector<float> line(static_cast<std::size_t>(len));
#pragma omp for schedule(static)
            for (std::int64_t l = 0; l < lines; ++l) {
                const std::int64_t i1 = l % n[a1], i2 = l / n[a1];
                const std::int64_t base = i1 * stride[a1] + i2 * stride[a2];
                for (std::int64_t i = 0; i < len; ++i)
                    line[static_cast<std::size_t>(i)] =
                        v.values[static_cast<std::size_t>(base + i * stride[axis])];
                for (std::int64_t i = 0; i < len; ++i) {
                    double acc = 0;
                    for (int j = -r; j <= r; ++j) {
                        const std::int64_t s = std::clamp<std::int64_t>(i + j, 0, len - 1);
                        acc +=
                            k[static_cast<std::size_t>(j + r)] * line[static_cast<std::size_t>(s)];
                    }
                    v.values[static_cast<std::size_t>(base + i * stride[axis])] =
                        static_cast<float>(acc);
                }
            }
        }
    }
}

/// A generator per slice and stream, so noise fields do not depend on the thread count.
std::mt19937_64 slice_rng(std::uint64_t seed, std::uint64_t stream, std::int64_t z) {
    std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                      static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(z)};
    return std::mt19937_64(seq);
}

} // namespace

Phantom make_phantom(const PhantomOptions& o, const std::function<void(double)>& progress) {
    check_options(o);
    auto report = [&](double f) {
        if (progress)
            progress(f);
    };
    const std::array<double, 3> vs{o.voxel_size_m, o.voxel_size_m, o.voxel_size_m};
    Phantom ph;
    ph.labels = Vol8(o.dims, vs, Phase::background);
    auto& labels = ph.labels;
    const auto& d = o.dims;

    const Cylinder cyl{d.nx / 2.0, d.ny / 2.0,
                       o.specimen_diameter_fraction * static_cast<double>(std::min(d.nx, d.ny)) /
                           2};
    std::size_t specimen = 0;
    for (std::int64_t z = 0; z < d.nz; ++z)
        for (std::int64_t y = 0; y < d.ny; ++y)
            for (std::int64_t x = 0; x < d.nx; ++x)
                if (cyl.r2(x + 0.5, y + 0.5) <= cyl.radius * cyl.radius) {
                    labels(x, y, z) = Phase::mortar;
                    ++specimen;
                }
    if (specimen == 0)
        throw InputError("the specimen cylinder holds no voxel");

    // Gray levels are written as inclusions are placed, so no per-voxel object index is needed
    // but on request (object_ids).
    VolF gray(d, vs, static_cast<float>(o.air_level));
    std::mt19937_64 rng(o.seed);
    std::normal_distribution<double> standard(0, 1);
    Placer placer(labels, cyl, rng);
    const double to_voxels = 1 / o.voxel_size_m;

    if (o.object_ids) {
        ph.aggregate_ids = volume::Volume<std::int32_t>(d, vs, 0);
        ph.pore_ids = volume::Volume<std::int32_t>(d, vs, 0);
    }
    // Ids follow the placement order, the count of objects placed so far.
    auto mark = [&](volume::Volume<std::int32_t>& ids, std::int32_t& last,
                    const std::vector<std::size_t>& cells) {
        ++last;
        if (o.object_ids)
            for (auto i : cells)
                ids.values[i] = last;
    };
    std::int32_t last_aggregate = 0, last_pore = 0;
    const auto aggregates =
        placer.fill(static_cast<std::size_t>(
                        std::llround(o.aggregate_fraction * static_cast<double>(specimen))),
                    o.aggregate_min_diameter_m * to_voxels, o.aggregate_max_diameter_m * to_voxels,
                    2.5, o.aggregate_min_aspect, o.touching_aggregates ? 0.0 : 1.0,
                    Phase::aggregate, Phase::mortar, [&](const std::vector<std::size_t>& cells) {
                        const auto level = static_cast<float>(
                            o.aggregate_level + o.aggregate_level_spread * standard(rng));
                        for (auto i : cells)
                            gray.values[i] = level;
                        mark(ph.aggregate_ids, last_aggregate, cells);
                    });
    report(0.4);
    const auto pores = placer.fill(
        static_cast<std::size_t>(std::llround(o.pore_fraction * static_cast<double>(specimen))),
        o.pore_min_diameter_m * to_voxels, o.pore_max_diameter_m * to_voxels, 2.5, 0.7, 1.0,
        Phase::pore, Phase::mortar,
        [&](const std::vector<std::size_t>& cells) { mark(ph.pore_ids, last_pore, cells); });
    report(0.6);

    // Mortar texture: white noise blurred to grain size, rescaled to the requested std.
    {
        VolF texture(d, vs, 0.0f);
#pragma omp parallel for schedule(static)
        for (std::int64_t z = 0; z < d.nz; ++z) {
            auto local = slice_rng(o.seed, 1, z);
            std::normal_distribution<float> n01(0, 1);
            float* p = texture.values.data() + static_cast<std::size_t>(z) * texture.slice_size();
            for (std::size_t i = 0; i < texture.slice_size(); ++i)
                p[i] = n01(local);
        }
        const double grain_sigma = o.texture_grain_voxels;
        blur(texture, grain_sigma);
        double k2 = 0;
        for (float w : gaussian_kernel(grain_sigma))
            k2 += static_cast<double>(w) * w;
        const auto scale = static_cast<float>(o.mortar_texture_std / std::pow(k2, 1.5));
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < static_cast<std::int64_t>(gray.size()); ++i) {
            const auto u = static_cast<std::size_t>(i);
            if (labels.values[u] == Phase::mortar)
                gray.values[u] = static_cast<float>(o.mortar_level) + scale * texture.values[u];
        }
    }
    report(0.75);

    blur(gray, o.blur_sigma_voxels);
    report(0.9);

    // The rings' offset against the distance from the scan's centre, tabulated at a tenth of a
    // voxel: one draw of radii and amplitudes, the same in every slice.
    constexpr double ring_table_step = 0.1;
    std::vector<double> ring_offset;
    if (o.ring_count > 0) {
        const double field = std::hypot(d.nx, d.ny) / 2;
        ring_offset.assign(static_cast<std::size_t>(field / ring_table_step) + 2, 0.0);
        std::mt19937_64 ring_rng(o.seed ^ 0x9e3779b97f4a7c15ULL);
        std::uniform_real_distribution<double> where(0, std::min(d.nx, d.ny) / 2.0);
        std::normal_distribution<double> n01(0, 1);
        for (int r = 0; r < o.ring_count; ++r) {
            const double radius = where(ring_rng), amplitude = o.ring_amplitude * n01(ring_rng);
            for (std::size_t t = 0; t < ring_offset.size(); ++t) {
                const double u =
                    (static_cast<double>(t) * ring_table_step - radius) / o.ring_width_voxels;
                ring_offset[t] += amplitude * std::exp(-0.5 * u * u);
            }
        }
    }
    ph.gray = volume::Volume<std::uint16_t>(d, vs, 0);
#pragma omp parallel for schedule(static)
    for (std::int64_t z = 0; z < d.nz; ++z) {
        auto local = slice_rng(o.seed, 2, z);
        std::normal_distribution<double> noise(0, 1);
        for (std::int64_t y = 0; y < d.ny; ++y)
            for (std::int64_t x = 0; x < d.nx; ++x) {
                const auto i = gray.index(x, y, z);
                const double rr = cyl.r2(x + 0.5, y + 0.5) / (cyl.radius * cyl.radius);
                const double cup = rr < 1 ? 1 - o.cupping * (1 - rr) : 1.0;
                double v = gray.values[i] * cup + o.noise_std * noise(local);
                if (!ring_offset.empty())
                    v += ring_offset[static_cast<std::size_t>(std::lround(
                        std::hypot(x + 0.5 - d.nx / 2.0, y + 0.5 - d.ny / 2.0) / ring_table_step))];
                ph.gray.values[i] =
                    static_cast<std::uint16_t>(std::clamp(std::lround(v), 0L, 65535L));
            }
    }

    auto& s = ph.stats;
    s.specimen_voxels = specimen;
    std::size_t count[4] = {0, 0, 0, 0};
    double sum[4] = {0, 0, 0, 0}, sum2[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < labels.size(); ++i) {
        const int l = labels.values[i];
        const double g = ph.gray.values[i];
        ++count[l];
        sum[l] += g;
        sum2[l] += g * g;
    }
    for (int l = 0; l < 4; ++l)
        if (count[l]) {
            const double c = static_cast<double>(count[l]);
            s.gray_mean[l] = sum[l] / c;
            s.gray_std[l] = std::sqrt(std::max(0.0, sum2[l] / c - s.gray_mean[l] * s.gray_mean[l]));
        }
    const auto fs = static_cast<double>(specimen);
    s.mortar_fraction = static_cast<double>(count[Phase::mortar]) / fs;
    s.aggregate_fraction = static_cast<double>(count[Phase::aggregate]) / fs;
    s.pore_fraction = static_cast<double>(count[Phase::pore]) / fs;
    s.aggregate_count = aggregates.count;
    s.pore_count = pores.count;
    report(1.0);
    return ph;
}

} // namespace tomodem::phantom
