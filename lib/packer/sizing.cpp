// SPDX-License-Identifier: GPL-3.0-or-later
#include "packer/sizing.hpp"

#include "core/error.hpp"

#include <cmath>
#include <fmt/format.h>

namespace tomodem::packer {

namespace {

// Fit of pack_jerier counts on mesh-cube meshes of a cube (V / L^3 from 17 to 2300, radius
// ratios 1.5 to 8; within 5 %, see bench/packer): N = a (V / L^3)^q ((ratio + 1) / 5)^p.
constexpr double count_a = 180.85;
constexpr double count_q = 0.983;
constexpr double count_p = 1.45;

} // namespace

double expected_sphere_count(const packing::Box& box, double mean_edge_m, double ratio) {
    const double l = mean_edge_m;
    return count_a * std::pow(box.volume() / (l * l * l), count_q) *
           std::pow((ratio + 1) / 5, count_p);
}

double mean_edge_for_count(const packing::Box& box, double spheres, double ratio) {
    if (!(spheres > 0))
        throw InputError("the number of spheres must be positive");
    if (!(ratio >= 1))
        throw InputError(fmt::format("the radius ratio must be at least 1, got {}", ratio));
    const double x =
        std::pow(spheres / (count_a * std::pow((ratio + 1) / 5, count_p)), 1 / count_q);
    return std::cbrt(box.volume() / x);
}

CountFit pack_to_count(const mesh::TetMesh& mesh, const PackerOptions& options, double target,
                       double tolerance, int max_packings, const PackProgress& progress) {
    if (!(target >= 1))
        throw InputError("the target number of spheres must be at least 1");
    CountFit best;
    double best_error = HUGE_VAL;
    double scale = 1, prev_scale = 0, prev_log_count = 0;
    for (int k = 1; k <= max_packings; ++k) {
        PackerOptions o = options;
        o.radius.min_m *= scale;
        o.radius.max_m *= scale;
        auto r = pack_jerier(mesh, o, progress);
        const double count = static_cast<double>(r.packing.size());
        const double error = std::abs(count / target - 1);
        if (error < best_error) {
            best_error = error;
            best.result = std::move(r);
            best.radius_scale = scale;
        }
        best.packings = k;
        if (error <= tolerance)
            break;
        // Count ~ scale^-slope: slope 3 to start, then the secant in log-log.
        double slope = 3;
        const double log_count = std::log(std::max(count, 1.0));
        if (prev_scale > 0 && std::abs(std::log(scale / prev_scale)) > 1e-6) {
            const double s = -(log_count - prev_log_count) / std::log(scale / prev_scale);
            if (s > 0.5 && s < 10)
                slope = s;
        }
        prev_scale = scale;
        prev_log_count = log_count;
        scale *= std::pow(std::max(count, 1.0) / target, 1.0 / slope);
    }
    return best;
}

} // namespace tomodem::packer
