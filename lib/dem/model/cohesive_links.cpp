#include "dem/model/cohesive_links.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace tomodem::dem::model {

CohesiveLinks create_cohesive_links(const std::vector<engine::Vec3>& x,
                                    const std::vector<double>& r, std::optional<double> factor,
                                    double target) {
    CohesiveLinks out;
    const double n = static_cast<double>(x.size());
    if (factor) {
        if (!(*factor >= 1.0) || !std::isfinite(*factor))
            throw InputError(fmt::format("cohesive_radius_factor = {} must be >= 1", *factor));
        for (const auto& p : engine::find_close_pairs(x, r, *factor, 0.0))
            out.pairs.push_back(p.pair);
        out.cohesive_radius_factor = *factor;
    } else {
        const auto wanted = static_cast<std::size_t>(std::llround(0.5 * target * n));
        std::vector<engine::PairWithRatio> candidates;
        for (double search = 1.5;; search *= 1.25) {
            candidates = engine::find_close_pairs(x, r, search, 0.0);
            if (candidates.size() >= wanted || search > 3.0)
                break;
        }
        if (candidates.size() < wanted || wanted == 0)
            throw InputError(fmt::format(
                "cohesive_radius_factor = \"auto\": {} spheres cannot have {} links each on "
                "average with a factor up to 3; give the factor explicitly",
                x.size(), target));
        std::vector<double> ratios;
        ratios.reserve(candidates.size());
        for (const auto& c : candidates)
            ratios.push_back(c.ratio);
        std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(wanted - 1),
                         ratios.end());
        out.cohesive_radius_factor = std::max(1.0, ratios[wanted - 1]);
        for (const auto& c : candidates)
            if (c.ratio <= out.cohesive_radius_factor)
                out.pairs.push_back(c.pair);
    }
    out.links_per_sphere = n > 0 ? 2.0 * static_cast<double>(out.pairs.size()) / n : 0.0;
    return out;
}

} // namespace tomodem::dem::model
