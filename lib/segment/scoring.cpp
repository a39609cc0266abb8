// SPDX-License-Identifier: GPL-3.0-or-later
#include "segment/scoring.hpp"

#include "core/error.hpp"
#include "segment/grains.hpp"
#include "segment/phases.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unordered_map>

namespace tomodem::segment {

namespace {

template <class T>
void check_same_grid(const volume::Volume<T>& truth, const volume::Volume<T>& segmented) {
    if (truth.dims != segmented.dims)
        throw InputError(fmt::format("the truth is {}x{}x{} voxels but the segmentation {}x{}x{}",
                                     truth.dims.nx, truth.dims.ny, truth.dims.nz, segmented.dims.nx,
                                     segmented.dims.ny, segmented.dims.nz));
    // The same voxel counts over other voxel sizes would compare two different specimens.
    if (!volume::same_voxel_size(truth.voxel_size_m, segmented.voxel_size_m))
        throw InputError(fmt::format("the truth's voxels are {} m but the segmentation's {} m",
                                     fmt::join(truth.voxel_size_m, " x "),
                                     fmt::join(segmented.voxel_size_m, " x ")));
}

bool counted(const ObjectMeasures& o, double min_diameter_m) {
    return o.voxels > 0 && o.equivalent_diameter_m >= min_diameter_m;
}

/// Equivalent diameters of the counted objects.
std::vector<double> diameters(const std::vector<ObjectMeasures>& objects, double min_diameter_m) {
    std::vector<double> d;
    for (const auto& o : objects)
        if (counted(o, min_diameter_m))
            d.push_back(o.equivalent_diameter_m);
    return d;
}

} // namespace

Score score_segmentation(const volume::Volume<std::uint8_t>& truth,
                         const volume::Volume<std::uint8_t>& segmented) {
    check_same_grid(truth, segmented);
    Score s;
    for (std::size_t i = 0; i < truth.size(); ++i) {
        const auto t = truth.values[i], g = segmented.values[i];
        if (t > volume::Phase::pore || g > volume::Phase::pore)
            throw InputError(fmt::format("phase label {} is not one of 0..3", int{t > 3 ? t : g}));
        ++s.confusion[t][g];
    }
    std::array<std::uint64_t, 4> in_truth{}, in_segmented{};
    for (std::size_t t = 0; t < 4; ++t)
        for (std::size_t g = 0; g < 4; ++g) {
            in_truth[t] += s.confusion[t][g];
            in_segmented[g] += s.confusion[t][g];
        }
    for (std::size_t p = 0; p < 4; ++p) {
        const auto both = in_truth[p] + in_segmented[p];
        s.dice[p] =
            both ? 2.0 * static_cast<double>(s.confusion[p][p]) / static_cast<double>(both) : 1.0;
    }
    s.truth_fraction = specimen_fractions(in_truth);
    s.segmented_fraction = specimen_fractions(in_segmented);
    return s;
}

ObjectScore score_objects(const volume::Volume<std::int32_t>& truth_ids,
                          const volume::Volume<std::int32_t>& segmented_ids, double size_class_m,
                          double min_diameter_m) {
    check_same_grid(truth_ids, segmented_ids);
    const auto truth = measure_objects(truth_ids), segmented = measure_objects(segmented_ids);
    ObjectScore s;
    const auto truth_d = diameters(truth, min_diameter_m),
               segmented_d = diameters(segmented, min_diameter_m);
    s.truth_count = truth_d.size();
    s.segmented_count = segmented_d.size();
    s.truth_grading = size_distribution(truth_d, size_class_m);
    s.segmented_grading = size_distribution(segmented_d, size_class_m);
    for (auto* g : {&s.truth_grading, &s.segmented_grading}) {
        const std::size_t n =
            std::max(s.truth_grading.count.size(), s.segmented_grading.count.size());
        g->count.resize(n, 0);
        g->volume_fraction.resize(n, 0.0);
    }
    for (std::size_t c = 0; c < s.truth_grading.count.size(); ++c)
        s.grading_max_error =
            std::max(s.grading_max_error, std::abs(s.segmented_grading.volume_fraction[c] -
                                                   s.truth_grading.volume_fraction[c]));

    // Overlap of each (truth, segmented) pair that shares a voxel.
    std::unordered_map<std::uint64_t, std::uint64_t> overlap;
    for (std::size_t i = 0; i < truth_ids.size(); ++i) {
        const auto t = truth_ids.values[i], g = segmented_ids.values[i];
        if (t > 0 && g > 0)
            ++overlap[static_cast<std::uint64_t>(t) << 32 | static_cast<std::uint32_t>(g)];
    }
    // Largest overlap per truth object, the smaller segmented id on a tie.
    std::vector<std::pair<std::uint64_t, std::int32_t>> best(truth.size(), {0, 0});
    for (const auto& [key, n] : overlap) {
        auto& b = best[(key >> 32) - 1];
        const auto g = static_cast<std::int32_t>(key & 0xffffffffu);
        if (n > b.first || (n == b.first && g < b.second))
            b = {n, g};
    }
    for (std::size_t t = 0; t < truth.size(); ++t) {
        if (!counted(truth[t], min_diameter_m))
            continue;
        const auto [n, g] = best[t];
        const double both = static_cast<double>(
            truth[t].voxels + (g > 0 ? segmented[static_cast<std::size_t>(g - 1)].voxels : 0));
        s.matches.push_back({static_cast<std::int32_t>(t + 1), g, truth[t].equivalent_diameter_m,
                             2.0 * static_cast<double>(n) / both});
    }
    if (!s.matches.empty()) {
        std::vector<double> dice;
        double sum = 0;
        for (const auto& m : s.matches) {
            dice.push_back(m.dice);
            sum += m.dice;
        }
        s.matched_dice_mean = sum / static_cast<double>(dice.size());
        std::sort(dice.begin(), dice.end());
        s.matched_dice_median = dice[dice.size() / 2];
    }
    return s;
}

} // namespace tomodem::segment
