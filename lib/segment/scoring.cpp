#include "segment/scoring.hpp"

#include "core/error.hpp"
#include "segment/phases.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace tomodem::segment {

Score score_segmentation(const volume::Volume<std::uint8_t>& truth,
                         const volume::Volume<std::uint8_t>& segmented) {
    if (truth.dims != segmented.dims)
        throw InputError(fmt::format("the truth is {}x{}x{} voxels but the segmentation {}x{}x{}",
                                     truth.dims.nx, truth.dims.ny, truth.dims.nz, segmented.dims.nx,
                                     segmented.dims.ny, segmented.dims.nz));
    // The same voxel counts over other voxel sizes would compare two different specimens.
    if (!volume::same_voxel_size(truth.voxel_size_m, segmented.voxel_size_m))
        throw InputError(fmt::format("the truth's voxels are {} m but the segmentation's {} m",
                                     fmt::join(truth.voxel_size_m, " x "),
                                     fmt::join(segmented.voxel_size_m, " x ")));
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

} // namespace tomodem::segment
