// SPDX-License-Identifier: GPL-3.0-or-later
#include "dem/model/cohesive_links.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace tomodem::dem::model {

namespace {

/// Spheres whose centres lie farther than `factor` (R_i + R_max) from every face of the
/// packing's bounding box.
std::vector<char> interior_spheres(const std::vector<engine::Vec3>& x, const std::vector<double>& r,
                                   double factor) {
    engine::Vec3 lo = engine::Vec3::Constant(INFINITY), hi = -lo;
    double r_max = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        lo = lo.cwiseMin(x[i] - engine::Vec3::Constant(r[i]));
        hi = hi.cwiseMax(x[i] + engine::Vec3::Constant(r[i]));
        r_max = std::max(r_max, r[i]);
    }
    std::vector<char> inside(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double reach = factor * (r[i] + r_max);
        inside[i] = ((x[i] - lo).array() >= reach).all() && ((hi - x[i]).array() >= reach).all();
    }
    return inside;
}

/// The smallest λ at which the candidate pairs give `wanted` links (infinite if they do not).
double factor_for(const std::vector<engine::PairWithRatio>& candidates, std::size_t wanted) {
    if (wanted == 0 || candidates.size() < wanted)
        return INFINITY;
    std::vector<double> ratios;
    ratios.reserve(candidates.size());
    for (const auto& c : candidates)
        ratios.push_back(c.ratio);
    std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(wanted - 1),
                     ratios.end());
    return std::max(1.0, ratios[wanted - 1]);
}

} // namespace

CohesiveLinks create_cohesive_links(const std::vector<engine::Vec3>& x,
                                    const std::vector<double>& r, std::optional<double> factor,
                                    double target) {
    CohesiveLinks out;
    const double n = static_cast<double>(x.size());
    if (factor) {
        if (!(*factor >= 1.0) || !std::isfinite(*factor))
            throw InputError(fmt::format("cohesive_radius_factor = {} must be >= 1", *factor));
        out.cohesive_radius_factor = *factor;
        for (const auto& p : engine::find_close_pairs(x, r, *factor, 0.0))
            out.pairs.push_back(p.pair);
    } else {
        const auto wanted = static_cast<std::size_t>(std::llround(0.5 * target * n));
        std::vector<engine::PairWithRatio> candidates;
        double reach = INFINITY;
        for (double search = 1.5; !std::isfinite(reach); search *= 1.25) {
            candidates = engine::find_close_pairs(x, r, std::min(search, largest_auto_factor), 0.0);
            reach = factor_for(candidates, wanted);
            if (search >= largest_auto_factor)
                break;
        }
        if (!std::isfinite(reach))
            throw InputError(fmt::format(
                "cohesive_radius_factor = \"auto\": {} spheres cannot have {} links each on "
                "average with a factor up to {:g}; give the factor explicitly",
                x.size(), target, largest_auto_factor));
        out.cohesive_radius_factor = reach;
        for (const auto& c : candidates)
            if (c.ratio <= reach)
                out.pairs.push_back(c.pair);
    }
    const auto interior = interior_spheres(x, r, out.cohesive_radius_factor);
    out.links_per_sphere = n > 0 ? 2.0 * static_cast<double>(out.pairs.size()) / n : 0.0;
    std::vector<double> links(x.size());
    for (const auto& p : out.pairs) {
        links[static_cast<std::size_t>(p.first)] += 1;
        links[static_cast<std::size_t>(p.second)] += 1;
    }
    double sum = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
        if (interior[i]) {
            sum += links[i];
            ++out.interior_spheres;
        }
    out.interior_links_per_sphere =
        out.interior_spheres > 0 ? sum / static_cast<double>(out.interior_spheres) : 0.0;
    return out;
}

} // namespace tomodem::dem::model
