#pragma once
// A segmentation scored against a ground-truth label volume (make-phantom's truth): the
// confusion matrix of phase codes, Dice per phase and the error of each phase fraction.
#include "volume/volume.hpp"

#include <array>
#include <cstdint>

namespace tomodem::segment {

struct Score {
    /// confusion[t][s]: voxels of truth phase t labelled s (volume::Phase codes 0..3).
    std::array<std::array<std::uint64_t, 4>, 4> confusion{};
    /// 2 |T ∩ S| / (|T| + |S|) per phase; 1 when a phase is absent from both.
    std::array<double, 4> dice{};
    /// Fractions of the specimen (phases 1..3) in the truth and in the segmentation; [0] = 0.
    std::array<double, 4> truth_fraction{}, segmented_fraction{};

    /// segmented - truth fraction, per phase 1..3 (absolute, not relative).
    double fraction_error(int phase) const {
        return segmented_fraction[static_cast<std::size_t>(phase)] -
               truth_fraction[static_cast<std::size_t>(phase)];
    }
};

/// Throws InputError if the volumes differ in size or hold labels other than 0..3.
Score score_segmentation(const volume::Volume<std::uint8_t>& truth,
                         const volume::Volume<std::uint8_t>& segmented);

} // namespace tomodem::segment
