#include "segment/distance.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace tomodem::segment {

namespace {

constexpr float infinity = std::numeric_limits<float>::infinity();

/// One pass along a line: out[p] = min_q (f[q] + (w (p - q))^2), by the lower envelope of the
/// parabolas rooted at the finite samples. `v` and `z` are scratch buffers.
void envelope_1d(const float* f, float* out, std::int64_t n, double w, std::vector<std::int64_t>& v,
                 std::vector<double>& z) {
    v.resize(static_cast<std::size_t>(n));
    z.resize(static_cast<std::size_t>(n + 1));
    const double w2 = w * w;
    std::int64_t k = -1;
    for (std::int64_t q = 0; q < n; ++q) {
        if (!std::isfinite(f[q]))
            continue;
        const double fq = f[q] + w2 * static_cast<double>(q) * static_cast<double>(q);
        double s = 0;
        while (k >= 0) {
            const std::int64_t p = v[static_cast<std::size_t>(k)];
            const double fp = f[p] + w2 * static_cast<double>(p) * static_cast<double>(p);
            s = (fq - fp) / (2 * w2 * static_cast<double>(q - p));
            if (s > z[static_cast<std::size_t>(k)])
                break;
            --k;
        }
        ++k;
        v[static_cast<std::size_t>(k)] = q;
        z[static_cast<std::size_t>(k)] = k == 0 ? -std::numeric_limits<double>::infinity() : s;
        z[static_cast<std::size_t>(k + 1)] = std::numeric_limits<double>::infinity();
    }
    if (k < 0) {
        for (std::int64_t p = 0; p < n; ++p)
            out[p] = infinity;
        return;
    }
    std::int64_t j = 0;
    for (std::int64_t p = 0; p < n; ++p) {
        while (z[static_cast<std::size_t>(j + 1)] < static_cast<double>(p))
            ++j;
        const std::int64_t q = v[static_cast<std::size_t>(j)];
        const double d = w * static_cast<double>(p - q);
        out[p] = static_cast<float>(f[q] + d * d);
    }
}

} // namespace

volume::Volume<float> squared_distance_to(const volume::Volume<std::uint8_t>& set,
                                          double max_distance) {
    const auto& d = set.dims;
    volume::Volume<float> dist(d, set.voxel_size_m, infinity);
    const auto cap = static_cast<float>(max_distance * max_distance);
    const auto n = static_cast<std::int64_t>(set.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i)
        if (set.values[static_cast<std::size_t>(i)])
            dist.values[static_cast<std::size_t>(i)] = 0.0f;

    const std::int64_t len[3] = {d.nx, d.ny, d.nz};
    const std::int64_t stride[3] = {1, d.nx, d.nx * d.ny};
    for (int axis = 0; axis < 3; ++axis) {
        const double weight =
            set.voxel_size_m[static_cast<std::size_t>(axis)] / set.voxel_size_m[0];
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        const std::int64_t lines = n / len[axis];
#pragma omp parallel
        {
            std::vector<float> in(static_cast<std::size_t>(len[axis])),
                out(static_cast<std::size_t>(len[axis]));
            std::vector<std::int64_t> v;
            std::vector<double> z;
#pragma omp for schedule(static)
            for (std::int64_t l = 0; l < lines; ++l) {
                const std::int64_t base = (l % len[a1]) * stride[a1] + (l / len[a1]) * stride[a2];
                float* p = dist.values.data() + base;
                for (std::int64_t i = 0; i < len[axis]; ++i)
                    in[static_cast<std::size_t>(i)] = p[i * stride[axis]];
                envelope_1d(in.data(), out.data(), len[axis], weight, v, z);
                // Values beyond the bound cannot lead to a distance within it.
                for (std::int64_t i = 0; i < len[axis]; ++i) {
                    const float o = out[static_cast<std::size_t>(i)];
                    p[i * stride[axis]] = o > cap ? infinity : o;
                }
            }
        }
    }
    return dist;
}

} // namespace tomodem::segment
